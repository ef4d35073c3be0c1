//! The `mujoco` subject (cargo feature `mujoco`): the robot exported as
//! MJCF and compiled by MuJoCo 3.17.0, with MuJoCo's contact settings of
//! the scene's `[mujoco]` table ([`crate::MujocoSettings`], its defaults
//! when left out), as a subject of the engine boundary.

use caster_model::RobotParams;
use caster_subject::{
    BuildSpec, CombineRule, DrawnSubject, EngineBounce, EngineReport, PairImpulse, Pose,
    RestRecord, SimError, SimState, Subject, WallMaterial, WheelShape,
};

use crate::{MUJOCO_NAME, MujocoRobot};

/// The robot in MuJoCo, with the wall it hits.
///
/// Re-making the model for the wall or a restitution cannot fail for a
/// model that compiled (the sizes do not change); if it ever does, the
/// error is kept and returned by the next [`Subject::step`], so a scene
/// ends with it instead of running on without the change.
#[derive(Debug, Clone)]
pub struct Mujoco {
    robot: MujocoRobot,
    failed: Option<String>,
}

impl Mujoco {
    /// The engine's robot.
    #[must_use]
    pub fn robot(&self) -> &MujocoRobot {
        &self.robot
    }

    fn keep(&mut self, result: Result<(), SimError>) {
        if let Err(e) = result {
            self.failed.get_or_insert_with(|| e.to_string());
        }
    }
}

impl DrawnSubject for Mujoco {
    fn params(&self) -> &RobotParams {
        self.robot.params()
    }
    fn wheel_shape(&self) -> WheelShape {
        self.robot.settings().wheel_shape
    }
    fn body_poses(&self) -> (Pose, [Pose; 3], [Pose; 3]) {
        self.robot.body_poses()
    }
}

impl Subject for Mujoco {
    const NAME: &'static str = MUJOCO_NAME;
    const ENGINE_BOUNCE: EngineBounce = EngineBounce::Exact;
    const ENGINE_BOUNCE_BY: &'static str =
        "the engine (MuJoCo's wall contact, a spring-damper with the damping ratio mapped from e)";
    const MEASURED_BECAUSE: &'static str = crate::MUJOCO_MEASURED_BECAUSE;

    fn build(spec: &BuildSpec<'_>) -> Result<Self, SimError> {
        let robot = MujocoRobot::build(
            spec.robot,
            spec.settings,
            spec.placement,
            spec.bumper_offset_m,
            spec.mujoco,
        )?;
        Ok(Self {
            robot,
            failed: None,
        })
    }
    fn step(&mut self) -> Result<(), SimError> {
        if let Some(e) = self.failed.take() {
            return Err(SimError::Load(e));
        }
        self.robot.step()
    }
    fn place_at_rest(&mut self) -> Result<RestRecord, SimError> {
        self.robot.place_at_rest()
    }
    fn stop(&mut self) {
        self.robot.stop();
    }
    fn set_dt(&mut self, dt_s: f64) -> Result<(), SimError> {
        self.robot.set_dt(dt_s)
    }
    fn time_s(&self) -> f64 {
        self.robot.time_s()
    }
    fn state(&self) -> SimState {
        self.robot.state()
    }
    fn kinetic_energy_j(&self) -> f64 {
        self.robot.kinetic_energy_j()
    }
    fn wheel_slip_m_per_s(&self) -> [[f64; 2]; 3] {
        self.robot.wheel_slip_m_per_s()
    }
    fn bumper_radius_m(&self) -> f64 {
        self.robot.bumper_radius_m()
    }
    fn set_bumper_restitution(&mut self, restitution: f64, combine: CombineRule) {
        let result = self.robot.set_bumper_restitution(restitution, combine);
        self.keep(result);
    }
    fn add_wall(&mut self, point_m: [f64; 2], normal_in_world: [f64; 2], material: &WallMaterial) {
        let result = self.robot.add_wall(point_m, normal_in_world, material);
        self.keep(result);
    }
    fn wall_impulse(&self, wall: usize) -> PairImpulse {
        self.robot.wall_impulse(wall)
    }
    fn wheel_ground_impulses(&self) -> [PairImpulse; 3] {
        self.robot.wheel_ground_impulses()
    }
    fn set_twist(&mut self, twist_in_body: &[f64; 3]) {
        self.robot.set_twist(twist_in_body);
    }
    fn push_platform(&mut self, impulse_in_world: [f64; 3], point_in_world: [f64; 3]) {
        self.robot.push_platform(impulse_in_world, point_in_world);
    }
    fn engine_record(&self) -> EngineReport {
        EngineReport::of(&self.robot.engine_record())
    }
}
