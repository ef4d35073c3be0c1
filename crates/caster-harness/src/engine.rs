//! The engine boundary: what a scene run needs from a simulated robot.
//!
//! The run drives a [`Subject`] (build, place at rest or settle, place the
//! wall, set it rolling, step, read state and contact impulses) and never names an
//! engine. The Rapier robot of `caster-sim` is two subjects: one multibody
//! ([`RapierMultibody`]) and seven bodies on impulse joints
//! ([`RapierImpulseJoints`]); the robot exported as URDF and loaded into
//! Rapier's f32 build is a third ([`RapierUrdfF32`], `caster-sim-f32`).
//! Another engine is another implementation of the trait, not a branch in
//! the run; [`crate::with_subject`] is where a name becomes a type. The state it reports ([`SimState`],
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
