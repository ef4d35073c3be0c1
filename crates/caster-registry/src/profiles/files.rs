//! The settings files: a subject's search space (`<subject>.space.toml`)
//! and the configuration the search chose (`<subject>.best.toml`), each
//! read with errors located at the key (`docs/engines.md`, "Defaults and
//! best", has the format).

use std::path::{Path, PathBuf};

use caster_harness::scene::{SceneError, error_at, parse_located};
use caster_subject::{EngineOptions, OptionValue};
use serde::{Deserialize, Serialize};

use super::{MUJOCO_OPTIONS, OptionTarget, ProfileError, RAPIER_SOLVER_OPTIONS, target_of};

/// The most values one option of a space may list (each costs a run of
/// the tuning half per round).
pub const MAX_VALUES_PER_OPTION: usize = 16;
/// The most coordinate-descent rounds a space may ask for.
pub const MAX_ROUNDS: usize = 8;

/// `<dir>/<subject>.space.toml`.
pub(super) fn space_path(dir: &Path, subject: &str) -> PathBuf {
    dir.join(format!("{subject}.space.toml"))
}

/// `<dir>/<subject>.best.toml`.
pub(super) fn best_path(dir: &Path, subject: &str) -> PathBuf {
    dir.join(format!("{subject}.best.toml"))
}

/// A subject's searched settings.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct Space {
    /// The subject it is for.
    pub subject: String,
    /// Coordinate-descent rounds at most (each visits every option once).
    #[serde(default = "default_rounds")]
    pub rounds: usize,
    /// The settings, in the order the search visits them.
    #[serde(rename = "option")]
    pub options: Vec<SpaceOption>,
}

fn default_rounds() -> usize {
    2
}

/// One searched setting.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SpaceOption {
    /// Its name, as the subject takes it.
    pub name: String,
    /// What the engine calls it and where it is set, for people.
    pub engine: String,
    /// The engine's default (left out: the engine without the setting,
    /// such as a rigid contact).
    #[serde(default)]
    pub default: Option<OptionValue>,
    /// The values the search tries besides the default.
    pub values: Vec<OptionValue>,
    /// The engine options this one sets together, when the engine's own
    /// settings act together (Bullet's contact distance and contact ERP
    /// make one velocity target): its `name` is then a label, and its
    /// default and each value a list of numbers, one per option named.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub sets: Vec<String>,
}

impl SpaceOption {
    /// The engine options it sets, each with its value (`None`: at its
    /// default) and its default, for `value` (`None`: the default).
    #[must_use]
    pub fn parts(
        &self,
        value: Option<&OptionValue>,
    ) -> Vec<(String, Option<OptionValue>, Option<OptionValue>)> {
        if self.sets.is_empty() {
            return vec![(self.name.clone(), value.cloned(), self.default.clone())];
        }
        let nth = |v: Option<&OptionValue>, k: usize| match v {
            Some(OptionValue::List(list)) => list.get(k).copied().map(OptionValue::Float),
            _ => None,
        };
        self.sets
            .iter()
            .enumerate()
            .map(|(k, name)| (name.clone(), nth(value, k), nth(self.default.as_ref(), k)))
            .collect()
    }

    /// The engine options it sets: its own name, or the ones it sets together.
    #[must_use]
    pub fn names(&self) -> Vec<&str> {
        if self.sets.is_empty() {
            vec![self.name.as_str()]
        } else {
            self.sets.iter().map(String::as_str).collect()
        }
    }
}

/// The configuration `caster tune` chose, and what its search measured.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct BestFile {
    /// The subject it is for.
    pub subject: String,
    /// The options set (every other one at the engine's default).
    #[serde(default)]
    pub options: EngineOptions,
    /// The search that chose them.
    pub search: SearchRecord,
}

/// What the search that chose a best configuration measured: scenes
/// within the targets on each half, at the defaults and at the choice.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SearchRecord {
    /// Configurations evaluated.
    pub evaluations: usize,
    /// Scenes of the tuning half.
    pub tune_scenes: usize,
    /// Of them within the targets at the defaults.
    pub tune_passed_defaults: usize,
    /// Of them within the targets at the choice.
    pub tune_passed: usize,
    /// Scenes of the held-out half.
    pub held_out_scenes: usize,
    /// Of them within the targets at the defaults.
    pub held_out_passed_defaults: usize,
    /// Of them within the targets at the choice (never seen by the search).
    pub held_out_passed: usize,
}

/// Read a settings file's text, or say why not.
fn read(path: &Path) -> Result<String, ProfileError> {
    std::fs::read_to_string(path).map_err(|e| ProfileError::File(SceneError::read(path, false, &e)))
}

/// An error at `key` of `[table]` in the file.
fn at(text: &str, path: &Path, table: &str, key: &str, message: String) -> ProfileError {
    ProfileError::File(error_at(
        text,
        &path.display().to_string(),
        table,
        key,
        message,
    ))
}

impl Space {
    /// Read and check `path`, the space of `subject`.
    ///
    /// # Errors
    /// The file cannot be read, is not a space, is for another subject, or
    /// names an option its subject cannot take.
    pub fn load(path: &Path, subject: &str) -> Result<Self, ProfileError> {
        let text = read(path)?;
        let origin = path.display().to_string();
        let space: Self = parse_located(&text, &origin).map_err(ProfileError::File)?;
        if space.subject != subject {
            return Err(at(
                &text,
                path,
                "",
                "subject",
                format!("subject = \"{}\": expected \"{subject}\"", space.subject),
            ));
        }
        if !(1..=MAX_ROUNDS).contains(&space.rounds) {
            return Err(at(
                &text,
                path,
                "",
                "rounds",
                format!("rounds = {}: expected 1..={MAX_ROUNDS}", space.rounds),
            ));
        }
        for (k, o) in space.options.iter().enumerate() {
            if let Some(why) = option_problem(subject, o, &space.options[..k]) {
                return Err(at(
                    &text,
                    path,
                    "option",
                    "name",
                    format!("option `{}`: {why}", o.name),
                ));
            }
        }
        Ok(space)
    }

    /// The option called `name`.
    #[must_use]
    pub fn option(&self, name: &str) -> Option<&SpaceOption> {
        self.options.iter().find(|o| o.name == name)
    }

    /// Whether the search sets engine option `name` (alone or together
    /// with others).
    #[must_use]
    pub fn sets(&self, name: &str) -> bool {
        self.options.iter().any(|o| o.names().contains(&name))
    }

    /// Every engine option the search sets, each once, in name order.
    #[must_use]
    pub fn engine_options(&self) -> Vec<&str> {
        let mut names: Vec<&str> = self.options.iter().flat_map(SpaceOption::names).collect();
        names.sort_unstable();
        names.dedup();
        names
    }
}

/// Why option `o` of `subject`'s space cannot be searched (`earlier`: the
/// options before it), or `None`.
fn option_problem(subject: &str, o: &SpaceOption, earlier: &[SpaceOption]) -> Option<String> {
    let allowed: &[&str] = match target_of(subject) {
        Some(OptionTarget::RapierSolver) => &RAPIER_SOLVER_OPTIONS,
        Some(OptionTarget::Mujoco) => &MUJOCO_OPTIONS,
        Some(OptionTarget::Adapter) | None => &[],
    };
    // (the adapter's own handshake lists what a child process takes)
    if let Some(bad) = o
        .names()
        .into_iter()
        .find(|n| !allowed.is_empty() && !allowed.contains(n))
    {
        return Some(format!(
            "`{bad}` is not one of the engine settings a profile may set ({})",
            allowed.join(", ")
        ));
    }
    if !o.sets.is_empty() {
        let n = o.sets.len();
        let fits = |v: &OptionValue| matches!(v, OptionValue::List(list) if list.len() == n);
        if n < 2 || !o.values.iter().chain(o.default.iter()).all(fits) {
            return Some(format!(
                "sets {n} options together: expected two or more, and its default and every value a list of {n} numbers"
            ));
        }
    }
    if earlier.iter().any(|e| e.name == o.name) {
        return Some("listed twice".to_owned());
    }
    if o.values.is_empty() || o.values.len() > MAX_VALUES_PER_OPTION {
        return Some(format!(
            "expected 1..={MAX_VALUES_PER_OPTION} values to try"
        ));
    }
    let finite = o
        .values
        .iter()
        .chain(o.default.iter())
        .all(OptionValue::is_finite);
    (!finite).then(|| "every value must be finite".to_owned())
}

impl BestFile {
    /// Read and check `path`, the best configuration of `subject`, whose
    /// every option must be one of `space`.
    ///
    /// # Errors
    /// The file cannot be read, is not a best file, is for another subject,
    /// or sets an option its space does not have.
    pub fn load(path: &Path, subject: &str, space: &Space) -> Result<Self, ProfileError> {
        let text = read(path)?;
        let origin = path.display().to_string();
        let best: Self = parse_located(&text, &origin).map_err(ProfileError::File)?;
        if best.subject != subject {
            return Err(at(
                &text,
                path,
                "",
                "subject",
                format!("subject = \"{}\": expected \"{subject}\"", best.subject),
            ));
        }
        for (name, value) in best.options.iter() {
            if !space.sets(name) {
                return Err(at(
                    &text,
                    path,
                    "options",
                    name,
                    format!(
                        "options.{name}: not a setting of {subject}'s space (settings/{subject}.space.toml)"
                    ),
                ));
            }
            if !value.is_finite() {
                return Err(at(
                    &text,
                    path,
                    "options",
                    name,
                    format!("options.{name}: expected a finite value"),
                ));
            }
        }
        Ok(best)
    }

    /// The file's text, as `caster tune --write` writes it.
    #[must_use]
    pub fn to_toml(&self) -> String {
        let body = toml::to_string(self).unwrap_or_else(|e| format!("# unserializable: {e}\n"));
        format!(
            "# Written by `caster tune --subject {} --write` (docs/engines.md, \"Defaults and best\");\n\
             # regenerate it with the same command rather than editing it.\n{body}",
            self.subject
        )
    }
}
