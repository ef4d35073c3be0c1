//! `caster validate`: every validation check, with a summary.
//!
//! First the analytic model checked against itself (the paper's formulation
//! against the independent constrained Lagrangian model, the natural
//! orthogonal complement against Eq. 53) over a fixed grid of steering
//! configurations; then every wall-collision scene in the scene folder, the
//! analytic model and Rapier side by side.

use std::io::Write;
use std::path::PathBuf;

use caster_model::kinematics::actuator_condition;
use caster_model::noc::NocModel;
use caster_model::{
    Formulation, RobotParams, WallContact, WheelDynamics, formulation, joint_space,
};
use clap::Args;
use nalgebra::{Vector2, Vector3};
use serde::Serialize;

use crate::CliError;

/// Two closed-form derivations of one quantity agree to this, relative to
/// its magnitude: each is at most a few hundred flops and one solve with a
/// condition number below 1e4, so rounding stays below ~1e-12; a missing
/// physical term (the smallest, errata E3, is ~1e-4 relative) fails it.
pub const AGREEMENT_REL_TOL: f64 = 1e-10;

/// Configurations with an actuator condition number above this are left out
/// of the joint-space checks (they are near the actuator singularity, where
/// the joint-space model does not exist); the tolerance is scaled by it.
pub const JOINT_SPACE_CONDITION_LIMIT: f64 = 1e4;

/// Grid step of the steering angles, degrees (12³ = 1728 configurations).
const GRID_STEP_DEG: usize = 30;

/// Arguments of `caster validate`.
#[derive(Debug, Args)]
pub struct ValidateArgs {
    /// The folder of scene files.
    #[arg(default_value = "scenes")]
    dir: PathBuf,
    /// Robot parameters for the model cross-checks (TOML; scenes carry their own).
    #[arg(long, value_name = "FILE")]
    params: Option<PathBuf>,
    /// Where to write `report.json` and `report.md`.
    #[arg(long, value_name = "DIR", default_value = "target/validation")]
    out: PathBuf,
    /// Also write the Markdown results table to this file.
    #[arg(long, value_name = "FILE")]
    markdown: Option<PathBuf>,
    /// Worker threads for the scenes (default: all cores).
    #[arg(long)]
    threads: Option<usize>,
    /// Run only the analytic model cross-checks, no scenes.
    #[arg(long)]
    model_only: bool,
    /// Also write a Rerun recording of every scene, `<out>/<scene>.rrd`.
    #[arg(long)]
    rrd: bool,
}

#[derive(Debug, Serialize)]
struct Check {
    name: &'static str,
    compared: &'static str,
    cases: usize,
    worst_rel_diff: f64,
    tolerance: f64,
    passed: bool,
}

fn rel(a: &[f64], b: &[f64]) -> f64 {
    let scale = a.iter().chain(b).fold(1e-9_f64, |m, x| m.max(x.abs()));
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
        / scale
}

struct Worst {
    value: f64,
    cases: usize,
}

impl Worst {
    fn new() -> Self {
        Self {
            value: 0.0,
            cases: 0,
        }
    }
    fn add(&mut self, d: f64) {
        self.cases += 1;
        // NaN must fail the check, not vanish in a max.
        self.value = if d.is_nan() || self.value.is_nan() {
            f64::NAN
        } else {
            self.value.max(d)
        };
    }
}

fn grid() -> Vec<[f64; 3]> {
    let steps: Vec<f64> = (0..360)
        .step_by(GRID_STEP_DEG)
        .map(|d| f64::from(u16::try_from(d).unwrap_or(0)))
        .collect();
    let mut out: Vec<[f64; 3]> = caster_model::PAPER_CONFIGURATIONS_DEG.to_vec();
    for &a in &steps {
        for &b in &steps {
            for &c in &steps {
                out.push([a, b, c]);
            }
        }
    }
    out
}

fn model_checks(params: &RobotParams) -> Result<Vec<Check>, CliError> {
    let fail =
        |e: caster_model::ModelError| CliError::failed(format!("model check could not run: {e}"));
    let (mut inertia, mut inertia_nw, mut rates, mut impulse, mut force, mut torque, mut noc) = (
        Worst::new(),
        Worst::new(),
        Worst::new(),
        Worst::new(),
        Worst::new(),
        Worst::new(),
        Worst::new(),
    );
    let twists = [
        Vector3::new(1.0, 0.0, 0.0),
        Vector3::new(0.0, 1.0, 0.0),
        Vector3::new(0.3, -0.4, 2.0),
    ];
    let twist_rate = Vector3::new(0.5, -0.2, 1.0);
    for cfg in grid() {
        let phi = caster_model::deg_to_rad(&cfg);
        for (w, acc) in [
            (WheelDynamics::Included, &mut inertia),
            (WheelDynamics::Ignored, &mut inertia_nw),
        ] {
            let a = formulation::inertia(Formulation::Paper, params, &phi, w).map_err(fail)?;
            let b = formulation::inertia(Formulation::Lagrangian, params, &phi, w).map_err(fail)?;
            acc.add(rel(a.as_slice(), b.as_slice()));
        }
        for u in &twists {
            let a = formulation::chain_rates(Formulation::Paper, params, &phi, u).map_err(fail)?;
            let b =
                formulation::chain_rates(Formulation::Lagrangian, params, &phi, u).map_err(fail)?;
            rates.add(
                (0..3)
                    .map(|i| rel(a[i].as_slice(), b[i].as_slice()))
                    .fold(0.0, f64::max),
            );
            let fa = formulation::operational_force(
                Formulation::Paper,
                params,
                &phi,
                u,
                &twist_rate,
                WheelDynamics::Included,
            )
            .map_err(fail)?;
            let fb = formulation::operational_force(
                Formulation::Lagrangian,
                params,
                &phi,
                u,
                &twist_rate,
                WheelDynamics::Included,
            )
            .map_err(fail)?;
            force.add(rel(fa.as_slice(), fb.as_slice()));
        }
        // 1 m/s into a wall in 8 directions, contact on the normal line through C.
        for k in 0..8 {
            let angle = f64::from(k) * std::f64::consts::FRAC_PI_4;
            let n = Vector2::new(angle.cos(), angle.sin());
            let contact = WallContact {
                contact_in_body: -n * 0.15,
                normal_in_body: n,
                restitution: 0.8,
            };
            let u = Vector3::new(-n.x, -n.y, 0.0);
            let a = formulation::impulse(
                Formulation::Paper,
                params,
                &phi,
                &u,
                &contact,
                WheelDynamics::Included,
            )
            .map_err(fail)?;
            let b = formulation::impulse(
                Formulation::Lagrangian,
                params,
                &phi,
                &u,
                &contact,
                WheelDynamics::Included,
            )
            .map_err(fail)?;
            impulse.add(
                rel(&[a.impulse_n_s], &[b.impulse_n_s]).max(rel(&a.twist_after, &b.twist_after)),
            );
        }
        let cond = actuator_condition(params, &phi);
        if cond < JOINT_SPACE_CONDITION_LIMIT {
            let (r, acc) = (Vector3::new(10.0, -20.0, 1.0), Vector3::new(1.0, 2.0, -0.5));
            let a = formulation::actuator_torque(
                Formulation::Paper,
                params,
                &phi,
                &r,
                &acc,
                WheelDynamics::Included,
            )
            .map_err(fail)?;
            let b = formulation::actuator_torque(
                Formulation::Lagrangian,
                params,
                &phi,
                &r,
                &acc,
                WheelDynamics::Included,
            )
            .map_err(fail)?;
            torque.add(rel(a.as_slice(), b.as_slice()) / cond);
            let m = NocModel::new(params, &phi).map_err(fail)?;
            let i53 = joint_space::joint_space_inertia(params, &phi, WheelDynamics::Included)
                .map_err(fail)?;
            let t = m.torque(&r, &acc);
            noc.add(
                (rel(m.inertia().as_slice(), i53.as_slice()).max(rel(t.as_slice(), b.as_slice())))
                    / m.jp_condition,
            );
        }
    }
    let check = |name, compared, w: Worst| Check {
        name,
        compared,
        cases: w.cases,
        worst_rel_diff: w.value,
        tolerance: AGREEMENT_REL_TOL,
        passed: w.value <= AGREEMENT_REL_TOL,
    };
    Ok(vec![
        check("inertia", "Eq. 45 vs Lagrangian SᵀMS", inertia),
        check(
            "inertia, no wheels",
            "Eq. 47 vs Lagrangian (massless chains)",
            inertia_nw,
        ),
        check("joint rates", "Eqs. 13–15 vs rolling constraints", rates),
        check(
            "operational force",
            "Eq. 44 (E3 restored) vs Lagrangian",
            force,
        ),
        check("wall impulse", "Eq. 62 vs constrained-impulse KKT", impulse),
        check("actuator torque ÷ cond", "Eq. 52 vs Lagrangian", torque),
        check(
            "orthogonal complement ÷ cond",
            "Eqs. 26–27 vs Eq. 53 / Lagrangian",
            noc,
        ),
    ])
}

/// Run `caster validate`.
pub fn run(args: &ValidateArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let params = match &args.params {
        None => RobotParams::default(),
        Some(p) => RobotParams::from_toml_file(p).map_err(|e| CliError::usage(e.to_string()))?,
    };
    let checks = model_checks(&params)?;
    writeln!(
        out,
        "Analytic model: the paper's formulation against an independent derivation"
    )?;
    writeln!(
        out,
        "({} steering configurations: Figs. 8–11 and a {GRID_STEP_DEG}° grid)\n",
        grid().len()
    )?;
    writeln!(
        out,
        "  {:<30} {:<42} {:>6} {:>11} {:>9}  result",
        "check", "compared", "cases", "worst rel", "tol"
    )?;
    for c in &checks {
        writeln!(
            out,
            "  {:<30} {:<42} {:>6} {:>11.3e} {:>9.1e}  {}",
            c.name,
            c.compared,
            c.cases,
            c.worst_rel_diff,
            c.tolerance,
            if c.passed { "pass" } else { "FAIL" }
        )?;
    }
    let model_passed = checks.iter().all(|c| c.passed);

    let report = if args.model_only {
        None
    } else {
        let scenes =
            caster_harness::load_scenes(&args.dir).map_err(|e| CliError::usage(e.to_string()))?;
        if scenes.is_empty() {
            return Err(CliError::usage(format!(
                "no scene files (*.toml) in {}",
                args.dir.display()
            )));
        }
        let threads = args
            .threads
            .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, usize::from));
        let reports = if args.rrd {
            std::fs::create_dir_all(&args.out).map_err(|e| {
                CliError::failed(format!("cannot create {}: {e}", args.out.display()))
            })?;
            let failed = std::sync::Mutex::new(Vec::new());
            let reports = caster_harness::run_scenes_with(&scenes, threads, |id, scene| {
                let sink = caster_viewer::Sink::File(caster_viewer::rrd_path(&args.out, id));
                let (report, recorded) = caster_viewer::record_scene(
                    id,
                    scene,
                    &sink,
                    crate::run_cmd::RECORD_AFTER_IMPACT_S,
                );
                if let (Err(e), Ok(mut f)) = (recorded, failed.lock()) {
                    f.push(format!("{id}: {e}"));
                }
                report
            });
            let failed = failed.into_inner().unwrap_or_default();
            if !failed.is_empty() {
                return Err(CliError::failed(format!(
                    "recordings failed: {}",
                    failed.join("; ")
                )));
            }
            reports
        } else {
            caster_harness::run_scenes(&scenes, threads)
        };
        Some(caster_harness::ValidationReport::new(reports))
    };
    if let Some(r) = &report {
        writeln!(
            out,
            "\nWall-collision scenes in {} (analytic model vs Rapier {}):\n",
            args.dir.display(),
            caster_sim_version()
        )?;
        write!(out, "{}", r.to_markdown())?;
        std::fs::create_dir_all(&args.out)
            .map_err(|e| CliError::failed(format!("cannot create {}: {e}", args.out.display())))?;
        let value = serde_json::json!({
            "passed": model_passed && r.passed(),
            "model_checks": checks,
            "summary": r.summary,
            "scenes": r.scenes,
        });
        let json_path = args.out.join("report.json");
        let md_path = args.out.join("report.md");
        std::fs::write(
            &json_path,
            serde_json::to_string_pretty(&value).map_err(|e| CliError::failed(e.to_string()))?
                + "\n",
        )
        .map_err(|e| CliError::failed(format!("cannot write {}: {e}", json_path.display())))?;
        std::fs::write(&md_path, r.to_markdown())
            .map_err(|e| CliError::failed(format!("cannot write {}: {e}", md_path.display())))?;
        if let Some(md) = &args.markdown {
            std::fs::write(md, r.to_markdown())
                .map_err(|e| CliError::failed(format!("cannot write {}: {e}", md.display())))?;
        }
        writeln!(
            out,
            "\nReports: {} and {}",
            json_path.display(),
            md_path.display()
        )?;
    }
    let scenes_passed = report
        .as_ref()
        .is_none_or(caster_harness::ValidationReport::passed);
    if model_passed && scenes_passed {
        writeln!(out, "All checks passed.")?;
        Ok(())
    } else {
        let mut why = Vec::new();
        if !model_passed {
            why.push(format!(
                "{} of {} model checks failed",
                checks.iter().filter(|c| !c.passed).count(),
                checks.len()
            ));
        }
        if let Some(r) = &report {
            if r.summary.passed < r.summary.scenes {
                why.push(format!(
                    "{} of {} scenes failed",
                    r.summary.scenes - r.summary.passed,
                    r.summary.scenes
                ));
            }
            if !r.summary.exact_impulse_median_ok {
                why.push(
                    "the median impulse error of the plastic and harness scenes exceeds 0.1 %"
                        .to_owned(),
                );
            }
        }
        Err(CliError::failed(why.join("; ")))
    }
}

fn caster_sim_version() -> &'static str {
    caster_sim::RAPIER_VERSION
}
