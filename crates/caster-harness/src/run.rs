//! One wall-collision scene, run in the engine and predicted by the model.
//!
//! The scene is a pipeline of small parts:
//! 1. bring the robot to rest, placed or settled ([`RestSpec`], shared
//!    between scenes by [`RestCache`]);
//! 2. place the wall a fraction of a step of travel ahead and set the robot
//!    rolling in a state consistent with the rolling constraints;
//! 3. step through the impact, an [`Episode`] state machine deciding when
//!    it starts and ends;
//! 4. predict from the state measured just before contact, measure, compare
//!    and judge ([`crate::predict`], [`crate::judge`]: pure functions).
//!
//! The run drives a [`Subject`] and knows no engine; observers (the viewer)
//! see every step and the report, and a recording never changes a verdict:
//! the report is complete before any extra recorded step.

use caster_model::WallContact;
use caster_model::planar::rotate;
use caster_subject::{CombineRule, RootMode, WallMaterial};
use nalgebra::{Vector2, Vector3};

use crate::consistency::{self, ContactStep, ImpactLog, ImpactSetting};
use crate::episode::{Action, Episode, Impact, Observation, Rules, Snapshot};
use crate::error::ENERGY_GROWTH_LIMIT;
use crate::error::RunError;
use crate::judge::judge;
use crate::predict::{compare, compression_vs_relaxed, contact_normal_velocity, measure, predict};
use crate::report::{JudgedBy, Phase, Prediction, SceneReport, StepRecord, WallGeometry};
use crate::rest::{RestCache, RestSpec};
use crate::scene::budget::Work;
use crate::scene::{RestitutionMode, Scene};
use crate::spatial::predict_spatial;
use caster_subject::Bumper;
use caster_subject::steps::{steps_in, steps_within};
use caster_subject::{Subject, SubjectFacts};

/// What happens in a scene, step by step: for recordings (the viewer crate
/// implements it; the harness knows nothing of any viewer).
pub trait SceneObserver<S> {
    /// Called once the robot is built and the wall is known, before rolling.
    fn setup(&mut self, _robot: &S, _scene: &Scene, _wall: &WallGeometry) {}
    /// Called after every engine step.
    fn step(&mut self, _robot: &S, _step: &StepRecord) {}
    /// Called with the final report, before any extra steps.
    fn finish(&mut self, _robot: &S, _report: &SceneReport) {}
    /// Simulated time to keep stepping after the impact, for the recording
    /// only (the report is computed at the impact's end) (s).
    fn extra_time_s(&self) -> f64 {
        0.0
    }
}

/// An observer that observes nothing.
#[derive(Debug, Default)]
pub struct NoObserver;

impl<S> SceneObserver<S> for NoObserver {}

/// One scene on any [`Subject`], telling `observer` about every step.
/// Never panics on a bad simulation: a divergence, energy growth or a
/// missing impact ends the scene as failed with the reason.
#[must_use]
pub fn run_scene_on<S: Subject>(
    id: &str,
    scene: &Scene,
    observer: &mut dyn SceneObserver<S>,
) -> SceneReport {
    let mut report = SceneReport::initial(id, scene, &SubjectFacts::of::<S>(), S::ENGINE_BOUNCE_BY);
    if let Err(over) = Work::of(&scene.run, &scene.engine).check() {
        return report.failed(RunError::OverBudget(over));
    }
    let mut step_index: u64 = 0;
    let at_rest = RestSpec::of(scene).rest(&mut |robot: &S| {
        step_index += 1;
        observer.step(robot, &record(step_index, robot, Phase::Settle, 0.0, 0.0));
    });
    match at_rest {
        Ok((robot, placed)) => {
            report.rest.placed = placed;
            Run::new(scene, robot, step_index, observer).finish(report)
        }
        Err(why) => report.failed(why),
    }
}

/// [`run_scene_on`] from a robot at rest out of `cache`: the same report, bit
/// for bit (a copy continues exactly as the original would), without
/// coming to rest again for every scene that shares a configuration.
#[must_use]
pub fn run_scene_cached<S: Subject>(id: &str, scene: &Scene, cache: &RestCache<S>) -> SceneReport {
    let mut report = SceneReport::initial(id, scene, &SubjectFacts::of::<S>(), S::ENGINE_BOUNCE_BY);
    if let Err(over) = Work::of(&scene.run, &scene.engine).check() {
        return report.failed(RunError::OverBudget(over));
    }
    let spec = RestSpec::of(scene);
    match cache.at_rest(&spec) {
        Ok((robot, placed)) => {
            report.rest.placed = placed;
            Run::new(scene, robot, spec.steps(), &mut NoObserver).finish(report)
        }
        Err(why) => report.failed(why),
    }
}

fn record<S: Subject>(step: u64, robot: &S, phase: Phase, wall_j: f64, push: f64) -> StepRecord {
    StepRecord {
        step,
        time_s: robot.time_s(),
        phase,
        wall_normal_impulse_n_s: wall_j,
        harness_push_n_s: push,
    }
}

fn snapshot<S: Subject>(robot: &S) -> Snapshot {
    Snapshot {
        state: robot.state(),
        kinetic_energy_j: robot.kinetic_energy_j(),
    }
}

/// The wall normal in the body frame at heading `heading_rad`.
fn normal_in_body(heading_rad: f64, normal_in_world: [f64; 2]) -> [f64; 2] {
    rotate(-heading_rad, normal_in_world)
}

/// A scene from its robot at rest on.
struct Run<'a, S: Subject> {
    scene: &'a Scene,
    robot: S,
    step_index: u64,
    observer: &'a mut dyn SceneObserver<S>,
}

impl<'a, S: Subject> Run<'a, S> {
    fn new(
        scene: &'a Scene,
        robot: S,
        step_index: u64,
        observer: &'a mut dyn SceneObserver<S>,
    ) -> Self {
        Self {
            scene,
            robot,
            step_index,
            observer,
        }
    }

    /// Wall, approach, impact, judgement, extra recorded steps.
    fn finish(mut self, mut report: SceneReport) -> SceneReport {
        let wall = match self.place_wall(&mut report) {
            Ok(wall) => wall,
            Err(why) => return report.failed(why),
        };
        let report = match self.impact(&wall) {
            Ok((impact, steps)) => self.evaluate(report, &wall, &impact, &steps),
            Err(why) => return report.failed(why),
        };
        self.observer.finish(&self.robot, &report);
        self.extra_steps();
        report
    }

    /// The engine's restitution in force: the scene's in engine mode, else 0.
    fn engine_restitution(&self) -> f64 {
        if self.scene.mode() == RestitutionMode::Engine {
            self.scene.wall.restitution
        } else {
            0.0
        }
    }

    /// Switch to the impact step, put the wall `gap_steps` steps of travel
    /// ahead of the bumper, and set the robot rolling.
    fn place_wall(&mut self, report: &mut SceneReport) -> Result<WallGeometry, RunError> {
        let scene = self.scene;
        let offset = scene.wall.bumper_offset_m;
        let normal = report.normal_in_body;
        let bumper = Bumper::new(&scene.robot, &scene.engine, offset)
            .map_err(|e| RunError::Bumper(e.into()))?;
        let touch = bumper
            .wall_touch(normal)
            .map_err(|e| RunError::Bumper(e.into()))?;
        let contact_in_body = touch.point_in_body_m;
        report.contact_in_body_m = contact_in_body;
        let engine_e = self.engine_restitution();
        self.robot
            .set_bumper_restitution(engine_e, CombineRule::Max);
        self.robot
            .set_dt(scene.engine.dt_s)
            .map_err(RunError::ImpactStep)?;
        report.engine = Some(self.robot.engine_record());
        let state = self.robot.state();
        let n_world = rotate(state.heading_rad, normal);
        let b = rotate(state.heading_rad, offset);
        let bumper_world = [state.position_m[0] + b[0], state.position_m[1] + b[1]];
        let gap = scene.wall.gap_steps * self.approach_normal_speed(normal) * scene.engine.dt_s;
        // `gap` behind the contact point along the normal: the bumper's
        // reach from its centre (its radius for the ball) plus the gap.
        let point_m = [
            bumper_world[0] - n_world[0] * (touch.reach_m + gap),
            bumper_world[1] - n_world[1] * (touch.reach_m + gap),
        ];
        let material = WallMaterial {
            restitution: engine_e,
            restitution_combine: CombineRule::Max,
            friction: scene.wall.friction,
            friction_combine: CombineRule::Max,
        };
        self.robot.add_wall(point_m, n_world, &material);
        let wall = WallGeometry {
            point_m,
            normal_in_world: n_world,
            contact_in_body_m: contact_in_body,
            bumper,
        };
        self.observer.setup(&self.robot, scene, &wall);
        self.robot.set_twist(&scene.twist_in_body());
        Ok(wall)
    }

    /// `|v_n|` of the approach twist at the contact along `normal` (m/s).
    fn approach_normal_speed(&self, normal: [f64; 2]) -> f64 {
        let travel = self.scene.travel_in_body();
        let speed = self.scene.approach.speed_m_per_s;
        (speed * (travel[0] * normal[0] + travel[1] * normal[1])).abs()
    }

    /// Step until the episode is done or the time limit runs out; the
    /// impact and its steps (after the state before it).
    fn impact(&mut self, wall: &WallGeometry) -> Result<(Impact, Vec<ContactStep>), RunError> {
        let scene = self.scene;
        let rules = Rules {
            mode: scene.mode(),
            restitution: scene.wall.restitution,
            approach_normal_speed_m_per_s: self.approach_normal_speed(scene.normal_in_body()),
        };
        let start_j = self.robot.kinetic_energy_j();
        let mut episode = Episode::start(snapshot(&self.robot));
        let mut steps = Vec::new();
        for _ in 0..steps_within(scene.run.time_limit_s, scene.engine.dt_s) {
            let push_n_s = episode.push_in_flight_n_s();
            self.robot.step().map_err(RunError::Step)?;
            let o = self.observe(wall);
            if let Some(reading) = o.non_finite() {
                return Err(RunError::NonFinite {
                    reading,
                    time_s: o.now.state.time_s,
                });
            }
            let now_j = o.now.kinetic_energy_j;
            if now_j > start_j * ENERGY_GROWTH_LIMIT {
                return Err(RunError::EnergyGrowth { start_j, now_j });
            }
            let phase = if episode.is_approach(o.wall.normal_n_s) {
                Phase::Approach
            } else {
                Phase::Impact
            };
            self.emit(phase, o.wall.normal_n_s, push_n_s);
            steps.push(ContactStep {
                observation: o,
                push_n_s,
            });
            let action;
            (episode, action) = episode.advance(&o, &rules);
            if let Action::Push { impulse_n_s } = action {
                self.push(wall, &o, impulse_n_s);
            }
            if let Some(impact) = episode.impact() {
                let pre_s = impact.pre.state.time_s;
                steps.retain(|s| s.observation.now.state.time_s > pre_s);
                return Ok((*impact, steps));
            }
        }
        Err(RunError::NoImpact {
            limit_s: scene.run.time_limit_s,
            started: episode.started(),
        })
    }

    /// What the last step showed. The contact's normal velocity is that of
    /// the platform's material point at the contact, at the bumper's height:
    /// `n·(v_C + ω × P)` (body frame), so a free root's roll and pitch count
    /// (with the root held level it is the planar `wᵀu`).
    fn observe(&self, wall: &WallGeometry) -> Observation {
        let now = snapshot(&self.robot);
        Observation {
            now,
            wall: self.robot.wall_impulse(),
            wheels: self.robot.wheel_ground_impulses(),
            wheel_slip_m_per_s: self.robot.wheel_slip_m_per_s(),
            contact_normal_velocity_m_per_s: self.normal_velocity(wall, &now.state),
        }
    }

    /// The wall contact's normal velocity in `state` (`contact_normal_velocity`).
    fn normal_velocity(&self, wall: &WallGeometry, state: &caster_subject::SimState) -> f64 {
        let contact = WallContact {
            contact_in_body: Vector2::from(wall.contact_in_body_m),
            normal_in_body: Vector2::from(normal_in_body(state.heading_rad, wall.normal_in_world)),
            restitution: self.scene.wall.restitution,
        };
        contact_normal_velocity(state, &contact, self.bumper_above_c_m())
    }

    /// The bumper's contact height above `C` (m).
    fn bumper_above_c_m(&self) -> f64 {
        let robot = &self.scene.robot;
        robot.bumper_contact_height_m() - robot.platform_height_m()
    }

    /// The harness's bounce: `impulse_n_s` along the wall normal at the contact point.
    fn push(&mut self, wall: &WallGeometry, o: &Observation, impulse_n_s: f64) {
        let s = o.now.state;
        let n = wall.normal_in_world;
        let c = rotate(s.heading_rad, wall.contact_in_body_m);
        self.robot.push_platform(
            [n[0] * impulse_n_s, n[1] * impulse_n_s, 0.0],
            [
                s.position_m[0] + c[0],
                s.position_m[1] + c[1],
                s.position_m[2] + self.bumper_above_c_m(),
            ],
        );
    }

    fn emit(&mut self, phase: Phase, wall_j: f64, push: f64) {
        self.step_index += 1;
        let step = record(self.step_index, &self.robot, phase, wall_j, push);
        self.observer.step(&self.robot, &step);
    }

    /// The model at the state just before contact, what the engine did, the
    /// errors and the verdict.
    fn evaluate(
        &self,
        mut report: SceneReport,
        wall: &WallGeometry,
        impact: &Impact,
        steps: &[ContactStep],
    ) -> SceneReport {
        let scene = self.scene;
        let pre = &impact.pre.state;
        let contact = WallContact {
            contact_in_body: Vector2::from(wall.contact_in_body_m),
            normal_in_body: Vector2::from(normal_in_body(pre.heading_rad, wall.normal_in_world)),
            restitution: scene.wall.restitution,
        };
        let phi_pre = pre.chains.map(|c| c.phi_rad);
        let u_pre = Vector3::from(pre.twist_in_body);
        let mut predicted = match predict(&scene.robot, &phi_pre, &u_pre, &contact) {
            Ok(p) => p,
            Err(why) => return report.failed(why),
        };
        if scene.engine.root == RootMode::Free {
            match predict_spatial(&scene.robot, &scene.engine, pre, &contact) {
                Ok(s) => predicted.spatial = Some(s),
                Err(why) => return report.failed(why),
            }
        }
        let measured = measure(&scene.robot, impact, &contact);
        let setting = ImpactSetting {
            params: &scene.robot,
            settings: &scene.engine,
            contact_in_body_m: wall.contact_in_body_m,
            normal_in_world: wall.normal_in_world,
            wall_friction: scene.wall.friction,
            mode: scene.mode(),
            restitution: scene.wall.restitution,
        };
        let log = ImpactLog {
            pre: &impact.pre,
            steps,
            pre_normal_velocity_m_per_s: self.normal_velocity(wall, &impact.pre.state),
        };
        let residuals = match consistency::residuals(&setting, &log) {
            Ok(r) => r,
            Err(why) => return report.failed(why),
        };
        let errors = compare(&measured, &predicted, wall.bumper.radius_m);
        let failures = match report.judged_by {
            JudgedBy::Reference => judge(
                scene.mode(),
                S::ENGINE_BOUNCE,
                scene.wall.restitution,
                &scene.tolerances,
                &measured,
                &predicted,
                &errors,
                &residuals,
            ),
            JudgedBy::Residuals => crate::judge::by_residuals(&residuals),
        };
        report.reference = (report.judged_by == JudgedBy::Reference)
            .then(|| crate::judge::reference(scene.mode(), S::ENGINE_BOUNCE, &predicted));
        report.impulse_rel_error = Some(errors.impulse_rel);
        report.incomplete_rel_error = Some(errors.incomplete_rel);
        report.two_mass_rel_error = Some(errors.two_mass_rel);
        report.twist_rel_error = Some(errors.twist_rel);
        report.momentum_rel_error = Some(errors.momentum_rel);
        report.analytic = Some(Prediction::from(&predicted.exact));
        report.incomplete = Some(Prediction::from(&predicted.incomplete));
        report.analytic_chain_rates_after = Some(predicted.chain_rates_after);
        report.two_mass = Some(predicted.two_mass);
        report.spatial_rel_error = errors.spatial_rel;
        report.relaxed_rel_error =
            compression_vs_relaxed(scene.mode(), &measured, predicted.spatial.as_ref());
        report.spatial = predicted.spatial;
        report.sim = Some(measured);
        report.residuals = Some(residuals);
        report.passed = failures.is_empty();
        report.failures = failures;
        report
    }

    /// For recordings only: keep stepping after the impact.
    fn extra_steps(&mut self) {
        for _ in 0..steps_in(self.observer.extra_time_s(), self.scene.engine.dt_s) {
            if self.robot.step().is_err() {
                break;
            }
            let j = self.robot.wall_impulse().normal_n_s;
            self.emit(Phase::After, j, 0.0);
        }
    }
}
