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

use caster_model::planar::rotate;
use caster_subject::{MAX_WALLS, PairImpulse};

use crate::assess::{ImpactInput, assess, assess_corner, wall_contact};
use crate::consistency::ContactStep;
use crate::episode::{Action, Episode, Impact, Observation, Rules, Snapshot};
use crate::error::ENERGY_GROWTH_LIMIT;
use crate::error::RunError;
use crate::judge::arrives_rolling;
use crate::predict::{compression_vs_relaxed, contact_normal_velocity};
use crate::report::{
    JudgedBy, LaterImpact, Phase, Prediction, SceneReport, StepRecord, WallGeometry,
};
use crate::rest::{RestCache, RestSpec};
use crate::scene::budget::Work;
use crate::scene::{Repeat, Scene};
use caster_subject::steps::{steps_in, steps_within};
use caster_subject::{Subject, SubjectFacts};

pub use crate::observer::{NoObserver, SceneObserver};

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
    run_scene_cached_observed(id, scene, cache, &mut NoObserver)
}

/// [`run_scene_cached`], telling `observer` about every step after the
/// robot is at rest (the settle, shared through the cache, is not
/// observed).
#[must_use]
pub fn run_scene_cached_observed<S: Subject>(
    id: &str,
    scene: &Scene,
    cache: &RestCache<S>,
    observer: &mut dyn SceneObserver<S>,
) -> SceneReport {
    let mut report = SceneReport::initial(id, scene, &SubjectFacts::of::<S>(), S::ENGINE_BOUNCE_BY);
    if let Err(over) = Work::of(&scene.run, &scene.engine).check() {
        return report.failed(RunError::OverBudget(over));
    }
    let spec = RestSpec::of(scene);
    match cache.at_rest(&spec) {
        Ok((robot, placed)) => {
            report.rest.placed = placed;
            Run::new(scene, robot, spec.steps(), observer).finish(report)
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

/// The fastest wheel slip of a step (m/s).
fn worst_slip(o: &Observation) -> f64 {
    o.wheel_slip_m_per_s
        .iter()
        .map(|s| s[0].hypot(s[1]))
        .fold(0.0, f64::max)
}

/// The wall normal in the body frame at heading `heading_rad`.
fn normal_in_body(heading_rad: f64, normal_in_world: [f64; 2]) -> [f64; 2] {
    rotate(-heading_rad, normal_in_world)
}

mod walls;

/// A scene from its robot at rest on.
struct Run<'a, S: Subject> {
    scene: &'a Scene,
    robot: S,
    step_index: u64,
    /// Steps since the robot was set rolling (bounded by `run.time_limit_s`).
    rolling_steps: u64,
    /// How many walls the scene put up.
    walls_placed: usize,
    /// A corner's second wall: its impulse joins the first's in one impact.
    corner_wall: Option<WallGeometry>,
    /// Each wall's normal impulse over the impact, summed (a corner's; N·s).
    wall_impulses_n_s: [f64; MAX_WALLS],
    /// The worst wheel slip in the last approach step of the latest impact
    /// (the state before it; m/s).
    slip_before_m_per_s: f64,
    /// Kinetic energy when set rolling (J): nothing in a scene adds energy,
    /// so no later state may hold more (every impact is checked against it).
    rolling_j: f64,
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
            rolling_steps: 0,
            rolling_j: 0.0,
            slip_before_m_per_s: 0.0,
            walls_placed: 0,
            corner_wall: None,
            wall_impulses_n_s: [0.0; MAX_WALLS],
            observer,
        }
    }

    /// Walls, approach, impacts, judgement, extra recorded steps.
    fn finish(mut self, mut report: SceneReport) -> SceneReport {
        let walls = match self.place_walls(&mut report) {
            Ok(walls) => walls,
            Err(why) => return report.failed(why),
        };
        // Checked once the report has the engine record and the wall, so
        // that a user sees the settings the robot sank under.
        if let Some(sank) = crate::rest::sank(report.rest.placed.as_ref(), &self.scene.robot) {
            return report.failed(sank);
        }
        let report = self.impacts(report, &walls);
        self.observer.finish(&self.robot, &report);
        self.extra_steps();
        report
    }

    /// The first impact, then each later one of a repeated-impact scene,
    /// each assessed from the state measured just before it.
    fn impacts(&mut self, report: SceneReport, walls: &[WallGeometry]) -> SceneReport {
        let scene = self.scene;
        let first = &walls[0];
        let rules = Rules {
            mode: scene.mode(),
            restitution: scene.wall.restitution,
            approach_normal_speed_m_per_s: self.approach_normal_speed(scene.normal_in_body()),
            until_separated: scene.corner.is_some(),
        };
        let mut report = match self.impact(&mut first.clone(), false, &rules) {
            Ok((impact, steps)) => {
                let report = self.evaluate(report, first, &impact, &steps);
                match (scene.corner, self.corner_wall) {
                    (Some(corner), Some(second)) => {
                        let sums = self.wall_impulses_n_s;
                        let walls = [first, &second];
                        report.judge_corner(assess_corner(scene, corner, walls, &impact, sums))
                    }
                    _ => report,
                }
            }
            Err(why) => return report.failed(why),
        };
        for k in 1..scene.impacts() {
            let wall = walls[Repeat::wall_of(k)];
            let name = format!("impact {} (wall {})", k + 1, wall.index + 1);
            match self.later_impact(k + 1, wall) {
                Ok(later) => report.push_later(later),
                Err(why) => return report.failed(format!("{name}: {why}")),
            }
        }
        report
    }

    /// Impact `number` (2, 3, …), at `wall`, from the robot as the last one
    /// left it: the contact point followed while the robot turns on its way.
    fn later_impact(&mut self, number: usize, wall: WallGeometry) -> Result<LaterImpact, RunError> {
        let mut wall = self.wall_now(&wall);
        let now = self.robot.state();
        let rules = Rules {
            mode: self.scene.mode(),
            restitution: self.scene.wall.restitution,
            approach_normal_speed_m_per_s: self.normal_velocity(&wall, &now).abs(),
            until_separated: false,
        };
        let (impact, steps) = self.impact(&mut wall, true, &rules)?;
        let wall = &wall;
        let slip_before_m_per_s = self.slip_before_m_per_s;
        let pre_vn = self.normal_velocity(wall, &impact.pre.state);
        // Both exact references start from rolling: a robot that arrives
        // sliding is judged by this impact's residuals.
        let judged_by = match JudgedBy::of(self.scene) {
            JudgedBy::Reference if arrives_rolling(slip_before_m_per_s, pre_vn) => {
                JudgedBy::Reference
            }
            _ => JudgedBy::Residuals,
        };
        let a = assess(&self.input(wall, &impact, &steps, judged_by))?;
        let pre = &impact.pre.state;
        Ok(LaterImpact {
            impact: number,
            wall: wall.index + 1,
            time_before_s: pre.time_s,
            slip_before_m_per_s,
            judged_by,
            normal_in_body: normal_in_body(pre.heading_rad, wall.normal_in_world),
            passed: a.failures.is_empty(),
            reference_rel_error: a
                .reference
                .map(|r| r.impulse_rel_error(a.measured.impulse_n_s)),
            twist_rel_error: a.reference.map(|_| a.errors.twist_rel),
            analytic: Prediction::from(&a.predicted.exact),
            spatial: a.predicted.spatial,
            cylinder: a.predicted.cylinder,
            sim: a.measured,
            reference: a.reference,
            residuals: a.residuals,
            failures: a.failures,
        })
    }

    /// Step until the episode is done or the scene's time limit runs out;
    /// the impact and its steps (after the state before it). With `follow`,
    /// the wall's contact point on the bumper is found again before every
    /// step of the approach, so that it is the one at the heading of the
    /// state before the impact (a later impact's robot may be turning).
    fn impact(
        &mut self,
        wall: &mut WallGeometry,
        follow: bool,
        rules: &Rules,
    ) -> Result<(Impact, Vec<ContactStep>), RunError> {
        let scene = self.scene;
        let start_j = self.rolling_j;
        let mut episode = Episode::start(snapshot(&self.robot));
        let mut steps = Vec::new();
        let limit = steps_within(scene.run.time_limit_s, scene.engine.dt_s);
        while self.rolling_steps < limit {
            self.rolling_steps += 1;
            if follow && matches!(episode, Episode::Approaching { .. }) {
                *wall = self.wall_now(wall);
            }
            let push_n_s = episode.push_in_flight_n_s();
            self.robot.step().map_err(RunError::Step)?;
            let o = self.observe(wall);
            if self.corner_wall.is_some() {
                for (k, sum) in self.wall_impulses_n_s.iter_mut().enumerate() {
                    *sum += self.robot.wall_impulse(k).normal_n_s;
                }
            }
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
                self.slip_before_m_per_s = worst_slip(&o);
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
            (episode, action) = episode.advance(&o, rules);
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
        if let Some(corner) = &self.corner_wall {
            return self.observe_corner(now, wall, corner);
        }
        let others = (0..self.walls_placed)
            .filter(|&k| k != wall.index)
            .map(|k| self.robot.wall_impulse(k))
            .sum();
        Observation {
            now,
            wall: self.robot.wall_impulse(wall.index),
            other_walls: others,
            wheels: self.robot.wheel_ground_impulses(),
            wheel_slip_m_per_s: self.robot.wheel_slip_m_per_s(),
            contact_normal_velocity_m_per_s: self.normal_velocity(wall, &now.state),
        }
    }

    /// A corner's step: both walls' impulses as the impact's, and the
    /// contact velocity of whichever contact approaches faster (the impact
    /// ends only once neither approaches).
    fn observe_corner(
        &self,
        now: Snapshot,
        first: &WallGeometry,
        second: &WallGeometry,
    ) -> Observation {
        Observation {
            now,
            wall: [first, second]
                .iter()
                .map(|w| self.robot.wall_impulse(w.index))
                .sum(),
            other_walls: PairImpulse::default(),
            wheels: self.robot.wheel_ground_impulses(),
            wheel_slip_m_per_s: self.robot.wheel_slip_m_per_s(),
            contact_normal_velocity_m_per_s: self
                .normal_velocity(first, &now.state)
                .min(self.normal_velocity(second, &now.state)),
        }
    }

    /// The wall contact's normal velocity in `state` (`contact_normal_velocity`).
    fn normal_velocity(&self, wall: &WallGeometry, state: &caster_subject::SimState) -> f64 {
        let contact = wall_contact(self.scene, wall, state.heading_rad);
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

    /// What one impact is assessed from.
    fn input<'b>(
        &self,
        wall: &'b WallGeometry,
        impact: &'b Impact,
        steps: &'b [ContactStep],
        judged_by: JudgedBy,
    ) -> ImpactInput<'b>
    where
        'a: 'b,
    {
        ImpactInput {
            scene: self.scene,
            bounce: S::ENGINE_BOUNCE,
            judged_by,
            wall,
            impact,
            steps,
            pre_normal_velocity_m_per_s: self.normal_velocity(wall, &impact.pre.state),
            precision: self.robot.precision(),
        }
    }

    /// The model at the state just before the first contact, what the
    /// engine did, the errors and the verdict, into the report.
    fn evaluate(
        &self,
        mut report: SceneReport,
        wall: &WallGeometry,
        impact: &Impact,
        steps: &[ContactStep],
    ) -> SceneReport {
        let a = match assess(&self.input(wall, impact, steps, report.judged_by)) {
            Ok(a) => a,
            Err(why) => return report.failed(why),
        };
        let errors = a.errors;
        let predicted = a.predicted;
        if let (Some(why), Some(no_reference)) = (a.no_cylinder, report.no_reference.as_mut()) {
            *no_reference = format!("{no_reference}; the cylinder model has none here: {why}");
        }
        report.reference = a.reference;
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
            compression_vs_relaxed(self.scene.mode(), &a.measured, predicted.spatial.as_ref());
        report.spatial = predicted.spatial;
        report.cylinder_rel_error = errors.cylinder_rel;
        report.cylinder_twist_rel_error = errors.cylinder_twist_rel;
        report.cylinder = predicted.cylinder;
        report.sim = Some(a.measured);
        report.residuals = Some(a.residuals);
        report.passed = a.failures.is_empty();
        report.failures = a.failures;
        report
    }

    /// For recordings only: keep stepping after the impact.
    fn extra_steps(&mut self) {
        for _ in 0..steps_in(self.observer.extra_time_s(), self.scene.engine.dt_s) {
            if self.robot.step().is_err() {
                break;
            }
            let j = (0..MAX_WALLS)
                .map(|k| self.robot.wall_impulse(k).normal_n_s)
                .sum();
            self.emit(Phase::After, j, 0.0);
        }
    }
}
