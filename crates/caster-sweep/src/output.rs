//! A sweep's outputs: `points.csv` (one row per point, in point order),
//! `summary.json` (percentiles and worst cases of each error, each worst
//! point with the scene file that re-runs it), heat maps over the steering
//! angles (`heatmaps/*.svg`) and a copy of the sweep file. Everything here is
//! a function of the sweep and its rows only, so a merged set of shards
//! writes the same bytes as a single run.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use serde::Serialize;

use caster_plot::heat_map;

use crate::error::SweepError;
use crate::eval::csv_header;
use crate::{Axis, Column, Compare, Input, Row, Sample, Shard, Status, SweepPlan};

/// Worst points listed per metric in the summary.
pub const WORST_LISTED: usize = 5;

/// The metrics summarized: the analytic ones, and for engine sweeps the
/// engine's errors (the two-mass explanation only where the engine bounces:
/// in harness mode it explains nothing).
#[must_use]
pub fn summarized_metrics(plan: &SweepPlan) -> Vec<Column> {
    let mut m = vec![
        Column::IncompleteRel,
        Column::IncompleteTwist,
        Column::LagrangianRel,
    ];
    if free_root(plan) {
        m.push(Column::ExactVsSpatialRel);
    }
    if plan.sweep.compare == Compare::Engine {
        m.push(Column::SimRel);
        if engine_bounces(plan) {
            m.push(Column::TwoMassRel);
        }
        m.push(Column::SimTwist);
        if free_root(plan) {
            m.push(Column::SimVsSpatialRel);
        }
    }
    m
}

/// A free root: the spatial model's columns are computed.
fn free_root(plan: &SweepPlan) -> bool {
    plan.sweep.engine.root == caster_sim::RootMode::Free
}

fn engine_bounces(plan: &SweepPlan) -> bool {
    plan.sweep.wall.restitution_mode == Some(caster_registry::RestitutionMode::Engine)
}

/// The metrics drawn as heat maps and in the recording.
#[must_use]
pub fn mapped_metrics(plan: &SweepPlan) -> Vec<Column> {
    let mut m = vec![Column::IncompleteRel];
    if free_root(plan) {
        m.extend([Column::ExactVsSpatialRel, Column::SpatialLifted]);
    }
    if plan.sweep.compare == Compare::Engine {
        m.push(Column::SimRel);
        if engine_bounces(plan) {
            m.push(Column::TwoMassRel);
        }
        if free_root(plan) {
            m.push(Column::SimVsSpatialRel);
        }
    }
    m
}

/// One axis as the summary shows it.
#[derive(Debug, Clone, Serialize)]
pub struct AxisSummary {
    /// The axis.
    pub name: &'static str,
    /// Its values (grid, or a random sample's choices) or range.
    pub axis: Axis,
    /// What its values stand for, where they are not numbers: the subject
    /// axis's names (its values are their positions in `caster subject list`).
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub labels: Vec<&'static str>,
}

/// One worst point.
#[derive(Debug, Clone, Serialize)]
pub struct WorstPoint {
    /// The point's number.
    pub point: u64,
    /// The metric's value there.
    pub value: f64,
    /// The point's inputs.
    pub inputs: crate::Point,
    /// Its status.
    pub status: Status,
    /// The scene file that re-runs it (`caster run`), also printed by
    /// `caster sweep scene SWEEP --point N`.
    pub scene_toml: String,
}

/// Percentiles and worst cases of one metric.
#[derive(Debug, Clone, Serialize)]
pub struct MetricSummary {
    /// The column.
    pub name: &'static str,
    /// Points with a finite value.
    pub count: u64,
    /// Points where it is missing or not finite.
    pub missing: u64,
    /// Smallest signed value.
    pub min: Option<f64>,
    /// Largest signed value.
    pub max: Option<f64>,
    /// Percentiles of |value| (nearest rank).
    pub abs_p50: Option<f64>,
    /// 90th percentile of |value|.
    pub abs_p90: Option<f64>,
    /// 99th percentile of |value|.
    pub abs_p99: Option<f64>,
    /// Largest |value|.
    pub abs_max: Option<f64>,
    /// The points of largest |value|, worst first (ties by point number).
    pub worst: Vec<WorstPoint>,
}

/// `summary.json`.
#[derive(Debug, Clone, Serialize)]
pub struct SweepSummary {
    /// The sweep's name (file stem).
    pub sweep: String,
    /// Its description.
    pub description: String,
    /// Fingerprint of the sweep file and the code (`SweepPlan::fingerprint`).
    pub fingerprint: String,
    /// `analytic` or `engine`.
    pub compare: Compare,
    /// Grid or random.
    pub sample: Sample,
    /// The shard these rows are, `K/N` (`1/1` for a whole sweep).
    pub shard: String,
    /// Points in the whole sweep.
    pub points_total: u64,
    /// Points in this output.
    pub points: u64,
    /// Points `ok`.
    pub ok: u64,
    /// Engine points outside their tolerances.
    pub failed: u64,
    /// Points where a comparison could not run.
    pub errors: u64,
    /// The axes.
    pub axes: Vec<AxisSummary>,
    /// One entry per metric.
    pub metrics: Vec<MetricSummary>,
    /// The errors at each value of every varying axis other than the
    /// steering angles (grid values or a random sample's choices, at most
    /// [`MAX_BREAKDOWN_VALUES`] per axis): which setting, speed or incidence
    /// makes the difference.
    pub by_value: Vec<ValueBreakdown>,
}

/// Axes with more values than this get no per-value breakdown.
pub const MAX_BREAKDOWN_VALUES: usize = 64;

/// The errors at one value of one axis.
#[derive(Debug, Clone, Serialize)]
pub struct ValueBreakdown {
    /// The axis.
    pub axis: &'static str,
    /// Its value.
    pub value: f64,
    /// The subject a subject-axis value stands for.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub label: Option<&'static str>,
    /// Points at this value.
    pub points: u64,
    /// Of which `failed` or `error`.
    pub not_ok: u64,
    /// Per metric: median and largest |value| (nearest rank).
    pub metrics: Vec<BreakdownMetric>,
}

/// Median and largest |value| of a metric over some points.
#[derive(Debug, Clone, Serialize)]
pub struct BreakdownMetric {
    /// The column.
    pub name: &'static str,
    /// Median |value|.
    pub abs_p50: Option<f64>,
    /// Largest |value|.
    pub abs_max: Option<f64>,
}

fn breakdown(plan: &SweepPlan, rows: &[Row]) -> Vec<ValueBreakdown> {
    let metrics = summarized_metrics(plan);
    let mut out = Vec::new();
    for (input, axis) in Input::ALL.into_iter().zip(&plan.axes) {
        let Axis::Values(values) = axis else { continue };
        if input.is_steering() {
            continue; // the heat maps show the steering angles
        }
        if values.len() < 2 || values.len() > MAX_BREAKDOWN_VALUES {
            continue;
        }
        for &value in values {
            let at: Vec<&Row> = rows
                .iter()
                .filter(|r| {
                    r.get(Column::Input(input))
                        .is_some_and(|v| v.to_bits() == value.to_bits())
                })
                .collect();
            let metrics = metrics
                .iter()
                .map(|&c| {
                    let mut abs: Vec<f64> = at
                        .iter()
                        .filter_map(|r| r.get(c).filter(|v| v.is_finite()).map(f64::abs))
                        .collect();
                    abs.sort_by(f64::total_cmp);
                    BreakdownMetric {
                        name: c.name(),
                        abs_p50: percentile(&abs, 0.5),
                        abs_max: abs.last().copied(),
                    }
                })
                .collect();
            out.push(ValueBreakdown {
                axis: input.name(),
                value,
                label: (input == Input::Subject).then(|| crate::input::subject_at(value)),
                points: at.len() as u64,
                not_ok: at.iter().filter(|r| r.status != Status::Ok).count() as u64,
                metrics,
            });
        }
    }
    out
}

fn percentile(sorted: &[f64], p: f64) -> Option<f64> {
    if sorted.is_empty() {
        return None;
    }
    // p in [0, 1]: the rank is clamped to 1..=len, so the cast is exact
    let rank = ((p * sorted.len() as f64).ceil() as usize).clamp(1, sorted.len());
    Some(sorted[rank - 1])
}

/// The summary of `rows` (sorted by point) of `shard`.
///
/// # Errors
/// If a worst point's scene cannot be written.
pub fn summarize(plan: &SweepPlan, shard: Shard, rows: &[Row]) -> Result<SweepSummary, SweepError> {
    let count = |s: Status| rows.iter().filter(|r| r.status == s).count() as u64;
    let mut out = Vec::new();
    for c in summarized_metrics(plan) {
        let mut finite: Vec<(f64, u64, &Row)> = rows
            .iter()
            .filter_map(|r| r.get(c).filter(|v| v.is_finite()).map(|v| (v, r.point, r)))
            .collect();
        let missing = rows.len() as u64 - finite.len() as u64;
        let min = finite.iter().map(|x| x.0).reduce(f64::min);
        let max = finite.iter().map(|x| x.0).reduce(f64::max);
        let mut abs: Vec<f64> = finite.iter().map(|x| x.0.abs()).collect();
        abs.sort_by(f64::total_cmp);
        finite.sort_by(|a, b| b.0.abs().total_cmp(&a.0.abs()).then(a.1.cmp(&b.1)));
        let mut worst = Vec::new();
        for (value, point, row) in finite.iter().take(WORST_LISTED) {
            let inputs = plan.point(*point);
            worst.push(WorstPoint {
                point: *point,
                value: *value,
                inputs,
                status: row.status,
                scene_toml: plan.scene_toml(&inputs)?,
            });
        }
        out.push(MetricSummary {
            name: c.name(),
            count: abs.len() as u64,
            missing,
            min,
            max,
            abs_p50: percentile(&abs, 0.5),
            abs_p90: percentile(&abs, 0.9),
            abs_p99: percentile(&abs, 0.99),
            abs_max: abs.last().copied(),
            worst,
        });
    }
    Ok(SweepSummary {
        sweep: plan.name.clone(),
        description: plan.sweep.description.clone(),
        fingerprint: plan.fingerprint(),
        compare: plan.sweep.compare,
        sample: plan.sweep.sample,
        shard: shard.to_string(),
        points_total: plan.total,
        points: rows.len() as u64,
        ok: count(Status::Ok),
        failed: count(Status::Failed),
        errors: count(Status::Error),
        axes: Input::ALL
            .iter()
            .zip(&plan.axes)
            .map(|(input, axis)| AxisSummary {
                name: input.name(),
                axis: axis.clone(),
                labels: if *input == Input::Subject {
                    plan.subjects()
                } else {
                    Vec::new()
                },
            })
            .collect(),
        metrics: out,
        by_value: breakdown(plan, rows),
    })
}

/// The pairs of axes a heat map is drawn over: every pair of varying
/// steering angles; with fewer than two, a varying steering angle against
/// the direction or the incidence; failing that, the first two varying axes.
fn map_pairs(plan: &SweepPlan) -> Vec<(Input, Input)> {
    let varying = |keep: fn(Input) -> bool| -> Vec<Input> {
        Input::ALL
            .into_iter()
            .filter(|i| keep(*i) && plan.axes[i.index()].varies())
            .collect()
    };
    let phis = varying(Input::is_steering);
    let mut pairs = Vec::new();
    for (k, &a) in phis.iter().enumerate() {
        for &b in &phis[k + 1..] {
            pairs.push((a, b));
        }
    }
    if pairs.is_empty() {
        let all = varying(|i| i != Input::Subject);
        let angles = varying(Input::is_angle);
        if angles.len() >= 2 {
            pairs.push((angles[0], angles[1]));
        } else if all.len() >= 2 {
            pairs.push((all[0], all[1]));
        }
    }
    pairs
}

/// Heat maps `(file name, SVG)`: for each mapped metric and axis pair, the
/// largest |value| (in %) over every other axis, per cell; with a varying
/// subject axis, one set per subject (`…@subject.svg`), never a cell that
/// mixes engines.
#[must_use]
pub fn heat_maps(plan: &SweepPlan, rows: &[Row]) -> Vec<(String, String)> {
    if !plan.axes[Input::Subject.index()].varies() {
        return heat_maps_of(plan, rows, "");
    }
    let mut out = Vec::new();
    for subject in plan.subjects() {
        let value = crate::input::subject_index(subject);
        let mine: Vec<Row> = rows
            .iter()
            .filter(|r| r.get(Column::Input(Input::Subject)) == Some(value))
            .cloned()
            .collect();
        out.extend(heat_maps_of(plan, &mine, &format!("@{subject}")));
    }
    out
}

fn heat_maps_of(plan: &SweepPlan, rows: &[Row], suffix: &str) -> Vec<(String, String)> {
    let mut out = Vec::new();
    for (x, y) in map_pairs(plan) {
        let (ax, ay) = (&plan.axes[x.index()], &plan.axes[y.index()]);
        for &c in &mapped_metrics(plan) {
            let mut cells = vec![vec![f64::NAN; ax.bins()]; ay.bins()];
            for r in rows {
                let (Some(vx), Some(vy), Some(v)) =
                    (r.get(Column::Input(x)), r.get(Column::Input(y)), r.get(c))
                else {
                    continue;
                };
                if let (Some(bx), Some(by)) = (ax.bin(vx), ay.bin(vy)) {
                    let cell = &mut cells[by][bx];
                    let a = 100.0 * v.abs();
                    if cell.is_nan() || a > *cell {
                        *cell = a;
                    }
                }
            }
            let title = format!(
                "max |{}| over the other axes (%){}",
                c.name(),
                suffix.replace('@', ", on ")
            );
            let svg = heat_map(
                &title,
                x.name(),
                y.name(),
                ax.plot_range(),
                ay.plot_range(),
                &cells,
                "%",
            );
            out.push((
                format!("{}__{}__{}{suffix}.svg", c.name(), x.name(), y.name()),
                svg,
            ));
        }
    }
    out
}

fn write(path: &Path, text: &str) -> Result<(), SweepError> {
    std::fs::write(path, text).map_err(|e| SweepError::io(path, "cannot write", &e))
}

/// Write `sweep.toml`, `points.csv`, `summary.json` and `heatmaps/` into
/// `dir` for `rows` (sorted by point) of `shard`; returns the files written.
///
/// # Errors
/// If a file cannot be written.
pub fn write_outputs(
    dir: &Path,
    plan: &SweepPlan,
    shard: Shard,
    rows: &[Row],
) -> Result<Vec<PathBuf>, SweepError> {
    let maps_dir = dir.join("heatmaps");
    std::fs::create_dir_all(&maps_dir)
        .map_err(|e| SweepError::io(&maps_dir, "cannot create", &e))?;
    // stale maps of an earlier sweep in the same folder would mislead
    if let Ok(entries) = std::fs::read_dir(&maps_dir) {
        for e in entries.filter_map(Result::ok) {
            if e.path().extension().is_some_and(|x| x == "svg") {
                let _ = std::fs::remove_file(e.path());
            }
        }
    }
    let mut files = Vec::new();
    let sweep_path = dir.join("sweep.toml");
    write(&sweep_path, &plan.text)?;
    files.push(sweep_path);
    let mut csv = csv_header();
    csv.push('\n');
    for r in rows {
        csv.push_str(&r.to_csv_line());
        csv.push('\n');
    }
    let csv_path = dir.join("points.csv");
    write(&csv_path, &csv)?;
    files.push(csv_path);
    let summary = summarize(plan, shard, rows)?;
    let json = serde_json::to_string_pretty(&summary)
        .map_err(|e| SweepError::Internal(format!("cannot write the summary: {e}")))?;
    let summary_path = dir.join("summary.json");
    write(&summary_path, &(json + "\n"))?;
    files.push(summary_path);
    for (name, svg) in heat_maps(plan, rows) {
        let p = maps_dir.join(name);
        write(&p, &svg)?;
        files.push(p);
    }
    Ok(files)
}

/// A one-line account of a summary for a terminal.
#[must_use]
pub fn summary_line(s: &SweepSummary) -> String {
    let mut line = format!(
        "{} points ({} ok, {} failed, {} errors)",
        s.points, s.ok, s.failed, s.errors
    );
    for m in &s.metrics {
        if let (Some(p50), Some(max)) = (m.abs_p50, m.abs_max) {
            let _ = write!(
                line,
                "; {} median {:.3} % max {:.3} %",
                m.name,
                p50 * 100.0,
                max * 100.0
            );
        }
    }
    line
}
