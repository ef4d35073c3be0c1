//! A measured subject's settings profile: the engine as it comes
//! ([`Profile::Defaults`]) or at the best of its own documented settings
//! that `caster tune` found ([`Profile::Best`]), and the engine options
//! each sets ([`EngineOptions`]).
//!
//! A profile never changes the scene's physics (masses, inertias, joints,
//! μ, e, the time step, contact filtering, passive joints): those come from
//! the scene for every profile. It sets only what the engine itself offers
//! as settings: its solver and their iterations and tolerances, contact
//! stiffness and softness, friction model and scaling, restitution
//! threshold, contact distance. The judged subject has no profiles: it runs
//! as the scenes state (`docs/engines.md`, "Defaults and best").

use std::collections::BTreeMap;
use std::fmt;

use serde::{Deserialize, Serialize};

/// Which of a subject's settings profiles a run uses.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Profile {
    /// The scene's own settings: the judged subject's only profile.
    AsStated,
    /// The engine as it comes: only what the scene's physics states is set.
    Defaults,
    /// The best configuration `caster tune` found over the engine's own
    /// documented settings (committed, one file per subject).
    Best,
    /// Options given for one run (`caster run --set`, a candidate of
    /// `caster tune`), over the engine's defaults.
    Custom,
}

impl Profile {
    /// Its name in files, flags and reports (`as_stated`, `defaults`, `best`).
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::AsStated => "as_stated",
            Self::Defaults => "defaults",
            Self::Best => "best",
            Self::Custom => "custom",
        }
    }

    /// The suffix a report's label and snapshot file carry after the
    /// subject's name: none for `best` (a measured subject's headline
    /// profile) and `as_stated`, `+defaults` for the defaults, `+custom`
    /// for options given for one run.
    #[must_use]
    pub fn label_suffix(self) -> &'static str {
        match self {
            Self::Defaults => "+defaults",
            Self::Custom => "+custom",
            Self::AsStated | Self::Best => "",
        }
    }

    /// The measured profiles, in the order tables show them.
    pub const MEASURED: [Self; 2] = [Self::Defaults, Self::Best];
}

impl fmt::Display for Profile {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// One engine option's value, as a settings file or the subject protocol
/// writes it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum OptionValue {
    /// `true` or `false`.
    Bool(bool),
    /// A whole number.
    Int(i64),
    /// A number.
    Float(f64),
    /// A name (a solver, a friction model).
    Text(String),
    /// A list of numbers (a `solref` pair, a stiffness and its damping).
    List(Vec<f64>),
}

impl OptionValue {
    /// The value as a number, if it is one (an integer converts).
    #[must_use]
    pub fn as_f64(&self) -> Option<f64> {
        match self {
            Self::Float(x) => Some(*x),
            #[expect(
                clippy::cast_precision_loss,
                reason = "option values are small integers"
            )]
            Self::Int(n) => Some(*n as f64),
            _ => None,
        }
    }

    /// Whether every number in it is finite.
    #[must_use]
    pub fn is_finite(&self) -> bool {
        match self {
            Self::Float(x) => x.is_finite(),
            Self::List(v) => v.iter().all(|x| x.is_finite()),
            Self::Bool(_) | Self::Int(_) | Self::Text(_) => true,
        }
    }

    /// Whether two values are the same setting (an integer and the float
    /// of the same value are).
    #[must_use]
    pub fn same_as(&self, other: &Self) -> bool {
        match (self.as_f64(), other.as_f64()) {
            (Some(a), Some(b)) => a == b,
            _ => self == other,
        }
    }
}

impl fmt::Display for OptionValue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Bool(b) => write!(f, "{b}"),
            Self::Int(n) => write!(f, "{n}"),
            Self::Float(x) => write!(f, "{x:?}"),
            Self::Text(s) => write!(f, "\"{s}\""),
            Self::List(v) => {
                let items: Vec<String> = v.iter().map(|x| format!("{x:?}")).collect();
                write!(f, "[{}]", items.join(", "))
            }
        }
    }
}

/// The engine options a profile sets, by the names its subject knows
/// (sorted, so their serialized form is a stable key). An option left out
/// is at the engine's default.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(transparent)]
pub struct EngineOptions(pub BTreeMap<String, OptionValue>);

impl EngineOptions {
    /// No option set: every one at the engine's default.
    #[must_use]
    pub fn none() -> Self {
        Self::default()
    }

    /// Whether no option is set.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.0.is_empty()
    }

    /// The value of option `name`, if set.
    #[must_use]
    pub fn get(&self, name: &str) -> Option<&OptionValue> {
        self.0.get(name)
    }

    /// These options with `name` set to `value`.
    #[must_use]
    pub fn with(mut self, name: &str, value: OptionValue) -> Self {
        self.0.insert(name.to_owned(), value);
        self
    }

    /// Every option, in name order.
    pub fn iter(&self) -> impl Iterator<Item = (&str, &OptionValue)> {
        self.0.iter().map(|(k, v)| (k.as_str(), v))
    }

    /// The options as `name = value` items joined by `, ` (`none` when
    /// empty), for tables and run headers.
    #[must_use]
    pub fn summary(&self) -> String {
        if self.is_empty() {
            return "none (the engine's defaults)".to_owned();
        }
        self.iter()
            .map(|(k, v)| format!("{k} = {v}"))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// The profile a run used and the options it set: carried from the scene
/// into its report.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ProfileRecord {
    /// Which profile.
    pub profile: Profile,
    /// The engine options it set (none: every one at the engine's default).
    pub options: EngineOptions,
}

impl Default for ProfileRecord {
    /// The scene's own settings, no engine option.
    fn default() -> Self {
        Self {
            profile: Profile::AsStated,
            options: EngineOptions::none(),
        }
    }
}

impl ProfileRecord {
    /// Whether this is the default record (for `skip_serializing_if`: a
    /// scene run as stated reports as it did before profiles existed).
    #[must_use]
    pub fn is_as_stated(&self) -> bool {
        self.profile == Profile::AsStated && self.options.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn options_serialize_in_name_order_whatever_the_insertion_order() {
        let a = EngineOptions::none()
            .with("zeta", OptionValue::Int(1))
            .with("alpha", OptionValue::Bool(true));
        let b = EngineOptions::none()
            .with("alpha", OptionValue::Bool(true))
            .with("zeta", OptionValue::Int(1));
        let (ja, jb) = (
            serde_json::to_string(&a).unwrap(),
            serde_json::to_string(&b).unwrap(),
        );
        assert_eq!(ja, jb);
        assert_eq!(ja, r#"{"alpha":true,"zeta":1}"#);
    }

    #[test]
    fn values_read_back_as_written_and_integers_compare_with_floats() {
        let v: Vec<OptionValue> =
            serde_json::from_str(r#"[true, 3, 0.5, "pgs", [0.02, 1.0]]"#).unwrap();
        assert_eq!(
            v,
            [
                OptionValue::Bool(true),
                OptionValue::Int(3),
                OptionValue::Float(0.5),
                OptionValue::Text("pgs".into()),
                OptionValue::List(vec![0.02, 1.0]),
            ]
        );
        assert!(OptionValue::Int(3).same_as(&OptionValue::Float(3.0)));
        assert!(!OptionValue::Int(3).same_as(&OptionValue::Float(3.5)));
        assert!(!OptionValue::Float(f64::NAN).is_finite());
    }

    #[test]
    fn only_the_defaults_profile_marks_its_label() {
        assert_eq!(Profile::Defaults.label_suffix(), "+defaults");
        assert_eq!(Profile::Best.label_suffix(), "");
        assert_eq!(Profile::AsStated.label_suffix(), "");
        assert!(ProfileRecord::default().is_as_stated());
    }
}
