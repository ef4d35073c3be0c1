//! Reading the MuJoCo robot back as `caster-sim` reads its own: the state
//! from MuJoCo's joint velocities, body velocities from its `cvel`
//! (`mj_objectVelocity`), energy from its mass matrix, impulses from its
//! contact forces times the step.

use caster_model::kinematics::CHAINS;
use caster_sim::{PairImpulse, Pose, Rotation, SimState, StateReads};
use mujoco_rs::prelude::*;

use super::{MujocoRobot, StepImpulses};
use caster_sim::RootMode;

impl MujocoRobot {
    /// World pose of a body's frame (the exported link frames).
    fn body_pose(&self, body: usize) -> Pose {
        let p = self.data.xpos()[body];
        let [w, x, y, z] = self.data.xquat()[body];
        Pose::from_parts(p.into(), Rotation::from_xyzw(x, y, z, w))
    }

    /// World poses `(platform, [link; 3], [wheel; 3])`.
    #[must_use]
    pub fn body_poses(&self) -> (Pose, [Pose; CHAINS], [Pose; CHAINS]) {
        let f = |b: usize| self.body_pose(b);
        (
            f(self.ids.platform),
            self.ids.links.map(f),
            self.ids.wheels.map(f),
        )
    }

    /// The platform's rotation matrix, row-major (`xmat`).
    fn platform_xmat(&self) -> [f64; 9] {
        self.data.xmat()[self.ids.platform]
    }

    /// Platform heading `β` (rad): the body x axis's direction in the plane.
    #[must_use]
    pub fn heading_rad(&self) -> f64 {
        let m = self.platform_xmat();
        m[3].atan2(m[0])
    }

    /// The velocity of `C` and the platform's angular velocity, world
    /// frame, from the joint velocities (a free joint's linear part is its
    /// body origin's, `C`; its angular part is in the body frame).
    fn platform_velocity_world(&self) -> ([f64; 3], [f64; 3]) {
        let q = self.data.qvel();
        let p = self.ids.platform_dof;
        if self.settings.root == RootMode::HeldLevel {
            return ([q[p], q[p + 1], q[p + 2]], [0.0, 0.0, q[p + 3]]);
        }
        let w_body = [q[p + 3], q[p + 4], q[p + 5]];
        (
            [q[p], q[p + 1], q[p + 2]],
            mat_vec(&self.platform_xmat(), w_body),
        )
    }

    /// Steering angles `φ` (rad): the value at build plus the joint's position.
    #[must_use]
    pub fn phi_rad(&self) -> [f64; CHAINS] {
        let q = self.data.qpos();
        std::array::from_fn(|i| self.phi0_rad[i] + q[self.ids.steer_qpos[i]])
    }

    /// The 12 generalized velocities in the spatial model's coordinates
    /// (platform body frame, then steering rates and spins).
    #[must_use]
    pub fn spatial_velocity(&self) -> [f64; 12] {
        let (v, w) = self.platform_velocity_world();
        let m = self.platform_xmat();
        let (v, w) = (mat_t_vec(&m, v), mat_t_vec(&m, w));
        let q = self.data.qvel();
        let mut nu = [0.0; 12];
        nu[..3].copy_from_slice(&v);
        nu[3..6].copy_from_slice(&w);
        for i in 0..CHAINS {
            nu[6 + i] = q[self.ids.steer_dof[i]];
            nu[9 + i] = q[self.ids.spin_dof[i]];
        }
        nu
    }

    /// The state, as `caster_sim::SimRobot::state` reads it.
    #[must_use]
    pub fn state(&self) -> SimState {
        let (v, w) = self.platform_velocity_world();
        SimState::from_reads(&StateReads {
            time_s: self.time_s,
            position_m: self.data.xpos()[self.ids.platform],
            heading_rad: self.heading_rad(),
            velocity_of_c_in_world: v,
            angular_velocity_in_world: w,
            phi_rad: self.phi_rad(),
            spatial_velocity: self.spatial_velocity(),
        })
    }

    /// Kinetic energy (J): `½ q̇ᵀ M q̇` with MuJoCo's mass matrix at the
    /// current positions.
    #[must_use]
    pub fn kinetic_energy_j(&self) -> f64 {
        let nv = self.data.qvel().len();
        let mut m = vec![0.0; nv * nv];
        if self.data.full_m(&mut m).is_err() {
            return f64::NAN;
        }
        let q = self.data.qvel();
        let mut e = 0.0;
        for r in 0..nv {
            for c in 0..nv {
                e += q[r] * m[r * nv + c] * q[c];
            }
        }
        0.5 * e
    }

    /// Horizontal slip velocity of each wheel's lowest material point (m/s):
    /// the wheel centre's velocity plus `ω × (0, 0, −r)`.
    #[must_use]
    pub fn wheel_slip_m_per_s(&self) -> [[f64; 2]; CHAINS] {
        self.ids.wheels.map(|b| {
            let v = self.data.object_velocity(MjtObjBase::mjOBJ_XBODY, b, false);
            let (w, lin) = ([v[0], v[1], v[2]], [v[3], v[4], v[5]]);
            let down = cross(w, [0.0, 0.0, -self.params.r_m]);
            [lin[0] + down[0], lin[1] + down[1]]
        })
    }

    /// The last step's impulses between the bumper and wall `wall` (0, 1
    /// in the order added; zero for a wall not added).
    #[must_use]
    pub fn wall_impulse(&self, wall: usize) -> PairImpulse {
        self.last.walls.get(wall).copied().unwrap_or_default()
    }

    /// The last step's impulses between each wheel and the ground.
    #[must_use]
    pub fn wheel_ground_impulses(&self) -> [PairImpulse; CHAINS] {
        self.last.wheels
    }

    /// The contact impulses of the step just solved (call between
    /// `mj_step2` and `mj_step1`): each contact's force (`mj_contactForce`,
    /// contact frame, normal first) times the time step.
    pub(super) fn step_impulses(&self) -> StepImpulses {
        let mut out = StepImpulses::default();
        let ncon = usize::try_from(self.data.ncon()).unwrap_or(0);
        for (k, c) in self.data.contact().iter().take(ncon).enumerate() {
            let Some((pair, sign)) = self.pair_of(c.geom1, c.geom2) else {
                continue;
            };
            let acc = match pair {
                Pair::Wall(k) => &mut out.walls[k],
                Pair::Wheel(i) => &mut out.wheels[i],
            };
            add_contact(
                acc,
                &self.data.contact_force(k),
                (&c.frame, &c.pos),
                sign,
                self.settings.dt_s,
            );
        }
        out
    }
}

/// A contact pair the subject reads.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Pair {
    /// Bumper and wall `k`.
    Wall(usize),
    /// Wheel `i` and the ground.
    Wheel(usize),
}

impl MujocoRobot {
    /// Which pair two geoms are, with the sign that turns the contact
    /// normal (from geom1 to geom2; the force on geom2 is along it) into
    /// the impulse on the pair's first member (bumper, wheel).
    fn pair_of(&self, geom1: i32, geom2: i32) -> Option<(Pair, f64)> {
        let ids = &self.ids;
        let (g1, g2) = (geom_id(geom1)?, geom_id(geom2)?);
        let sign = |first: usize, second: usize| {
            if (g1, g2) == (first, second) {
                Some(-1.0)
            } else if (g1, g2) == (second, first) {
                Some(1.0)
            } else {
                None
            }
        };
        for (k, &wall) in ids.wall_geoms.iter().enumerate() {
            if let Some(s) = self.bumper_geoms.iter().find_map(|&part| sign(part, wall)) {
                return Some((Pair::Wall(k), s));
            }
        }
        (0..CHAINS)
            .find_map(|i| sign(ids.wheel_geoms[i], ids.ground_geom).map(|s| (Pair::Wheel(i), s)))
    }
}

/// Add one contact's impulse over a step of `dt_s` to `acc`.
fn add_contact(
    acc: &mut PairImpulse,
    force: &[f64; 6],
    (frame, pos): (&[f64; 9], &[f64; 3]),
    sign: f64,
    dt_s: f64,
) {
    let jn = force[0] * dt_s;
    let jt = force[1].hypot(force[2]) * dt_s;
    if jn != 0.0 || jt != 0.0 {
        acc.points += 1;
    }
    acc.normal_n_s += jn;
    acc.tangential_n_s += jt;
    // The contact frame's rows: the normal, then the two tangents the
    // force's second and third components are along.
    let (t1, t2) = (force[1] * dt_s, force[2] * dt_s);
    let row = |r: usize| nalgebra::Vector3::new(frame[3 * r], frame[3 * r + 1], frame[3 * r + 2]);
    let n = row(0) * (sign * jn);
    let t = (row(1) * t1 + row(2) * t2) * sign;
    let add = |acc: &mut [f64; 3], v: nalgebra::Vector3<f64>| {
        for k in 0..3 {
            acc[k] += v[k];
        }
    };
    add(&mut acc.normal_on_first_in_world, n);
    add(&mut acc.tangential_on_first_in_world, t);
    // At the contact's position (midway between the surfaces).
    add(
        &mut acc.moment_on_first_about_origin_in_world,
        nalgebra::Vector3::from(*pos).cross(&(n + t)),
    );
}

fn geom_id(g: i32) -> Option<usize> {
    usize::try_from(g).ok()
}

/// `M v` for a row-major 3×3 `M`.
fn mat_vec(m: &[f64; 9], v: [f64; 3]) -> [f64; 3] {
    std::array::from_fn(|r| m[3 * r] * v[0] + m[3 * r + 1] * v[1] + m[3 * r + 2] * v[2])
}

/// `Mᵀ v` for a row-major 3×3 `M`.
fn mat_t_vec(m: &[f64; 9], v: [f64; 3]) -> [f64; 3] {
    std::array::from_fn(|c| m[c] * v[0] + m[3 + c] * v[1] + m[6 + c] * v[2])
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}
