//! The groups of scenes (root × how the bounce is made, and the scenes
//! judged by their residuals): the validation summary's, the engines
//! table's and the report site's, from a scene report or from its JSON
//! in `report.json` (one rule, read both ways).

use caster_subject::RootMode;
use serde_json::Value;

use crate::report::SceneReport;
use crate::scene::RestitutionMode;

/// A group of scenes: root and how the bounce is made (also the groups of
/// the validation summary, `Summary::of`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Group {
    /// Held level, plastic or harness bounce: against the exact model.
    HeldExact,
    /// Held level, the engine's own bounce.
    HeldEngine,
    /// Free root, plastic or harness bounce: against the spatial model.
    FreeExact,
    /// Free root, the engine's own bounce.
    FreeEngine,
    /// Judged by its residuals (no exact reference): in no group above.
    Residuals,
}

impl Group {
    /// The group of a scene's report (a report without an engine record,
    /// whose subject failed before building, reads as held level).
    #[must_use]
    pub fn of(r: &SceneReport) -> Self {
        if r.judged_by == crate::report::JudgedBy::Residuals {
            return Self::Residuals;
        }
        let held = r
            .engine
            .as_ref()
            .is_none_or(|e| e.root() == RootMode::HeldLevel);
        Self::of_parts(held, r.restitution_mode == RestitutionMode::Engine)
    }

    fn of_parts(held: bool, engine_bounce: bool) -> Self {
        match (held, engine_bounce) {
            (true, false) => Self::HeldExact,
            (true, true) => Self::HeldEngine,
            (false, false) => Self::FreeExact,
            (false, true) => Self::FreeEngine,
        }
    }

    /// Every group, in the order of the engines table.
    pub const ALL: [Self; 5] = [
        Self::HeldExact,
        Self::HeldEngine,
        Self::FreeExact,
        Self::FreeEngine,
        Self::Residuals,
    ];

    /// Its heading.
    #[must_use]
    pub fn label(self) -> &'static str {
        match self {
            Self::HeldExact => "held level, plastic + harness bounce",
            Self::HeldEngine => "held level, engine bounce",
            Self::FreeExact => "free root, plastic + harness bounce",
            Self::FreeEngine => "free root, engine bounce",
            Self::Residuals => "judged by residuals",
        }
    }

    /// Its id in pages' anchors.
    #[must_use]
    pub fn id(self) -> &'static str {
        match self {
            Self::HeldExact => "held-exact",
            Self::HeldEngine => "held-engine",
            Self::FreeExact => "free-exact",
            Self::FreeEngine => "free-engine",
            Self::Residuals => "residuals",
        }
    }

    /// Whether a run's root was held level, from its engine record
    /// (`engine.root`, or `engine.settings.root` in Rapier's); `None` for
    /// a run with no record (its subject failed before building the
    /// robot), whose root is its scene's, read from another run.
    ///
    /// # Errors
    /// A root that is neither `held_level` nor `free`.
    pub fn held_of_json(v: &Value) -> Result<Option<bool>, (&'static str, &'static str)> {
        let Some(engine) = v.get("engine").filter(|e| !e.is_null()) else {
            return Ok(None);
        };
        let root = engine
            .get("root")
            .or_else(|| engine.get("settings")?.get("root"))
            .and_then(Value::as_str);
        match root {
            Some("held_level") => Ok(Some(true)),
            Some("free") => Ok(Some(false)),
            _ => Err(("engine.root", "\"held_level\" or \"free\"")),
        }
    }

    /// The group of one scene run: `judged_by`, whether its root is held
    /// level (`held`, its own or its scene's; unknown reads as held, as
    /// [`Group::of`] reads a report without an engine record)
    /// and `restitution_mode`.
    ///
    /// # Errors
    /// The key that is missing or not what it should be, and what was
    /// expected.
    pub fn of_json(v: &Value, held: Option<bool>) -> Result<Self, (&'static str, &'static str)> {
        let judged_by = v
            .get("judged_by")
            .and_then(Value::as_str)
            .ok_or(("judged_by", "\"reference\" or \"residuals\""))?;
        if judged_by == "residuals" {
            return Ok(Self::Residuals);
        }
        let held = held.unwrap_or(true);
        let bounce = v
            .get("restitution_mode")
            .and_then(Value::as_str)
            .ok_or(("restitution_mode", "\"plastic\", \"harness\" or \"engine\""))?;
        let engine_bounce = match bounce {
            "engine" => true,
            "plastic" | "harness" => false,
            _ => return Err(("restitution_mode", "\"plastic\", \"harness\" or \"engine\"")),
        };
        Ok(Self::of_parts(held, engine_bounce))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn rapier_and_process_records_give_their_root() {
        let rapier = json!({"judged_by": "reference", "restitution_mode": "harness",
            "engine": {"settings": {"root": "free"}}});
        let process = json!({"judged_by": "reference", "restitution_mode": "engine",
            "engine": {"root": "held_level"}});
        let of = |v: &Value| Group::of_json(v, Group::held_of_json(v).expect("a root"));
        assert_eq!(of(&rapier), Ok(Group::FreeExact));
        assert_eq!(of(&process), Ok(Group::HeldEngine));
    }

    #[test]
    fn residuals_come_first_and_a_bad_root_is_named() {
        let cyl = json!({"judged_by": "residuals"});
        assert_eq!(Group::of_json(&cyl, None), Ok(Group::Residuals));
        let bad = json!({"judged_by": "reference", "restitution_mode": "engine",
            "engine": {"root": "tilted"}});
        assert_eq!(
            Group::held_of_json(&bad).map_err(|e| e.0),
            Err("engine.root")
        );
        let failed =
            json!({"judged_by": "reference", "restitution_mode": "plastic", "engine": null});
        assert_eq!(Group::held_of_json(&failed), Ok(None));
        assert_eq!(Group::of_json(&failed, Some(false)), Ok(Group::FreeExact));
    }
}
