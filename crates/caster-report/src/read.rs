//! A validation run's `report.json`, read into the runs the site shows.
//!
//! Read from the JSON (as the regression gate reads a baseline), so a site
//! can be made from any saved report with these fields; every number the
//! site shows keeps the JSON pointer of the field it came from.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use caster_harness::consistency::{IMPACT_LAWS, ImpactLaw};
use caster_subject::{Precision, Profile};
use serde_json::Value;

use crate::ReportError;
use caster_harness::group::Group;

/// The report as the site reads it.
#[derive(Debug, Clone)]
pub struct Report {
    /// Where it was read from.
    pub path: PathBuf,
    /// Its verdict (`passed`).
    pub passed: bool,
    /// Every scene run, in the file's order.
    pub runs: Vec<Run>,
    /// The file's `scenes`, each kept whole for the site's data files.
    pub raw_runs: Vec<Value>,
}

/// One scene run (an element of `scenes`).
#[derive(Debug, Clone)]
pub struct Run {
    /// Its position in `scenes` (its JSON pointer is `/scenes/{index}`).
    pub index: usize,
    /// The scene id.
    pub scene: String,
    /// The subject.
    pub subject: String,
    /// The settings profile.
    pub profile: Profile,
    /// The options the profile set (name, value as JSON text).
    pub options: Vec<(String, String)>,
    /// What the scene is.
    pub description: String,
    /// Its verdict.
    pub passed: bool,
    /// Its group of scenes.
    pub group: Group,
    /// The impulse tolerance (relative).
    pub impulse_tolerance: f64,
    /// The engine's impulse (N·s), when the impact happened.
    pub sim_impulse_n_s: Option<f64>,
    /// The reference impulse (N·s) and the model it comes from.
    pub reference: Option<(f64, String)>,
    /// Why the scene has no exact reference, where it has none.
    pub no_reference: Option<String>,
    /// The post-impact twist's relative error, when measured.
    pub twist_error: Option<f64>,
    /// Each law measured and its residual.
    pub residuals: Vec<(ImpactLaw, f64)>,
    /// The engine's precision, as the residuals say (double when they do
    /// not), which sets the rounding laws' tolerances.
    pub precision: Precision,
    /// The failures, one line each as the report has them.
    pub failures: Vec<String>,
    /// The engine and its version, as its record names them.
    pub engine: String,
}

impl Run {
    /// `(J_sim − J_ref)/J_ref`, when both exist.
    #[must_use]
    pub fn error(&self) -> Option<f64> {
        let (reference, _) = self.reference.as_ref()?;
        Some((self.sim_impulse_n_s? - reference) / reference)
    }

    /// The JSON pointer of one of its fields (`/scenes/3/sim/impulse_n_s`).
    #[must_use]
    pub fn pointer(&self, field: &str) -> String {
        format!("/scenes/{}/{field}", self.index)
    }

    /// The name its recording and its snapshot carry:
    /// `<scene>` for the judged subject, `<scene>@<subject>` for a
    /// measured subject's best, `+defaults` after its defaults.
    #[must_use]
    pub fn label(&self, judged: bool) -> String {
        if judged {
            self.scene.clone()
        } else {
            format!(
                "{}@{}{}",
                self.scene,
                self.subject,
                self.profile.label_suffix()
            )
        }
    }
}

impl Report {
    /// Read and check `path`.
    ///
    /// # Errors
    /// The file cannot be read, is not JSON, has no scene runs, or a field
    /// the site reads is missing or of the wrong type (named by its key).
    pub fn read(path: &Path) -> Result<Self, ReportError> {
        let value = read_json(path)?;
        let field = |key: String, expected: &'static str| ReportError::Field {
            path: path.to_owned(),
            key,
            expected,
        };
        let passed = value
            .get("passed")
            .and_then(Value::as_bool)
            .ok_or_else(|| field("passed".to_owned(), "true or false"))?;
        let raw_runs = value
            .get("scenes")
            .and_then(Value::as_array)
            .ok_or_else(|| field("scenes".to_owned(), "an array of scene reports"))?
            .clone();
        if raw_runs.is_empty() {
            return Err(field(
                "scenes".to_owned(),
                "at least one scene run (a `caster validate` that ran scenes, not `--model-only`)",
            ));
        }
        // A run whose subject failed before building has no engine record:
        // its root is its scene's, as another run of the scene records it.
        let mut held_by_scene: BTreeMap<&str, bool> = BTreeMap::new();
        for (i, v) in raw_runs.iter().enumerate() {
            let located = |(key, expected)| field(format!("scenes[{i}].{key}"), expected);
            if let (Some(scene), Some(held)) = (
                v.get("scene").and_then(Value::as_str),
                Group::held_of_json(v).map_err(located)?,
            ) {
                held_by_scene.entry(scene).or_insert(held);
            }
        }
        let runs = raw_runs
            .iter()
            .enumerate()
            .map(|(i, v)| {
                let held = Group::held_of_json(v).ok().flatten().or_else(|| {
                    let scene = v.get("scene").and_then(Value::as_str)?;
                    held_by_scene.get(scene).copied()
                });
                run(i, v, held)
                    .map_err(|(key, expected)| field(format!("scenes[{i}].{key}"), expected))
            })
            .collect::<Result<_, _>>()?;
        Ok(Self {
            path: path.to_owned(),
            passed,
            runs,
            raw_runs,
        })
    }

    /// The scene ids, sorted, each once.
    #[must_use]
    pub fn scenes(&self) -> Vec<&str> {
        let mut ids: Vec<&str> = self.runs.iter().map(|r| r.scene.as_str()).collect();
        ids.sort_unstable();
        ids.dedup();
        ids
    }
}

/// A JSON file, or why it does not read (the file, and the line and
/// column where it stops being JSON).
///
/// # Errors
/// The file cannot be read or is not JSON.
pub(crate) fn read_json(path: &Path) -> Result<Value, ReportError> {
    let text = std::fs::read_to_string(path).map_err(|source| ReportError::Io {
        path: path.to_owned(),
        source,
    })?;
    serde_json::from_str(&text).map_err(|e| ReportError::Json {
        path: path.to_owned(),
        line: e.line(),
        column: e.column(),
        message: e.to_string(),
    })
}

type Missing = (&'static str, &'static str);

fn text<'a>(v: &'a Value, key: &'static str) -> Result<&'a str, Missing> {
    v.get(key).and_then(Value::as_str).ok_or((key, "a string"))
}

fn number(v: &Value, a: &str, b: &str) -> Option<f64> {
    v.get(a)?.get(b)?.as_f64()
}

fn profile(v: &Value) -> Result<(Profile, Vec<(String, String)>), Missing> {
    let Some(p) = v.get("profile").filter(|p| !p.is_null()) else {
        return Ok((Profile::AsStated, Vec::new()));
    };
    let name = p
        .get("profile")
        .and_then(Value::as_str)
        .ok_or(("profile.profile", "a string"))?;
    let profile = [
        Profile::AsStated,
        Profile::Defaults,
        Profile::Best,
        Profile::Custom,
    ]
    .into_iter()
    .find(|q| q.name() == name)
    .ok_or(("profile.profile", "as_stated, defaults, best or custom"))?;
    let options = p
        .get("options")
        .and_then(Value::as_object)
        .map(|o| o.iter().map(|(k, v)| (k.clone(), v.to_string())).collect())
        .unwrap_or_default();
    Ok((profile, options))
}

/// The engine and its version, as the run's engine record names them.
fn engine(v: &Value) -> String {
    let e = v.get("engine");
    let get = |k: &str| e.and_then(|e| e.get(k)).and_then(Value::as_str);
    if let Some(version) = get("rapier") {
        return format!("Rapier {version}");
    }
    if let Some(version) = get("mujoco") {
        return format!("MuJoCo {version}");
    }
    match (get("engine"), get("version")) {
        (Some(name), Some(version)) => format!("{name} {version}"),
        (Some(name), None) => name.to_owned(),
        _ => "—".to_owned(),
    }
}

fn residuals(v: &Value) -> Vec<(ImpactLaw, f64)> {
    let Some(r) = v.get("residuals") else {
        return Vec::new();
    };
    IMPACT_LAWS
        .iter()
        .filter_map(|law| Some((*law, r.get(law.report_key())?.as_f64()?)))
        .collect()
}

fn run(index: usize, v: &Value, held: Option<bool>) -> Result<Run, Missing> {
    let (profile, options) = profile(v)?;
    let passed = v
        .get("passed")
        .and_then(Value::as_bool)
        .ok_or(("passed", "true or false"))?;
    let group = Group::of_json(v, held)?;
    let reference = number(v, "reference", "impulse_n_s").map(|j| {
        let model = v
            .get("reference")
            .and_then(|r| r.get("impulse_model"))
            .and_then(Value::as_str)
            .unwrap_or("—");
        (j, model.to_owned())
    });
    let failures = v
        .get("failures")
        .and_then(Value::as_array)
        .ok_or(("failures", "an array of strings"))?
        .iter()
        .filter_map(Value::as_str)
        .map(str::to_owned)
        .collect();
    Ok(Run {
        index,
        scene: text(v, "scene")?.to_owned(),
        subject: text(v, "subject")?.to_owned(),
        profile,
        options,
        description: text(v, "description")?.to_owned(),
        passed,
        group,
        impulse_tolerance: number(v, "tolerances", "impulse_rel")
            .ok_or(("tolerances.impulse_rel", "a number"))?,
        sim_impulse_n_s: number(v, "sim", "impulse_n_s"),
        reference,
        no_reference: v
            .get("no_reference")
            .and_then(Value::as_str)
            .map(str::to_owned),
        twist_error: v.get("twist_rel_error").and_then(Value::as_f64),
        residuals: residuals(v),
        precision: v
            .get("residuals")
            .and_then(|r| r.get("precision"))
            .and_then(|p| serde_json::from_value(p.clone()).ok())
            .unwrap_or_default(),
        failures,
        engine: engine(v),
    })
}
