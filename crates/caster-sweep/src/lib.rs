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
//! shards (whole groups of points that share a robot at rest, dealt out in
//! turn) and merged is the same sweep. The sensitivity study
//! ([`sensitivity`]) re-runs the shipped scenes under varied engine settings;
//! the search for a measured subject's best settings ([`tune`]) runs them
//! under its engine's own.
#![warn(missing_docs)]

mod axis;
mod column;
mod error;
mod eval;
mod file;
pub mod frontier;
mod input;
mod merge;
mod output;
mod plan;
mod point;
mod run;
pub mod sensitivity;
mod shard;
pub mod tune;

use caster_registry::scene::SceneError;

pub use axis::Axis;
pub use column::{COLUMN_COUNT, COLUMNS, Column};
pub use error::{RowError, SweepError};
pub use eval::{Row, Status, csv_header, evaluate};
pub use file::{Axes, AxisSpec, Compare, Sample, SubjectAxis, Sweep, SweepWall};
pub use input::Input;
pub use merge::{merge_outputs, read_points_csv};
pub use output::{
    AxisSummary, MAX_BREAKDOWN_VALUES, MetricSummary, SweepSummary, WorstPoint, heat_maps,
    mapped_metrics, summarize, summarized_metrics, summary_line, write_outputs,
};
pub use plan::SweepPlan;
pub use point::Point;
pub use run::{JOURNAL_FILE, RunOptions, SweepOutcome, run_sweep};
pub use shard::Shard;

/// Sweeps larger than this are refused: a typo in `steps`, not a sweep (a
/// run keeps its rows in memory, about half a kilobyte each; split larger
/// studies into several sweep files).
pub const MAX_POINTS: u64 = 2_000_000;
/// Bins per axis of a heat map of a random sample's range axis.
pub const RANDOM_BINS: usize = 36;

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

/// Every `*.toml` sweep directly in `dir`, sorted.
///
/// # Errors
/// As [`caster_registry::scene_files`].
pub fn sweep_files(dir: &std::path::Path) -> Result<Vec<std::path::PathBuf>, SceneError> {
    caster_registry::scene_files(dir)
}
