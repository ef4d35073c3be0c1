//! Driving the MuJoCo robot: the split step, coming to rest, setting it
//! rolling, the wall, a push, and the settings record.

use caster_model::kinematics::{CHAINS, chain_rates};
use caster_sim::{CombineRule, EngineSettings, RestRecord, RootMode, SimError, WallMaterial};
use mujoco_rs::prelude::*;
use nalgebra::Vector3;

use super::{MUJOCO_REST_SETTLE_S, MujocoRobot, WALL_HALF_SIZE_M, Wall};
use crate::MujocoRecord;
use caster_subject::MAX_WALLS;

impl MujocoRobot {
    /// One engine step: `mj_step2` (forces, constraint solve, integration),
    /// the step's contact impulses read, then `mj_step1` for the new state.
    ///
    /// # Errors
    /// [`SimError::Diverged`] if a velocity becomes non-finite (or MuJoCo
    /// reset the state after its own bad-state check).
    pub fn step(&mut self) -> Result<(), SimError> {
        self.advance();
        self.time_s += self.settings.dt_s;
        self.check_finite()
    }

    /// The two halves of a step, the push cleared after it acted.
    fn advance(&mut self) {
        self.data.step2();
        self.last = self.step_impulses();
        if self.push_pending {
            self.data.xfrc_applied_mut()[self.ids.platform] = [0.0; 6];
            self.push_pending = false;
        }
        self.data.step1();
    }

    fn check_finite(&self) -> Result<(), SimError> {
        let bad_state = self.data.warning()[MjtWarning::mjWARN_BADQACC as usize].number > 0;
        if bad_state || self.data.qvel().iter().any(|v| !v.is_finite()) {
            return Err(SimError::Diverged {
                time_s: self.time_s,
                what: "a joint velocity",
            });
        }
        Ok(())
    }

    /// Zero every velocity (and recompute what depends on them).
    pub fn stop(&mut self) {
        self.data.qvel_mut().fill(0.0);
        self.data.step1();
    }

    /// Bring the robot (built touching the ground) to rest: step it at rest
    /// for [`MUJOCO_REST_SETTLE_S`] without advancing the clock, then stop
    /// it. MuJoCo's soft contacts need it to sink into them; no contact
    /// law is solved here. While it sinks, every steering and wheel joint
    /// and the platform's horizontal motion and heading are held (their
    /// velocities zeroed after each step): MuJoCo's soft friction lets the
    /// sinking robot creep, and the casters would swing out of the scene's
    /// configuration (by 0.05 rad in 1 s with a free root, measured),
    /// which rolling then amplifies.
    ///
    /// # Errors
    /// [`SimError::Diverged`].
    pub fn place_at_rest(&mut self) -> Result<RestRecord, SimError> {
        let height = self.data.xpos()[self.ids.platform][2];
        let steps = caster_sim::steps::steps_in(MUJOCO_REST_SETTLE_S, self.settings.dt_s);
        for _ in 0..steps {
            self.advance();
            self.hold_all_but_settling();
        }
        self.stop();
        self.check_finite()?;
        let m = self.data.xmat()[self.ids.platform];
        // The body z axis in the world is xmat's third column.
        let z = [m[2], m[5], m[8]];
        Ok(RestRecord {
            contacts: Vec::new(),
            platform_drop_m: height - self.data.xpos()[self.ids.platform][2],
            platform_tilt_rad: [(-z[1]).atan2(z[2]), z[0].atan2(z[2])],
            warm_start_steps: usize::try_from(steps).unwrap_or(usize::MAX),
            settled_in_place_s: Some(MUJOCO_REST_SETTLE_S),
        })
    }

    /// Zero the velocities the settle holds: all but the platform's height
    /// (and, with a free root, its roll and pitch).
    fn hold_all_but_settling(&mut self) {
        let ids = self.ids;
        let p = ids.platform_dof;
        let yaw = match self.settings.root {
            RootMode::HeldLevel => p + 3,
            RootMode::Free => p + 5,
        };
        let q = self.data.qvel_mut();
        for k in [p, p + 1, yaw] {
            q[k] = 0.0;
        }
        for k in ids.steer_dof.iter().chain(&ids.spin_dof) {
            q[*k] = 0.0;
        }
        self.data.step1();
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
        self.reconfigure()
    }

    /// Set the robot rolling with a body-frame twist: every joint rate from
    /// Eqs. (13)–(15), as `caster_sim::SimRobot::set_twist` does. The
    /// platform's velocity goes through its own frame, as the subject
    /// protocol carries it ([`caster_subject::platform_twist_in_body`]),
    /// so that the `mujoco-python` subject's adapter, given the same
    /// numbers, sets the same bits.
    pub fn set_twist(&mut self, twist_in_body: &[f64; 3]) {
        let u = Vector3::from(*twist_in_body);
        let rates = chain_rates(&self.params, &self.phi_rad(), &u);
        let [qw, qx, qy, qz] = self.data.xquat()[self.ids.platform];
        let (v, w) = caster_subject::platform_twist_in_body([qx, qy, qz, qw], twist_in_body);
        let m = self.data.xmat()[self.ids.platform];
        let world = |b: [f64; 3]| {
            [0, 1, 2].map(|r| m[3 * r] * b[0] + m[3 * r + 1] * b[1] + m[3 * r + 2] * b[2])
        };
        let (v_world, w_world) = (world(v), world(w));
        let held = self.settings.root == RootMode::HeldLevel;
        let ids = self.ids;
        let q = self.data.qvel_mut();
        q.fill(0.0);
        let p = ids.platform_dof;
        q[p..p + 3].copy_from_slice(&v_world);
        if held {
            q[p + 3] = w_world[2];
        } else {
            // A free joint's angular velocity is in the body frame.
            q[p + 3..p + 6].copy_from_slice(&w);
        }
        for i in 0..CHAINS {
            q[ids.steer_dof[i]] = rates[i][2];
            q[ids.spin_dof[i]] = rates[i][1];
        }
        self.data.step1();
    }

    /// Apply an impulse (N·s, world) at a world point of the platform, as a
    /// constant force over the next step (`xfrc_applied` acts at the body's
    /// centre of mass: the torque of the offset is added).
    pub fn push_platform(&mut self, impulse_in_world: [f64; 3], point_in_world: [f64; 3]) {
        let dt = self.settings.dt_s;
        let f = impulse_in_world.map(|j| j / dt);
        let com = self.data.xipos()[self.ids.platform];
        let r = [
            point_in_world[0] - com[0],
            point_in_world[1] - com[1],
            point_in_world[2] - com[2],
        ];
        let t = [
            r[1] * f[2] - r[2] * f[1],
            r[2] * f[0] - r[0] * f[2],
            r[0] * f[1] - r[1] * f[0],
        ];
        self.data.xfrc_applied_mut()[self.ids.platform] = [f[0], f[1], f[2], t[0], t[1], t[2]];
        self.push_pending = true;
    }

    /// Place one more wall the bumper hits (at most [`MAX_WALLS`]): a box whose face passes through
    /// `point_m` with inward normal `normal_in_world` (as
    /// `caster_sim::SimRobot::add_wall`), its friction and restitution the
    /// material's.
    ///
    /// # Errors
    /// As [`MujocoRobot::build`] (the model is re-made with the wall).
    pub fn add_wall(
        &mut self,
        point_m: [f64; 2],
        normal_in_world: [f64; 2],
        wall: &WallMaterial,
    ) -> Result<(), SimError> {
        if self.walls.len() == MAX_WALLS {
            return Err(SimError::Load(format!(
                "the mujoco subject holds {MAX_WALLS} walls (parked geoms in its model): a wall more was added"
            )));
        }
        let [nx, ny] = normal_in_world;
        let len = nx.hypot(ny);
        let (nx, ny) = (nx / len, ny / len);
        let h = WALL_HALF_SIZE_M[0];
        self.walls.push(Wall {
            centre_m: [point_m[0] - nx * h, point_m[1] - ny * h, 1.0],
            yaw_rad: ny.atan2(nx),
            friction: wall.friction,
            restitution: wall.restitution,
            restitution_combine: wall.restitution_combine,
        });
        self.reconfigure()
    }

    /// Set the bumper's restitution and combine rule (the wall contact is
    /// re-made if the wall is placed).
    ///
    /// # Errors
    /// As [`MujocoRobot::add_wall`].
    pub fn set_bumper_restitution(
        &mut self,
        restitution: f64,
        rule: CombineRule,
    ) -> Result<(), SimError> {
        self.bumper_restitution = restitution;
        self.bumper_combine = rule;
        self.reconfigure()
    }

    /// What MuJoCo is running with, read from the model in force.
    #[must_use]
    pub fn engine_record(&self) -> MujocoRecord {
        let model = self.data.model();
        let opt = model.opt();
        let g = self.ids.wall_geoms[0];
        MujocoRecord {
            mujoco: mujoco_rs::mujoco_version().to_owned(),
            loaded_from: "the exported MJCF (caster export mjcf) and two parked wall geoms, compiled by mj_loadXML through mujoco-rs 7.0.0",
            dt_s: opt.timestep,
            root: self.settings.root,
            wheel_shape: self.settings.wheel_shape,
            gravity_m_per_s2: opt.gravity,
            integrator: name_of(
                opt.integrator,
                &["Euler", "RK4", "implicit", "implicitfast"],
            ),
            cone: name_of(opt.cone, &["pyramidal", "elliptic"]),
            solver: name_of(opt.solver, &["PGS", "CG", "Newton"]),
            iterations: opt.iterations,
            tolerance: opt.tolerance,
            noslip_iterations: opt.noslip_iterations,
            impratio: opt.impratio,
            wall_contact: self.wall_contact(),
            wall_solref: model.geom_solref()[g],
            wall_solimp: model.geom_solimp()[g],
            ground_solref: model.geom_solref()[self.ids.ground_geom],
            ground_solimp: model.geom_solimp()[self.ids.ground_geom],
            wheel_friction: model.geom_friction()[self.ids.wheel_geoms[0]][0],
            joint_damping: model.dof_damping()[self.ids.steer_dof[0]],
        }
    }
}

/// A MuJoCo enum's value as its documented name.
fn name_of(value: i32, names: &[&str]) -> String {
    usize::try_from(value)
        .ok()
        .and_then(|i| names.get(i))
        .map_or_else(|| format!("unknown ({value})"), |n| (*n).to_owned())
}
