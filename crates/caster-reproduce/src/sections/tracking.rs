//! Open-loop feed-forward tracking of the circle in Rapier with the exact
//! and the incomplete model's torques.

use std::fmt::Write as _;

use caster_model::RobotParams;
use caster_plot::{Plot, Series};
use caster_sim::SimError;

use super::{COLORS, Options, Outputs, col, csv};
use crate::TrackRow;

/// The tracking runs are sampled every this many seconds (s).
const TRACK_SAMPLE_S: f64 = 0.1;

/// `tracking.csv`, the error figure and the table.
///
/// # Errors
/// The engine's, if a run diverges.
pub fn tracking(
    params: &RobotParams,
    opts: &Options,
    o: &mut Outputs,
) -> Result<Vec<TrackRow>, SimError> {
    let settings = caster_sim::EngineSettings::default();
    let rows = crate::tracking(params, &settings, opts.radius_m, TRACK_SAMPLE_S)?;
    let columns = [
        col("t_s", |r: &TrackRow| r.t_s),
        col("desired_x_m", |r: &TrackRow| r.desired[0]),
        col("desired_y_m", |r: &TrackRow| r.desired[1]),
        col("desired_beta_rad", |r: &TrackRow| r.desired[2]),
        col("exact_x_m", |r: &TrackRow| r.exact_ff[0]),
        col("exact_y_m", |r: &TrackRow| r.exact_ff[1]),
        col("exact_beta_rad", |r: &TrackRow| r.exact_ff[2]),
        col("incomplete_x_m", |r: &TrackRow| r.incomplete_ff[0]),
        col("incomplete_y_m", |r: &TrackRow| r.incomplete_ff[1]),
        col("incomplete_beta_rad", |r: &TrackRow| r.incomplete_ff[2]),
    ];
    o.data("tracking.csv", csv(&rows, &columns));
    let err = |r: &TrackRow, s: [f64; 3]| (s[0] - r.desired[0]).hypot(s[1] - r.desired[1]);
    let plot = Plot {
        title: "Feed-forward tracking of the circle in Rapier (open loop)".to_owned(),
        x_label: "t (s)".to_owned(),
        y_label: "position error (m)".to_owned(),
        series: vec![
            Series {
                name: "exact model".to_owned(),
                points: rows.iter().map(|r| (r.t_s, err(r, r.exact_ff))).collect(),
                color: COLORS[1],
                markers: false,
            },
            Series {
                name: "without wheels".to_owned(),
                points: rows
                    .iter()
                    .map(|r| (r.t_s, err(r, r.incomplete_ff)))
                    .collect(),
                color: COLORS[3],
                markers: false,
            },
        ],
        equal_aspect: false,
    };
    o.figure("tracking_error.svg", plot.to_svg());
    let _ = writeln!(
        o.markdown,
        "\n### Feed-forward tracking in Rapier (Eq. 52 torques on θ1, θ2, φ3, open loop, dt 1 ms)\n"
    );
    let _ = writeln!(
        o.markdown,
        "| t (s) | position error, exact FF (m) | heading error, exact FF (°) | position error, incomplete FF (m) | heading error, incomplete FF (°) |\n|---|---|---|---|---|"
    );
    for t in [5.0, 10.0, 15.0, 20.0, 30.0, 60.0] {
        if let Some(r) = rows
            .iter()
            .min_by(|a, b| (a.t_s - t).abs().total_cmp(&(b.t_s - t).abs()))
        {
            let _ = writeln!(
                o.markdown,
                "| {t} | {:.4} | {:.2} | {:.4} | {:.2} |",
                err(r, r.exact_ff),
                (r.exact_ff[2] - r.desired[2]).to_degrees(),
                err(r, r.incomplete_ff),
                (r.incomplete_ff[2] - r.desired[2]).to_degrees()
            );
        }
    }
    Ok(rows)
}
