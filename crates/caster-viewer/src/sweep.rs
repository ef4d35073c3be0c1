//! The recording of a sweep: the map of each error over the steering angles
//! as a coloured point cloud (one point per sweep point at
//! `(φ1, φ2, φ3) / 100°`, coloured by |error| on the heat maps' scale), and
//! each error as a series along the `point` sequence, to scrub through.
//!
//! | path | what |
//! |---|---|
//! | `map/<metric>` | the point cloud of one metric (static) |
//! | `plots/sweep/<metric>` | |metric| in % per point, on the `point` timeline |
//! | `log/summary` | the summary line |

use caster_plot::viridis_rgb;
use caster_sweep::{Column, Input, Row, Shard, SweepPlan, mapped_metrics};
use rerun::blueprint::{
    Blueprint, Horizontal, Spatial3DView, TextLogView, TimePanel, TimeSeriesView, Vertical,
};

use crate::{Recorder, Sink, ViewerError};

/// The point-number sequence of a sweep recording.
pub const POINT: &str = "point";
/// Map coordinates: scene units per degree of steering angle.
const MAP_UNITS_PER_DEG: f64 = 0.01;

/// The sweep layout: the map beside the per-point series and the summary.
#[must_use]
pub fn sweep_blueprint() -> Blueprint {
    Blueprint::new(Horizontal::new([
        Spatial3DView::new("steering map (φ1, φ2, φ3) / 100°")
            .with_origin("/map")
            .into(),
        Vertical::new([
            TimeSeriesView::new("|error| per point (%)")
                .with_origin("/plots/sweep")
                .into(),
            TextLogView::new("summary").with_origin("/log").into(),
        ])
        .into(),
    ]))
    .with_time_panel(TimePanel::new().with_timeline(POINT))
}

/// The recording name of `shard` of a sweep: `sweep-<name>`, and
/// `sweep-<name>-shard-K-of-N` for a part, so the parts open side by side.
#[must_use]
pub fn sweep_recording_name(plan: &SweepPlan, shard: Shard) -> String {
    if shard == Shard::WHOLE {
        format!("sweep-{}", plan.name)
    } else {
        format!(
            "sweep-{}-shard-{}-of-{}",
            plan.name, shard.number, shard.count
        )
    }
}

/// Record the `rows` of `shard` of a sweep into `sink`; `summary` goes to
/// the text log.
///
/// # Errors
/// [`ViewerError::Rerun`] if the recording fails.
pub fn record_sweep(
    plan: &SweepPlan,
    shard: Shard,
    rows: &[Row],
    summary: &str,
    sink: &Sink,
) -> Result<(), ViewerError> {
    let rec = Recorder::open_with(
        &sweep_recording_name(plan, shard),
        &format!("{} {shard}", plan.fingerprint()),
        sink,
        sweep_blueprint(),
    )?;
    let stream = rec.stream();
    // f32 is display precision only
    let f = |x: f64| (x * MAP_UNITS_PER_DEG) as f32;
    let steering = [Input::Phi1, Input::Phi2, Input::Phi3].map(Column::Input);
    let positions: Vec<[f32; 3]> = rows
        .iter()
        .map(|r| steering.map(|c| f(r.get(c).unwrap_or(0.0))))
        .collect();
    let mapped = mapped_metrics(plan);
    for &c in &mapped {
        let abs: Vec<f64> = rows
            .iter()
            .map(|r| r.get(c).map_or(f64::NAN, f64::abs))
            .collect();
        let max = abs
            .iter()
            .copied()
            .filter(|v| v.is_finite())
            .fold(0.0, f64::max);
        let colors: Vec<rerun::Color> = abs
            .iter()
            .map(|v| {
                if v.is_finite() {
                    let [r, g, b] = viridis_rgb(if max > 0.0 { v / max } else { 0.0 });
                    rerun::Color::from_rgb(r, g, b)
                } else {
                    rerun::Color::from_rgb(255, 0, 255)
                }
            })
            .collect();
        stream.log_static(
            format!("map/{}", c.name()),
            &rerun::Points3D::new(positions.clone())
                .with_colors(colors)
                .with_radii([0.015f32]),
        )?;
        rec.name_series(
            &format!("plots/sweep/{}", c.name()),
            &format!("|{}| (%)", c.name()),
        )?;
    }
    for r in rows {
        stream.set_time_sequence(POINT, i64::try_from(r.point).unwrap_or(i64::MAX));
        for &c in &mapped {
            if let Some(v) = r.get(c).filter(|v| v.is_finite()) {
                rec.scalar(&format!("plots/sweep/{}", c.name()), 100.0 * v.abs())?;
            }
        }
    }
    rec.text("log/summary", summary, true)?;
    rec.flush()
}
