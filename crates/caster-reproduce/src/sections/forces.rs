//! The operational forces along the circle from three formulations (Figs. 4–7).

use std::fmt::Write as _;

use caster_model::{ModelError, RobotParams};
use caster_plot::{Plot, Series};

use super::{COLORS, Options, Outputs, col, csv};
use crate::{FORCE_MODELS, ForceRow};

/// The forces are sampled every this many seconds of the circle (s).
const FORCE_SAMPLE_S: f64 = 0.1;

// Indices into [`FORCE_MODELS`] (and each row's `forces`).
/// The exact model as the paper prints it (errata E3 not applied).
const AS_PRINTED: usize = 0;
/// The paper's exact model with E3 restored.
const E3_RESTORED: usize = 1;
/// The independent Lagrangian (the reference).
const EXACT: usize = 2;
/// The model without wheel dynamics.
const INCOMPLETE: usize = 3;

/// `forces.csv`, Figs. 4–7 and the peak-force table.
///
/// # Errors
/// The model's, if a configuration on the circle is singular.
pub fn forces(
    params: &RobotParams,
    opts: &Options,
    o: &mut Outputs,
) -> Result<Vec<ForceRow>, ModelError> {
    let forces = crate::forces(params, opts.radius_m, FORCE_SAMPLE_S)?;
    o.data("forces.csv", forces_csv(&forces));
    figures(&forces, o);
    table(&forces, o);
    Ok(forces)
}

/// One row per sample: the time, then `(F_x, F_y, M_z)` of every model.
fn forces_csv(forces: &[ForceRow]) -> String {
    let mut columns = vec![col("t_s", |r: &ForceRow| r.t_s)];
    for (m, model) in FORCE_MODELS.iter().enumerate() {
        for (c, quantity) in ["fx_n", "fy_n", "mz_n_m"].iter().enumerate() {
            columns.push(col(format!("{model}_{quantity}"), move |r: &ForceRow| {
                r.forces[m][c]
            }));
        }
    }
    csv(forces, &columns)
}

/// Figs. 4–7: forces and moment with and without wheel dynamics.
fn figures(forces: &[ForceRow], o: &mut Outputs) {
    let series = |model: usize, comp: usize, name: &str, color: &'static str| Series {
        name: name.to_owned(),
        points: forces
            .iter()
            .map(|r| (r.t_s, r.forces[model][comp]))
            .collect(),
        color,
        markers: false,
    };
    let figs = [
        (
            "fig04_forces_with_wheels.svg",
            "Fig. 4: F_x, F_y with wheel dynamics",
            "force (N)",
            vec![
                series(EXACT, 0, "F_x exact", COLORS[0]),
                series(EXACT, 1, "F_y exact", COLORS[1]),
                series(AS_PRINTED, 0, "F_x as printed (E3)", COLORS[3]),
                series(AS_PRINTED, 1, "F_y as printed (E3)", COLORS[4]),
            ],
        ),
        (
            "fig05_forces_without_wheels.svg",
            "Fig. 5: F_x, F_y without wheel dynamics",
            "force (N)",
            vec![
                series(INCOMPLETE, 0, "F_x incomplete", COLORS[0]),
                series(INCOMPLETE, 1, "F_y incomplete", COLORS[1]),
            ],
        ),
        (
            "fig06_moment_with_wheels.svg",
            "Fig. 6: M_z with wheel dynamics",
            "moment (N·m)",
            vec![
                series(EXACT, 2, "M_z exact", COLORS[2]),
                series(AS_PRINTED, 2, "M_z as printed (E3)", COLORS[3]),
            ],
        ),
        (
            "fig07_moment_without_wheels.svg",
            "Fig. 7: M_z without wheel dynamics",
            "moment (N·m)",
            vec![series(INCOMPLETE, 2, "M_z incomplete", COLORS[2])],
        ),
    ];
    for (file, title, y, s) in figs {
        let p = Plot {
            title: title.to_owned(),
            x_label: "t (s)".to_owned(),
            y_label: y.to_owned(),
            series: s,
            equal_aspect: false,
        };
        o.figure(file, p.to_svg());
    }
}

/// The peak forces of every model and the largest differences between them.
fn table(forces: &[ForceRow], o: &mut Outputs) {
    let peak = |m: usize, c: usize| {
        forces
            .iter()
            .map(|r| r.forces[m][c].abs())
            .fold(0.0, f64::max)
    };
    let max_diff = |m1: usize, m2: usize, c: usize| {
        forces
            .iter()
            .map(|r| (r.forces[m1][c] - r.forces[m2][c]).abs())
            .fold(0.0, f64::max)
    };
    let _ = writeln!(
        o.markdown,
        "\n### Operational forces along the circle (Figs. 4–7; body frame)\n"
    );
    let _ = writeln!(
        o.markdown,
        "| quantity | exact (Lagrangian) | paper, E3 restored | paper as printed | without wheels |\n|---|---|---|---|---|"
    );
    for (c, name) in [
        (0, "peak |F_x| (N)"),
        (1, "peak |F_y| (N)"),
        (2, "peak |M_z| (N·m)"),
    ] {
        let _ = writeln!(
            o.markdown,
            "| {name} | {:.5} | {:.5} | {:.5} | {:.5} |",
            peak(EXACT, c),
            peak(E3_RESTORED, c),
            peak(AS_PRINTED, c),
            peak(INCOMPLETE, c)
        );
    }
    let _ = writeln!(
        o.markdown,
        "\nLargest difference over the 60 s: paper (E3 restored) vs Lagrangian {:.2e} N; as printed vs Lagrangian F_x {:.5} N, F_y {:.5} N, M_z {:.6} N·m; without wheels vs exact F_x {:.5} N, F_y {:.5} N, M_z {:.6} N·m.",
        (0..3)
            .map(|c| max_diff(E3_RESTORED, EXACT, c))
            .fold(0.0, f64::max),
        max_diff(AS_PRINTED, EXACT, 0),
        max_diff(AS_PRINTED, EXACT, 1),
        max_diff(AS_PRINTED, EXACT, 2),
        max_diff(INCOMPLETE, EXACT, 0),
        max_diff(INCOMPLETE, EXACT, 1),
        max_diff(INCOMPLETE, EXACT, 2)
    );
}
