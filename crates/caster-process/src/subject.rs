//! Child-process subjects as subjects of the engine boundary: an engine
//! the harness cannot link, run as an adapter process that speaks the
//! subject protocol (`docs/subject-protocol.md`). A subject is an
//! [`Adapter`] (its name and how to start it); [`ProcessSubject`] is the
//! [`Subject`] for any of them. The first is Bullet (PyBullet 3.2.7
//! through `adapters/bullet/caster_bullet.py`), declared in the registry.
//!
//! Whether a child-process subject is available is known only at run
//! time (its interpreter and engine may be missing): [`availability_of`]
//! starts the adapter once and keeps its handshake or the reason it failed.

use std::marker::PhantomData;
use std::sync::OnceLock;

use caster_model::RobotParams;
use caster_subject::{
    BuildSpec, CombineRule, DrawnSubject, EngineBounce, EngineReport, PairImpulse, Pose,
    RestRecord, SettingsRecord, SimError, SimState, Subject, WallMaterial, WheelShape,
};

use crate::{AdapterCommand, Connection, ProcessRecord, ProcessRobot};

impl SettingsRecord for ProcessRecord {
    fn headline(&self) -> String {
        format!(
            "{}: {} (child process, protocol {}, {})",
            self.engine, self.version, self.protocol, self.adapter
        )
    }
    fn headline_keys(&self) -> &'static [&'static str] {
        &["engine", "version", "protocol", "adapter"]
    }
    fn root(&self) -> caster_subject::RootMode {
        self.root
    }
}

/// A child-process subject: its name and how its adapter starts.
pub trait Adapter: Send + Sync + 'static {
    /// The subject's name in reports.
    const NAME: &'static str;
    /// Who bounces in engine mode, said plainly in every report.
    const ENGINE_BOUNCE_BY: &'static str;
    /// Why it is measured, not judged (every child-process subject is).
    const MEASURED_BECAUSE: &'static str =
        "measured, not judged: a child-process subject (docs/subject-protocol.md)";
    /// The adapter's command line, or why it cannot be found here.
    ///
    /// # Errors
    /// What is missing (the interpreter, the script), and how to install it.
    fn command() -> Result<AdapterCommand, String>;
}

/// The subject run by adapter `A` as a child process.
#[derive(Debug)]
pub struct ProcessSubject<A> {
    robot: ProcessRobot,
    adapter: PhantomData<fn() -> A>,
}

impl<A> Clone for ProcessSubject<A> {
    fn clone(&self) -> Self {
        Self {
            robot: self.robot.clone(),
            adapter: PhantomData,
        }
    }
}

impl<A> ProcessSubject<A> {
    /// The robot behind the protocol.
    #[must_use]
    pub fn robot(&self) -> &ProcessRobot {
        &self.robot
    }
}

impl<A: Adapter> DrawnSubject for ProcessSubject<A> {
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

impl<A: Adapter> Subject for ProcessSubject<A> {
    const NAME: &'static str = A::NAME;
    const ENGINE_BOUNCE: EngineBounce = EngineBounce::Exact;
    const ENGINE_BOUNCE_BY: &'static str = A::ENGINE_BOUNCE_BY;
    const MEASURED_BECAUSE: &'static str = A::MEASURED_BECAUSE;

    fn build(spec: &BuildSpec<'_>) -> Result<Self, SimError> {
        let command = A::command().map_err(SimError::Process)?;
        let robot = ProcessRobot::build(
            spec.robot,
            spec.settings,
            spec.placement,
            spec.bumper_offset_m,
            spec.options,
            &command,
        )?;
        Ok(Self {
            robot,
            adapter: PhantomData,
        })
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
    fn precision(&self) -> caster_subject::Precision {
        self.robot.hello().precision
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
        EngineReport::of(&self.robot.process_record())
    }
}

/// Whether the child-process subject `A` can run here: its handshake
/// (engine and version), or why not. Found once per process.
///
/// # Errors
/// Why the adapter cannot be started or greeted.
pub fn availability_of<A: Adapter>(
    cell: &'static OnceLock<Result<String, String>>,
) -> Result<String, String> {
    cell.get_or_init(|| {
        let command = A::command()?;
        let conn = Connection::start(&command).map_err(|e| e.to_string())?;
        let h = conn.hello().clone();
        crate::pool::give_back(conn);
        Ok(format!("{} {}", h.engine, h.version))
    })
    .clone()
}
