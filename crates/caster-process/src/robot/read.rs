//! Reading the adapter's robot as `caster-sim` reads its own: the state
//! from the platform's frame and the joint rates ([`SimState::from_reads`]),
//! slip from the wheels' velocities at their lowest point, poses for
//! drawing, and the impulses as the adapter reported them.

use caster_model::kinematics::CHAINS;
use caster_sim::{PairImpulse, Pose, Rotation, SimState, StateReads};
use nalgebra::{Quaternion, UnitQuaternion, Vector3};

use super::ProcessRobot;
use crate::wire::{BodyReading, Readings};

impl ProcessRobot {
    pub(super) fn body(&self, k: usize) -> Option<&BodyReading> {
        self.readings.bodies.get(k)
    }

    pub(super) fn rotation(&self, k: usize) -> UnitQuaternion<f64> {
        let [x, y, z, w] = self
            .body(k)
            .map_or([0.0, 0.0, 0.0, 1.0], |b| b.orientation_xyzw);
        UnitQuaternion::from_quaternion(Quaternion::new(w, x, y, z))
    }

    /// Platform heading `β` (rad): the body x axis's direction in the plane.
    #[must_use]
    pub fn heading_rad(&self) -> f64 {
        let x = self.rotation(0) * Vector3::x();
        x.y.atan2(x.x)
    }

    /// Steering angles `φ` (rad): the value at build plus the joint's position.
    #[must_use]
    pub fn phi_rad(&self) -> [f64; CHAINS] {
        std::array::from_fn(|i| {
            self.phi0_rad[i]
                + self
                    .readings
                    .steering_rad
                    .get(i)
                    .copied()
                    .unwrap_or(f64::NAN)
        })
    }

    /// The 12 generalized velocities in the spatial model's coordinates.
    #[must_use]
    pub fn spatial_velocity(&self) -> [f64; 12] {
        let Some(p) = self.body(0) else {
            return [f64::NAN; 12];
        };
        let r = self.rotation(0).inverse();
        let v = r * Vector3::from(p.velocity_m_per_s);
        let w = r * Vector3::from(p.angular_velocity_rad_per_s);
        let r = &self.readings;
        let at = |v: &[f64], i: usize| v.get(i).copied().unwrap_or(f64::NAN);
        std::array::from_fn(|k| match k {
            0..3 => v[k],
            3..6 => w[k - 3],
            6..9 => at(&r.steering_rate_rad_per_s, k - 6),
            _ => at(&r.wheel_rate_rad_per_s, k - 9),
        })
    }

    /// The state, as `caster_sim::SimRobot::state` reads it.
    #[must_use]
    pub fn state(&self) -> SimState {
        let p = self.body(0).copied().unwrap_or(BodyReading {
            position_m: [f64::NAN; 3],
            orientation_xyzw: [0.0, 0.0, 0.0, 1.0],
            velocity_m_per_s: [f64::NAN; 3],
            angular_velocity_rad_per_s: [f64::NAN; 3],
        });
        SimState::from_reads(&StateReads {
            time_s: self.readings.time_s,
            position_m: p.position_m,
            heading_rad: self.heading_rad(),
            velocity_of_c_in_world: p.velocity_m_per_s,
            angular_velocity_in_world: p.angular_velocity_rad_per_s,
            phi_rad: self.phi_rad(),
            spatial_velocity: self.spatial_velocity(),
        })
    }

    /// Kinetic energy, from the engine's own masses (J).
    #[must_use]
    pub fn kinetic_energy_j(&self) -> f64 {
        self.readings.kinetic_energy_j
    }

    /// Horizontal slip velocity of each wheel's lowest material point (m/s).
    #[must_use]
    pub fn wheel_slip_m_per_s(&self) -> [[f64; 2]; CHAINS] {
        std::array::from_fn(|i| {
            self.body(1 + CHAINS + i).map_or([f64::NAN; 2], |b| {
                let w = Vector3::from(b.angular_velocity_rad_per_s);
                let v = Vector3::from(b.velocity_m_per_s)
                    + w.cross(&Vector3::new(0.0, 0.0, -self.params.r_m));
                [v.x, v.y]
            })
        })
    }

    /// The last step's impulses between the bumper and wall `wall` (0, 1
    /// in the order added; zero for a wall not added).
    #[must_use]
    pub fn wall_impulse(&self, wall: usize) -> PairImpulse {
        self.readings
            .walls
            .get(wall)
            .map_or_else(PairImpulse::default, |&w| w.into())
    }

    /// The last step's impulses between each wheel and the ground.
    #[must_use]
    pub fn wheel_ground_impulses(&self) -> [PairImpulse; CHAINS] {
        std::array::from_fn(|i| {
            self.readings
                .wheels
                .get(i)
                .copied()
                .unwrap_or_default()
                .into()
        })
    }

    /// World poses `(platform, [link; 3], [wheel; 3])`.
    #[must_use]
    pub fn body_poses(&self) -> (Pose, [Pose; CHAINS], [Pose; CHAINS]) {
        let pose = |k: usize| {
            self.body(k).map_or(Pose::IDENTITY, |b| {
                let [x, y, z, w] = b.orientation_xyzw;
                Pose::from_parts(b.position_m.into(), Rotation::from_xyzw(x, y, z, w))
            })
        };
        (
            pose(0),
            std::array::from_fn(|i| pose(1 + i)),
            std::array::from_fn(|i| pose(1 + CHAINS + i)),
        )
    }
}

/// Whether every number of a reading is finite.
#[must_use]
pub fn readings_finite(r: &Readings) -> bool {
    let bodies = r.bodies.iter().all(|b| {
        b.position_m
            .iter()
            .chain(&b.orientation_xyzw)
            .chain(&b.velocity_m_per_s)
            .chain(&b.angular_velocity_rad_per_s)
            .all(|x| x.is_finite())
    });
    let joints = r
        .steering_rad
        .iter()
        .chain(&r.steering_rate_rad_per_s)
        .chain(&r.wheel_rate_rad_per_s)
        .all(|x| x.is_finite());
    bodies && joints && r.time_s.is_finite() && r.kinetic_energy_j.is_finite()
}
