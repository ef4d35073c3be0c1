//! The sweep file as written: what it compares, how points are chosen,
//! the axes, and the robot, wall, engine and tolerances every point shares.
//! Format: `docs/sweeps.md`.

use caster_model::RobotParams;
use caster_registry::scene::{
    RestitutionMode, RunLimits, Tolerances, default_gap_steps, finite2, nonnegative, positive,
};
use caster_sim::EngineSettings;
use serde::{Deserialize, Serialize};

/// What each point is checked against.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Compare {
    /// The analytic models only: exact (Eq. 45), without wheel dynamics
    /// (Eq. 47) and the independent Lagrangian, at the nominal state.
    Analytic,
    /// Also a full wall scene in Rapier per point.
    Engine,
}

/// How points are chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Sample {
    /// Every combination of the axes' values (`{ from, to, steps }` or `values`).
    Grid,
    /// `count` points, each axis drawn uniformly (`{ from, to }` or `values`)
    /// from a generator seeded by `seed` and the point's number.
    Random {
        /// Number of points.
        count: u64,
        /// Seed.
        seed: u64,
    },
}

/// One axis as written: a number, `{ values = [...] }`, or
/// `{ from, to, steps }` (grid, both ends included) / `{ from, to }` (random).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged, deny_unknown_fields)]
pub enum AxisSpec {
    /// A fixed value.
    Fixed(f64),
    /// An explicit list.
    Values {
        /// The values.
        values: Vec<f64>,
    },
    /// A range.
    Range {
        /// First value.
        from: f64,
        /// Last value (included in a grid).
        to: f64,
        /// Number of values (grid only).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        steps: Option<u64>,
    },
}

/// The subject axis as written: one subject's name or a list of them
/// (`caster subject list`'s names).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum SubjectAxis {
    /// One subject.
    One(String),
    /// Several, in the order their points are numbered.
    Many(Vec<String>),
}

impl SubjectAxis {
    /// The names, in order.
    #[must_use]
    pub fn names(&self) -> Vec<&str> {
        match self {
            Self::One(c) => vec![c.as_str()],
            Self::Many(v) => v.iter().map(String::as_str).collect(),
        }
    }
}

/// The axes; an axis left out is fixed at its default (steering angles and
/// direction 0°, head-on, 1 m/s, e = 0.8, the `[engine]` table's settings).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Axes {
    /// The subjects an engine sweep runs each point on (outermost: every
    /// point of one subject, then the next's); `compare = "engine"` only,
    /// and not with `[engine] subject`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub subject: Option<SubjectAxis>,
    /// `φ1` (degrees).
    pub phi1_deg: Option<AxisSpec>,
    /// `φ2` (degrees).
    pub phi2_deg: Option<AxisSpec>,
    /// `φ3` (degrees).
    pub phi3_deg: Option<AxisSpec>,
    /// Direction of travel of `C`, body frame (degrees).
    pub direction_deg: Option<AxisSpec>,
    /// Wall incidence (degrees, 0 = head-on, |·| < 80).
    pub incidence_deg: Option<AxisSpec>,
    /// Approach speed of `C` (m/s).
    pub speed_m_per_s: Option<AxisSpec>,
    /// Coefficient of restitution `e`.
    pub restitution: Option<AxisSpec>,
    /// Engine time step at impact (s); `compare = "engine"` only.
    pub dt_s: Option<AxisSpec>,
    /// Rapier's stabilization iterations (an integer); `compare = "engine"` only.
    pub stabilization_iterations: Option<AxisSpec>,
    /// Wheel friction coefficient; `compare = "engine"`, or with a free
    /// root (`[engine] root = "free"`, the spatial model's μ).
    pub wheel_friction: Option<AxisSpec>,
    /// The bumper's contact height above the ground (m).
    pub bumper_height_m: Option<AxisSpec>,
    /// The platform's centre-of-mass height above the ground (m).
    pub platform_com_height_m: Option<AxisSpec>,
}

/// The wall's setup shared by every point (incidence and restitution are axes).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepWall {
    /// How the bounce is produced when `e > 0` (required for `compare = "engine"`).
    #[serde(default)]
    pub restitution_mode: Option<RestitutionMode>,
    /// Wall friction coefficient.
    #[serde(default, deserialize_with = "nonnegative")]
    pub friction: f64,
    /// Bumper centre offset from `C`, body frame (m).
    #[serde(default, deserialize_with = "finite2")]
    pub bumper_offset_m: [f64; 2],
    /// Initial gap in steps of travel (as in scenes).
    #[serde(default = "default_gap_steps", deserialize_with = "positive")]
    pub gap_steps: f64,
}

impl Default for SweepWall {
    fn default() -> Self {
        Self {
            restitution_mode: None,
            friction: 0.0,
            bumper_offset_m: [0.0; 2],
            gap_steps: default_gap_steps(),
        }
    }
}

/// A sweep file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Sweep {
    /// What the sweep is about, for people.
    pub description: String,
    /// `analytic` or `engine`.
    pub compare: Compare,
    /// Grid or random sample.
    pub sample: Sample,
    /// The axes.
    #[serde(default)]
    pub axes: Axes,
    /// Robot parameters (Table 1 for keys left out).
    #[serde(default)]
    pub robot: RobotParams,
    /// The wall.
    #[serde(default)]
    pub wall: SweepWall,
    /// Base engine settings (the engine axes override theirs).
    #[serde(default)]
    pub engine: EngineSettings,
    /// Tolerances each engine point is judged by (as scenes).
    #[serde(default)]
    pub tolerances: Tolerances,
    /// Time limits of each engine point (as scenes).
    #[serde(default)]
    pub run: RunLimits,
}
