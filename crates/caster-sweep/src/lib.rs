//! # caster-sweep
//!
//! Sweeps over the configuration space: a TOML sweep file (format in
//! `docs/sweeps.md`) names a grid or a seeded random sample over steering
//! angles, approach directions, speeds, restitution and engine settings, and
//! which comparison to run at every point: the analytic models only (exact,
//! without wheel dynamics, the independent Lagrangian) or also the engine
//! (a full wall scene per point).
//!
//! Points are numbered; a point's values depend only on the sweep and its
//! number, never on threads, shards or what ran before, so a sweep split in
//! shards (whole groups of points that share a settled robot, dealt out in
//! turn) and merged is the same sweep. The sensitivity study
//! ([`sensitivity`]) re-runs the shipped scenes under varied engine settings.
#![warn(missing_docs)]

mod error;
mod eval;
mod output;
mod run;
pub mod sensitivity;

use caster_model::RobotParams;
use caster_sim::EngineSettings;
use serde::{Deserialize, Serialize};

use caster_harness::scene::{
    Approach, RestitutionMode, RunLimits, Scene, SceneError, Tolerances, Wall,
    check_robot_and_engine, error_at, finite2, nonnegative, parse_located, positive,
};

pub use error::{RowError, SweepError};
pub use eval::{COLUMNS, Column, Row, Status, csv_header, evaluate};
pub use output::{
    AxisSummary, MetricSummary, SweepSummary, WorstPoint, heat_maps, mapped_metrics, merge_outputs,
    read_points_csv, summarize, summarized_metrics, summary_line, write_outputs,
};
pub use run::{JOURNAL_FILE, RunOptions, SweepOutcome, run_sweep};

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

/// The axes; an axis left out is fixed at its default (steering angles and
/// direction 0°, head-on, 1 m/s, e = 0.8, the `[engine]` table's settings).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Axes {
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
    /// Wheel friction coefficient; `compare = "engine"` only.
    pub wheel_friction: Option<AxisSpec>,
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

fn default_gap_steps() -> f64 {
    0.25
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

/// The axes in point-numbering order, outermost first: points that share a
/// settled robot (steering angles and the engine settings that settle) are
/// consecutive, so a small settle cache serves a whole grid.
pub const AXIS_NAMES: [&str; 10] = [
    "phi1_deg",
    "phi2_deg",
    "phi3_deg",
    "stabilization_iterations",
    "wheel_friction",
    "dt_s",
    "direction_deg",
    "incidence_deg",
    "speed_m_per_s",
    "restitution",
];

/// The one whole-number axis (`stabilization_iterations`) in [`AXIS_NAMES`].
const INTEGER_AXIS: usize = 3;
/// Sweeps larger than this are refused: a typo in `steps`, not a sweep (a
/// run keeps its rows in memory, about half a kilobyte each; split larger
/// studies into several sweep files).
pub const MAX_POINTS: u64 = 2_000_000;
/// Bins per axis of a heat map of a random sample's range axis.
pub const RANDOM_BINS: usize = 36;

/// An axis resolved for the sample kind.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Axis {
    /// Values (a grid's, or a random sample's choices).
    Values(Vec<f64>),
    /// Uniform in `[from, to]` (random samples).
    Uniform {
        /// Lower end.
        from: f64,
        /// Upper end.
        to: f64,
    },
}

impl Axis {
    /// Whether the axis takes more than one value.
    #[must_use]
    pub fn varies(&self) -> bool {
        match self {
            Self::Values(v) => v.len() > 1,
            Self::Uniform { from, to } => from != to,
        }
    }

    /// Number of heat-map bins.
    #[must_use]
    pub fn bins(&self) -> usize {
        match self {
            Self::Values(v) => v.len(),
            Self::Uniform { .. } => RANDOM_BINS,
        }
    }

    /// The bin of a value of this axis.
    #[must_use]
    pub fn bin(&self, value: f64) -> Option<usize> {
        match self {
            Self::Values(v) => v.iter().position(|x| x.to_bits() == value.to_bits()),
            Self::Uniform { from, to } => {
                if to == from {
                    return Some(0);
                }
                let t = (value - from) / (to - from);
                #[allow(
                    clippy::cast_possible_truncation,
                    clippy::cast_sign_loss,
                    clippy::cast_precision_loss
                )]
                let b = (t * RANDOM_BINS as f64)
                    .floor()
                    .clamp(0.0, (RANDOM_BINS - 1) as f64) as usize;
                Some(b)
            }
        }
    }

    /// The range the bins cover, for plot ticks: cell centres at the values.
    #[must_use]
    pub fn plot_range(&self) -> (f64, f64) {
        match self {
            Self::Values(v) => {
                let lo = v.iter().copied().fold(f64::INFINITY, f64::min);
                let hi = v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
                #[allow(clippy::cast_precision_loss)]
                let half = if v.len() > 1 {
                    0.5 * (hi - lo) / (v.len() - 1) as f64
                } else {
                    0.5
                };
                (lo - half, hi + half)
            }
            Self::Uniform { from, to } => (*from, *to),
        }
    }
}

/// One point of a sweep: every input of its evaluation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Point {
    /// The point's number (0-based, over the whole sweep).
    pub index: u64,
    /// `(φ1, φ2, φ3)` (degrees).
    pub phi_deg: [f64; 3],
    /// Rapier's stabilization iterations.
    pub stabilization_iterations: usize,
    /// Wheel friction.
    pub wheel_friction: f64,
    /// Impact time step (s).
    pub dt_s: f64,
    /// Direction of travel, body frame (degrees).
    pub direction_deg: f64,
    /// Wall incidence (degrees).
    pub incidence_deg: f64,
    /// Approach speed (m/s).
    pub speed_m_per_s: f64,
    /// Coefficient of restitution.
    pub restitution: f64,
}

impl Point {
    /// The inputs in [`AXIS_NAMES`] order.
    #[must_use]
    pub fn axis_values(&self) -> [f64; 10] {
        #[allow(clippy::cast_precision_loss)] // a small iteration count
        [
            self.phi_deg[0],
            self.phi_deg[1],
            self.phi_deg[2],
            self.stabilization_iterations as f64,
            self.wheel_friction,
            self.dt_s,
            self.direction_deg,
            self.incidence_deg,
            self.speed_m_per_s,
            self.restitution,
        ]
    }
}

/// A part of a sweep. Points come in groups that share a settled robot
/// ([`SweepPlan::group_size`] consecutive points); shard `K` of `N` holds the
/// groups with `group % N == K − 1`, so no settled robot is split between
/// shards.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub struct Shard {
    /// 1-based shard number.
    pub number: u64,
    /// Number of shards.
    pub count: u64,
}

impl Shard {
    /// The whole sweep.
    pub const WHOLE: Self = Self {
        number: 1,
        count: 1,
    };

    /// Whether group `group` belongs to this shard.
    #[must_use]
    pub fn contains_group(&self, group: u64) -> bool {
        group % self.count == self.number - 1
    }

    /// How many of `groups` groups belong to this shard.
    #[must_use]
    pub fn groups(&self, groups: u64) -> u64 {
        let k = self.number - 1;
        if groups > k {
            (groups - k).div_ceil(self.count)
        } else {
            0
        }
    }

    /// The `j`-th group of this shard.
    #[must_use]
    pub fn group(&self, j: u64) -> u64 {
        j * self.count + self.number - 1
    }
}

impl std::fmt::Display for Shard {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{}/{}", self.number, self.count)
    }
}

impl std::str::FromStr for Shard {
    type Err = SweepError;

    fn from_str(s: &str) -> Result<Self, SweepError> {
        let bad = || {
            SweepError::Input(format!(
                "expected a shard as K/N with 1 <= K <= N (e.g. 2/8), got `{s}`"
            ))
        };
        let (k, n) = s.split_once('/').ok_or_else(bad)?;
        let number: u64 = k.trim().parse().map_err(|_| bad())?;
        let count: u64 = n.trim().parse().map_err(|_| bad())?;
        if number == 0 || count == 0 || number > count {
            return Err(bad());
        }
        Ok(Self { number, count })
    }
}

/// A checked sweep: the file, its axes resolved, its point count.
#[derive(Debug, Clone)]
pub struct SweepPlan {
    /// The sweep's name (file stem).
    pub name: String,
    /// The file as parsed.
    pub sweep: Sweep,
    /// The file's text (kept with every output, so shards can be merged and
    /// checked to come from the same sweep).
    pub text: String,
    /// Axes in [`AXIS_NAMES`] order.
    pub axes: Vec<Axis>,
    /// Number of points.
    pub total: u64,
}

/// `splitmix64`: a tiny, well-mixed generator, enough for sampling and
/// fully specified here so a sample never changes with a dependency.
#[derive(Debug, Clone)]
struct SplitMix64(u64);

impl SplitMix64 {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1) with 53 random bits.
    fn unit(&mut self) -> f64 {
        #[allow(clippy::cast_precision_loss)]
        let x = (self.next() >> 11) as f64;
        x * (1.0 / 9_007_199_254_740_992.0)
    }
}

/// FNV-1a, 64 bits, as 16 hex digits: a fingerprint, not security.
#[must_use]
pub fn fingerprint(text: &str) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in text.bytes() {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    format!("{h:016x}")
}

fn axis_domain(name: &str, v: f64) -> Result<(), &'static str> {
    let ok = match name {
        "phi1_deg" | "phi2_deg" | "phi3_deg" | "direction_deg" => v.is_finite(),
        "incidence_deg" => v.is_finite() && v.abs() < 80.0,
        "speed_m_per_s" | "dt_s" => v.is_finite() && v > 0.0,
        "restitution" => (0.0..=1.0).contains(&v),
        "wheel_friction" => v.is_finite() && v >= 0.0,
        "stabilization_iterations" => v.is_finite() && v >= 1.0 && v.fract() == 0.0 && v <= 1e4,
        _ => true,
    };
    if ok {
        return Ok(());
    }
    Err(match name {
        "incidence_deg" => "an incidence in (-80, 80) degrees",
        "speed_m_per_s" | "dt_s" => "numbers > 0",
        "restitution" => "numbers in [0, 1]",
        "wheel_friction" => "numbers >= 0",
        "stabilization_iterations" => "whole numbers from 1 to 10000",
        _ => "finite numbers",
    })
}

impl SweepPlan {
    /// Parse and check a sweep file's text; `origin` names it in errors,
    /// `name` is the sweep's name (its file stem).
    ///
    /// # Errors
    /// [`SceneError`] with the file, line, column, key and what was expected.
    #[allow(clippy::too_many_lines)] // one check per rule, each with its message
    pub fn from_toml_str(text: &str, origin: &str, name: &str) -> Result<Self, SceneError> {
        let sweep: Sweep = parse_located(text, origin)?;
        let at =
            |table: &str, key: &str, message: String| error_at(text, origin, table, key, message);
        check_robot_and_engine(text, origin, &sweep.robot, &sweep.engine)?;
        if let Sample::Random { count, .. } = sweep.sample
            && (count == 0 || count > MAX_POINTS)
        {
            return Err(at(
                "sample",
                "count",
                format!("sample.count = {count}: expected 1 to {MAX_POINTS} points"),
            ));
        }
        let grid = sweep.sample == Sample::Grid;
        let specs = [
            &sweep.axes.phi1_deg,
            &sweep.axes.phi2_deg,
            &sweep.axes.phi3_deg,
            &sweep.axes.stabilization_iterations,
            &sweep.axes.wheel_friction,
            &sweep.axes.dt_s,
            &sweep.axes.direction_deg,
            &sweep.axes.incidence_deg,
            &sweep.axes.speed_m_per_s,
            &sweep.axes.restitution,
        ];
        #[allow(clippy::cast_precision_loss)] // small iteration counts
        let defaults = [
            0.0,
            0.0,
            0.0,
            sweep.engine.stabilization_iterations as f64,
            sweep.engine.wheel_friction,
            sweep.engine.dt_s,
            0.0,
            0.0,
            1.0,
            0.8,
        ];
        let mut axes = Vec::with_capacity(AXIS_NAMES.len());
        for ((name, spec), default) in AXIS_NAMES.iter().zip(specs).zip(defaults) {
            let engine_axis = matches!(
                *name,
                "dt_s" | "stabilization_iterations" | "wheel_friction"
            );
            if engine_axis && spec.is_some() && sweep.compare == Compare::Analytic {
                return Err(at(
                    "axes",
                    name,
                    format!(
                        "axes.{name} varies the engine, but compare = \"analytic\" runs no engine: remove it or set compare = \"engine\""
                    ),
                ));
            }
            let axis = match spec {
                None => Axis::Values(vec![default]),
                Some(AxisSpec::Fixed(v)) => Axis::Values(vec![*v]),
                Some(AxisSpec::Values { values }) => {
                    if values.is_empty() {
                        return Err(at(
                            "axes",
                            name,
                            format!("axes.{name}.values is empty: expected at least one value"),
                        ));
                    }
                    Axis::Values(values.clone())
                }
                Some(AxisSpec::Range { from, to, steps }) => match (grid, steps) {
                    (true, None) => {
                        return Err(at(
                            "axes",
                            name,
                            format!(
                                "axes.{name}: a grid range needs `steps` (the number of values, both ends included)"
                            ),
                        ));
                    }
                    (true, Some(0)) => {
                        return Err(at(
                            "axes",
                            name,
                            format!("axes.{name}.steps = 0: expected at least 1"),
                        ));
                    }
                    (true, Some(n)) => {
                        #[allow(clippy::cast_precision_loss)]
                        let values = (0..*n)
                            .map(|k| {
                                if *n == 1 {
                                    *from
                                } else {
                                    from + (to - from) * (k as f64) / ((n - 1) as f64)
                                }
                            })
                            .collect();
                        Axis::Values(values)
                    }
                    (false, Some(_)) => {
                        return Err(at(
                            "axes",
                            name,
                            format!(
                                "axes.{name}.steps: a random sample draws uniformly from {{ from, to }}; `steps` is for grids"
                            ),
                        ));
                    }
                    (false, None) => Axis::Uniform {
                        from: *from,
                        to: *to,
                    },
                },
            };
            let ends: Vec<f64> = match &axis {
                Axis::Values(v) => v.clone(),
                Axis::Uniform { from, to } => vec![*from, *to],
            };
            for v in ends {
                if let Err(expected) = axis_domain(name, v) {
                    return Err(at(
                        "axes",
                        name,
                        format!("axes.{name} takes {v}: expected {expected}"),
                    ));
                }
            }
            axes.push(axis);
        }
        // Engine settings at the ends of the engine axes must be valid.
        if sweep.compare == Compare::Engine {
            for (i, name) in AXIS_NAMES.iter().enumerate().skip(3).take(3) {
                let ends: Vec<f64> = match &axes[i] {
                    Axis::Values(v) => v.clone(),
                    Axis::Uniform { from, to } => vec![*from, *to],
                };
                for v in ends {
                    let mut s = sweep.engine;
                    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
                    match *name {
                        "stabilization_iterations" => s.stabilization_iterations = v as usize,
                        "wheel_friction" => s.wheel_friction = v,
                        _ => s.dt_s = v,
                    }
                    if let Err(e) = s.validate() {
                        return Err(at(
                            "axes",
                            name,
                            format!(
                                "axes.{name} takes {v}: engine.{} expected {}",
                                e.field, e.expected
                            ),
                        ));
                    }
                }
            }
            let bouncing = match &axes[9] {
                Axis::Values(v) => v.iter().any(|e| *e > 0.0),
                Axis::Uniform { to, .. } => *to > 0.0,
            };
            match (bouncing, sweep.wall.restitution_mode) {
                (true, None) => {
                    return Err(at("wall", "restitution_mode", "compare = \"engine\" with restitution > 0 needs wall.restitution_mode = \"engine\" (Rapier's bounce) or \"harness\" (the bounce applied by the harness)".to_owned()));
                }
                (true, Some(RestitutionMode::Plastic)) => {
                    return Err(at(
                        "wall",
                        "restitution_mode",
                        "wall.restitution_mode = \"plastic\" needs every restitution to be 0"
                            .to_owned(),
                    ));
                }
                _ => {}
            }
        }
        let total = match sweep.sample {
            Sample::Random { count, .. } => count,
            Sample::Grid => {
                let mut n: u64 = 1;
                for a in &axes {
                    if let Axis::Values(v) = a {
                        n = n.saturating_mul(v.len() as u64);
                    }
                }
                if n > MAX_POINTS {
                    return Err(at(
                        "axes",
                        "",
                        format!(
                            "the grid has {n} points: expected at most {MAX_POINTS} (split it into several sweeps)"
                        ),
                    ));
                }
                n
            }
        };
        Ok(Self {
            name: name.to_owned(),
            sweep,
            text: text.to_owned(),
            axes,
            total,
        })
    }

    /// Read a sweep file.
    ///
    /// # Errors
    /// [`SceneError`] if it cannot be read or used.
    pub fn from_file(path: &std::path::Path) -> Result<Self, SceneError> {
        let text = std::fs::read_to_string(path).map_err(|e| SceneError::read(path, false, &e))?;
        Self::from_toml_str(&text, &path.display().to_string(), &caster_harness::scene_id(path))
    }

    /// A fingerprint of the sweep file and the code that runs it: outputs
    /// and journals carry it, so a resumed run or a merge refuses parts of a
    /// different sweep.
    #[must_use]
    pub fn fingerprint(&self) -> String {
        fingerprint(&format!(
            "{}\n{}\ncaster {}\nrapier {}",
            self.name,
            self.text,
            env!("CARGO_PKG_VERSION"),
            caster_sim::RAPIER_VERSION
        ))
    }

    /// Consecutive points that share a settled robot: in a grid, all the
    /// values of the axes that do not change settling (impact step,
    /// direction, incidence, speed, restitution: the innermost five); in a
    /// random sample, one.
    #[must_use]
    pub fn group_size(&self) -> u64 {
        match self.sweep.sample {
            Sample::Random { .. } => 1,
            Sample::Grid => self.axes[5..]
                .iter()
                .map(|a| match a {
                    Axis::Values(v) => v.len() as u64,
                    Axis::Uniform { .. } => 1,
                })
                .product(),
        }
    }

    /// Number of groups (the grid's total is a whole number of groups).
    #[must_use]
    pub fn groups(&self) -> u64 {
        self.total.div_ceil(self.group_size())
    }

    /// The points of `shard`, in order.
    pub fn shard_points(&self, shard: Shard) -> impl Iterator<Item = u64> + '_ {
        let g = self.group_size();
        (0..shard.groups(self.groups())).flat_map(move |j| {
            let first = shard.group(j) * g;
            first..(first + g).min(self.total)
        })
    }

    /// Whether point `index` belongs to `shard`.
    #[must_use]
    pub fn in_shard(&self, shard: Shard, index: u64) -> bool {
        index < self.total && shard.contains_group(index / self.group_size())
    }

    /// Number of points of `shard`.
    #[must_use]
    pub fn shard_size(&self, shard: Shard) -> u64 {
        let g = self.group_size();
        let groups = shard.groups(self.groups());
        let last_group = self.groups() - 1;
        let full = groups * g;
        // only the sweep's last group can be short (never in a grid)
        if groups > 0 && shard.contains_group(last_group) {
            full - (self.groups() * g - self.total)
        } else {
            full
        }
    }

    /// Point number `index` (`index < total`).
    #[must_use]
    pub fn point(&self, index: u64) -> Point {
        let mut v = [0.0; 10];
        match self.sweep.sample {
            Sample::Grid => {
                // mixed radix, the last axis fastest
                let mut rest = index;
                for (slot, axis) in v.iter_mut().zip(&self.axes).rev() {
                    if let Axis::Values(values) = axis {
                        let n = values.len() as u64;
                        #[allow(clippy::cast_possible_truncation)] // < values.len()
                        let k = (rest % n) as usize;
                        *slot = values[k];
                        rest /= n;
                    }
                }
            }
            Sample::Random { seed, .. } => {
                let mut g = SplitMix64(seed ^ index.wrapping_mul(0xD1B5_4A32_D192_ED03));
                g.next();
                for (i, (slot, axis)) in v.iter_mut().zip(&self.axes).enumerate() {
                    *slot = match axis {
                        Axis::Values(values) => {
                            #[allow(clippy::cast_possible_truncation)] // < values.len()
                            let k = (g.next() % values.len() as u64) as usize;
                            values[k]
                        }
                        // whole numbers from `from` to `to`, both included
                        Axis::Uniform { from, to } if i == INTEGER_AXIS => {
                            (from + (to - from + 1.0) * g.unit()).floor().min(*to)
                        }
                        Axis::Uniform { from, to } => from + (to - from) * g.unit(),
                    };
                }
            }
        }
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)] // checked whole and >= 1
        Point {
            index,
            phi_deg: [v[0], v[1], v[2]],
            stabilization_iterations: v[3].floor() as usize,
            wheel_friction: v[4],
            dt_s: v[5],
            direction_deg: v[6],
            incidence_deg: v[7],
            speed_m_per_s: v[8],
            restitution: v[9],
        }
    }

    /// The engine settings at a point.
    #[must_use]
    pub fn engine_at(&self, p: &Point) -> EngineSettings {
        EngineSettings {
            dt_s: p.dt_s,
            stabilization_iterations: p.stabilization_iterations,
            wheel_friction: p.wheel_friction,
            ..self.sweep.engine
        }
    }

    /// The wall scene of a point: what `caster run` runs to reproduce it.
    #[must_use]
    pub fn scene_at(&self, p: &Point) -> Scene {
        let s = &self.sweep;
        let mode = if p.restitution == 0.0 {
            None
        } else {
            Some(s.wall.restitution_mode.unwrap_or(RestitutionMode::Harness))
        };
        Scene {
            description: format!(
                "point {} of sweep {}: phi ({}, {}, {}) deg, travel {} deg, incidence {} deg, {} m/s, e = {}",
                p.index,
                self.name,
                p.phi_deg[0],
                p.phi_deg[1],
                p.phi_deg[2],
                p.direction_deg,
                p.incidence_deg,
                p.speed_m_per_s,
                p.restitution
            ),
            robot: s.robot,
            approach: Approach {
                phi_deg: p.phi_deg,
                speed_m_per_s: p.speed_m_per_s,
                direction_deg: p.direction_deg,
            },
            wall: Wall {
                incidence_deg: p.incidence_deg,
                restitution: p.restitution,
                restitution_mode: mode,
                friction: s.wall.friction,
                bumper_offset_m: s.wall.bumper_offset_m,
                gap_steps: s.wall.gap_steps,
            },
            engine: self.engine_at(p),
            tolerances: s.tolerances,
            run: s.run,
        }
    }

    /// [`SweepPlan::scene_at`] as a scene file.
    ///
    /// # Errors
    /// If TOML cannot represent the scene (it always can; kept an error, not a panic).
    pub fn scene_toml(&self, p: &Point) -> Result<String, SweepError> {
        toml::to_string(&self.scene_at(p))
            .map_err(|e| SweepError::Internal(format!("cannot write the scene: {e}")))
    }
}

/// Every `*.toml` sweep directly in `dir`, sorted.
///
/// # Errors
/// As [`caster_harness::scene_files`].
pub fn sweep_files(dir: &std::path::Path) -> Result<Vec<std::path::PathBuf>, SceneError> {
    caster_harness::scene_files(dir)
}
