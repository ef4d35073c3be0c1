//! The regression gate: this run's scene reports against a saved
//! `report.json` (`caster validate --baseline FILE`).
//!
//! Every scene run (scene, subject, settings profile) present in both is
//! compared on its verdict and on its impulse's error from the scene's own
//! reference (`reference.impulse_n_s`, the number the verdict is about).
//! A verdict that went from pass to fail, an error whose magnitude grew by
//! more than [`Thresholds::error_growth`], and an error that is no longer
//! measured (the engine produced no impact) are regressions; the opposite
//! moves are improvements. A run with no error on either side (a scene
//! judged by its residuals, where no exact model gives a reference) whose
//! measured impulse moved by more than the same fraction of itself is
//! listed as moved: nothing says whether for better or worse, and the gate
//! does not fail on it, but a person reads it (MuJoCo's cylinder-wheel
//! impact moved by 10.9 % between two releases that way:
//! `docs/history/mujoco-python.md`). Both files are read the same way, from their
//! JSON, so a baseline written by an older build compares as long as it
//! has the few fields read here.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde_json::Value;

use caster_harness::report::SceneReport;

mod compare;
pub use compare::{CHANGES_SHOWN, Change, Comparison, Move, compare, compare_runs};

/// How much the magnitude of a scene's relative impulse error may grow
/// before it is a regression: 1e-4, a hundredth of a percentage point.
/// A subject's report is the same bit for bit from run to run (the
/// judged subject's held by `tests/tests/determinism.rs`; Drake's 258
/// scene runs were unchanged across four releases, PyBullet's across two:
/// `docs/history/`), so any growth is a change of the engine or of its
/// settings; the threshold only keeps a floating-point
/// reordering (another compiler, another CPU) from being called one. It
/// is a fiftieth of the tightest per-scene impulse tolerance (0.5 %) and a
/// tenth of the median target (0.1 %).
pub const ERROR_GROWTH: f64 = 1e-4;

/// The gate's thresholds.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Thresholds {
    /// The growth of `|error|` (a fraction, not a percentage) beyond which
    /// a scene regressed.
    pub error_growth: f64,
}

impl Default for Thresholds {
    fn default() -> Self {
        Self {
            error_growth: ERROR_GROWTH,
        }
    }
}

/// A baseline that cannot be read, located at the file and the key.
#[derive(Debug, thiserror::Error)]
pub enum BaselineError {
    /// The file cannot be read.
    #[error("{}: cannot read the baseline: {source}", path.display())]
    Io {
        /// The baseline file.
        path: PathBuf,
        /// Why.
        source: std::io::Error,
    },
    /// The file is not JSON.
    #[error("{}: not a report.json (line {line}, column {column}): {message}", path.display())]
    Json {
        /// The baseline file.
        path: PathBuf,
        /// Where.
        line: usize,
        /// Where.
        column: usize,
        /// What the parser said.
        message: String,
    },
    /// A field the gate reads is missing or of the wrong type.
    #[error("{}: `{key}`: expected {expected}", path.display())]
    Field {
        /// The baseline file.
        path: PathBuf,
        /// The key, as a path into the JSON (`scenes[3].passed`).
        key: String,
        /// What was expected there.
        expected: &'static str,
    },
}

/// One scene run, as the gate sees it.
#[derive(Debug, Clone, PartialEq)]
pub struct Run {
    /// Its key: scene, subject, settings profile.
    pub key: RunKey,
    /// Whether it passed its checks.
    pub passed: bool,
    /// `(J_sim − J_reference)/J_reference`, when both exist.
    pub error: Option<f64>,
    /// The measured impulse `J_sim` (N·s), when there is one.
    pub impulse_n_s: Option<f64>,
    /// The engine's version, when the report names one.
    pub version: Option<String>,
    /// Its first failure, when it failed.
    pub first_failure: Option<String>,
}

/// A scene run's identity.
#[derive(Debug, Clone, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct RunKey {
    /// The scene id.
    pub scene: String,
    /// The subject.
    pub subject: String,
    /// The settings profile (`as_stated`, `defaults`, `best`, `custom`).
    pub profile: String,
}

impl std::fmt::Display for RunKey {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{} on {} ({})", self.scene, self.subject, self.profile)
    }
}

/// The profile name of a run without a `profile` field (the judged
/// subject's, run as the scene states).
const AS_STATED: &str = "as_stated";

impl Run {
    /// One element of a report's `scenes`; `Err` names the missing key
    /// relative to the element.
    fn from_json(v: &Value) -> Result<Self, (&'static str, &'static str)> {
        let text = |key: &'static str| {
            v.get(key)
                .and_then(Value::as_str)
                .map(str::to_owned)
                .ok_or((key, "a string"))
        };
        let key = RunKey {
            scene: text("scene")?,
            subject: text("subject")?,
            profile: match v.get("profile") {
                None | Some(Value::Null) => AS_STATED.to_owned(),
                Some(p) => p
                    .get("profile")
                    .and_then(Value::as_str)
                    .ok_or(("profile.profile", "a string"))?
                    .to_owned(),
            },
        };
        let passed = v
            .get("passed")
            .and_then(Value::as_bool)
            .ok_or(("passed", "true or false"))?;
        let number = |a: &str, b: &str| v.get(a)?.get(b)?.as_f64();
        let impulse_n_s = number("sim", "impulse_n_s");
        let error = number("reference", "impulse_n_s")
            .zip(impulse_n_s)
            .map(|(reference, sim)| (sim - reference) / reference);
        let engine = v.get("engine");
        let version = ["version", "rapier", "mujoco"]
            .iter()
            .find_map(|k| engine?.get(*k)?.as_str())
            .map(str::to_owned);
        let first_failure = v
            .get("failures")
            .and_then(Value::as_array)
            .and_then(|f| f.first())
            .and_then(Value::as_str)
            .map(first_line);
        Ok(Self {
            key,
            passed,
            error,
            impulse_n_s,
            version,
            first_failure,
        })
    }

    /// A scene report of this run.
    ///
    /// # Panics
    /// Never: a scene report always serializes with the fields read.
    #[must_use]
    pub fn of(report: &SceneReport) -> Self {
        let v = serde_json::to_value(report).unwrap_or(Value::Null);
        // The report's own fields are there by construction; were one
        // not, the run reads as a failure with no error, never a pass.
        Self::from_json(&v).unwrap_or_else(|_| Self {
            key: RunKey {
                scene: report.scene.clone(),
                subject: report.subject.to_owned(),
                profile: report.profile.profile.to_string(),
            },
            passed: false,
            error: None,
            impulse_n_s: None,
            version: None,
            first_failure: Some("the report did not serialize".to_owned()),
        })
    }
}

/// The most characters of a failure the gate quotes.
pub const FAILURE_QUOTED_CHARS: usize = 160;

/// A failure's first line, cut at [`FAILURE_QUOTED_CHARS`] (a child
/// process's failure carries its stderr; the report has all of it).
fn first_line(failure: &str) -> String {
    let line = failure.lines().next().unwrap_or_default();
    match line.char_indices().nth(FAILURE_QUOTED_CHARS) {
        Some((cut, _)) => format!("{}…", &line[..cut]),
        None => line.to_owned(),
    }
}

/// A saved report's scene runs.
#[derive(Debug, Clone)]
pub struct Baseline {
    /// The file it was read from.
    pub path: PathBuf,
    /// Its runs by key.
    pub runs: BTreeMap<RunKey, Run>,
}

impl Baseline {
    /// Read a `report.json` written by `caster validate`.
    ///
    /// # Errors
    /// The file cannot be read, is not JSON, or a scene lacks a field the
    /// gate reads: the error names the file and the key.
    pub fn read(path: &Path) -> Result<Self, BaselineError> {
        let text = std::fs::read_to_string(path).map_err(|source| BaselineError::Io {
            path: path.to_owned(),
            source,
        })?;
        Self::parse(path, &text)
    }

    /// [`Baseline::read`] of text already read.
    ///
    /// # Errors
    /// As [`Baseline::read`].
    pub fn parse(path: &Path, text: &str) -> Result<Self, BaselineError> {
        let value: Value = serde_json::from_str(text).map_err(|e| BaselineError::Json {
            path: path.to_owned(),
            line: e.line(),
            column: e.column(),
            message: e.to_string(),
        })?;
        let field = |key: String, expected| BaselineError::Field {
            path: path.to_owned(),
            key,
            expected,
        };
        let scenes = value
            .get("scenes")
            .and_then(Value::as_array)
            .ok_or_else(|| field("scenes".to_owned(), "an array of scene reports"))?;
        let mut runs = BTreeMap::new();
        for (i, s) in scenes.iter().enumerate() {
            let run = Run::from_json(s)
                .map_err(|(key, expected)| field(format!("scenes[{i}].{key}"), expected))?;
            runs.insert(run.key.clone(), run);
        }
        Ok(Self {
            path: path.to_owned(),
            runs,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A quoted failure is its first line, at most so many characters.
    #[test]
    fn a_quoted_failure_is_one_short_line() {
        assert_eq!(
            first_line("the adapter exited; its stderr:\n  File"),
            "the adapter exited; its stderr:"
        );
        let long = "é".repeat(FAILURE_QUOTED_CHARS + 5);
        assert_eq!(first_line(&long).chars().count(), FAILURE_QUOTED_CHARS + 1);
    }

    /// A baseline's missing field is named with its scene's index.
    #[test]
    fn a_baseline_without_a_field_names_the_file_and_the_key() {
        let p = Path::new("old/report.json");
        let e = Baseline::parse(p, r#"{"scenes": [{"scene": "a", "subject": "bullet"}]}"#)
            .unwrap_err()
            .to_string();
        assert_eq!(
            e,
            "old/report.json: `scenes[0].passed`: expected true or false"
        );
        let e = Baseline::parse(p, "{}").unwrap_err().to_string();
        assert!(e.contains("`scenes`"), "{e}");
        let e = Baseline::parse(p, "{\n oops").unwrap_err().to_string();
        assert!(e.contains("line 2"), "{e}");
    }

    /// The error read from the JSON is the impulse's from the reference,
    /// and a run without a profile is the judged subject's, as stated.
    #[test]
    fn a_run_reads_its_error_from_its_reference() {
        let v: Value = serde_json::from_str(
            r#"{"scene": "s", "subject": "rapier-multibody", "passed": true,
                "reference": {"impulse_n_s": 10.0}, "sim": {"impulse_n_s": 10.5},
                "engine": {"rapier": "0.36.1"}, "failures": []}"#,
        )
        .unwrap();
        let r = Run::from_json(&v).unwrap();
        assert_eq!(r.key.profile, AS_STATED);
        assert!((r.error.unwrap() - 0.05).abs() < 1e-15);
        assert_eq!(r.version.as_deref(), Some("0.36.1"));
    }
}
