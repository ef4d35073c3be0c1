//! Reading the robot's state back from the engine: generalized velocities,
//! body velocities, kinetic energy, wheel slip, contact impulses.

use super::*;

impl SimRobot {
    /// The velocity of `C` and the platform's angular velocity, world frame,
    /// from the multibody's generalized velocities: a held-level root's
    /// linear DoFs are its joint frame's, at `C`; a free root's are its
    /// centre of mass's (Rapier's root velocity), shifted back to `C`.
    pub(crate) fn platform_velocity_world(&self) -> (Vector, Vector) {
        if self.joints == Joints::Impulse {
            let (v_com, w) = self.body_velocity(self.platform);
            return (v_com - w.cross(self.platform_com_from_c_world()), w);
        }
        let (mb, _) = self.multibody();
        let gv = mb.generalized_velocity();
        let p = self.dofs.platform;
        if self.settings.root == RootMode::HeldLevel {
            (v3(gv[p], gv[p + 1], gv[p + 2]), v3(0.0, 0.0, gv[p + 3]))
        } else {
            let w = v3(gv[p + 3], gv[p + 4], gv[p + 5]);
            let v_com = v3(gv[p], gv[p + 1], gv[p + 2]);
            (v_com - w.cross(self.platform_com_from_c_world()), w)
        }
    }

    /// The platform's centre of mass from `C`, world frame.
    pub(crate) fn platform_com_from_c_world(&self) -> Vector {
        self.platform_pose().rotation * v3(0.0, 0.0, self.params.platform_com_offset_m())
    }

    /// The state, read from the multibody's generalized velocities.
    #[must_use]
    pub fn state(&self) -> SimState {
        let (v, w) = self.platform_velocity_world();
        SimState::from_reads(&StateReads {
            time_s: self.time_s,
            position_m: self.platform_pose().translation.into(),
            heading_rad: self.heading_rad(),
            velocity_of_c_in_world: v.into(),
            angular_velocity_in_world: w.into(),
            phi_rad: self.phi_rad(),
            spatial_velocity: self.spatial_velocity(),
        })
    }

    /// The 12 generalized velocities in the spatial model's coordinates
    /// (`caster_model::spatial`): the velocity of `C` and the platform's
    /// angular velocity in the platform's body frame, then the steering
    /// rates and the wheel spins, read from the multibody. With the root
    /// held level the angular velocity has only its yaw.
    #[must_use]
    pub fn spatial_velocity(&self) -> [f64; 12] {
        if self.joints == Joints::Impulse {
            return self.spatial_velocity_impulse();
        }
        let (mb, _) = self.multibody();
        let gv = mb.generalized_velocity();
        let (v_world, w_world) = self.platform_velocity_world();
        let to_body = self.platform_pose().rotation.inverse();
        let (v, w) = (to_body * v_world, to_body * w_world);
        let mut nu = [v.x, v.y, v.z, w.x, w.y, w.z, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        for i in 0..CHAINS {
            nu[6 + i] = gv[self.dofs.steer[i]];
            nu[9 + i] = gv[self.dofs.spin[i]];
        }
        nu
    }

    /// Linear (of the centre of mass) and angular velocity of a robot body,
    /// world frame, from the multibody's own body Jacobian and generalized
    /// velocities (never from the possibly stale `RigidBody` velocities);
    /// on impulse joints the rigid body's own, which are the state there.
    pub(crate) fn body_velocity(&self, body: RigidBodyHandle) -> (Vector, Vector) {
        if self.joints == Joints::Impulse {
            let rb = &self.world.bodies[body];
            return (rb.linvel(), rb.angvel());
        }
        let (mb, _) = self.multibody();
        let id = Self::link_id(&self.world.multibody_joints, body)
            .expect("robot body is in the multibody");
        // J·q̇ by hand into a fixed array: the harness reads velocities every
        // step, and a matrix-vector product would allocate its result.
        let (jac, qdot) = (mb.body_jacobian(id), mb.generalized_velocity());
        let mut v = [0.0; 6];
        for (row, out) in v.iter_mut().enumerate() {
            for (col, q) in qdot.iter().enumerate() {
                *out += jac[(row, col)] * q;
            }
        }
        (v3(v[0], v[1], v[2]), v3(v[3], v[4], v[5]))
    }

    /// Total kinetic energy of the seven bodies (J), from the engine's body
    /// velocities and its stored mass properties.
    #[must_use]
    pub fn kinetic_energy_j(&self) -> f64 {
        self.bodies()
            .into_iter()
            .map(|h| {
                let rb = &self.world.bodies[h];
                let mp = &rb.mass_properties().local_mprops;
                let (v, w) = self.body_velocity(h);
                let rot = self.body_pose(h).rotation * mp.principal_inertia_local_frame;
                let w_local = rot.inverse() * w;
                let i = mp.principal_inertia();
                0.5 * rb.mass() * v.length_squared()
                    + 0.5
                        * (i.x * w_local.x * w_local.x
                            + i.y * w_local.y * w_local.y
                            + i.z * w_local.z * w_local.z)
            })
            .sum()
    }

    /// Horizontal slip velocity of each wheel's ground contact point, world
    /// frame (m/s): the velocity of the wheel's material point directly below
    /// its centre, from the engine's body velocities.
    #[must_use]
    pub fn wheel_slip_m_per_s(&self) -> [[f64; 2]; CHAINS] {
        self.wheels.map(|h| {
            let (v, w) = self.body_velocity(h);
            let at_contact = v + w.cross(v3(0.0, 0.0, -self.params.r_m));
            [at_contact.x, at_contact.y]
        })
    }

    /// The step's contact impulses between two colliders (zero if none).
    #[must_use]
    pub fn pair_impulse(&self, first: ColliderHandle, second: ColliderHandle) -> PairImpulse {
        let Some(pair) = self.world.narrow_phase.contact_pair(first, second) else {
            return PairImpulse::default();
        };
        // The manifold normal points from the pair's collider1 towards collider2,
        // and its impulse pushes collider1 along −normal.
        let first_is_1 = pair.collider1 == first;
        let sign = if first_is_1 { -1.0 } else { 1.0 };
        let pose = *self.world.colliders[first].position();
        let mut out = PairImpulse::default();
        let mut vec = Vector::ZERO;
        let mut tangential = Vector::ZERO;
        let mut moment = Vector::ZERO;
        for m in compat::solver_manifolds(pair) {
            let [t1, t2] = friction_basis(m.data.normal);
            let sub = compat::subshape_pos(m, first_is_1);
            for pt in &m.points {
                // The contact point on the first collider, where its body is now.
                let local = if first_is_1 { pt.local_p1 } else { pt.local_p2 };
                let local = sub.map_or(local, |s| *s * local);
                let at = pose * local;
                let j = pt.data.impulse;
                let ti = pt.data.tangent_impulse;
                let t = ti.norm();
                if j != 0.0 || t != 0.0 {
                    out.points += 1;
                }
                out.normal_n_s += j;
                out.tangential_n_s += t;
                let normal = m.data.normal * (sign * j);
                let friction = (t1 * ti.x + t2 * ti.y) * (-sign);
                vec += normal;
                tangential += friction;
                moment += at.cross(normal + friction);
            }
        }
        out.normal_on_first_in_world = vec.into();
        out.tangential_on_first_in_world = tangential.into();
        out.moment_on_first_about_origin_in_world = moment.into();
        out
    }
}

/// Rapier's friction directions for a manifold with normal `normal` (from
/// collider1 to collider2): its solver builds them from the force direction
/// `d = −normal` as `t₁ = d.orthonormal_vector()`, `t₂ = d × t₁`
/// (`compute_tangent_contact_directions`, a basis fixed by the normal
/// alone), and a point's `tangent_impulse` is the impulse on collider1's
/// body along them. The impact's momentum residual checks the reading: a
/// wrong basis leaves the wheels' friction unbalanced.
pub(crate) fn friction_basis(normal: Vector) -> [Vector; 2] {
    use rapier3d_f64::utils::OrthonormalBasis;
    let d = -normal;
    let t1 = d.orthonormal_vector();
    [t1, d.cross(t1)]
}
