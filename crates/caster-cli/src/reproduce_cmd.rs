//! `caster reproduce`: Section 5 of the paper regenerated (data, figures,
//! recordings and the numbers table of `docs/reproduction.md`).

use std::fmt::Write as _;
use std::io::Write;
use std::path::PathBuf;

use caster_plot::{Plot, Series, heat_map};
use caster_reproduce::{self as rp, FORCE_MODELS};
use caster_model::RobotParams;
use clap::Args;

use crate::CliError;

/// Arguments of `caster reproduce`.
#[derive(Debug, Args)]
pub struct ReproduceArgs {
    /// Circle radius (m); the paper does not give it.
    #[arg(long, default_value_t = 1.0)]
    radius: f64,
    /// Where the data go.
    #[arg(long, value_name = "DIR", default_value = "target/reproduce")]
    out: PathBuf,
    /// Where the figures go.
    #[arg(long, value_name = "DIR", default_value = "docs/figures")]
    figures: PathBuf,
    /// Also write the numbers table (Markdown) to this file.
    #[arg(long, value_name = "FILE")]
    markdown: Option<PathBuf>,
    /// Impulse-geometry direction step (degrees).
    #[arg(long, default_value_t = 15)]
    direction_step_deg: u32,
    /// Singularity-scan grid step (degrees).
    #[arg(long, default_value_t = 10)]
    scan_step_deg: u32,
    /// Skip the 60 s feed-forward runs in Rapier (the slowest part).
    #[arg(long)]
    no_tracking: bool,
    /// Worker threads (default: all cores).
    #[arg(long)]
    threads: Option<usize>,
}

use crate::{to_json as json, write_file as write};

const COLORS: [&str; 5] = ["#d62728", "#1f77b4", "#2ca02c", "#ff7f0e", "#9467bd"];

/// Run `caster reproduce`.
#[allow(clippy::too_many_lines)] // one linear list of outputs
pub fn run(args: &ReproduceArgs, out: &mut dyn Write) -> Result<(), CliError> {
    if !(args.radius.is_finite() && args.radius > 0.0) {
        return Err(CliError::usage(format!(
            "--radius: expected a length > 0 m, got {}",
            args.radius
        )));
    }
    if args.direction_step_deg == 0
        || 360 % args.direction_step_deg != 0
        || args.scan_step_deg == 0
        || 360 % args.scan_step_deg != 0
    {
        return Err(CliError::usage(
            "--direction-step-deg and --scan-step-deg must divide 360",
        ));
    }
    let params = RobotParams::default();
    let threads = args
        .threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, usize::from));
    let model_err = |e: caster_model::ModelError| CliError::failed(e.to_string());
    let mut md = String::new();

    // Circle and inertia.
    let circle = rp::circle(&params, args.radius).map_err(model_err)?;
    write(&args.out.join("circle.json"), &json(&circle)?)?;
    let _ = writeln!(
        md,
        "### The circle's configuration (R = {} m, centre of rotation at ({}, 0) in the body frame)\n",
        args.radius, -args.radius
    );
    let [a, b, c] = circle.steering_deg;
    let _ = writeln!(
        md,
        "Steering angles (trailing casters, φ̇ = 0): ({a:.3}°, {b:.3}°, {c:.3}°); actuator condition number {:.1}.\n",
        circle.actuator_condition
    );
    let _ = writeln!(
        md,
        "| entry | paper, exact | ours, exact | paper, incomplete | ours, incomplete |\n|---|---|---|---|---|"
    );
    for r in 0..3 {
        for col in r..3 {
            let _ = writeln!(
                md,
                "| I[{r}{col}] | {} | {:.5} | {} | {:.5} |",
                circle.inertia_exact_paper[r][col],
                circle.inertia_exact[r][col],
                circle.inertia_incomplete_paper[r][col],
                circle.inertia_incomplete[r][col]
            );
        }
    }

    // Operational forces, Figs. 4–7.
    let forces = rp::forces(&params, args.radius, 0.1).map_err(model_err)?;
    let mut csv = String::from("t_s");
    for m in FORCE_MODELS {
        let _ = write!(csv, ",{m}_fx_n,{m}_fy_n,{m}_mz_n_m");
    }
    csv.push('\n');
    for r in &forces {
        let _ = write!(csv, "{}", r.t_s);
        for f in &r.forces {
            let _ = write!(csv, ",{},{},{}", f[0], f[1], f[2]);
        }
        csv.push('\n');
    }
    write(&args.out.join("forces.csv"), &csv)?;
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
                series(2, 0, "F_x exact", COLORS[0]),
                series(2, 1, "F_y exact", COLORS[1]),
                series(0, 0, "F_x as printed (E3)", COLORS[3]),
                series(0, 1, "F_y as printed (E3)", COLORS[4]),
            ],
        ),
        (
            "fig05_forces_without_wheels.svg",
            "Fig. 5: F_x, F_y without wheel dynamics",
            "force (N)",
            vec![
                series(3, 0, "F_x incomplete", COLORS[0]),
                series(3, 1, "F_y incomplete", COLORS[1]),
            ],
        ),
        (
            "fig06_moment_with_wheels.svg",
            "Fig. 6: M_z with wheel dynamics",
            "moment (N·m)",
            vec![
                series(2, 2, "M_z exact", COLORS[2]),
                series(0, 2, "M_z as printed (E3)", COLORS[3]),
            ],
        ),
        (
            "fig07_moment_without_wheels.svg",
            "Fig. 7: M_z without wheel dynamics",
            "moment (N·m)",
            vec![series(3, 2, "M_z incomplete", COLORS[2])],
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
        write(&args.figures.join(file), &p.to_svg())?;
    }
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
        md,
        "\n### Operational forces along the circle (Figs. 4–7; body frame)\n"
    );
    let _ = writeln!(
        md,
        "| quantity | exact (Lagrangian) | paper, E3 restored | paper as printed | without wheels |\n|---|---|---|---|---|"
    );
    for (c, name) in [
        (0, "peak |F_x| (N)"),
        (1, "peak |F_y| (N)"),
        (2, "peak |M_z| (N·m)"),
    ] {
        let _ = writeln!(
            md,
            "| {name} | {:.5} | {:.5} | {:.5} | {:.5} |",
            peak(2, c),
            peak(1, c),
            peak(0, c),
            peak(3, c)
        );
    }
    let _ = writeln!(
        md,
        "\nLargest difference over the 60 s: paper (E3 restored) vs Lagrangian {:.2e} N; as printed vs Lagrangian F_x {:.5} N, F_y {:.5} N, M_z {:.6} N·m; without wheels vs exact F_x {:.5} N, F_y {:.5} N, M_z {:.6} N·m.",
        (0..3).map(|c| max_diff(1, 2, c)).fold(0.0, f64::max),
        max_diff(0, 2, 0),
        max_diff(0, 2, 1),
        max_diff(0, 2, 2),
        max_diff(3, 2, 0),
        max_diff(3, 2, 1),
        max_diff(3, 2, 2)
    );

    // Impulse geometry, Figs. 8–11.
    let (geometry, reports) = rp::impulse_geometry(args.direction_step_deg, threads);
    let mut csv = String::from(
        "phi1_deg,phi2_deg,phi3_deg,direction_deg,exact_n_s,incomplete_n_s,rapier_harness_n_s,rapier_passed\n",
    );
    for g in &geometry {
        let _ = writeln!(
            csv,
            "{},{},{},{},{},{},{},{}",
            g.phi_deg[0],
            g.phi_deg[1],
            g.phi_deg[2],
            g.direction_deg,
            g.exact_n_s,
            g.incomplete_n_s,
            g.rapier_n_s,
            g.rapier_passed
        );
    }
    write(&args.out.join("impulse_geometry.csv"), &csv)?;
    let _ = writeln!(
        md,
        "\n### Impulse geometry (Figs. 8–11; e = 0.8, 1 m/s, every {}°)\n",
        args.direction_step_deg
    );
    let _ = writeln!(
        md,
        "| configuration | exact min–max (N·s) | incomplete (N·s) | Rapier vs exact, worst | Rapier scenes passed |\n|---|---|---|---|---|"
    );
    for (n, cfg) in caster_model::PAPER_CONFIGURATIONS_DEG.iter().enumerate() {
        let rows: Vec<_> = geometry.iter().filter(|g| g.phi_deg == *cfg).collect();
        let pol = |f: fn(&rp::GeometryRow) -> f64| {
            rows.iter()
                .map(|g| {
                    let a = g.direction_deg.to_radians();
                    (f(g) * a.cos(), f(g) * a.sin())
                })
                .collect::<Vec<_>>()
        };
        let closed = |f: fn(&rp::GeometryRow) -> f64| {
            let mut p = pol(f);
            if let Some(first) = p.first().copied() {
                p.push(first);
            }
            p
        };
        let plot = Plot {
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
        };
        write(
            &args
                .figures
                .join(format!("fig{:02}_impulse_geometry.svg", 8 + n)),
            &plot.to_svg(),
        )?;
        let (lo, hi) = rows.iter().fold((f64::INFINITY, 0.0f64), |(l, h), g| {
            (l.min(g.exact_n_s), h.max(g.exact_n_s))
        });
        let worst = rows
            .iter()
            .map(|g| (g.rapier_n_s / g.exact_n_s - 1.0).abs())
            .fold(0.0, f64::max);
        let inc = rows.first().map_or(f64::NAN, |g| g.incomplete_n_s);
        let _ = writeln!(
            md,
            "| ({}°, {}°, {}°) | {lo:.4}–{hi:.4} | {inc:.4} | {:.3} % | {}/{} |",
            cfg[0],
            cfg[1],
            cfg[2],
            worst * 100.0,
            rows.iter().filter(|g| g.rapier_passed).count(),
            rows.len()
        );
    }
    let _ = reports;

    // Singularity scan.
    let scan = rp::singularity_scan(&params, args.scan_step_deg);
    let mut csv = String::from(
        "phi1_deg,phi2_deg,phi3_deg,actuator_condition,jp_condition,noc_vs_eq53_rel,operational_inertia_max\n",
    );
    for s in &scan {
        let _ = writeln!(
            csv,
            "{},{},{},{},{},{},{}",
            s.phi_deg[0],
            s.phi_deg[1],
            s.phi_deg[2],
            s.actuator_condition,
            s.jp_condition,
            s.noc_vs_eq53_rel
                .map_or_else(String::new, |v| v.to_string()),
            s.operational_inertia_max
        );
    }
    write(&args.out.join("singularity.csv"), &csv)?;
    // A slice through the map: φ2 = 45°, log10 of cond J_p over (φ3, φ1).
    let n = (360 / args.scan_step_deg) as usize;
    let slice: Vec<Vec<f64>> = (0..n)
        .map(|i| {
            (0..n)
                .map(|k| {
                    let s = &scan[i * n * n + (45 / args.scan_step_deg) as usize * n + k];
                    s.jp_condition.log10().min(16.0)
                })
                .collect()
        })
        .collect();
    write(
        &args.figures.join("singularity_map.svg"),
        &heat_map(
            "log10 cond J_p (Eq. 23) at φ2 = 45°",
            "φ3 (deg)",
            "φ1 (deg)",
            (0.0, 360.0),
            (0.0, 360.0),
            &slice,
            "log10 cond",
        ),
    )?;
    let defined: Vec<_> = scan
        .iter()
        .filter_map(|s| s.noc_vs_eq53_rel.map(|v| (v, s)))
        .collect();
    let well: Vec<f64> = defined
        .iter()
        .filter(|(_, s)| s.actuator_condition < 1e4)
        .map(|(v, _)| *v)
        .collect();
    let worst_well = well.iter().copied().fold(0.0, f64::max);
    let refused = scan.len() - defined.len();
    let refused_on_actuator_singularity = scan
        .iter()
        .filter(|s| {
            s.noc_vs_eq53_rel.is_none()
                && (s.actuator_condition.is_nan()
                    || s.actuator_condition > caster_model::error::SINGULAR_CONDITION_LIMIT)
        })
        .count();
    let op_max = scan
        .iter()
        .map(|s| s.operational_inertia_max)
        .fold(0.0, f64::max);
    let _ = writeln!(
        md,
        "\n### The algorithmic singularity (grid every {}°, {} configurations)\n",
        args.scan_step_deg,
        scan.len()
    );
    let _ = writeln!(
        md,
        "- the orthogonal complement refuses {refused} configurations (cond J_p > 1e8); at {refused_on_actuator_singularity} of them the actuator Jacobian's condition number exceeds 1e8 too (the same singular set);"
    );
    let _ = writeln!(
        md,
        "- where the actuator condition number is below 1e4 ({} configurations), GᵀMG and Eq. 53 agree to {worst_well:.1e} (relative, worst);",
        well.len()
    );
    let _ = writeln!(
        md,
        "- the operational inertia stays finite everywhere: its largest entry over the grid is {op_max:.4} kg."
    );

    // Feed-forward tracking in Rapier.
    let mut tracking_rows = None;
    if !args.no_tracking {
        let settings = caster_sim::EngineSettings::default();
        let rows = rp::tracking(&params, &settings, args.radius, 0.1)
            .map_err(|e| CliError::failed(e.to_string()))?;
        let mut csv = String::from(
            "t_s,desired_x_m,desired_y_m,desired_beta_rad,exact_x_m,exact_y_m,exact_beta_rad,incomplete_x_m,incomplete_y_m,incomplete_beta_rad\n",
        );
        for r in &rows {
            let _ = writeln!(
                csv,
                "{},{},{},{},{},{},{},{},{},{}",
                r.t_s,
                r.desired[0],
                r.desired[1],
                r.desired[2],
                r.exact_ff[0],
                r.exact_ff[1],
                r.exact_ff[2],
                r.incomplete_ff[0],
                r.incomplete_ff[1],
                r.incomplete_ff[2]
            );
        }
        write(&args.out.join("tracking.csv"), &csv)?;
        let err = |r: &rp::TrackRow, s: [f64; 3]| (s[0] - r.desired[0]).hypot(s[1] - r.desired[1]);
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
        write(&args.figures.join("tracking_error.svg"), &plot.to_svg())?;
        let _ = writeln!(
            md,
            "\n### Feed-forward tracking in Rapier (Eq. 52 torques on θ1, θ2, φ3, open loop, dt 1 ms)\n"
        );
        let _ = writeln!(
            md,
            "| t (s) | position error, exact FF (m) | heading error, exact FF (°) | position error, incomplete FF (m) | heading error, incomplete FF (°) |\n|---|---|---|---|---|"
        );
        for t in [5.0, 10.0, 15.0, 20.0, 30.0, 60.0] {
            if let Some(r) = rows
                .iter()
                .min_by(|a, b| (a.t_s - t).abs().total_cmp(&(b.t_s - t).abs()))
            {
                let _ = writeln!(
                    md,
                    "| {t} | {:.4} | {:.2} | {:.4} | {:.2} |",
                    err(r, r.exact_ff),
                    (r.exact_ff[2] - r.desired[2]).to_degrees(),
                    err(r, r.incomplete_ff),
                    (r.incomplete_ff[2] - r.desired[2]).to_degrees()
                );
            }
        }
        tracking_rows = Some(rows);
    }

    // The same series in a Rerun recording.
    let rrd = args.out.join("reproduce.rrd");
    let rec = caster_viewer::Recorder::open("reproduce", &caster_viewer::Sink::File(rrd.clone()))
        .map_err(|e| CliError::failed(e.to_string()))?;
    let rerun_err = |e: caster_viewer::ViewerError| CliError::failed(e.to_string());
    for model in FORCE_MODELS {
        for comp in ["fx", "fy", "mz"] {
            rec.name_series(
                &format!("plots/forces/{comp}/{model}"),
                &format!("{comp} {model}"),
            )
            .map_err(rerun_err)?;
        }
    }
    for (k, r) in forces.iter().enumerate() {
        rec.set_time(k as u64, r.t_s);
        for (m, model) in FORCE_MODELS.iter().enumerate() {
            for (c, comp) in ["fx", "fy", "mz"].iter().enumerate() {
                rec.scalar(&format!("plots/forces/{comp}/{model}"), r.forces[m][c])
                    .map_err(rerun_err)?;
            }
        }
    }
    for g in &geometry {
        let path = format!(
            "plots/impulse_geometry/phi_{}_{}_{}",
            g.phi_deg[0], g.phi_deg[1], g.phi_deg[2]
        );
        #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)]
        rec.set_time(g.direction_deg as u64, g.direction_deg);
        rec.scalar(&format!("{path}/exact"), g.exact_n_s)
            .map_err(rerun_err)?;
        rec.scalar(&format!("{path}/incomplete"), g.incomplete_n_s)
            .map_err(rerun_err)?;
        rec.scalar(&format!("{path}/rapier"), g.rapier_n_s)
            .map_err(rerun_err)?;
    }
    if let Some(rows) = &tracking_rows {
        for (k, r) in rows.iter().enumerate() {
            rec.set_time(k as u64, r.t_s);
            for (name, p) in [
                ("desired", r.desired),
                ("exact_ff", r.exact_ff),
                ("incomplete_ff", r.incomplete_ff),
            ] {
                rec.scalar(&format!("plots/tracking/{name}/x"), p[0])
                    .map_err(rerun_err)?;
                rec.scalar(&format!("plots/tracking/{name}/y"), p[1])
                    .map_err(rerun_err)?;
                rec.point(&format!("world/tracking/{name}"), [p[0], p[1], 0.0], 0.01)
                    .map_err(rerun_err)?;
            }
        }
    }
    rec.flush().map_err(rerun_err)?;

    write!(out, "{md}")?;
    if let Some(path) = &args.markdown {
        write(path, &md)?;
    }
    writeln!(
        out,
        "\nData in {}, figures in {}, recording {}.",
        args.out.display(),
        args.figures.display(),
        rrd.display()
    )?;
    Ok(())
}
