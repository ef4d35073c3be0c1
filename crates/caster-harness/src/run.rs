//! One wall-collision scene, run in the engine and predicted by the model.
//!
//! The robot settles on the ground, is set rolling toward the wall in a state
//! consistent with the rolling constraints, and hits it within a fraction of
//! a step. The impact episode is every step in which the wall carries a
//! normal impulse; its impulses are summed. The twist and joint rates are
//! measured just before (the last step without wall impulse) and just after
//! (the first step after the episode). The model is evaluated at the
//! configuration and twist measured just before contact (Eqs. 59, 62).

use caster_model::impulse::impulse_for_inertia;
use caster_model::kinematics::chain_rates;
use caster_model::lagrangian::LagrangianModel;
use caster_model::operational::operational_inertia;
use caster_model::{ImpulseResult, WallContact, WheelDynamics};
use caster_sim::{CombineRule, EngineRecord, Placement, SimRobot, SimState, WallMaterial};
use nalgebra::{Vector2, Vector3};
use serde::Serialize;

use crate::scene::{RestitutionMode, Scene};

/// The end of compression: the contact's normal velocity has come back to
/// within this fraction of the approach speed (the plastic solve drives it
/// to zero up to the solver's residual).
const COMPRESSION_END_FRACTION: f64 = 1e-3;
/// Kinetic energy may not grow beyond this factor during a run: more is a
/// diverging simulation (nothing in a scene adds energy).
const ENERGY_GROWTH_LIMIT: f64 = 1.01;

/// What happens in a scene, step by step: for recordings (the viewer crate
/// implements it; the harness knows nothing of any viewer).
pub trait SceneObserver {
    /// Called once the robot is built and the wall is known, before rolling.
    fn setup(&mut self, _robot: &SimRobot, _scene: &Scene, _wall: &WallGeometry) {}
    /// Called after every engine step.
    fn step(&mut self, _robot: &SimRobot, _step: &StepRecord) {}
    /// Called with the final report, before any extra steps.
    fn finish(&mut self, _robot: &SimRobot, _report: &SceneReport) {}
    /// Simulated time to keep stepping after the impact, for the recording
    /// only (the report is computed at the impact's end) (s).
    fn extra_time_s(&self) -> f64 {
        0.0
    }
}

/// An observer that observes nothing.
#[derive(Debug, Default)]
pub struct NoObserver;

impl SceneObserver for NoObserver {}

/// Where the wall and the contact are.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct WallGeometry {
    /// A point of the wall plane on the ground, world (m).
    pub point_m: [f64; 2],
    /// The wall normal, world, from the wall into the robot.
    pub normal_in_world: [f64; 2],
    /// Bumper radius (m).
    pub bumper_radius_m: f64,
    /// Bumper centre, body frame (m).
    pub bumper_centre_in_body_m: [f64; 2],
    /// Contact point on the bumper, body frame, from C (m).
    pub contact_in_body_m: [f64; 2],
}

/// The phase of a scene.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Phase {
    /// Resting on the ground.
    Settle,
    /// Rolling towards the wall.
    Approach,
    /// The impact episode.
    Impact,
    /// After the impact (recordings only).
    After,
}

/// One step, as the harness saw it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StepRecord {
    /// Step index since the robot was built.
    pub step: u64,
    /// Simulated time (s).
    pub time_s: f64,
    /// Phase.
    pub phase: Phase,
    /// The wall's normal impulse this step (N·s).
    pub wall_normal_impulse_n_s: f64,
    /// The harness's restitution push applied in this step (N·s).
    pub harness_push_n_s: f64,
}

/// The model's prediction for one impact.
#[derive(Debug, Clone, Serialize)]
pub struct Prediction {
    /// Impulse magnitude (N·s).
    pub impulse_n_s: f64,
    /// Effective mass at the contact along the normal (kg).
    pub effective_mass_kg: f64,
    /// Twist after impact (v_x, v_y, ω), body frame.
    pub twist_after: [f64; 3],
    /// Kinetic energy lost, ½(1−e²) m_n v_n² (J).
    pub energy_lost_j: f64,
}

impl From<&ImpulseResult> for Prediction {
    fn from(r: &ImpulseResult) -> Self {
        Self {
            impulse_n_s: r.impulse_n_s,
            effective_mass_kg: r.effective_mass_kg,
            twist_after: r.twist_after,
            energy_lost_j: r.energy_lost_j,
        }
    }
}

/// The explanation of the engine's own restitution: compression with the
/// wheels rolling, the bounce re-solved with the wheels free to slide,
/// `J = m_c v + e m_free v`.
#[derive(Debug, Clone, Serialize)]
pub struct TwoMass {
    /// Effective mass with the wheels rolling (the exact model's) (kg).
    pub rolling_mass_kg: f64,
    /// Effective mass of the seven bodies with the wheels free to slide (kg).
    pub free_mass_kg: f64,
    /// `m_c |v_n| + e m_free |v_n|` (N·s).
    pub impulse_n_s: f64,
}

/// What the engine did.
#[derive(Debug, Clone, Serialize)]
pub struct Measured {
    /// Total impulse at the wall: the engine's plus, in harness mode, the
    /// restitution impulse the harness applied (N·s).
    pub impulse_n_s: f64,
    /// The engine's normal impulse at the wall summed over the episode (N·s).
    pub engine_impulse_n_s: f64,
    /// The restitution impulse applied by the harness (harness mode) (N·s).
    pub harness_impulse_n_s: f64,
    /// Tangential (friction) impulse at the wall, summed magnitudes (N·s).
    pub tangential_impulse_n_s: f64,
    /// Steps in which the wall carried impulse.
    pub impact_steps: usize,
    /// Twist just before contact, body frame.
    pub twist_before: [f64; 3],
    /// Twist just after the episode, body frame.
    pub twist_after: [f64; 3],
    /// Steering angles just before contact (degrees).
    pub phi_before_deg: [f64; 3],
    /// `(η̇, θ̇, φ̇)` per chain just before contact (rad/s).
    pub chain_rates_before: [[f64; 3]; 3],
    /// `(η̇, θ̇, φ̇)` per chain just after (rad/s).
    pub chain_rates_after: [[f64; 3]; 3],
    /// `−v_n⁺ / v_n⁻` at the contact point.
    pub effective_restitution: f64,
    /// Kinetic energy before minus after (J).
    pub energy_lost_j: f64,
    /// Worst wheel contact slip during the episode (m/s).
    pub max_slip_during_impact_m_per_s: f64,
    /// The impulse implied by the measured twist change through the exact
    /// inertia, `wᵀ[I_uu]Δu / |w|²` (N·s).
    pub momentum_impulse_n_s: f64,
}

/// Everything reported for one scene.
#[derive(Debug, Clone, Serialize)]
pub struct SceneReport {
    /// The scene id (file stem).
    pub scene: String,
    /// The scene's description.
    pub description: String,
    /// Whether every check passed.
    pub passed: bool,
    /// Why not, one line per failed check (empty if passed).
    pub failures: Vec<String>,
    /// `engine`, `harness` or `plastic`.
    pub restitution_mode: &'static str,
    /// Said plainly: who produced the bounce.
    pub bounce_applied_by: &'static str,
    /// Coefficient of restitution.
    pub restitution: f64,
    /// The exact model's prediction (Eqs. 59, 62, Eq. 45 inertia).
    pub analytic: Option<Prediction>,
    /// The model without wheel dynamics (Eq. 47 inertia).
    pub incomplete: Option<Prediction>,
    /// The two-mass explanation of the engine's restitution.
    pub two_mass: Option<TwoMass>,
    /// The joint rates after impact predicted by the exact model.
    pub analytic_chain_rates_after: Option<[[f64; 3]; 3]>,
    /// What the engine did.
    pub sim: Option<Measured>,
    /// `(J_sim − J_exact)/J_exact`.
    pub impulse_rel_error: Option<f64>,
    /// `(J_incomplete − J_exact)/J_exact`.
    pub incomplete_rel_error: Option<f64>,
    /// `(J_sim − J_two_mass)/J_two_mass`.
    pub two_mass_rel_error: Option<f64>,
    /// Post-impact twist error against the exact model, as a velocity:
    /// `|(Δv_x, Δv_y, Δω·R_b)| / |v_C⁻|` with `R_b` the bumper radius, so each
    /// component is the error of a point's velocity on the bumper rim.
    pub twist_rel_error: Option<f64>,
    /// `(J_momentum − J_sim)/J_sim`.
    pub momentum_rel_error: Option<f64>,
    /// Contact point, body frame, from C (m) and wall normal, body frame.
    pub contact_in_body_m: [f64; 2],
    /// Wall normal (from the wall into the robot), body frame.
    pub normal_in_body: [f64; 2],
    /// Engine parameters in force.
    pub engine: Option<EngineRecord>,
    /// Robot parameters.
    pub robot: caster_model::RobotParams,
}

fn rot(angle: f64, v: [f64; 2]) -> [f64; 2] {
    let (s, c) = angle.sin_cos();
    [c * v[0] - s * v[1], s * v[0] + c * v[1]]
}

fn chain_rates_of(s: &SimState) -> [[f64; 3]; 3] {
    s.chains.map(|c| [c.eta_dot, c.theta_dot, c.phi_dot])
}

struct Snapshot {
    state: SimState,
    kinetic_energy_j: f64,
}

fn snapshot(robot: &SimRobot) -> Snapshot {
    Snapshot {
        state: robot.state(),
        kinetic_energy_j: robot.kinetic_energy_j(),
    }
}

/// `|x| <= tol`, and false for NaN: a non-finite result must fail its check.
fn within(x: f64, tol: f64) -> bool {
    x.abs() <= tol
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b) / b
}

/// The report before anything has run: the scene's setup, no results.
fn initial_report(id: &str, scene: &Scene) -> SceneReport {
    let params = scene.robot;
    let mode = scene.mode();
    let e = scene.wall.restitution;
    let dir = scene.approach.direction_deg.to_radians();
    let travel_in_body = [dir.cos(), dir.sin()];
    // normal from the wall into the robot: against the travel, turned by the incidence
    let normal_in_body = rot(
        scene.wall.incidence_deg.to_radians(),
        [-travel_in_body[0], -travel_in_body[1]],
    );
    SceneReport {
        scene: id.to_owned(),
        description: scene.description.clone(),
        passed: false,
        failures: Vec::new(),
        restitution_mode: mode.name(),
        bounce_applied_by: match mode {
            RestitutionMode::Engine => "the engine (Rapier's restitution)",
            RestitutionMode::Harness => "the harness (an impulse e·J_c applied after compression)",
            RestitutionMode::Plastic => "nobody (e = 0)",
        },
        restitution: e,
        analytic: None,
        incomplete: None,
        two_mass: None,
        analytic_chain_rates_after: None,
        sim: None,
        impulse_rel_error: None,
        incomplete_rel_error: None,
        two_mass_rel_error: None,
        twist_rel_error: None,
        momentum_rel_error: None,
        contact_in_body_m: [0.0; 2],
        normal_in_body,
        engine: None,
        robot: params,
    }
}

/// Run one scene. Never panics on a bad simulation: a divergence, energy
/// growth or a missing impact ends the scene as failed with the reason.
#[must_use]
pub fn run_scene(id: &str, scene: &Scene) -> SceneReport {
    run_scene_observed(id, scene, &mut NoObserver)
}

/// [`run_scene`], telling `observer` about every step (settling included).
#[must_use]
pub fn run_scene_observed(
    id: &str,
    scene: &Scene,
    observer: &mut dyn SceneObserver,
) -> SceneReport {
    let report = initial_report(id, scene);
    let mut step_index: u64 = 0;
    let robot = match build_and_settle(scene, &mut |robot: &SimRobot| {
        step_index += 1;
        observer.step(
            robot,
            &StepRecord {
                step: step_index,
                time_s: robot.time_s(),
                phase: Phase::Settle,
                wall_normal_impulse_n_s: 0.0,
                harness_push_n_s: 0.0,
            },
        );
    }) {
        Ok(r) => r,
        Err(why) => return fail(report, why),
    };
    run_settled(report, scene, robot, step_index, observer)
}

/// Build the robot of `scene` and let it settle on the ground (the part of a
/// scene that depends only on [`settle_key`]); `on_step` sees every step.
fn build_and_settle(scene: &Scene, on_step: &mut dyn FnMut(&SimRobot)) -> Result<SimRobot, String> {
    let placement = Placement {
        position_m: [0.0, 0.0],
        heading_rad: 0.0,
        phi_rad: caster_model::deg_to_rad(&scene.approach.phi_deg),
    };
    let settle_settings = caster_sim::EngineSettings {
        dt_s: scene.run.settle_dt_s,
        ..scene.engine
    };
    let mut robot = SimRobot::with_bumper(
        &scene.robot,
        &settle_settings,
        &placement,
        scene.wall.bumper_offset_m,
    )
    .map_err(|err| format!("cannot build the robot: {err}"))?;
    // Settle: rest on the ground, then stop every velocity.
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)] // a small positive count
    let settle_steps = (scene.run.settle_s / scene.run.settle_dt_s)
        .round()
        .max(0.0) as usize;
    for _ in 0..settle_steps {
        robot
            .step()
            .map_err(|err| format!("while settling: {err}"))?;
        on_step(&robot);
    }
    robot.stop();
    Ok(robot)
}

/// What the settled robot of a scene depends on: two scenes with the same
/// key settle to bit-identical robots, so one settled copy serves both.
/// (Robot parameters, steering angles, bumper offset, the engine settings
/// at the settling step, the settling time.)
#[must_use]
pub fn settle_key(scene: &Scene) -> String {
    let settle_settings = caster_sim::EngineSettings {
        dt_s: scene.run.settle_dt_s,
        ..scene.engine
    };
    // serde_json prints floats shortest-round-trip: equal text, equal bits.
    serde_json::json!([
        scene.robot,
        scene.approach.phi_deg,
        scene.wall.bumper_offset_m,
        settle_settings,
        scene.run.settle_s,
    ])
    .to_string()
}

/// Settled robots shared by scenes with the same [`settle_key`], bounded to
/// the most recent `capacity` keys. Safe to share between threads: a key
/// being settled by one thread is waited for, not settled twice.
pub struct SettleCache {
    capacity: usize,
    #[allow(clippy::type_complexity)] // key → slot, plus the keys' insertion order
    entries: std::sync::Mutex<(
        std::collections::HashMap<
            String,
            std::sync::Arc<std::sync::OnceLock<Result<SimRobot, String>>>,
        >,
        std::collections::VecDeque<String>,
    )>,
    hits: std::sync::atomic::AtomicUsize,
    misses: std::sync::atomic::AtomicUsize,
}

impl std::fmt::Debug for SettleCache {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SettleCache")
            .field("capacity", &self.capacity)
            .field("hits", &self.hits())
            .field("misses", &self.misses())
            .finish_non_exhaustive()
    }
}

impl SettleCache {
    /// A cache of at most `capacity` settled robots (at least one).
    #[must_use]
    pub fn new(capacity: usize) -> Self {
        Self {
            capacity: capacity.max(1),
            entries: std::sync::Mutex::new(Default::default()),
            hits: std::sync::atomic::AtomicUsize::new(0),
            misses: std::sync::atomic::AtomicUsize::new(0),
        }
    }

    /// Scenes that found their settled robot already there.
    #[must_use]
    pub fn hits(&self) -> usize {
        self.hits.load(std::sync::atomic::Ordering::Relaxed)
    }

    /// Scenes that had to settle one.
    #[must_use]
    pub fn misses(&self) -> usize {
        self.misses.load(std::sync::atomic::Ordering::Relaxed)
    }

    /// A copy of the settled robot of `scene`, settling it if no scene with
    /// the same key has.
    fn settled(&self, scene: &Scene) -> Result<SimRobot, String> {
        let key = settle_key(scene);
        let slot = {
            let mut guard = self
                .entries
                .lock()
                .unwrap_or_else(std::sync::PoisonError::into_inner);
            let (map, order) = &mut *guard;
            if let Some(slot) = map.get(&key) {
                std::sync::Arc::clone(slot)
            } else {
                let slot = std::sync::Arc::new(std::sync::OnceLock::new());
                map.insert(key.clone(), std::sync::Arc::clone(&slot));
                order.push_back(key);
                while order.len() > self.capacity {
                    if let Some(old) = order.pop_front() {
                        map.remove(&old);
                    }
                }
                slot
            }
        };
        let mut settled_here = false;
        let robot = slot.get_or_init(|| {
            settled_here = true;
            build_and_settle(scene, &mut |_| {})
        });
        let counter = if settled_here {
            &self.misses
        } else {
            &self.hits
        };
        counter.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        robot.clone()
    }
}

/// [`run_scene`] from a settled robot out of `cache`: the same report, bit
/// for bit (a settled copy continues exactly as the original would), without
/// settling again for every scene that shares a configuration.
#[must_use]
pub fn run_scene_cached(id: &str, scene: &Scene, cache: &SettleCache) -> SceneReport {
    let report = initial_report(id, scene);
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)] // a small positive count
    let settle_steps = (scene.run.settle_s / scene.run.settle_dt_s)
        .round()
        .max(0.0) as u64;
    match cache.settled(scene) {
        Ok(robot) => run_settled(report, scene, robot, settle_steps, &mut NoObserver),
        Err(why) => fail(report, why),
    }
}

fn fail(mut r: SceneReport, why: String) -> SceneReport {
    r.failures.push(why);
    r.passed = false;
    r
}

/// The scene from the settled robot on: wall, approach, impact, judgement.
#[allow(clippy::too_many_lines)] // one linear procedure, commented step by step
fn run_settled(
    mut report: SceneReport,
    scene: &Scene,
    mut robot: SimRobot,
    mut step_index: u64,
    observer: &mut dyn SceneObserver,
) -> SceneReport {
    let params = scene.robot;
    let mode = scene.mode();
    let e = scene.wall.restitution;
    let dir = scene.approach.direction_deg.to_radians();
    let travel_in_body = [dir.cos(), dir.sin()];
    let normal_in_body = report.normal_in_body;
    let offset = scene.wall.bumper_offset_m;
    let bumper_radius = robot.bumper_radius_m();
    let contact_in_body = [
        offset[0] - bumper_radius * normal_in_body[0],
        offset[1] - bumper_radius * normal_in_body[1],
    ];
    report.contact_in_body_m = contact_in_body;
    let engine_e = if mode == RestitutionMode::Engine {
        e
    } else {
        0.0
    };
    robot.set_bumper_restitution(engine_e, CombineRule::Max);
    let record = |step_index: &mut u64,
                  robot: &SimRobot,
                  phase,
                  wall_j: f64,
                  push: f64,
                  observer: &mut dyn SceneObserver| {
        *step_index += 1;
        observer.step(
            robot,
            &StepRecord {
                step: *step_index,
                time_s: robot.time_s(),
                phase,
                wall_normal_impulse_n_s: wall_j,
                harness_push_n_s: push,
            },
        );
    };
    if let Err(err) = robot.set_dt(scene.engine.dt_s) {
        return fail(report, format!("cannot set the impact time step: {err}"));
    }
    report.engine = Some(robot.engine_record());

    // Place the wall from the settled pose: the bumper gap_steps steps of travel away.
    let speed = scene.approach.speed_m_per_s;
    let beta = robot.heading_rad();
    let pos = robot.state().position_m;
    let n_world = rot(beta, normal_in_body);
    let b = rot(beta, offset);
    let bumper_world = [pos[0] + b[0], pos[1] + b[1]];
    let v_n =
        speed * (travel_in_body[0] * normal_in_body[0] + travel_in_body[1] * normal_in_body[1]);
    let gap = scene.wall.gap_steps * v_n.abs() * scene.engine.dt_s;
    let wall_point = [
        bumper_world[0] - n_world[0] * (bumper_radius + gap),
        bumper_world[1] - n_world[1] * (bumper_radius + gap),
    ];
    let wall = robot.add_wall(
        wall_point,
        n_world,
        &WallMaterial {
            restitution: engine_e,
            restitution_combine: CombineRule::Max,
            friction: scene.wall.friction,
            friction_combine: CombineRule::Max,
        },
    );
    observer.setup(
        &robot,
        scene,
        &WallGeometry {
            point_m: wall_point,
            normal_in_world: n_world,
            bumper_radius_m: bumper_radius,
            bumper_centre_in_body_m: offset,
            contact_in_body_m: contact_in_body,
        },
    );
    robot.set_twist(&[speed * travel_in_body[0], speed * travel_in_body[1], 0.0]);

    // Step through the impact. The episode starts with the first step that
    // carries wall impulse. Plastic: it ends when compression ends. Harness:
    // at compression end the harness pushes for one step, which ends it.
    // Engine: it ends with the last step that carries wall impulse (the
    // engine bounces inside the step). `post` is the state at its end.
    let ke_start = robot.kinetic_energy_j();
    let mut before = snapshot(&robot);
    let mut pre: Option<Snapshot> = None;
    let (mut engine_j, mut tangential, mut steps_with_impulse) = (0.0, 0.0, 0usize);
    let mut harness_j = 0.0;
    let mut pushed = false;
    let mut push_recorded = false;
    let mut max_slip = 0.0f64;
    let mut post: Option<Snapshot> = None;
    let mut last_impulse: Option<Snapshot> = None;
    let limit_steps = (scene.run.time_limit_s / scene.engine.dt_s).ceil();
    let contact_normal_velocity = |s: &SimState| {
        let n = Vector2::from(s_normal(s.heading_rad, n_world));
        let rho = Vector2::from(contact_in_body);
        let w = Vector3::new(n.x, n.y, rho.x * n.y - rho.y * n.x);
        w.dot(&Vector3::from(s.twist_in_body))
    };
    let mut step_count = 0.0;
    while step_count < limit_steps {
        step_count += 1.0;
        if let Err(err) = robot.step() {
            return fail(report, err.to_string());
        }
        let ke = robot.kinetic_energy_j();
        if !ke.is_finite() || ke > ke_start * ENERGY_GROWTH_LIMIT {
            return fail(
                report,
                format!("the simulation diverged: kinetic energy grew from {ke_start} J to {ke} J"),
            );
        }
        let j = robot.pair_impulse(robot.bumper, wall);
        let phase = if pre.is_none() && j.normal_n_s == 0.0 {
            Phase::Approach
        } else {
            Phase::Impact
        };
        let push = if pushed && post.is_none() && harness_j > 0.0 && !push_recorded {
            push_recorded = true;
            harness_j
        } else {
            0.0
        };
        record(&mut step_index, &robot, phase, j.normal_n_s, push, observer);
        let now = snapshot(&robot);
        if pre.is_none() {
            if j.normal_n_s > 0.0 {
                pre = Some(std::mem::replace(&mut before, snapshot(&robot)));
            } else {
                before = now;
                continue;
            }
        }
        engine_j += j.normal_n_s;
        tangential += j.tangential_n_s;
        if j.normal_n_s > 0.0 {
            steps_with_impulse += 1;
        }
        for s in robot.wheel_slip_m_per_s() {
            max_slip = max_slip.max(s[0].hypot(s[1]));
        }
        let vn = contact_normal_velocity(&now.state);
        let compressed = vn >= -COMPRESSION_END_FRACTION * v_n.abs();
        match mode {
            RestitutionMode::Plastic => {
                if compressed {
                    post = Some(now);
                    break;
                }
            }
            RestitutionMode::Harness => {
                if pushed {
                    post = Some(now);
                    break;
                }
                if compressed {
                    // Compression is over: apply e·J_c along the normal at the contact point.
                    harness_j = e * engine_j;
                    let s = now.state;
                    let c = rot(s.heading_rad, contact_in_body);
                    robot.push_platform(
                        [n_world[0] * harness_j, n_world[1] * harness_j, 0.0],
                        [
                            s.position_m[0] + c[0],
                            s.position_m[1] + c[1],
                            s.position_m[2],
                        ],
                    );
                    pushed = true;
                }
            }
            RestitutionMode::Engine => {
                if j.normal_n_s > 0.0 {
                    last_impulse = Some(now);
                } else {
                    post = last_impulse.take();
                    break;
                }
            }
        }
    }
    let (Some(pre), Some(post)) = (pre, post) else {
        return fail(
            report,
            format!(
                "no complete impact within the time limit of {} s (impact {}started)",
                scene.run.time_limit_s,
                if engine_j > 0.0 { "" } else { "never " }
            ),
        );
    };

    // The model at the configuration and twist just before contact.
    let phi_pre = pre.state.chains.map(|c| c.phi_rad);
    let u_pre = Vector3::from(pre.state.twist_in_body);
    let contact = WallContact {
        contact_in_body: Vector2::from(contact_in_body),
        normal_in_body: Vector2::from(s_normal(pre.state.heading_rad, n_world)),
        restitution: e,
    };
    let predict = |wheels: WheelDynamics| {
        impulse_for_inertia(
            &operational_inertia(&params, &phi_pre, wheels),
            &u_pre,
            &contact,
        )
    };
    let (exact, incomplete) = match (
        predict(WheelDynamics::Included),
        predict(WheelDynamics::Ignored),
    ) {
        (Ok(a), Ok(b)) => (a, b),
        (Err(err), _) | (_, Err(err)) => {
            return fail(
                report,
                format!("the model refused the pre-impact state: {err}"),
            );
        }
    };
    let lagrangian = LagrangianModel::new(&params, WheelDynamics::Included);
    let q = LagrangianModel::coordinates(&phi_pre, [0.0; 3]);
    let free_mass = match lagrangian.free_effective_mass(&q, &contact) {
        Ok(m) => m,
        Err(err) => {
            return fail(
                report,
                format!("cannot compute the free effective mass: {err}"),
            );
        }
    };
    let vn_abs = exact.normal_velocity_before_m_per_s.abs();
    let two_mass = TwoMass {
        rolling_mass_kg: exact.effective_mass_kg,
        free_mass_kg: free_mass,
        impulse_n_s: exact.effective_mass_kg * vn_abs + e * free_mass * vn_abs,
    };

    // What the engine did.
    let u_post = Vector3::from(post.state.twist_in_body);
    let w = contact.wrench_direction();
    let i_exact = operational_inertia(&params, &phi_pre, WheelDynamics::Included);
    let total = engine_j + harness_j;
    let measured = Measured {
        impulse_n_s: total,
        engine_impulse_n_s: engine_j,
        harness_impulse_n_s: harness_j,
        tangential_impulse_n_s: tangential,
        impact_steps: steps_with_impulse,
        twist_before: pre.state.twist_in_body,
        twist_after: post.state.twist_in_body,
        phi_before_deg: phi_pre.map(f64::to_degrees),
        chain_rates_before: chain_rates_of(&pre.state),
        chain_rates_after: chain_rates_of(&post.state),
        effective_restitution: -w.dot(&u_post) / w.dot(&u_pre),
        energy_lost_j: pre.kinetic_energy_j - post.kinetic_energy_j,
        max_slip_during_impact_m_per_s: max_slip,
        momentum_impulse_n_s: w.dot(&(i_exact * (u_post - u_pre))) / w.norm_squared(),
    };
    let exact_after = Vector3::from(exact.twist_after);
    let analytic_rates = chain_rates(&params, &phi_pre, &exact_after).map(|r| [r[0], r[1], r[2]]);

    report.impulse_rel_error = Some(rel(total, exact.impulse_n_s));
    report.incomplete_rel_error = Some(rel(incomplete.impulse_n_s, exact.impulse_n_s));
    report.two_mass_rel_error = Some(rel(total, two_mass.impulse_n_s));
    let dtw = u_post - exact_after;
    report.twist_rel_error =
        Some(Vector3::new(dtw.x, dtw.y, dtw.z * bumper_radius).norm() / u_pre.xy().norm());
    report.momentum_rel_error = Some(rel(measured.momentum_impulse_n_s, total));

    // Judge.
    let tol = scene.tolerances;
    let mut failures = Vec::new();
    let (reference, name) = match mode {
        RestitutionMode::Engine => (two_mass.impulse_n_s, "the two-mass explanation"),
        _ => (exact.impulse_n_s, "the exact model"),
    };
    let impulse_err = rel(total, reference);
    if impulse_err.abs() > tol.impulse_rel || !impulse_err.is_finite() {
        failures.push(format!(
            "impulse {total:.6} N·s is {:+.4} % from {name} ({reference:.6} N·s); tolerance {} %",
            impulse_err * 100.0,
            tol.impulse_rel * 100.0
        ));
    }
    if mode != RestitutionMode::Engine {
        let twist_err = report.twist_rel_error.unwrap_or(f64::NAN);
        if !within(twist_err, tol.twist_rel) {
            failures.push(format!("post-impact twist is {:.4} % of |v_C⁻| from the exact model's (ω scaled by the bumper radius); tolerance {} %", twist_err * 100.0, tol.twist_rel * 100.0));
        }
        let momentum_err = report.momentum_rel_error.unwrap_or(f64::NAN);
        if !within(momentum_err, tol.momentum_rel) {
            failures.push(format!("the measured momentum change implies {:.6} N·s, {:+.4} % from the summed contact impulse; tolerance {} %", measured.momentum_impulse_n_s, momentum_err * 100.0, tol.momentum_rel * 100.0));
        }
    }
    if mode == RestitutionMode::Harness
        && !within(measured.effective_restitution - e, tol.restitution_abs)
    {
        failures.push(format!(
            "effective restitution {:.5} vs e = {e}; tolerance {}",
            measured.effective_restitution, tol.restitution_abs
        ));
    }

    report.analytic = Some(Prediction::from(&exact));
    report.incomplete = Some(Prediction::from(&incomplete));
    report.two_mass = Some(two_mass);
    report.analytic_chain_rates_after = Some(analytic_rates);
    report.sim = Some(measured);
    report.passed = failures.is_empty();
    report.failures = failures;
    observer.finish(&robot, &report);
    // For recordings only: keep stepping after the impact.
    #[allow(clippy::cast_possible_truncation, clippy::cast_sign_loss)] // a small positive count
    let extra = (observer.extra_time_s() / scene.engine.dt_s)
        .round()
        .max(0.0) as usize;
    for _ in 0..extra {
        if robot.step().is_err() {
            break;
        }
        let j = robot.pair_impulse(robot.bumper, wall);
        record(
            &mut step_index,
            &robot,
            Phase::After,
            j.normal_n_s,
            0.0,
            observer,
        );
    }
    report
}

/// The wall normal in the body frame at heading `beta`.
fn s_normal(beta: f64, n_world: [f64; 2]) -> [f64; 2] {
    rot(-beta, n_world)
}
