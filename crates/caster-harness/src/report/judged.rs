//! What a scene is judged by: its reference (and which model that is), or
//! its residuals, and why.

use serde::Serialize;

use crate::scene::Scene;

/// A model a scene can be judged against.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum ReferenceModel {
    /// The exact planar model (Eq. 62).
    Exact,
    /// The spatial model (a free root).
    Spatial,
    /// The two-mass explanation of an engine's own bounce (held level).
    TwoMass,
    /// The spatial model's two-mass explanation (a free root).
    SpatialTwoMass,
}

impl std::fmt::Display for ReferenceModel {
    /// As every view names it.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Self::Exact => "the exact model",
            Self::Spatial => "the spatial model",
            Self::TwoMass => "the two-mass explanation",
            Self::SpatialTwoMass => "the spatial two-mass explanation",
        })
    }
}

/// What decides a scene's verdict: its exact reference, or, where no exact
/// model follows (a corner's two contacts; cylinder wheels), the impact's
/// residuals.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum JudgedBy {
    /// The exact, spatial or two-mass reference ([`Reference`]).
    Reference,
    /// The laws of mechanics alone (`crate::consistency`).
    Residuals,
}

impl JudgedBy {
    /// What judges `scene`: its residuals where it has no exact reference
    /// ([`JudgedBy::why_not`]), else its reference.
    #[must_use]
    pub fn of(scene: &Scene) -> Self {
        if Self::why_not(scene).is_some() {
            Self::Residuals
        } else {
            Self::Reference
        }
    }

    /// Why `scene` has no exact reference, if it has none: a corner (two
    /// wall contacts at once or nearly), or cylinder wheels (held level, or
    /// free with the cylinder model's solution not known to be the only
    /// one, `crate::cylinder`).
    #[must_use]
    pub fn why_not(scene: &Scene) -> Option<&'static str> {
        let cylinder = scene.engine.wheel_shape == caster_subject::WheelShape::Cylinder;
        if scene.corner.is_some() {
            Some(
                "two wall contacts at once or nearly, whose outcome depends on the order the contacts meet",
            )
        } else if cylinder && !crate::cylinder::applies(&scene.engine) {
            Some(crate::cylinder::HELD_LEVEL_REASON)
        } else if cylinder {
            Some(crate::cylinder::FREE_REASON)
        } else {
            None
        }
    }
}

impl std::fmt::Display for JudgedBy {
    /// As every view names it.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Self::Reference => "its reference",
            Self::Residuals => "the impact's residuals",
        })
    }
}

/// What a scene is judged against: its impulse's reference and its
/// twist's.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Reference {
    /// The impulse's reference: the exact or the spatial model, or the
    /// (spatial) two-mass explanation when the engine bounces.
    pub impulse_model: ReferenceModel,
    /// Its impulse (N·s).
    pub impulse_n_s: f64,
    /// The twist's reference: the exact or the spatial model.
    pub twist_model: ReferenceModel,
    /// Its twist after the impact, body frame.
    pub twist_after: [f64; 3],
    /// Whether the twist is judged (not when the engine's own bounce is
    /// judged against a two-mass explanation).
    pub twist_judged: bool,
}

impl Reference {
    /// The simulated impulse's relative error from the reference.
    #[must_use]
    pub fn impulse_rel_error(&self, simulated_n_s: f64) -> f64 {
        (simulated_n_s - self.impulse_n_s) / self.impulse_n_s
    }
}
