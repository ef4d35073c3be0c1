//! Driving the robot: twist, pushes, time step, torques, stepping, walls.

use super::*;

impl SimRobot {
    /// Set every DoF velocity for a platform twist (body frame) consistent
    /// with rolling without slipping at the current configuration (Eqs. 13–15):
    /// the first step is then not a transient. Vertical, roll and pitch rates
    /// are set to zero.
    pub fn set_twist(&mut self, twist_in_body: &[f64; 3]) {
        // caster-model's own vector type (its nalgebra: a Rapier release
        // may bring another, `adapters/rapier`).
        let u = caster_model::nalgebra::Vector3::from(*twist_in_body);
        let rates = caster_model::kinematics::chain_rates(&self.params, &self.phi_rad(), &u);
        let beta = self.heading_rad();
        let (s, c) = beta.sin_cos();
        if self.joints == Joints::Impulse {
            let v_c = v3(c * u.x - s * u.y, s * u.x + c * u.y, 0.0);
            let steer = std::array::from_fn(|i| rates[i][2]);
            let spin = std::array::from_fn(|i| rates[i][1]);
            self.set_body_velocities(v_c, v3(0.0, 0.0, u.z), steer, spin);
            return;
        }
        let held = self.settings.root == RootMode::HeldLevel;
        // A free root's linear DoFs are its centre of mass's velocity.
        let com_shift = if held {
            Vector::ZERO
        } else {
            v3(0.0, 0.0, u.z).cross(self.platform_com_from_c_world())
        };
        let v_world = [
            c * u.x - s * u.y + com_shift.x,
            s * u.x + c * u.y + com_shift.y,
        ];
        let dofs = self.dofs;
        let (mb, _) = Self::multibody_mut_of(&mut self.world.multibody_joints, self.platform)
            .expect("checked at build");
        let mut gv = mb.generalized_velocity_mut();
        gv.fill(0.0);
        let p = dofs.platform;
        gv[p] = v_world[0];
        gv[p + 1] = v_world[1];
        if held {
            gv[p + 3] = u.z;
        } else {
            gv[p + 5] = u.z;
        }
        for i in 0..CHAINS {
            gv[dofs.steer[i]] = rates[i][2];
            gv[dofs.spin[i]] = rates[i][1];
        }
        self.world.wake_up(self.platform, true);
    }

    /// Set all 12 generalized velocities of a free root, in the spatial
    /// model's coordinates ([`SimRobot::spatial_velocity`]): any motion,
    /// pitch, roll and heave included, consistent with the ground or not.
    ///
    /// # Errors
    /// [`SimError::Joint`] with the root held level (it has no roll, pitch).
    pub fn set_spatial_velocity(&mut self, nu: &[f64; 12]) -> Result<(), SimError> {
        if self.settings.root == RootMode::HeldLevel {
            return Err(SimError::Joint(
                "a held-level root has no roll or pitch velocity",
            ));
        }
        let to_world = self.platform_pose().rotation;
        if self.joints == Joints::Impulse {
            let v_c = to_world * Vector::new(nu[0], nu[1], nu[2]);
            let w = to_world * Vector::new(nu[3], nu[4], nu[5]);
            let steer = [nu[6], nu[7], nu[8]];
            let spin = [nu[9], nu[10], nu[11]];
            self.set_body_velocities(v_c, w, steer, spin);
            return Ok(());
        }
        let w = to_world * Vector::new(nu[3], nu[4], nu[5]);
        // A free root's linear DoFs are its centre of mass's velocity.
        let v =
            to_world * Vector::new(nu[0], nu[1], nu[2]) + w.cross(self.platform_com_from_c_world());
        let dofs = self.dofs;
        let (mb, _) = Self::multibody_mut_of(&mut self.world.multibody_joints, self.platform)?;
        let mut gv = mb.generalized_velocity_mut();
        let p = dofs.platform;
        for (k, x) in [v.x, v.y, v.z, w.x, w.y, w.z].into_iter().enumerate() {
            gv[p + k] = x;
        }
        for i in 0..CHAINS {
            gv[dofs.steer[i]] = nu[6 + i];
            gv[dofs.spin[i]] = nu[9 + i];
        }
        self.world.wake_up(self.platform, true);
        Ok(())
    }

    /// Apply an impulse (N·s, world frame) at a world point of the platform,
    /// spread over the next step as a constant force, so that the step's
    /// contact solve (ground friction included) responds to it. The force is
    /// removed after that step.
    pub fn push_platform(&mut self, impulse_in_world: [f64; 3], point_in_world: [f64; 3]) {
        let dt = self.settings.dt_s;
        if let Some(rb) = self.world.bodies.get_mut(self.platform) {
            let [jx, jy, jz] = impulse_in_world;
            let [px, py, pz] = point_in_world;
            rb.add_force_at_point(v3(jx / dt, jy / dt, jz / dt), v3(px, py, pz), true);
            self.push_pending = true;
        }
    }

    /// Change the time step from the next step on (s). The engine settings
    /// recorded by [`SimRobot::engine_record`] follow.
    ///
    /// # Errors
    /// [`SimError::Settings`] if `dt_s` is out of range.
    pub fn set_dt(&mut self, dt_s: f64) -> Result<(), SimError> {
        let settings = EngineSettings {
            dt_s,
            ..self.settings
        };
        settings.validate()?;
        self.settings = settings;
        self.world.integration_parameters.dt = dt_s;
        Ok(())
    }

    /// Set the torques of the paper's actuators `(τ_θ1, τ_θ2, τ_φ3)` (N·m),
    /// applied from the next step on until changed: each as an equal and
    /// opposite pair of torques on the two bodies of its joint (wheel and
    /// link about the axle; link and platform about the steering axis, with
    /// the sign that makes a positive `τ_φ3` drive `φ3` up).
    pub fn set_actuator_torques(&mut self, torques_n_m: [f64; 3]) {
        let (_, links, wheels) = self.body_poses();
        let [t1, t2, t3] = torques_n_m;
        let mut pairs: Vec<(RigidBodyHandle, Vector)> = Vec::new();
        for (i, tau) in [(0, t1), (1, t2)] {
            // the axle is the wheel's local y (the joint frame maps x to y)
            let axle = wheels[i].rotation * Vector::Y;
            pairs.push((self.wheels[i], axle * tau));
            pairs.push((self.links[i], -axle * tau));
        }
        // φ increases when the link turns about −z relative to the platform
        let _ = links;
        pairs.push((self.links[2], -Vector::Z * t3));
        pairs.push((self.platform, Vector::Z * t3));
        for h in self.bodies() {
            if let Some(rb) = self.world.bodies.get_mut(h) {
                rb.reset_torques(true);
            }
        }
        for (h, torque) in pairs {
            if let Some(rb) = self.world.bodies.get_mut(h) {
                rb.add_torque(torque, true);
            }
        }
    }

    /// Zero every velocity.
    pub fn stop(&mut self) {
        if self.joints == Joints::Impulse {
            for h in self.bodies() {
                if let Some(rb) = self.world.bodies.get_mut(h) {
                    rb.set_linvel(Vector::ZERO, false);
                    rb.set_angvel(Vector::ZERO, false);
                }
            }
            return;
        }
        let (mb, _) = Self::multibody_mut_of(&mut self.world.multibody_joints, self.platform)
            .expect("checked at build");
        mb.generalized_velocity_mut().fill(0.0);
    }

    /// One engine step.
    ///
    /// # Errors
    /// [`SimError::Diverged`] if any generalized velocity becomes non-finite.
    pub fn step(&mut self) -> Result<(), SimError> {
        self.world.step();
        self.time_s += self.settings.dt_s;
        if self.push_pending {
            if let Some(rb) = self.world.bodies.get_mut(self.platform) {
                // A force at a point is a force and a torque: clear both.
                rb.reset_forces(true);
                rb.reset_torques(true);
            }
            self.push_pending = false;
        }
        if self.joints == Joints::Impulse {
            return self.check_finite_impulse();
        }
        let (mb, _) = self.multibody();
        if mb.generalized_velocity().iter().any(|v| !v.is_finite()) {
            return Err(SimError::Diverged {
                time_s: self.time_s,
                what: "a generalized velocity",
            });
        }
        Ok(())
    }

    /// Step for a duration (s), rounded to whole steps.
    ///
    /// # Errors
    /// As [`SimRobot::step`].
    pub fn run_for(&mut self, duration_s: f64) -> Result<(), SimError> {
        // Whole steps: the count is small and positive by construction.
        let n = crate::steps::steps_in(duration_s, self.settings.dt_s);
        for _ in 0..n {
            self.step()?;
        }
        Ok(())
    }

    /// Let the robot come to rest on the ground for `duration_s`, then zero
    /// every velocity (a fresh ground contact holds no friction on its first
    /// step, so a robot set rolling without settling first skids).
    ///
    /// # Errors
    /// As [`SimRobot::step`].
    pub fn settle(&mut self, duration_s: f64) -> Result<(), SimError> {
        self.run_for(duration_s)?;
        self.stop();
        Ok(())
    }

    /// Add a fixed wall: a plane through `point_m` (world, on the ground) with
    /// unit normal `normal_in_world` (horizontal, pointing at the robot's side),
    /// with a restitution and a friction coefficient and their combine rules.
    /// Returns its collider.
    pub fn add_wall(
        &mut self,
        point_m: [f64; 2],
        normal_in_world: [f64; 2],
        wall: &WallMaterial,
    ) -> ColliderHandle {
        let n = v3(normal_in_world[0], normal_in_world[1], 0.0).normalize();
        let half_thickness = 0.5;
        let centre = v3(point_m[0], point_m[1], 1.0) - n * half_thickness;
        let rotation = rot_z(n.y.atan2(n.x));
        self.world.insert_collider(
            ColliderBuilder::cuboid(half_thickness, 50.0, 1.0)
                .position(Pose::from_parts(centre, rotation))
                .friction(wall.friction)
                .friction_combine_rule(wall.friction_combine.to_rapier())
                .restitution(wall.restitution)
                .restitution_combine_rule(wall.restitution_combine.to_rapier())
                .collision_groups(InteractionGroups::new(
                    WALL_GROUP,
                    BUMPER_GROUP,
                    InteractionTestMode::And,
                )),
            None,
        )
    }

    /// Set the bumper's restitution and combine rule (the wall's are set in [`SimRobot::add_wall`]).
    pub fn set_bumper_restitution(
        &mut self,
        restitution: f64,
        combine: crate::settings::CombineRule,
    ) {
        if let Some(c) = self.world.colliders.get_mut(self.bumper) {
            c.set_restitution(restitution);
            c.set_restitution_combine_rule(combine.to_rapier());
        }
    }
}
