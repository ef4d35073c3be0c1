//! Driving the loaded robot: stepping, coming to rest, setting it rolling,
//! the wall, a push, and the settings record; as `caster-sim` drives its own.

use caster_model::kinematics::{CHAINS, chain_rates};
use caster_sim::{EngineRecord, EngineSettings, RestRecord, SimError, WallMaterial};
use nalgebra::Vector3;
use rapier3d::prelude::*;

use crate::{
    BUMPER_GROUP, F32_REST_SETTLE_S, RAPIER_F32_VERSION, RootMode, UrdfRobot, WALL_GROUP, combine,
    out3, v3,
};

impl UrdfRobot {
    /// One engine step.
    ///
    /// # Errors
    /// [`SimError::Diverged`] if a generalized velocity becomes non-finite.
    pub fn step(&mut self) -> Result<(), SimError> {
        self.world.step();
        self.time_s += self.settings.dt_s;
        if self.push_pending {
            if let Some(rb) = self.world.bodies.get_mut(self.platform) {
                rb.reset_forces(true);
                rb.reset_torques(true);
            }
            self.push_pending = false;
        }
        self.check_finite()
    }

    pub(crate) fn check_finite(&self) -> Result<(), SimError> {
        if self
            .multibody()
            .generalized_velocity()
            .iter()
            .any(|v| !v.is_finite())
        {
            return Err(SimError::Diverged {
                time_s: self.time_s,
                what: "a generalized velocity",
            });
        }
        Ok(())
    }

    /// Zero every velocity.
    pub fn stop(&mut self) {
        self.multibody_mut().generalized_velocity_mut().fill(0.0);
    }

    /// Bring the loaded robot (built touching the ground) to rest: placed
    /// from the engine's contact law on ball wheels (`rest.rs`, the f64
    /// multibody's method), settled in place ([`UrdfRobot::settle_in_place`])
    /// on cylinders, whose line contact the placement does not model.
    ///
    /// # Errors
    /// [`SimError::Rest`] if it cannot rest where it stands;
    /// [`SimError::Diverged`].
    pub fn place_at_rest(&mut self) -> Result<RestRecord, SimError> {
        match self.settings.wheel_shape {
            caster_sim::WheelShape::Ball => self.place_from_contact_law(),
            caster_sim::WheelShape::Cylinder => self.settle_in_place(),
        }
    }

    /// Step the robot at rest for [`F32_REST_SETTLE_S`] without advancing
    /// the clock, then stop it: how cylinder wheels come to rest, and the
    /// reference the placement is checked against. What the settle did is
    /// recorded.
    ///
    /// # Errors
    /// [`SimError::Diverged`].
    pub fn settle_in_place(&mut self) -> Result<RestRecord, SimError> {
        let height = self.body_pose(self.platform).translation.z;
        let steps = caster_sim::steps::steps_in(F32_REST_SETTLE_S, self.settings.dt_s);
        for _ in 0..steps {
            self.world.step();
        }
        self.stop();
        self.check_finite()?;
        let pose = self.body_pose(self.platform);
        let tilt = out3(pose.rotation * Vector::Z);
        Ok(RestRecord {
            contacts: Vec::new(),
            platform_drop_m: f64::from(height - pose.translation.z),
            platform_tilt_rad: [(-tilt[1]).atan2(tilt[2]), tilt[0].atan2(tilt[2])],
            warm_start_steps: usize::try_from(steps).unwrap_or(usize::MAX),
            settled_in_place_s: Some(F32_REST_SETTLE_S),
        })
    }

    /// Change the time step from the next step on (s).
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
        self.world.integration_parameters.dt = dt_s as Real;
        Ok(())
    }

    /// Set the robot rolling with a body-frame twist: every joint rate from
    /// Eqs. (13)–(15), as `caster_sim::SimRobot::set_twist` does.
    pub fn set_twist(&mut self, twist_in_body: &[f64; 3]) {
        let u = Vector3::from(*twist_in_body);
        let rates = chain_rates(&self.params, &self.phi_rad(), &u);
        let (s, c) = self.heading_rad().sin_cos();
        let held = self.settings.root == RootMode::HeldLevel;
        let com = self.body_pose(self.platform).rotation
            * v3(0.0, 0.0, self.params.platform_com_offset_m());
        // A free root's linear DoFs are its centre of mass's velocity.
        let shift = if held {
            [0.0; 3]
        } else {
            out3(v3(0.0, 0.0, u.z).cross(com))
        };
        let v_world = [c * u.x - s * u.y + shift[0], s * u.x + c * u.y + shift[1]];
        let dofs = self.dofs;
        let mut gv = self.multibody_mut().generalized_velocity_mut();
        gv.fill(0.0);
        let p = dofs.platform;
        gv[p] = v_world[0] as Real;
        gv[p + 1] = v_world[1] as Real;
        gv[if held { p + 3 } else { p + 5 }] = u.z as Real;
        for i in 0..CHAINS {
            gv[dofs.steer[i]] = rates[i][2] as Real;
            gv[dofs.spin[i]] = rates[i][1] as Real;
        }
        self.world.wake_up(self.platform, true);
    }

    /// Apply an impulse (N·s, world) at a world point of the platform, as a
    /// constant force over the next step.
    pub fn push_platform(&mut self, impulse_in_world: [f64; 3], point_in_world: [f64; 3]) {
        let dt = self.settings.dt_s;
        if let Some(rb) = self.world.bodies.get_mut(self.platform) {
            let [jx, jy, jz] = impulse_in_world;
            let [px, py, pz] = point_in_world;
            rb.add_force_at_point(v3(jx / dt, jy / dt, jz / dt), v3(px, py, pz), true);
            self.push_pending = true;
        }
    }

    /// Add one more fixed wall the bumper hits (as `caster_sim::SimRobot::add_wall`).
    pub fn add_wall(&mut self, point_m: [f64; 2], normal_in_world: [f64; 2], wall: &WallMaterial) {
        let n = v3(normal_in_world[0], normal_in_world[1], 0.0).normalize();
        let half_thickness: Real = 0.5;
        let centre = v3(point_m[0], point_m[1], 1.0) - n * half_thickness;
        let rotation = Rotation::from_rotation_z(n.y.atan2(n.x));
        let wall = self.world.insert_collider(
            ColliderBuilder::cuboid(half_thickness, 50.0, 1.0)
                .position(Pose::from_parts(centre, rotation))
                .friction(wall.friction as Real)
                .friction_combine_rule(combine(wall.friction_combine))
                .restitution(wall.restitution as Real)
                .restitution_combine_rule(combine(wall.restitution_combine))
                .collision_groups(InteractionGroups::new(
                    WALL_GROUP,
                    BUMPER_GROUP,
                    InteractionTestMode::And,
                )),
            None,
        );
        self.walls.push(wall);
    }

    /// Set the bumper's restitution and combine rule.
    pub fn set_bumper_restitution(&mut self, restitution: f64, rule: caster_sim::CombineRule) {
        for h in &self.bumper {
            let Some(c) = self.world.colliders.get_mut(*h) else {
                continue;
            };
            c.set_restitution(restitution as Real);
            c.set_restitution_combine_rule(combine(rule));
        }
    }

    /// What the f32 engine is running with (the f64 robot's record, its
    /// numbers read from this engine).
    #[must_use]
    pub fn engine_record(&self) -> EngineRecord {
        let ip = &self.world.integration_parameters;
        let max_joint_damping = self
            .multibody()
            .damping()
            .iter()
            .fold(0.0, |m: f64, x| m.max(f64::from(x.abs())));
        EngineRecord {
            rapier: RAPIER_F32_VERSION,
            float: match self.inertia {
                crate::Inertia::FromFile => {
                    "f32 (rapier3d), enhanced-determinism; loaded by rapier3d-urdf 0.36.1, inertia re-set from the file"
                }
                crate::Inertia::AsLoaded => {
                    "f32 (rapier3d), enhanced-determinism; loaded by rapier3d-urdf 0.36.1, inertia as loaded"
                }
            },
            dt_s: f64::from(ip.dt),
            num_solver_iterations: ip.num_solver_iterations,
            num_internal_stabilization_iterations: ip.num_internal_stabilization_iterations,
            num_internal_pgs_iterations: ip.num_internal_pgs_iterations,
            contact_softness: [
                f64::from(ip.contact_softness.natural_frequency),
                f64::from(ip.contact_softness.damping_ratio),
            ],
            static_contact_softness: Some([
                f64::from(ip.static_contact_softness.natural_frequency),
                f64::from(ip.static_contact_softness.damping_ratio),
            ]),
            warmstart_coefficient: f64::from(ip.warmstart_coefficient),
            normalized_allowed_linear_error: f64::from(ip.normalized_allowed_linear_error),
            normalized_prediction_distance: f64::from(ip.normalized_prediction_distance),
            normalized_max_corrective_velocity: f64::from(ip.normalized_max_corrective_velocity),
            contact_recycling: Some(ip.contact_recycling),
            contact_clustering: Some(ip.contact_clustering),
            friction_in_bias_pass: Some(ip.friction_in_bias_pass),
            max_ccd_substeps: ip.max_ccd_substeps,
            friction_model: format!("{:?}", ip.friction_model),
            gravity_m_per_s2: out3(self.world.gravity),
            max_joint_damping,
            joint_softness: None,
            settings: self.settings,
        }
    }
}
