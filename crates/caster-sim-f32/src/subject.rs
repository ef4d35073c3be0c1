//! The robot of this crate as a subject of the engine boundary
//! ([`caster_subject::Subject`]): `rapier-urdf-f32`, measured.

use caster_model::RobotParams;
use caster_subject::{
    BuildSpec, CombineRule, DrawnSubject, EngineReport, PairImpulse, Pose, RestRecord, SimError,
    SimState, Subject, WallMaterial, WheelShape,
};

use crate::UrdfRobot;

/// The robot exported as URDF and loaded by `rapier3d-urdf` into Rapier's
/// f32 build as a multibody (`caster-sim-f32`), with the walls it hits.
#[derive(Debug, Clone)]
pub struct RapierUrdfF32 {
    robot: UrdfRobot,
}

impl RapierUrdfF32 {
    /// The engine's robot.
    #[must_use]
    pub fn robot(&self) -> &UrdfRobot {
        &self.robot
    }
}

impl DrawnSubject for RapierUrdfF32 {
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

impl Subject for RapierUrdfF32 {
    const NAME: &'static str = "rapier-urdf-f32";
    const MEASURED_BECAUSE: &'static str = "measured, not judged: placed at rest as the multibody is, it follows the multibody within thousandths of a per cent but on the free-root Fig. 8 head-on scenes (docs/engines.md), and meets its targets only with its inertia re-set from the file after loading (rapier3d-urdf permutes the steering link's principal axes: docs/upstream/parry-small-inertia-eigenvectors.md); the run's verdict stays the multibody's";

    fn build(spec: &BuildSpec<'_>) -> Result<Self, SimError> {
        let robot = UrdfRobot::build(
            spec.robot,
            spec.settings,
            spec.placement,
            spec.bumper_offset_m,
        )?;
        Ok(Self { robot })
    }
    fn step(&mut self) -> Result<(), SimError> {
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
        self.robot.set_bumper_restitution(restitution, combine);
    }
    fn add_wall(&mut self, point_m: [f64; 2], normal_in_world: [f64; 2], material: &WallMaterial) {
        self.robot.add_wall(point_m, normal_in_world, material);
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
