//! The `[repeat]` table: a second wall parallel to the first, facing it
//! behind the robot, so that the robot bounces between the two for several
//! impacts, each judged against its own reference from the state measured
//! just before it (`docs/scenes.md`, "Repeated impacts").

use serde::{Deserialize, Deserializer, Serialize};

/// The most impacts a scene judges: enough to see a bounce repeat itself
/// (a reference impact by impact) while every run stays within the time
/// limit's bound.
pub const MAX_IMPACTS: usize = 6;

/// The farthest the second wall may stand behind the bumper (m): a longer
/// flight only adds steps, bounded by `run.time_limit_s`.
pub const MAX_SECOND_WALL_GAP_M: f64 = 5.0;

/// Two parallel walls and the number of impacts judged.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Repeat {
    /// Impacts judged, alternating between the first wall and the second
    /// (2 to [`MAX_IMPACTS`]); the scene fails if one does not happen
    /// before `run.time_limit_s`.
    #[serde(deserialize_with = "impacts")]
    pub impacts: usize,
    /// The gap between the bumper and the second wall when the robot is set
    /// rolling, along the first wall's normal (m, in (0, 5]).
    #[serde(deserialize_with = "second_wall_gap")]
    pub second_wall_gap_m: f64,
}

fn impacts<'de, D: Deserializer<'de>>(d: D) -> Result<usize, D::Error> {
    let v = f64::deserialize(d)?;
    let whole = v.fract() == 0.0 && (2.0..=MAX_IMPACTS as f64).contains(&v);
    if whole {
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        Ok(v as usize)
    } else {
        Err(serde::de::Error::custom(format!(
            "expected a whole number of impacts from 2 to {MAX_IMPACTS}, got {v}"
        )))
    }
}

fn second_wall_gap<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    let v = f64::deserialize(d)?;
    if v.is_finite() && v > 0.0 && v <= MAX_SECOND_WALL_GAP_M {
        Ok(v)
    } else {
        Err(serde::de::Error::custom(format!(
            "expected a gap in (0, {MAX_SECOND_WALL_GAP_M}] m, got {v}"
        )))
    }
}

impl Repeat {
    /// The wall impact `k` (0, 1, …) meets: the first wall, then the second,
    /// alternating.
    #[must_use]
    pub fn wall_of(k: usize) -> usize {
        k % 2
    }
}
