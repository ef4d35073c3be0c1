//! Reading the loaded robot back, as `caster-sim` reads its own: the state
//! from the multibody's generalized velocities, body velocities from its
//! body Jacobians, energy from its stored mass properties, impulses from
//! the solver's manifolds; f32 numbers become f64 here.

use caster_model::kinematics::CHAINS;
use caster_sim::{PairImpulse, SimState, StateReads};
use rapier3d::prelude::*;
use rapier3d::utils::OrthonormalBasis;

use crate::{RootMode, UrdfRobot, out3, v3};

impl UrdfRobot {
    /// The generalized velocities as f64.
    fn gv(&self) -> Vec<f64> {
        self.multibody()
            .generalized_velocity()
            .iter()
            .map(|&x| f64::from(x))
            .collect()
    }

    /// World pose of a body, from the multibody's forward kinematics.
    pub(crate) fn body_pose(&self, body: RigidBodyHandle) -> Pose {
        let id = self.link_id(body).expect("robot body is in the multibody");
        *self
            .multibody()
            .link(id)
            .expect("link exists")
            .local_to_world()
    }

    /// World poses `(platform, [link; 3], [wheel; 3])` as f64 poses: the
    /// URDF link frames (on the steering axis for a link, at the wheel
    /// centre for a wheel).
    #[must_use]
    pub fn body_poses(
        &self,
    ) -> (
        caster_sim::Pose,
        [caster_sim::Pose; CHAINS],
        [caster_sim::Pose; CHAINS],
    ) {
        let f = |h: RigidBodyHandle| to_f64(&self.body_pose(h));
        (f(self.platform), self.links.map(f), self.wheels.map(f))
    }

    /// The platform's centre of mass from `C`, world frame.
    fn platform_com_from_c_world(&self) -> [f64; 3] {
        let r = self.body_pose(self.platform).rotation;
        out3(r * v3(0.0, 0.0, self.params.platform_com_offset_m()))
    }

    /// The velocity of `C` and the platform's angular velocity (world), from
    /// the generalized velocities (a free root's linear DoFs are its centre
    /// of mass's).
    fn platform_velocity_world(&self) -> ([f64; 3], [f64; 3]) {
        let gv = self.gv();
        let p = self.dofs.platform;
        if self.settings.root == RootMode::HeldLevel {
            return ([gv[p], gv[p + 1], gv[p + 2]], [0.0, 0.0, gv[p + 3]]);
        }
        let w = [gv[p + 3], gv[p + 4], gv[p + 5]];
        let c = self.platform_com_from_c_world();
        let w_x_c = cross(w, c);
        (
            [gv[p] - w_x_c[0], gv[p + 1] - w_x_c[1], gv[p + 2] - w_x_c[2]],
            w,
        )
    }

    /// Platform heading `β` (rad).
    #[must_use]
    pub fn heading_rad(&self) -> f64 {
        let x = out3(self.body_pose(self.platform).rotation * Vector::X);
        x[1].atan2(x[0])
    }

    /// Steering angles `φ` (rad): the value at build plus the steering
    /// joint's coordinate.
    #[must_use]
    pub fn phi_rad(&self) -> [f64; CHAINS] {
        let mb = self.multibody();
        std::array::from_fn(|i| {
            let id = self.link_id(self.links[i]).expect("link in multibody");
            self.phi0_rad[i] + f64::from(mb.link(id).expect("link exists").joint().coords()[3])
        })
    }

    /// The 12 generalized velocities in the spatial model's coordinates
    /// (platform body frame, then steering rates and spins).
    #[must_use]
    pub fn spatial_velocity(&self) -> [f64; 12] {
        let gv = self.gv();
        let (v, w) = self.platform_velocity_world();
        let to_body = self.body_pose(self.platform).rotation.inverse();
        let (v, w) = (
            out3(to_body * v3(v[0], v[1], v[2])),
            out3(to_body * v3(w[0], w[1], w[2])),
        );
        let mut nu = [
            v[0], v[1], v[2], w[0], w[1], w[2], 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
        ];
        for i in 0..CHAINS {
            nu[6 + i] = gv[self.dofs.steer[i]];
            nu[9 + i] = gv[self.dofs.spin[i]];
        }
        nu
    }

    /// The state, as `caster_sim::SimRobot::state` reads it.
    #[must_use]
    pub fn state(&self) -> SimState {
        let (v, w) = self.platform_velocity_world();
        SimState::from_reads(&StateReads {
            time_s: self.time_s,
            position_m: out3(self.body_pose(self.platform).translation),
            heading_rad: self.heading_rad(),
            velocity_of_c_in_world: v,
            angular_velocity_in_world: w,
            phi_rad: self.phi_rad(),
            spatial_velocity: self.spatial_velocity(),
        })
    }

    /// A body's velocity (of its centre of mass) and angular velocity,
    /// world frame: its body Jacobian times the generalized velocities.
    fn body_velocity(&self, body: RigidBodyHandle) -> ([f64; 3], [f64; 3]) {
        let mb = self.multibody();
        let id = self.link_id(body).expect("robot body is in the multibody");
        let (jac, qdot) = (mb.body_jacobian(id), mb.generalized_velocity());
        let mut v = [0.0; 6];
        for (row, out) in v.iter_mut().enumerate() {
            for (col, q) in qdot.iter().enumerate() {
                *out += f64::from(jac[(row, col)]) * f64::from(*q);
            }
        }
        ([v[0], v[1], v[2]], [v[3], v[4], v[5]])
    }

    /// Kinetic energy of the seven bodies (J), from the engine's body
    /// velocities and stored mass properties.
    #[must_use]
    pub fn kinetic_energy_j(&self) -> f64 {
        self.bodies()
            .into_iter()
            .map(|h| {
                let rb = &self.world.bodies[h];
                let mp = &rb.mass_properties().local_mprops;
                let (v, w) = self.body_velocity(h);
                let frame = self.body_pose(h).rotation * mp.principal_inertia_local_frame;
                let w_local = out3(frame.inverse() * v3(w[0], w[1], w[2]));
                let i = out3(mp.principal_inertia());
                0.5 * f64::from(rb.mass()) * dot(v, v)
                    + 0.5
                        * (i[0] * w_local[0].powi(2)
                            + i[1] * w_local[1].powi(2)
                            + i[2] * w_local[2].powi(2))
            })
            .sum()
    }

    /// Horizontal slip velocity of each wheel's lowest material point (m/s).
    #[must_use]
    pub fn wheel_slip_m_per_s(&self) -> [[f64; 2]; CHAINS] {
        self.wheels.map(|h| {
            let (v, w) = self.body_velocity(h);
            let down = cross(w, [0.0, 0.0, -self.params.r_m]);
            [v[0] + down[0], v[1] + down[1]]
        })
    }

    /// The step's impulses between the bumper (all its parts) and wall
    /// `wall` (0, 1, … in the order added; zero before it exists or
    /// without contact).
    #[must_use]
    pub fn wall_impulse(&self, wall: usize) -> PairImpulse {
        self.walls
            .get(wall)
            .map_or_else(PairImpulse::default, |&wall| {
                self.bumper
                    .iter()
                    .map(|part| self.pair_impulse(*part, wall))
                    .sum()
            })
    }

    /// The step's impulses between each wheel and the ground.
    #[must_use]
    pub fn wheel_ground_impulses(&self) -> [PairImpulse; CHAINS] {
        self.wheel_colliders
            .map(|c| self.pair_impulse(c, self.ground))
    }

    /// The step's contact impulses between two colliders (zero if none), as
    /// `caster_sim::SimRobot::pair_impulse` reads them.
    fn pair_impulse(&self, first: ColliderHandle, second: ColliderHandle) -> PairImpulse {
        let Some(pair) = self.world.narrow_phase.contact_pair(first, second) else {
            return PairImpulse::default();
        };
        // The manifold normal points from collider1 to collider2; its
        // impulse pushes collider1 along −normal.
        let sign = if pair.collider1 == first { -1.0 } else { 1.0 };
        let mut out = PairImpulse::default();
        let first_is_1 = pair.collider1 == first;
        let pose = *self.world.colliders[first].position();
        let f64s = |v: Vector| nalgebra::Vector3::from(out3(v));
        let mut vec = nalgebra::Vector3::zeros();
        let mut tangential = nalgebra::Vector3::zeros();
        let mut moment = nalgebra::Vector3::zeros();
        for m in pair.solver_manifolds() {
            let sub = if first_is_1 {
                m.subshape_pos1()
            } else {
                m.subshape_pos2()
            };
            let n = f64s(m.data.normal);
            // Rapier's friction basis, as `caster_sim`'s `friction_basis`
            // (the same solver, in f32).
            let d = -m.data.normal;
            let t1 = d.orthonormal_vector();
            let (t1, t2) = (f64s(t1), f64s(d.cross(t1)));
            for pt in &m.points {
                let j = f64::from(pt.data.impulse);
                let ti = pt.data.tangent_impulse;
                let t = f64::from(ti.norm());
                if j != 0.0 || t != 0.0 {
                    out.points += 1;
                }
                out.normal_n_s += j;
                out.tangential_n_s += t;
                let (a, b) = (f64::from(ti.x), f64::from(ti.y));
                let local = if first_is_1 { pt.local_p1 } else { pt.local_p2 };
                let at = f64s(pose * sub.map_or(local, |s| *s * local));
                let normal = n * (sign * j);
                let friction = (t1 * a + t2 * b) * (-sign);
                vec += normal;
                tangential += friction;
                moment += at.cross(&(normal + friction));
            }
        }
        out.normal_on_first_in_world = vec.into();
        out.tangential_on_first_in_world = tangential.into();
        out.moment_on_first_about_origin_in_world = moment.into();
        out
    }
}

/// An f32 pose as the f64 pose the viewer draws.
fn to_f64(p: &Pose) -> caster_sim::Pose {
    let t = out3(p.translation);
    let r = p.rotation;
    caster_sim::Pose::from_parts(
        t.into(),
        caster_sim::Rotation::from_xyzw(r.x.into(), r.y.into(), r.z.into(), r.w.into()),
    )
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn dot(a: [f64; 3], b: [f64; 3]) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}
