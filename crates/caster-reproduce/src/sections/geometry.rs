//! The impulse over directions of approach at the paper's configurations,
//! exact, without wheels and in Rapier (Figs. 8–11).

use std::fmt::Write as _;

use caster_plot::{Plot, Series};

use super::{COLORS, Options, Outputs, col, csv};
use crate::GeometryRow;

/// `impulse_geometry.csv`, Figs. 8–11 and their table.
#[must_use]
pub fn impulse_geometry(opts: &Options, o: &mut Outputs) -> Vec<GeometryRow> {
    let (geometry, _reports) = crate::impulse_geometry(opts.direction_step_deg, opts.threads);
    let columns = [
        col("phi1_deg", |g: &GeometryRow| g.phi_deg[0]),
        col("phi2_deg", |g: &GeometryRow| g.phi_deg[1]),
        col("phi3_deg", |g: &GeometryRow| g.phi_deg[2]),
        col("direction_deg", |g: &GeometryRow| g.direction_deg),
        col("exact_n_s", |g: &GeometryRow| g.exact_n_s),
        col("incomplete_n_s", |g: &GeometryRow| g.incomplete_n_s),
        col("rapier_harness_n_s", |g: &GeometryRow| g.rapier_n_s),
        col("rapier_passed", |g: &GeometryRow| g.rapier_passed),
    ];
    o.data("impulse_geometry.csv", csv(&geometry, &columns));
    let _ = writeln!(
        o.markdown,
        "\n### Impulse geometry (Figs. 8–11; e = 0.8, 1 m/s, every {}°)\n",
        opts.direction_step_deg
    );
    let _ = writeln!(
        o.markdown,
        "| configuration | exact min–max (N·s) | incomplete (N·s) | Rapier vs exact, worst | Rapier scenes passed |\n|---|---|---|---|---|"
    );
    for (n, cfg) in caster_model::PAPER_CONFIGURATIONS_DEG.iter().enumerate() {
        let rows: Vec<_> = geometry.iter().filter(|g| g.phi_deg == *cfg).collect();
        o.figure(
            &format!("fig{:02}_impulse_geometry.svg", 8 + n),
            figure(n, cfg, &rows).to_svg(),
        );
        let (lo, hi) = rows.iter().fold((f64::INFINITY, 0.0f64), |(l, h), g| {
            (l.min(g.exact_n_s), h.max(g.exact_n_s))
        });
        let worst = rows
            .iter()
            .map(|g| (g.rapier_n_s / g.exact_n_s - 1.0).abs())
            .fold(0.0, f64::max);
        let inc = rows.first().map_or(f64::NAN, |g| g.incomplete_n_s);
        let _ = writeln!(
            o.markdown,
            "| ({}°, {}°, {}°) | {lo:.4}–{hi:.4} | {inc:.4} | {:.3} % | {}/{} |",
            cfg[0],
            cfg[1],
            cfg[2],
            worst * 100.0,
            rows.iter().filter(|g| g.rapier_passed).count(),
            rows.len()
        );
    }

    geometry
}

/// Fig. `8 + n`: the impulse over directions at configuration `cfg`, as a
/// polar curve (exact and without wheels closed, Rapier as markers).
fn figure(n: usize, cfg: &[f64; 3], rows: &[&GeometryRow]) -> Plot {
    let pol = |f: fn(&GeometryRow) -> f64| {
        rows.iter()
            .map(|g| {
                let a = g.direction_deg.to_radians();
                (f(g) * a.cos(), f(g) * a.sin())
            })
            .collect::<Vec<_>>()
    };
    let closed = |f: fn(&GeometryRow) -> f64| {
        let mut p = pol(f);
        if let Some(first) = p.first().copied() {
            p.push(first);
        }
        p
    };
    Plot {
        title: format!(
            "Fig. {}: impulse over directions, φ = ({}°, {}°, {}°)",
            8 + n,
            cfg[0],
            cfg[1],
            cfg[2]
        ),
        x_label: "J cos(direction) (N·s)".to_owned(),
        y_label: "J sin(direction) (N·s)".to_owned(),
        series: vec![
            Series {
                name: "exact model".to_owned(),
                points: closed(|g| g.exact_n_s),
                color: COLORS[1],
                markers: false,
            },
            Series {
                name: "without wheels".to_owned(),
                points: closed(|g| g.incomplete_n_s),
                color: COLORS[3],
                markers: false,
            },
            Series {
                name: "Rapier (harness bounce)".to_owned(),
                points: pol(|g| g.rapier_n_s),
                color: COLORS[0],
                markers: true,
            },
        ],
        equal_aspect: true,
    }
}
