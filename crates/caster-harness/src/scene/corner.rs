//! The `[corner]` table: a second wall meeting the first at a corner, so
//! that the bumper hits both at once or nearly at once; the time offset
//! between the two contacts is the scene's, and a sweep of it through zero
//! shows the spread of the outcome of simultaneous impacts, which no
//! single-contact law decides (`docs/scenes.md`, "Corner impacts").

use serde::{Deserialize, Deserializer, Serialize};

/// The largest time offset between the two contacts, in steps: beyond a
/// few steps the two impacts are simply one after the other.
pub const MAX_OFFSET_STEPS: f64 = 20.0;

/// The smallest and largest turn between the two walls' normals (degrees):
/// below 30° the walls are nearly one wall, beyond 150° they nearly face
/// each other (repeated impacts are `[repeat]`'s).
pub const CORNER_ANGLE_RANGE_DEG: (f64, f64) = (30.0, 150.0);

/// The second wall of a corner.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Corner {
    /// The second wall's inward normal is the first's turned by this
    /// (degrees, counter-clockwise; 30 to 150 either way).
    #[serde(deserialize_with = "angle")]
    pub angle_deg: f64,
    /// When the bumper reaches the second wall after the first, in steps
    /// of the impact step (negative: the second first; 0: both at once;
    /// at most 20 either way). The earlier contact keeps `wall.gap_steps`.
    #[serde(default, deserialize_with = "offset")]
    pub offset_steps: f64,
}

fn angle<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    let v = f64::deserialize(d)?;
    let (lo, hi) = CORNER_ANGLE_RANGE_DEG;
    if v.is_finite() && (lo..=hi).contains(&v.abs()) {
        Ok(v)
    } else {
        Err(serde::de::Error::custom(format!(
            "expected a turn between the walls' normals of {lo}° to {hi}° either way, got {v}"
        )))
    }
}

fn offset<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    let v = f64::deserialize(d)?;
    if v.is_finite() && v.abs() <= MAX_OFFSET_STEPS {
        Ok(v)
    } else {
        Err(serde::de::Error::custom(format!(
            "expected an offset of at most {MAX_OFFSET_STEPS} steps either way, got {v}"
        )))
    }
}

impl Corner {
    /// The gaps of the first and second wall, in steps of each one's
    /// normal travel: the earlier contact at `gap_steps`, the later one
    /// `|offset_steps|` after it.
    #[must_use]
    pub fn gaps_steps(&self, gap_steps: f64) -> [f64; 2] {
        [
            gap_steps + (-self.offset_steps).max(0.0),
            gap_steps + self.offset_steps.max(0.0),
        ]
    }
}
