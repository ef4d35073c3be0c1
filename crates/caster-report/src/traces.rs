//! The time series of every run (`traces.json`, which `caster validate`
//! writes beside `report.json` in its order), plotted scene by scene: the
//! wall impulse summed, the speed of C and the turn rate against time,
//! one line per subject and profile (`caster-plot`).

use std::path::Path;

use caster_harness::trace::Trace;
use caster_plot::{Plot, Series};
use serde_json::Value;

use crate::ReportError;
use crate::read::{Report, Run};

/// The traces of `report`'s runs, index for index, from `traces.json`
/// beside it; `None` when there is no such file (a recorded run keeps
/// none, an older build wrote none).
///
/// # Errors
/// The file does not read, or is not this report's: its runs are not
/// the report's scene runs in the report's order.
pub fn read_traces(path: &Path, report: &Report) -> Result<Option<Vec<Trace>>, ReportError> {
    if !path.is_file() {
        return Ok(None);
    }
    let value = crate::read::read_json(path)?;
    let field = |key: String, expected: &'static str| ReportError::Field {
        path: path.to_owned(),
        key,
        expected,
    };
    let runs = value
        .get("runs")
        .and_then(Value::as_array)
        .filter(|r| r.len() == report.runs.len())
        .ok_or_else(|| {
            field(
                "runs".to_owned(),
                "one trace per scene run of the report.json beside it",
            )
        })?;
    runs.iter()
        .zip(&report.runs)
        .enumerate()
        .map(|(i, (v, run))| {
            let same = v.get("scene").and_then(Value::as_str) == Some(run.scene.as_str())
                && v.get("subject").and_then(Value::as_str) == Some(run.subject.as_str())
                && v.get("profile").and_then(Value::as_str) == Some(run.profile.name());
            if !same {
                return Err(field(
                    format!("runs[{i}]"),
                    "the scene, subject and profile of report.json's scene run at the same index",
                ));
            }
            v.get("trace")
                .and_then(|t| serde_json::from_value::<Trace>(t.clone()).ok())
                .filter(Trace::is_consistent)
                .ok_or_else(|| {
                    field(
                        format!("runs[{i}].trace"),
                        "time_s, wall_impulse_n_s and twist_in_body, of one length",
                    )
                })
        })
        .collect::<Result<Vec<_>, _>>()
        .map(Some)
}

/// Line colours, one per run of a scene, in the overview's column order.
const COLOURS: [&str; 16] = [
    "#1f77b4", "#aec7e8", "#ff7f0e", "#ffbb78", "#2ca02c", "#98df8a", "#d62728", "#ff9896",
    "#9467bd", "#c5b0d5", "#8c564b", "#c49c94", "#e377c2", "#f7b6d2", "#7f7f7f", "#17becf",
];

/// A plotted quantity: title, y-axis label, its value at a point.
type Quantity = (&'static str, &'static str, fn(&Trace, usize) -> f64);

/// The file names' part for each of [`scene_plots`]' plots, in order.
pub const PLOT_NAMES: [&str; 3] = ["wall-impulse", "speed", "turn-rate"];

/// The three plots of one scene (SVG), from its runs' traces.
#[must_use]
pub fn scene_plots(runs: &[(String, &Run)], traces: &[Trace]) -> Vec<String> {
    let quantities: [Quantity; 3] = [
        ("Wall impulse, summed", "J (N·s)", |t, k| {
            f64::from(t.wall_impulse_n_s[k])
        }),
        ("Speed of C", "|v_C| (m/s)", |t, k| {
            f64::from(t.twist_in_body[k][0].hypot(t.twist_in_body[k][1]))
        }),
        ("Turn rate", "ω (rad/s)", |t, k| {
            f64::from(t.twist_in_body[k][2])
        }),
    ];
    quantities
        .iter()
        .map(|(title, y_label, value)| {
            let series = runs
                .iter()
                .enumerate()
                .filter_map(|(n, (name, run))| {
                    let t = traces.get(run.index)?;
                    (!t.time_s.is_empty()).then(|| Series {
                        name: name.clone(),
                        points: (0..t.time_s.len())
                            .map(|k| (f64::from(t.time_s[k]) * 1e3, value(t, k)))
                            .collect(),
                        color: COLOURS[n % COLOURS.len()],
                        markers: false,
                    })
                })
                .collect();
            Plot {
                title: (*title).to_owned(),
                x_label: "t (ms)".to_owned(),
                y_label: (*y_label).to_owned(),
                series,
                equal_aspect: false,
            }
            .to_svg()
        })
        .collect()
}
