//! The engine boundary: what a scene run needs from a simulated robot.
//!
//! The run drives a [`Subject`] (build, place at rest or settle, place the
//! wall, set it rolling, step, read state and contact impulses) and never names an
//! engine. The Rapier robot of `caster-sim` is two subjects: one multibody
//! ([`RapierMultibody`]) and seven bodies on impulse joints
//! ([`RapierImpulseJoints`]); the robot exported as URDF and loaded into
//! Rapier's f32 build is a third ([`RapierUrdfF32`], `caster-sim-f32`).
//! Another engine is another implementation of the trait, not a branch in
//! the run; [`with_subject`] is where a name becomes a type. The state it reports ([`SimState`],
//! [`PairImpulse`]) is the engine's own measurement: nothing here computes
//! it from the model.

use caster_model::RobotParams;
use caster_sim::ColliderHandle;
use caster_sim::{
    CombineRule, EngineSettings, Joints, PairImpulse, Placement, Pose, RestRecord, SimError,
    SimRobot, SimState, WallMaterial, WheelShape,
};
use caster_sim_f32::UrdfRobot;

use crate::report::EngineReport;

/// What a subject needs to be built: the robot, its pose and steering, the
/// bumper's offset from `C`, and the engine settings in force while it comes to rest.
#[derive(Debug, Clone, Copy)]
pub struct BuildSpec<'a> {
    /// Robot parameters.
    pub robot: &'a RobotParams,
    /// Engine settings (the settling step's).
    pub settings: &'a EngineSettings,
    /// Pose and steering angles at rest.
    pub placement: &'a Placement,
    /// Bumper centre offset from `C`, body frame (m).
    pub bumper_offset_m: [f64; 2],
    /// MuJoCo's own settings (read by the `mujoco` subject only).
    pub mujoco: &'a caster_mujoco::MujocoSettings,
}

/// What a subject's own bounce (`restitution_mode = "engine"`) is judged
/// against.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EngineBounce {
    /// Rapier's end-of-step restitution pass, which re-solves the bouncing
    /// contact with the wheels free to slide: judged against the two-mass
    /// explanation, its twist not judged
    /// (`docs/upstream/rapier-restitution-pass-sliding-mass.md`).
    TwoMass,
    /// A bounce that claims the coefficient it was given: judged as the
    /// harness's bounce is, against the exact (or spatial) model, twist,
    /// momentum and effective restitution included.
    Exact,
}

/// A simulated robot the scene run can drive. Reads must not change the
/// simulation: a run that reads more often gives the same report.
pub trait Subject: Clone + Send + Sync + Sized {
    /// The subject's name in reports and JUnit files (`rapier-multibody`).
    const NAME: &'static str;
    /// What its own bounce is judged against.
    const ENGINE_BOUNCE: EngineBounce = EngineBounce::TwoMass;
    /// Who bounces in engine mode, said plainly in every report.
    const ENGINE_BOUNCE_BY: &'static str = "the engine (Rapier's restitution)";

    /// Build the robot at rest, as `spec` says.
    ///
    /// # Errors
    /// The engine refused the robot or the settings.
    fn build(spec: &BuildSpec<'_>) -> Result<Self, SimError>;
    /// Advance one time step.
    ///
    /// # Errors
    /// The engine diverged (a non-finite state).
    fn step(&mut self) -> Result<(), SimError>;
    /// Put the robot, built touching the ground, into the engine's resting
    /// state on its wheels (pose, contact impulses for the next step's warm
    /// start, every velocity zero), without advancing the clock.
    ///
    /// # Errors
    /// The robot cannot rest where it stands, or the engine diverged.
    fn place_at_rest(&mut self) -> Result<RestRecord, SimError>;
    /// Stop every body (velocities to zero), keeping the pose.
    fn stop(&mut self);
    /// Change the time step.
    ///
    /// # Errors
    /// A time step the engine cannot use.
    fn set_dt(&mut self, dt_s: f64) -> Result<(), SimError>;
    /// Simulated time since the robot was built (s).
    fn time_s(&self) -> f64;
    /// Pose, twist and joint rates, as the engine holds them.
    fn state(&self) -> SimState;
    /// Kinetic energy of every body (J).
    fn kinetic_energy_j(&self) -> f64;
    /// Each wheel's contact-point slip velocity on the ground (m/s).
    fn wheel_slip_m_per_s(&self) -> [[f64; 2]; 3];
    /// The bumper's radius (m).
    fn bumper_radius_m(&self) -> f64;
    /// The bumper's restitution and how it combines with the wall's.
    fn set_bumper_restitution(&mut self, restitution: f64, combine: CombineRule);
    /// Put a wall (a half-space) through `point_m` with inward normal `normal_in_world`.
    fn add_wall(&mut self, point_m: [f64; 2], normal_in_world: [f64; 2], material: &WallMaterial);
    /// The impulse between bumper and wall in the last step (zero without a wall).
    fn wall_impulse(&self) -> PairImpulse;
    /// Set the platform rolling with this twist, every joint rate consistent
    /// with rolling.
    fn set_twist(&mut self, twist_in_body: &[f64; 3]);
    /// Apply an impulse to the platform at a point in the next step.
    fn push_platform(&mut self, impulse_in_world: [f64; 3], point_in_world: [f64; 3]);
    /// Every engine setting in force, for the report.
    fn engine_record(&self) -> EngineReport;
}

/// A subject observers can draw (the viewer records every Rapier subject
/// alike): its robot, its bodies' poses and its wheels' ground impulses.
pub trait DrawnSubject: Subject {
    /// The robot parameters it was built from.
    fn params(&self) -> &RobotParams;
    /// Its wheels' collision shape.
    fn wheel_shape(&self) -> WheelShape;
    /// World poses `(platform, [link; 3], [wheel; 3])`.
    fn body_poses(&self) -> (Pose, [Pose; 3], [Pose; 3]);
    /// The step's impulses between each wheel and the ground.
    fn wheel_ground_impulses(&self) -> [PairImpulse; 3];
}

/// A Rapier subject of `caster-sim`: the robot with the joints of its
/// formulation, and the wall it hits. Both Rapier subjects are this macro:
/// the same bodies, colliders and reads, only [`Joints`] differs.
macro_rules! rapier_subject {
    ($(#[$doc:meta])* $name:ident, $label:literal, $joints:expr) => {
        $(#[$doc])*
        #[derive(Debug, Clone)]
        pub struct $name {
            robot: SimRobot,
            wall: Option<ColliderHandle>,
        }

        impl $name {
            /// The engine's robot, for observers that draw it.
            #[must_use]
            pub fn robot(&self) -> &SimRobot {
                &self.robot
            }
        }

        impl DrawnSubject for $name {
            fn params(&self) -> &RobotParams {
                self.robot.params()
            }
            fn wheel_shape(&self) -> WheelShape {
                self.robot.settings().wheel_shape
            }
            fn body_poses(&self) -> (Pose, [Pose; 3], [Pose; 3]) {
                self.robot.body_poses()
            }
            fn wheel_ground_impulses(&self) -> [PairImpulse; 3] {
                self.robot
                    .wheel_colliders
                    .map(|c| self.robot.pair_impulse(c, self.robot.ground))
            }
        }

        impl Subject for $name {
            const NAME: &'static str = $label;

            fn build(spec: &BuildSpec<'_>) -> Result<Self, SimError> {
                let robot = SimRobot::build(
                    spec.robot,
                    spec.settings,
                    spec.placement,
                    spec.bumper_offset_m,
                    $joints,
                )?;
                Ok(Self { robot, wall: None })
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
            fn add_wall(
                &mut self,
                point_m: [f64; 2],
                normal_in_world: [f64; 2],
                material: &WallMaterial,
            ) {
                self.wall = Some(self.robot.add_wall(point_m, normal_in_world, material));
            }
            fn wall_impulse(&self) -> PairImpulse {
                self.wall.map_or_else(PairImpulse::default, |wall| {
                    self.robot.pair_impulse(self.robot.bumper, wall)
                })
            }
            fn set_twist(&mut self, twist_in_body: &[f64; 3]) {
                self.robot.set_twist(twist_in_body);
            }
            fn push_platform(&mut self, impulse_in_world: [f64; 3], point_in_world: [f64; 3]) {
                self.robot.push_platform(impulse_in_world, point_in_world);
            }
            fn engine_record(&self) -> EngineReport {
                EngineReport::Rapier(self.robot.engine_record())
            }
        }
    };
}

rapier_subject!(
    /// The `rapier3d-f64` multibody of `caster-sim`, with the wall it hits.
    RapierMultibody,
    "rapier-multibody",
    Joints::Multibody
);

rapier_subject!(
    /// The same seven bodies and colliders as free `rapier3d-f64` rigid
    /// bodies joined by impulse joints (revolute steering and wheel joints,
    /// the held root likewise), with the wall it hits.
    RapierImpulseJoints,
    "rapier-impulse-joints",
    Joints::Impulse
);

/// The robot exported as URDF and loaded by `rapier3d-urdf` into Rapier's
/// f32 build as a multibody (`caster-sim-f32`), with the wall it hits.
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
    fn wheel_ground_impulses(&self) -> [PairImpulse; 3] {
        self.robot.wheel_ground_impulses()
    }
}

impl Subject for RapierUrdfF32 {
    const NAME: &'static str = "rapier-urdf-f32";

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
    fn wall_impulse(&self) -> PairImpulse {
        self.robot.wall_impulse()
    }
    fn set_twist(&mut self, twist_in_body: &[f64; 3]) {
        self.robot.set_twist(twist_in_body);
    }
    fn push_platform(&mut self, impulse_in_world: [f64; 3], point_in_world: [f64; 3]) {
        self.robot.push_platform(impulse_in_world, point_in_world);
    }
    fn engine_record(&self) -> EngineReport {
        EngineReport::Rapier(self.robot.engine_record())
    }
}

/// The name of the MuJoCo subject (`crate::Mujoco` when built with the
/// cargo feature `mujoco`); known whether or not it is built, so that
/// its snapshots and scene choices are recognised everywhere.
pub const MUJOCO_NAME: &str = "mujoco";

/// Every subject the harness knows, built or not, available or not.
pub const KNOWN_SUBJECTS: [&str; 5] = [
    RapierMultibody::NAME,
    RapierImpulseJoints::NAME,
    RapierUrdfF32::NAME,
    MUJOCO_NAME,
    crate::process::BULLET_NAME,
];

/// The names of every in-process subject that is built, in the order runs use.
#[cfg(not(feature = "mujoco"))]
pub const SUBJECTS: [&str; 3] = [
    RapierMultibody::NAME,
    RapierImpulseJoints::NAME,
    RapierUrdfF32::NAME,
];

/// The names of every in-process subject that is built, in the order runs use.
#[cfg(feature = "mujoco")]
pub const SUBJECTS: [&str; 4] = [
    RapierMultibody::NAME,
    RapierImpulseJoints::NAME,
    RapierUrdfF32::NAME,
    MUJOCO_NAME,
];

/// The child-process subjects the harness knows (available or not).
pub const PROCESS_SUBJECTS: [&str; 1] = [crate::process::BULLET_NAME];

/// Every subject that can run here, in the order runs use: the built
/// in-process ones ([`SUBJECTS`]), then each child-process subject whose
/// adapter answered its handshake ([`crate::process::availability`],
/// found once per process).
#[must_use]
pub fn subjects() -> Vec<&'static str> {
    let mut out = SUBJECTS.to_vec();
    out.extend(
        PROCESS_SUBJECTS
            .iter()
            .filter(|s| matches!(crate::process::availability(s), Some(Ok(_)))),
    );
    out
}

/// One subject as `caster validate --subject list` prints it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SubjectInfo {
    /// Its name.
    pub name: &'static str,
    /// Its engine and version (`rapier 0.36.1`, `pybullet 3.2.7`).
    pub engine: String,
    /// Whether its verdicts decide the exit status.
    pub judged: bool,
    /// `Ok(how it runs)` or `Err(why it cannot run here)`.
    pub available: Result<String, String>,
}

/// Every subject the harness knows, with its engine, whether it is judged
/// and whether it can run here.
#[must_use]
pub fn subject_list() -> Vec<SubjectInfo> {
    KNOWN_SUBJECTS
        .iter()
        .map(|&name| {
            let rapier = format!("rapier {}", caster_sim::RAPIER_VERSION);
            let (engine, available) = match name {
                MUJOCO_NAME => (
                    format!("mujoco {}", caster_mujoco::MUJOCO_VERSION),
                    if SUBJECTS.contains(&MUJOCO_NAME) {
                        Ok("in process (cargo feature `mujoco`)".to_owned())
                    } else {
                        Err("not built: build with `--features mujoco` after `scripts/install-mujoco.sh`".to_owned())
                    },
                ),
                _ if PROCESS_SUBJECTS.contains(&name) => match crate::process::availability(name) {
                    Some(Ok(engine)) => (engine, Ok("child process (docs/subject-protocol.md)".to_owned())),
                    Some(Err(why)) => (format!("pybullet {}", crate::process::PYBULLET_VERSION), Err(why)),
                    None => (String::new(), Err("unknown".to_owned())),
                },
                RapierUrdfF32::NAME => (format!("{rapier} (f32, from the URDF)"), Ok("in process".to_owned())),
                _ => (format!("{rapier} (f64)"), Ok("in process".to_owned())),
            };
            SubjectInfo {
                name,
                engine,
                judged: is_judged(name),
                available,
            }
        })
        .collect()
}

/// Something to do with one subject's type: [`with_subject`] calls `run`
/// with the type a subject's name stands for, so that code which runs any
/// subject names them in one place.
pub trait ForSubject {
    /// What it gives.
    type Out;
    /// Do it with subject `S`.
    fn run<S: DrawnSubject + 'static>(self) -> Self::Out;
}

/// Call `f` with the subject named `name` (one of [`subjects`]; any other
/// name is the multibody, the judged subject).
pub fn with_subject<F: ForSubject>(name: &str, f: F) -> F::Out {
    #[cfg(feature = "mujoco")]
    if name == MUJOCO_NAME {
        return f.run::<crate::mujoco::Mujoco>();
    }
    if name == crate::process::BULLET_NAME {
        return f.run::<crate::process::Bullet>();
    }
    if name == RapierImpulseJoints::NAME {
        f.run::<RapierImpulseJoints>()
    } else if name == RapierUrdfF32::NAME {
        f.run::<RapierUrdfF32>()
    } else {
        f.run::<RapierMultibody>()
    }
}

/// What the subject named `name` has its own bounce judged against
/// ([`Subject::ENGINE_BOUNCE`]; any other name is the multibody's).
#[must_use]
pub fn engine_bounce_of(name: &str) -> EngineBounce {
    /// The constant of the subject [`with_subject`] picks.
    struct BounceOf;
    impl ForSubject for BounceOf {
        type Out = EngineBounce;
        fn run<S: DrawnSubject + 'static>(self) -> EngineBounce {
            S::ENGINE_BOUNCE
        }
    }
    with_subject(name, BounceOf)
}

/// Whether a subject's verdicts decide `caster validate`'s exit status.
/// A measured subject runs every scene, is snapshotted, summarized and
/// reported scene by scene with its failures, but a failure is its
/// measured gap, not a broken build (`docs/engines.md` gives the cause).
#[must_use]
pub fn is_judged(subject: &str) -> bool {
    subject == RapierMultibody::NAME
}

/// Why a measured subject is not judged, for reports.
#[must_use]
pub fn measured_because(subject: &str) -> Option<&'static str> {
    match subject {
        RapierImpulseJoints::NAME => Some(
            "measured, not judged: Rapier's impulse joints do not converge through the 0.05 kg steering link in a one-step impact (the wheels slide; the error moves from -20 % to +3 % with the solver's iterations; docs/engines.md)",
        ),
        MUJOCO_NAME => Some(
            "measured, not judged: MuJoCo's contacts are soft and it has no coefficient of restitution (the bounce is a spring-damper whose damping ratio is mapped from e); docs/engines.md gives its gaps and their causes",
        ),
        crate::process::BULLET_NAME => Some(
            "measured, not judged: Bullet runs as a child process (PyBullet 3.2.7); its rigid contacts are solved with position correction and a velocity-threshold restitution, and its gaps and their causes are in docs/engines.md",
        ),
        RapierUrdfF32::NAME => Some(
            "measured, not judged: within every target on the shipped scenes (docs/engines.md), but only with its inertia re-set from the file after loading (rapier3d-urdf permutes the steering link's principal axes: docs/upstream/parry-small-inertia-eigenvectors.md); the run's verdict stays the multibody's",
        ),
        _ => None,
    }
}
