//! # caster-reproduce
//!
//! Section 5 of the paper regenerated: the circular path (Eq. 63), the
//! operational forces with and without wheel dynamics, feed-forward tracking
//! in Rapier, the impulse geometry of Figs. 8–11 and the algorithmic
//! singularity. `caster reproduce` writes the data, the figures and the
//! recordings; this crate computes them (the figures are drawn with
//! `caster-plot`). Not wall-collision validation: it uses the harness only
//! to run the impulse-geometry scenes.
#![warn(missing_docs)]

mod sections;

pub use sections::{Options, Outputs, ReproduceError, Reproduction, SLICE_PHI2_DEG, reproduce};

use caster_model::kinematics::{CasterSense, actuator_condition, steering_for_rotation_about};
use caster_model::noc::{NocModel, jp_condition};
use caster_model::{Formulation, ModelError, RobotParams, WheelDynamics, formulation, joint_space};
use caster_sim::steps::steps_in;
use caster_sim::{EngineSettings, Placement, SimError, SimRobot};
use nalgebra::Vector3;
use serde::Serialize;

use caster_registry::{Scene, SceneReport, run_scenes};

/// Duration of the circular motion (s), Eq. (63).
pub const CIRCLE_DURATION_S: f64 = 60.0;

/// `β(t)` of Eq. (63): one turn in 60 s, starting and ending at rest.
#[must_use]
pub fn beta(t: f64) -> [f64; 3] {
    use std::f64::consts::PI;
    let (a3, a4, a5) = (
        20.0 * PI / 60f64.powi(3),
        -30.0 * PI / 60f64.powi(4),
        12.0 * PI / 60f64.powi(5),
    );
    [
        a3 * t.powi(3) + a4 * t.powi(4) + a5 * t.powi(5),
        3.0 * a3 * t * t + 4.0 * a4 * t.powi(3) + 5.0 * a5 * t.powi(4),
        6.0 * a3 * t + 12.0 * a4 * t * t + 20.0 * a5 * t.powi(3),
    ]
}

/// The circle: the platform centre on a circle of radius `R` about the
/// origin at heading `β` with its body `x` axis pointing outward, so the
/// centre of rotation is fixed at `(−R, 0)` in the body frame and the
/// configuration is constant.
#[derive(Debug, Clone, Serialize)]
pub struct Circle {
    /// Circle radius (m). The paper does not give it: default 1 m.
    pub radius_m: f64,
    /// The centre of rotation in the body frame (m).
    pub icr_in_body_m: [f64; 2],
    /// Steering angles that keep `φ̇ = 0` (trailing casters), degrees.
    pub steering_deg: [f64; 3],
    /// `[I_uu]` of the exact model at that configuration.
    pub inertia_exact: [[f64; 3]; 3],
    /// `[I_uu]` without wheel dynamics.
    pub inertia_incomplete: [[f64; 3]; 3],
    /// The paper's printed exact matrix (Sec. 5), for comparison.
    pub inertia_exact_paper: [[f64; 3]; 3],
    /// The paper's printed incomplete matrix (Sec. 5).
    pub inertia_incomplete_paper: [[f64; 3]; 3],
    /// Condition number of the actuator Jacobian there.
    pub actuator_condition: f64,
}

/// Section 5's printed exact inertia matrix.
pub const PAPER_EXACT_INERTIA: [[f64; 3]; 3] = [
    [5.4329, 0.0537, -0.00078],
    [0.0537, 7.5379, 0.0107],
    [-0.00078, 0.0107, 0.0397],
];
/// Section 5's printed incomplete inertia matrix.
pub const PAPER_INCOMPLETE_INERTIA: [[f64; 3]; 3] =
    [[5.0, 0.0, 0.0], [0.0, 5.0, 0.0], [0.0, 0.0, 0.025]];

fn rows(m: &nalgebra::Matrix3<f64>) -> [[f64; 3]; 3] {
    std::array::from_fn(|r| [m[(r, 0)], m[(r, 1)], m[(r, 2)]])
}

/// The circle's configuration and inertias.
///
/// # Errors
/// [`ModelError`] if no steering angles roll about the centre (radius below d).
pub fn circle(params: &RobotParams, radius_m: f64) -> Result<Circle, ModelError> {
    let icr = [-radius_m, 0.0];
    let phi = steering_for_rotation_about(params, icr, 1.0, CasterSense::Trailing)?;
    Ok(Circle {
        radius_m,
        icr_in_body_m: icr,
        steering_deg: phi.map(f64::to_degrees),
        inertia_exact: rows(&caster_model::operational::operational_inertia(
            params,
            &phi,
            WheelDynamics::Included,
        )),
        inertia_incomplete: rows(&caster_model::operational::operational_inertia(
            params,
            &phi,
            WheelDynamics::Ignored,
        )),
        inertia_exact_paper: PAPER_EXACT_INERTIA,
        inertia_incomplete_paper: PAPER_INCOMPLETE_INERTIA,
        actuator_condition: actuator_condition(params, &phi),
    })
}

/// The body-frame twist and its rate at time `t` on the circle.
#[must_use]
pub fn circle_motion(radius_m: f64, t: f64) -> (Vector3<f64>, Vector3<f64>) {
    let [_, w, a] = beta(t);
    (
        Vector3::new(0.0, radius_m * w, w),
        Vector3::new(0.0, radius_m * a, a),
    )
}

/// One time of the operational forces (Figs. 4–7).
#[derive(Debug, Clone, Serialize)]
pub struct ForceRow {
    /// Time (s).
    pub t_s: f64,
    /// `(F_x, F_y, M_z)` per (formulation, wheel dynamics): exact printed,
    /// exact corrected (errata E3), exact Lagrangian, incomplete printed,
    /// incomplete Lagrangian.
    pub forces: [[f64; 3]; 5],
}

/// Column names of [`ForceRow::forces`].
pub const FORCE_MODELS: [&str; 5] = [
    "exact_paper_as_printed",
    "exact_paper",
    "exact_lagrangian",
    "incomplete_paper",
    "incomplete_lagrangian",
];

/// The operational forces along the circle every `step_s`.
///
/// # Errors
/// [`ModelError`] as [`circle`].
pub fn forces(
    params: &RobotParams,
    radius_m: f64,
    step_s: f64,
) -> Result<Vec<ForceRow>, ModelError> {
    let phi = circle(params, radius_m)?.steering_deg.map(f64::to_radians);
    let cases = [
        (Formulation::PaperAsPrinted, WheelDynamics::Included),
        (Formulation::Paper, WheelDynamics::Included),
        (Formulation::Lagrangian, WheelDynamics::Included),
        (Formulation::Paper, WheelDynamics::Ignored),
        (Formulation::Lagrangian, WheelDynamics::Ignored),
    ];
    let n = steps_in(CIRCLE_DURATION_S, step_s);
    (0..=n)
        .map(|k| {
            let t = k as f64 * step_s;
            let (u, ud) = circle_motion(radius_m, t);
            let mut forces = [[0.0; 3]; 5];
            for (slot, (f, w)) in forces.iter_mut().zip(cases) {
                let v = formulation::operational_force(f, params, &phi, &u, &ud, w)?;
                *slot = [v.x, v.y, v.z];
            }
            Ok(ForceRow { t_s: t, forces })
        })
        .collect()
}

/// One time of a tracking run.
#[derive(Debug, Clone, Serialize)]
pub struct TrackRow {
    /// Time (s).
    pub t_s: f64,
    /// Desired `(x, y, β)`.
    pub desired: [f64; 3],
    /// Simulated `(x, y, β)` with feed-forward from the exact model.
    pub exact_ff: [f64; 3],
    /// Simulated `(x, y, β)` with feed-forward from the model without wheel dynamics.
    pub incomplete_ff: [f64; 3],
}

/// Drive the Rapier robot along the circle, open loop, with the actuator
/// torques of Eq. (52) (via Eq. 51) from the exact and the incomplete
/// model; sample every `sample_s`.
///
/// # Errors
/// [`SimError`] if the simulation fails, or the model refuses (actuator
/// singularity) — reported as a divergence.
pub fn tracking(
    params: &RobotParams,
    settings: &EngineSettings,
    radius_m: f64,
    sample_s: f64,
) -> Result<Vec<TrackRow>, SimError> {
    let circle =
        circle(params, radius_m).map_err(|_| SimError::Joint("no circle configuration"))?;
    let phi = circle.steering_deg.map(f64::to_radians);
    let mut runs = Vec::new();
    for wheels in [WheelDynamics::Included, WheelDynamics::Ignored] {
        let mut robot = SimRobot::new(
            params,
            settings,
            &Placement {
                position_m: [radius_m, 0.0],
                heading_rad: 0.0,
                phi_rad: phi,
            },
        )?;
        robot.settle(0.3)?;
        let t0 = robot.time_s();
        let mut samples = Vec::new();
        let n = steps_in(CIRCLE_DURATION_S, settings.dt_s);
        let every = steps_in(sample_s, settings.dt_s).max(1);
        for k in 0..=n {
            let s = robot.state();
            if k % every == 0 {
                samples.push([s.position_m[0], s.position_m[1], s.heading_rad]);
            }
            if k == n {
                break;
            }
            let t = (k as f64 + 0.5) * settings.dt_s; // torques at mid-step
            let (u, ud) = circle_motion(radius_m, t);
            let tau = joint_space::actuator_torque_for_twist(
                params,
                &phi,
                &u,
                &ud,
                wheels,
                caster_model::ChainPower::Corrected,
            )
            .map_err(|_| SimError::Diverged {
                time_s: robot.time_s() - t0,
                what: "the feed-forward (actuator singularity)",
            })?;
            robot.set_actuator_torques([tau.x, tau.y, tau.z]);
            robot.step()?;
        }
        runs.push(samples);
    }
    let unwrap_heading = |v: &mut Vec<[f64; 3]>| {
        for i in 1..v.len() {
            let d = v[i][2] - v[i - 1][2];
            v[i][2] -= (d / std::f64::consts::TAU).round() * std::f64::consts::TAU;
        }
    };
    for r in &mut runs {
        unwrap_heading(r);
    }
    Ok(runs[0]
        .iter()
        .zip(&runs[1])
        .enumerate()
        .map(|(k, (a, b))| {
            let t = (k as u64 * steps_in(sample_s, settings.dt_s).max(1)) as f64 * settings.dt_s;
            let [bt, _, _] = beta(t);
            TrackRow {
                t_s: t,
                desired: [radius_m * bt.cos(), radius_m * bt.sin(), bt],
                exact_ff: *a,
                incomplete_ff: *b,
            }
        })
        .collect())
}

/// The paper's four configurations as wall scenes at every `step_deg` of
/// direction (e = 0.8, 1 m/s, head-on, bounce by the harness, the scene
/// settings of `scenes/`).
#[must_use]
pub fn impulse_geometry_scenes(step_deg: u32) -> Vec<(String, Scene)> {
    let mut out = Vec::new();
    for cfg in caster_model::PAPER_CONFIGURATIONS_DEG {
        for k in 0..(360 / step_deg) {
            let dir = k * step_deg;
            let text = format!(
                "description = \"impulse geometry\"\n[approach]\nphi_deg = [{}, {}, {}]\nspeed_m_per_s = 1.0\ndirection_deg = {dir}\n[wall]\nrestitution = 0.8\nrestitution_mode = \"harness\"\n[engine]\ndt_s = 0.00025\nstabilization_iterations = 16\nwheel_friction = 1000.0\n",
                cfg[0], cfg[1], cfg[2]
            );
            if let Ok(scene) = Scene::from_toml_str(&text, "impulse-geometry") {
                out.push((
                    format!("geometry-{}-{}-{}-dir{dir:03}", cfg[0], cfg[1], cfg[2]),
                    scene,
                ));
            }
        }
    }
    out
}

/// One point of the impulse geometry.
#[derive(Debug, Clone, Serialize)]
pub struct GeometryRow {
    /// Configuration (degrees).
    pub phi_deg: [f64; 3],
    /// Direction of travel in the body frame (degrees).
    pub direction_deg: f64,
    /// Exact model (N·s).
    pub exact_n_s: f64,
    /// Without wheel dynamics (N·s).
    pub incomplete_n_s: f64,
    /// Rapier, bounce by the harness (N·s).
    pub rapier_n_s: f64,
    /// Whether the Rapier scene passed its default tolerances.
    pub rapier_passed: bool,
}

/// Run the impulse-geometry scenes.
#[must_use]
pub fn impulse_geometry(step_deg: u32, threads: usize) -> (Vec<GeometryRow>, Vec<SceneReport>) {
    let scenes = impulse_geometry_scenes(step_deg);
    let reports = run_scenes(&scenes, threads);
    let rows = scenes
        .iter()
        .zip(&reports)
        .map(|((_, s), r)| GeometryRow {
            phi_deg: s.approach.phi_deg,
            direction_deg: s.approach.direction_deg,
            exact_n_s: r.analytic.as_ref().map_or(f64::NAN, |a| a.impulse_n_s),
            incomplete_n_s: r.incomplete.as_ref().map_or(f64::NAN, |a| a.impulse_n_s),
            rapier_n_s: r.sim.as_ref().map_or(f64::NAN, |a| a.impulse_n_s),
            rapier_passed: r.passed,
        })
        .collect();
    (rows, reports)
}

/// One configuration of the singularity scan.
#[derive(Debug, Clone, Serialize)]
pub struct SingularityRow {
    /// Configuration (degrees).
    pub phi_deg: [f64; 3],
    /// Condition number of the actuator Jacobian `[G_u^a]`.
    pub actuator_condition: f64,
    /// Condition number of `J_p` (Eq. 23).
    pub jp_condition: f64,
    /// `|GᵀMG − [I_aa]| / |[I_aa]|` where the orthogonal complement exists.
    pub noc_vs_eq53_rel: Option<f64>,
    /// Largest entry of `[I_uu]` (stays finite everywhere).
    pub operational_inertia_max: f64,
}

/// `log10 cond J_p` (Eq. 23), capped at 16 (a singular `J_p`), over
/// `(φ1, φ3)` on a grid of `step_deg` at `phi2_deg`: rows `φ1 = 0, step, …`,
/// columns `φ3 = 0, step, …`. `phi2_deg` need not be on the grid.
#[must_use]
pub fn singularity_slice(params: &RobotParams, step_deg: u32, phi2_deg: f64) -> Vec<Vec<f64>> {
    let steps: Vec<f64> = (0..360).step_by(step_deg as usize).map(f64::from).collect();
    steps
        .iter()
        .map(|&phi1| {
            steps
                .iter()
                .map(|&phi3| {
                    let phi = caster_model::deg_to_rad(&[phi1, phi2_deg, phi3]);
                    jp_condition(params, &phi).log10().min(16.0)
                })
                .collect()
        })
        .collect()
}

/// Scan the steering configurations on a grid of `step_deg`.
#[must_use]
pub fn singularity_scan(params: &RobotParams, step_deg: u32) -> Vec<SingularityRow> {
    let steps: Vec<f64> = (0..360).step_by(step_deg as usize).map(f64::from).collect();
    let mut out = Vec::new();
    for &a in &steps {
        for &b in &steps {
            for &c in &steps {
                let phi = caster_model::deg_to_rad(&[a, b, c]);
                let noc = NocModel::new(params, &phi).ok().and_then(|m| {
                    let i53 =
                        joint_space::joint_space_inertia(params, &phi, WheelDynamics::Included)
                            .ok()?;
                    Some((m.inertia() - i53).amax() / i53.amax())
                });
                out.push(SingularityRow {
                    phi_deg: [a, b, c],
                    actuator_condition: actuator_condition(params, &phi),
                    jp_condition: jp_condition(params, &phi),
                    noc_vs_eq53_rel: noc,
                    operational_inertia_max: caster_model::operational::operational_inertia(
                        params,
                        &phi,
                        WheelDynamics::Included,
                    )
                    .amax(),
                });
            }
        }
    }
    out
}
