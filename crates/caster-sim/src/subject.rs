//! The Rapier robot as two subjects of the engine boundary
//! ([`caster_subject::Subject`]): one multibody ([`RapierMultibody`], the
//! judged subject) and seven bodies on impulse joints
//! ([`RapierImpulseJoints`]). Both are one macro: the same bodies,
//! colliders and reads, only [`Joints`] differs.

use caster_model::RobotParams;
use caster_subject::{
    BuildSpec, CombineRule, DrawnSubject, EngineReport, Joints, PairImpulse, Pose, RestRecord,
    SettingsRecord, SimError, SimState, Subject, WallMaterial, WheelShape,
};
use rapier3d_f64::prelude::ColliderHandle;

use crate::robot::{EngineRecord, SimRobot};

/// The keys of a Rapier subject's engine record its headline shows.
pub const HEADLINE_KEYS: &[&str] = &["rapier", "float"];

impl SettingsRecord for EngineRecord {
    fn headline(&self) -> String {
        format!("rapier: {} ({})", self.rapier, self.float)
    }
    fn headline_keys(&self) -> &'static [&'static str] {
        HEADLINE_KEYS
    }
    fn root(&self) -> caster_subject::RootMode {
        self.settings.root
    }
}

/// A Rapier subject: the robot with the joints of its
/// formulation, and the walls it hits. Both Rapier subjects are this macro:
/// the same bodies, colliders and reads, only [`Joints`] differs.
macro_rules! rapier_subject {
    ($(#[$doc:meta])* $name:ident, $label:literal, $joints:expr, $judged:expr, $because:expr) => {
        $(#[$doc])*
        #[derive(Debug, Clone)]
        pub struct $name {
            robot: SimRobot,
            walls: Vec<ColliderHandle>,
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
        }

        impl Subject for $name {
            const NAME: &'static str = $label;
            const JUDGED: bool = $judged;
            const MEASURED_BECAUSE: &'static str = $because;

            fn build(spec: &BuildSpec<'_>) -> Result<Self, SimError> {
                let robot = SimRobot::build(
                    spec.robot,
                    spec.settings,
                    spec.placement,
                    spec.bumper_offset_m,
                    $joints,
                )?;
                Ok(Self {
                    robot,
                    walls: Vec::new(),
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
            fn set_bumper_restitution(&mut self, restitution: f64, combine: CombineRule) {
                self.robot.set_bumper_restitution(restitution, combine);
            }
            fn add_wall(
                &mut self,
                point_m: [f64; 2],
                normal_in_world: [f64; 2],
                material: &WallMaterial,
            ) {
                let wall = self.robot.add_wall(point_m, normal_in_world, material);
                self.walls.push(wall);
            }
            fn wall_impulse(&self, wall: usize) -> PairImpulse {
                self.walls
                    .get(wall)
                    .map_or_else(PairImpulse::default, |&wall| {
                        self.robot.pair_impulse(self.robot.bumper, wall)
                    })
            }
            fn wheel_ground_impulses(&self) -> [PairImpulse; 3] {
                self.robot
                    .wheel_colliders
                    .map(|c| self.robot.pair_impulse(c, self.robot.ground))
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
    };
}

rapier_subject!(
    /// The `rapier3d-f64` multibody of `caster-sim`, with the wall it hits:
    /// the judged subject.
    RapierMultibody,
    "rapier-multibody",
    Joints::Multibody,
    true,
    ""
);

rapier_subject!(
    /// The same seven bodies and colliders as free `rapier3d-f64` rigid
    /// bodies joined by impulse joints (revolute steering and wheel joints,
    /// the held root likewise), with the wall it hits.
    RapierImpulseJoints,
    "rapier-impulse-joints",
    Joints::Impulse,
    false,
    "measured, not judged: Rapier's impulse joints do not converge through the 0.05 kg steering link in a one-step impact (the wheels slide; the error moves from -20 % to +3 % with the solver's iterations; docs/engines.md)"
);
