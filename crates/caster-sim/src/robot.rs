//! The seven-body robot as a Rapier multibody, built from [`RobotParams`].
//!
//! ## Geometry (Z up, body frame of `caster_model`)
//! - Platform: centre of mass at `C`, at the steering-joint height `r + h`.
//! - Steering link `i`: a revolute joint about the vertical at `A_i`; its
//!   centre of mass lies `d − p` from `A_i` along the link and `h/2` below it.
//!   The joint's positive sense increases the paper's `φ_i` (the link points
//!   along `(cos φ, −sin φ)`), so its joint rate *is* `φ̇_i`.
//! - Wheel `i`: a revolute joint about the axle `a = (sin φ, cos φ)` through
//!   the wheel centre `O_i = A_i + d e − h z`, positive sense rolling forward
//!   along `e`, so its joint rate is `θ̇_i`.
//! - Every body's origin is its centre of mass; masses and inertia tensors
//!   are set explicitly from `RobotParams` (colliders have zero density).
//! - Colliders: the wheels (ball or cylinder of radius `r`) touch only the
//!   ground; a ball bumper on the platform, large enough that no wheel or
//!   link reaches a wall first, touches only walls. Links have no collider.

use caster_model::RobotParams;
use caster_model::kinematics::CHAINS;
use nalgebra::Vector3;
use rapier3d_f64::prelude::*;

use crate::settings::{EngineSettings, RootMode, SettingsError, WheelShape};

/// Collision group of the ground.
const GROUND_GROUP: Group = Group::GROUP_1;
/// Collision group of the walls.
const WALL_GROUP: Group = Group::GROUP_2;
/// Collision group of the wheels.
const WHEEL_GROUP: Group = Group::GROUP_3;
/// Collision group of the bumper.
const BUMPER_GROUP: Group = Group::GROUP_4;

/// What can go wrong building or driving the simulated robot.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    /// Robot parameters out of range.
    #[error(transparent)]
    Params(#[from] caster_model::ParamsError),
    /// Engine settings out of range.
    #[error(transparent)]
    Settings(#[from] SettingsError),
    /// Rapier refused a joint (it would close a loop).
    #[error("rapier refused the multibody joint {0}")]
    Joint(&'static str),
    /// The simulation produced a non-finite number.
    #[error("the simulation diverged at t = {time_s} s: {what} is not finite")]
    Diverged {
        /// Simulated time.
        time_s: f64,
        /// Which quantity.
        what: &'static str,
    },
}

/// Where the robot starts.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Placement {
    /// Platform centre `C` in the world, (m).
    pub position_m: [f64; 2],
    /// Platform heading `β` (rad).
    pub heading_rad: f64,
    /// Steering angles `φ` (rad).
    pub phi_rad: [f64; CHAINS],
}

/// Indices into the multibody's generalized velocity.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct DofLayout {
    /// First platform DoF: `[vx, vy, vz, ωz]` held level, `[v; ω]` free (world).
    platform: usize,
    steer: [usize; CHAINS],
    spin: [usize; CHAINS],
}

/// One chain's state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ChainState {
    /// Steering angle `φ` (rad, accumulated, not wrapped).
    pub phi_rad: f64,
    /// `η̇ = ω − φ̇` (rad/s).
    pub eta_dot: f64,
    /// Wheel spin rate `θ̇` (rad/s).
    pub theta_dot: f64,
    /// Steering rate `φ̇` (rad/s).
    pub phi_dot: f64,
}

/// The state read back from the engine.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimState {
    /// Simulated time (s).
    pub time_s: f64,
    /// Platform centre in the world `(x, y, z)` (m).
    pub position_m: [f64; 3],
    /// Platform heading `β` (rad).
    pub heading_rad: f64,
    /// Platform twist `(v_x, v_y, ω)`, body frame, from the generalized velocities.
    pub twist_in_body: [f64; 3],
    /// Platform vertical velocity (m/s).
    pub vertical_velocity_m_per_s: f64,
    /// Each chain.
    pub chains: [ChainState; CHAINS],
}

/// Normal and tangential impulse of one step between two colliders.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PairImpulse {
    /// Sum of the normal impulses (N·s, ≥ 0).
    pub normal_n_s: f64,
    /// The impulse on the first collider's body, world frame (N·s), normal part.
    pub normal_on_first_in_world: [f64; 3],
    /// Sum of the magnitudes of the tangential (friction) impulses (N·s).
    pub tangential_n_s: f64,
    /// Number of contact points that carried impulse.
    pub points: usize,
}

/// The robot in a Rapier world.
pub struct SimRobot {
    /// The Rapier world (public so that tests and the harness can inspect it).
    pub world: PhysicsWorld,
    params: RobotParams,
    settings: EngineSettings,
    platform: RigidBodyHandle,
    links: [RigidBodyHandle; CHAINS],
    wheels: [RigidBodyHandle; CHAINS],
    /// The ground collider.
    pub ground: ColliderHandle,
    /// The bumper collider.
    pub bumper: ColliderHandle,
    /// The wheel colliders.
    pub wheel_colliders: [ColliderHandle; CHAINS],
    bumper_radius_m: f64,
    bumper_centre_in_body_m: [f64; 2],
    phi0_rad: [f64; CHAINS],
    dofs: DofLayout,
    time_s: f64,
    /// A force on the platform that must be removed after the next step.
    push_pending: bool,
}

/// A copy of the robot and its world that continues exactly as the original
/// would: every part of the world's state is cloned (bodies, colliders,
/// joints, islands, broad and narrow phase with their warm-start impulses);
/// the pipelines and the CCD solver hold only workspace buffers (rapier's
/// docs: "you can create a new one anytime"), so the copy gets fresh ones.
/// `tests/clone.rs` checks that a copy and its original step bit for bit
/// alike. The harness uses this to settle a configuration once and run
/// every scene that shares it from the settled copy.
impl Clone for SimRobot {
    fn clone(&self) -> Self {
        let w = &self.world;
        let world = PhysicsWorld {
            gravity: w.gravity,
            integration_parameters: w.integration_parameters,
            physics_pipeline: rapier3d_f64::prelude::PhysicsPipeline::new(),
            collision_pipeline: rapier3d_f64::prelude::CollisionPipeline::new(),
            islands: w.islands.clone(),
            broad_phase: w.broad_phase.clone(),
            narrow_phase: w.narrow_phase.clone(),
            bodies: w.bodies.clone(),
            colliders: w.colliders.clone(),
            impulse_joints: w.impulse_joints.clone(),
            multibody_joints: w.multibody_joints.clone(),
            soft_bodies: w.soft_bodies.clone(),
            ccd_solver: rapier3d_f64::prelude::CCDSolver::new(),
        };
        Self {
            world,
            params: self.params,
            settings: self.settings,
            platform: self.platform,
            links: self.links,
            wheels: self.wheels,
            ground: self.ground,
            bumper: self.bumper,
            wheel_colliders: self.wheel_colliders,
            bumper_radius_m: self.bumper_radius_m,
            bumper_centre_in_body_m: self.bumper_centre_in_body_m,
            phi0_rad: self.phi0_rad,
            dofs: self.dofs,
            time_s: self.time_s,
            push_pending: self.push_pending,
        }
    }
}

impl std::fmt::Debug for SimRobot {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("SimRobot")
            .field("time_s", &self.time_s)
            .field("settings", &self.settings)
            .field("bumper_radius_m", &self.bumper_radius_m)
            .field("state", &self.state())
            .finish_non_exhaustive()
    }
}

fn v3(x: f64, y: f64, z: f64) -> Vector {
    Vector::new(x, y, z)
}

fn rot_z(angle: f64) -> Rotation {
    Rotation::from_rotation_z(angle)
}

impl SimRobot {
    /// Platform centre height above the ground: the steering-joint height `r + h` (m).
    #[must_use]
    pub fn platform_height_m(params: &RobotParams) -> f64 {
        params.r_m + params.h_m
    }

    /// The bumper radius: the farthest any wheel or link can reach from the
    /// bumper centre, at any steering angle, plus the clearance (m).
    #[must_use]
    pub fn bumper_radius(
        params: &RobotParams,
        settings: &EngineSettings,
        bumper_centre_in_body_m: [f64; 2],
    ) -> f64 {
        let wheel_extent = match settings.wheel_shape {
            WheelShape::Ball => params.r_m,
            WheelShape::Cylinder => params.r_m.hypot(0.5 * Self::wheel_width_m(params)),
        };
        (0..CHAINS)
            .map(|i| {
                let [ax, ay] = params.steering_axis_in_body(i);
                (ax - bumper_centre_in_body_m[0]).hypot(ay - bumper_centre_in_body_m[1])
                    + params.d_m
                    + wheel_extent
            })
            .fold(0.0, f64::max)
            + settings.bumper_clearance_m
    }

    /// Cylinder wheel width: the paper gives none; `r` (a wheel as wide as its
    /// radius), documented in `docs/simulation.md`.
    #[must_use]
    pub fn wheel_width_m(params: &RobotParams) -> f64 {
        params.r_m
    }

    /// Build the robot at rest at a placement, with the bumper centred at `C`.
    ///
    /// # Errors
    /// Invalid parameters or settings, or a joint Rapier refuses.
    pub fn new(
        params: &RobotParams,
        settings: &EngineSettings,
        placement: &Placement,
    ) -> Result<Self, SimError> {
        Self::with_bumper(params, settings, placement, [0.0, 0.0])
    }

    /// Build the robot with the bumper's centre offset from `C` (body frame, m),
    /// so that a wall contact can also spin the robot.
    ///
    /// # Errors
    /// Invalid parameters or settings, or a joint Rapier refuses.
    // one linear recipe: bodies, colliders, joints
    pub fn with_bumper(
        params: &RobotParams,
        settings: &EngineSettings,
        placement: &Placement,
        bumper_centre_in_body_m: [f64; 2],
    ) -> Result<Self, SimError> {
        params.validate()?;
        settings.validate()?;
        let mut world = PhysicsWorld::new();
        world.gravity = v3(0.0, 0.0, -settings.gravity_m_per_s2);
        let ip = &mut world.integration_parameters;
        ip.dt = settings.dt_s;
        ip.num_solver_iterations = settings.substeps;
        ip.num_internal_stabilization_iterations = settings.stabilization_iterations;
        ip.num_internal_pgs_iterations = settings.pgs_iterations;
        ip.contact_recycling = settings.contact_recycling;

        let friction = settings.wheel_friction;
        let combine = settings.friction_combine.to_rapier();
        // Ground: top face at z = 0, no parent body.
        let ground = world.insert_collider(
            ColliderBuilder::cuboid(1000.0, 1000.0, 0.5)
                .translation(v3(0.0, 0.0, -0.5))
                .friction(friction)
                .friction_combine_rule(combine)
                .restitution(0.0)
                .restitution_combine_rule(CoefficientCombineRule::Min)
                .collision_groups(InteractionGroups::new(
                    GROUND_GROUP,
                    WHEEL_GROUP,
                    InteractionTestMode::And,
                )),
            None,
        );

        let z_p = Self::platform_height_m(params);
        let [x0, y0] = placement.position_m;
        let beta0 = placement.heading_rad;
        let world_from_platform = Pose::from_parts(v3(x0, y0, z_p), rot_z(beta0));
        let m_pl = params.platform_mass_kg;
        let i_rp = settings
            .platform_roll_pitch_inertia_kg_m2
            .unwrap_or(0.25 * m_pl * params.platform_radius_m * params.platform_radius_m);
        let platform = world.insert_body(
            RigidBodyBuilder::dynamic()
                .pose(world_from_platform)
                .can_sleep(false)
                .additional_mass_properties(MassProperties::new(
                    Vector::ZERO,
                    m_pl,
                    v3(i_rp, i_rp, params.platform_inertia_vertical_kg_m2()),
                )),
        );
        let bumper_radius_m = Self::bumper_radius(params, settings, bumper_centre_in_body_m);
        let bumper = world.insert_collider(
            ColliderBuilder::ball(bumper_radius_m)
                .translation(v3(
                    bumper_centre_in_body_m[0],
                    bumper_centre_in_body_m[1],
                    0.0,
                ))
                .density(0.0)
                .friction(0.0)
                .friction_combine_rule(CoefficientCombineRule::Min)
                .restitution(0.0)
                .restitution_combine_rule(CoefficientCombineRule::Max)
                .collision_groups(InteractionGroups::new(
                    BUMPER_GROUP,
                    WALL_GROUP,
                    InteractionTestMode::And,
                )),
            Some(platform),
        );

        let held = settings.root == RootMode::HeldLevel;
        if held {
            let anchor = world.insert_body(RigidBodyBuilder::fixed());
            // x, y, z and yaw free, in world axes; the initial heading sits in frame 2.
            let joint = GenericJointBuilder::new(JointAxesMask::ANG_X | JointAxesMask::ANG_Y)
                .local_frame1(Pose::from_translation(v3(x0, y0, z_p)))
                .local_frame2(Pose::from_rotation(rot_z(-beta0)))
                .contacts_enabled(false);
            world
                .insert_multibody_joint(anchor, platform, joint)
                .ok_or(SimError::Joint("anchor → platform"))?;
        }

        let (d, p, h, r) = (params.d_m, params.p_m, params.h_m, params.r_m);
        // Joint frames: the free axis of a revolute is the frame's local x.
        let x_to_minus_z = Rotation::from_rotation_y(std::f64::consts::FRAC_PI_2);
        let x_to_y = rot_z(std::f64::consts::FRAC_PI_2);
        let [w_roll, w_spin, w_vert] = params.wheel_inertia_kg_m2;
        let mut links = [platform; CHAINS];
        let mut wheels = [platform; CHAINS];
        let mut wheel_colliders = [bumper; CHAINS];
        for i in 0..CHAINS {
            let [ax, ay] = params.steering_axis_in_body(i);
            let phi = placement.phi_rad[i];
            let platform_from_link = Pose::from_parts(v3(ax, ay, 0.0), rot_z(-phi))
                * Pose::from_translation(v3(d - p, 0.0, -h / 2.0));
            let [l_along, l_across, l_vert] = params.link_inertia_kg_m2;
            let link = world.insert_body(
                RigidBodyBuilder::dynamic()
                    .pose(world_from_platform * platform_from_link)
                    .can_sleep(false)
                    .additional_mass_properties(MassProperties::new(
                        Vector::ZERO,
                        params.link_mass_kg,
                        v3(l_along, l_across, l_vert),
                    )),
            );
            let steer = GenericJointBuilder::new(JointAxesMask::LOCKED_REVOLUTE_AXES)
                .local_frame1(Pose::from_parts(
                    v3(ax, ay, 0.0),
                    rot_z(-phi) * x_to_minus_z,
                ))
                .local_frame2(Pose::from_parts(v3(-(d - p), 0.0, h / 2.0), x_to_minus_z))
                .contacts_enabled(false);
            world
                .insert_multibody_joint(platform, link, steer)
                .ok_or(SimError::Joint("platform → link"))?;

            let link_from_wheel = Pose::from_translation(v3(p, 0.0, -h / 2.0));
            let wheel = world.insert_body(
                RigidBodyBuilder::dynamic()
                    .pose(world_from_platform * platform_from_link * link_from_wheel)
                    .can_sleep(false)
                    .additional_mass_properties(MassProperties::new(
                        Vector::ZERO,
                        params.wheel_mass_kg,
                        v3(w_roll, w_spin, w_vert),
                    )),
            );
            let shape = match settings.wheel_shape {
                WheelShape::Ball => ColliderBuilder::ball(r),
                // parry's cylinder axis is local y: the axle.
                WheelShape::Cylinder => {
                    ColliderBuilder::cylinder(0.5 * Self::wheel_width_m(params), r)
                }
            };
            wheel_colliders[i] = world.insert_collider(
                shape
                    .density(0.0)
                    .friction(friction)
                    .friction_combine_rule(combine)
                    .restitution(0.0)
                    .restitution_combine_rule(CoefficientCombineRule::Min)
                    .collision_groups(InteractionGroups::new(
                        WHEEL_GROUP,
                        GROUND_GROUP,
                        InteractionTestMode::And,
                    )),
                Some(wheel),
            );
            let spin = GenericJointBuilder::new(JointAxesMask::LOCKED_REVOLUTE_AXES)
                .local_frame1(Pose::from_parts(v3(p, 0.0, -h / 2.0), x_to_y))
                .local_frame2(Pose::from_rotation(x_to_y))
                .contacts_enabled(false);
            world
                .insert_multibody_joint(link, wheel, spin)
                .ok_or(SimError::Joint("link → wheel"))?;
            links[i] = link;
            wheels[i] = wheel;
        }

        let mut robot = Self {
            world,
            params: *params,
            settings: *settings,
            platform,
            links,
            wheels,
            ground,
            bumper,
            wheel_colliders,
            bumper_radius_m,
            bumper_centre_in_body_m,
            phi0_rad: placement.phi_rad,
            dofs: DofLayout {
                platform: 0,
                steer: [0; CHAINS],
                spin: [0; CHAINS],
            },
            time_s: 0.0,
            push_pending: false,
        };
        robot.finish_build()?;
        Ok(robot)
    }

    fn finish_build(&mut self) -> Result<(), SimError> {
        // Mass properties are zero until the first step unless recomputed.
        for h in [self.platform]
            .into_iter()
            .chain(self.links)
            .chain(self.wheels)
        {
            let colliders = &self.world.colliders;
            if let Some(rb) = self.world.bodies.get_mut(h) {
                rb.recompute_mass_properties_from_colliders(colliders);
            }
        }
        let damping = self.settings.joint_damping;
        let set = &self.world.multibody_joints;
        let platform_id = Self::link_id(set, self.platform)?;
        let mut link_ids = [0; CHAINS];
        let mut wheel_ids = [0; CHAINS];
        for i in 0..CHAINS {
            link_ids[i] = Self::link_id(set, self.links[i])?;
            wheel_ids[i] = Self::link_id(set, self.wheels[i])?;
        }
        let bodies = &mut self.world.bodies;
        let (mb, _) = Self::multibody_mut_of(&mut self.world.multibody_joints, self.platform)?;
        mb.damping_mut().fill(damping);
        mb.forward_kinematics(bodies, true);
        mb.update_rigid_bodies(bodies, true);
        let assembly = |id: usize| -> Result<usize, SimError> {
            Ok(mb
                .link(id)
                .ok_or(SimError::Joint("link lookup"))?
                .assembly_id())
        };
        let platform = assembly(platform_id)?;
        let mut steer = [0; CHAINS];
        let mut spin = [0; CHAINS];
        for i in 0..CHAINS {
            steer[i] = assembly(link_ids[i])?;
            spin[i] = assembly(wheel_ids[i])?;
        }
        self.dofs = DofLayout {
            platform,
            steer,
            spin,
        };
        Ok(())
    }

    fn link_id(set: &MultibodyJointSet, body: RigidBodyHandle) -> Result<usize, SimError> {
        set.rigid_body_link(body)
            .map(|l| l.id)
            .ok_or(SimError::Joint("body is not in the multibody"))
    }

    fn multibody_mut_of(
        set: &mut MultibodyJointSet,
        body: RigidBodyHandle,
    ) -> Result<(&mut Multibody, usize), SimError> {
        let link = *set
            .rigid_body_link(body)
            .ok_or(SimError::Joint("body is not in the multibody"))?;
        let mb = set
            .get_multibody_mut(link.multibody)
            .ok_or(SimError::Joint("multibody lookup"))?;
        Ok((mb, link.id))
    }

    fn multibody(&self) -> (&Multibody, usize) {
        let link = self
            .world
            .multibody_joints
            .rigid_body_link(self.platform)
            .copied()
            .expect("the platform is always in the multibody (checked at build)");
        let mb = self
            .world
            .multibody_joints
            .get_multibody(link.multibody)
            .expect("multibody exists (checked at build)");
        (mb, link.id)
    }

    /// The robot parameters it was built from.
    #[must_use]
    pub fn params(&self) -> &RobotParams {
        &self.params
    }

    /// The engine settings it was built with.
    #[must_use]
    pub fn settings(&self) -> &EngineSettings {
        &self.settings
    }

    /// Bumper radius (m).
    #[must_use]
    pub fn bumper_radius_m(&self) -> f64 {
        self.bumper_radius_m
    }

    /// Bumper centre, body frame (m).
    #[must_use]
    pub fn bumper_centre_in_body_m(&self) -> [f64; 2] {
        self.bumper_centre_in_body_m
    }

    /// Simulated time (s).
    #[must_use]
    pub fn time_s(&self) -> f64 {
        self.time_s
    }

    /// World pose of the platform.
    #[must_use]
    pub fn platform_pose(&self) -> Pose {
        self.body_pose(self.platform)
    }

    /// World pose of a body of the robot, from the multibody's forward kinematics.
    fn body_pose(&self, body: RigidBodyHandle) -> Pose {
        let (mb, _) = self.multibody();
        let id = Self::link_id(&self.world.multibody_joints, body)
            .expect("robot body is in the multibody");
        *mb.link(id).expect("link exists").local_to_world()
    }

    /// World poses `(platform, [link; 3], [wheel; 3])` for drawing.
    #[must_use]
    pub fn body_poses(&self) -> (Pose, [Pose; CHAINS], [Pose; CHAINS]) {
        (
            self.platform_pose(),
            self.links.map(|h| self.body_pose(h)),
            self.wheels.map(|h| self.body_pose(h)),
        )
    }

    /// Platform heading `β` (yaw of the body x axis, rad).
    #[must_use]
    pub fn heading_rad(&self) -> f64 {
        let x = self.platform_pose().rotation * Vector::X;
        x.y.atan2(x.x)
    }

    /// Current steering angles `φ` (rad).
    #[must_use]
    pub fn phi_rad(&self) -> [f64; CHAINS] {
        let (mb, _) = self.multibody();
        std::array::from_fn(|i| {
            let id = Self::link_id(&self.world.multibody_joints, self.links[i])
                .expect("link in multibody");
            self.phi0_rad[i] + mb.link(id).expect("link exists").joint().coords()[3]
        })
    }

    /// Set every DoF velocity for a platform twist (body frame) consistent
    /// with rolling without slipping at the current configuration (Eqs. 13–15):
    /// the first step is then not a transient. Vertical, roll and pitch rates
    /// are set to zero.
    pub fn set_twist(&mut self, twist_in_body: &[f64; 3]) {
        let u = Vector3::from(*twist_in_body);
        let rates = caster_model::kinematics::chain_rates(&self.params, &self.phi_rad(), &u);
        let beta = self.heading_rad();
        let (s, c) = beta.sin_cos();
        let v_world = [c * u.x - s * u.y, s * u.x + c * u.y];
        let held = self.settings.root == RootMode::HeldLevel;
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
        for h in [self.platform]
            .into_iter()
            .chain(self.links)
            .chain(self.wheels)
        {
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
        let n = (duration_s / self.settings.dt_s).round().max(0.0) as usize;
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

    /// The state, read from the multibody's generalized velocities.
    #[must_use]
    pub fn state(&self) -> SimState {
        let (mb, _) = self.multibody();
        let gv = mb.generalized_velocity();
        let p = self.dofs.platform;
        let pose = self.platform_pose();
        let (v_world, w_world) = if self.settings.root == RootMode::HeldLevel {
            (v3(gv[p], gv[p + 1], gv[p + 2]), v3(0.0, 0.0, gv[p + 3]))
        } else {
            (
                v3(gv[p], gv[p + 1], gv[p + 2]),
                v3(gv[p + 3], gv[p + 4], gv[p + 5]),
            )
        };
        let beta = self.heading_rad();
        let (s, c) = beta.sin_cos();
        let twist = [
            c * v_world.x + s * v_world.y,
            -s * v_world.x + c * v_world.y,
            w_world.z,
        ];
        let phi = self.phi_rad();
        let chains = std::array::from_fn(|i| {
            let phi_dot = gv[self.dofs.steer[i]];
            ChainState {
                phi_rad: phi[i],
                eta_dot: twist[2] - phi_dot,
                theta_dot: gv[self.dofs.spin[i]],
                phi_dot,
            }
        });
        SimState {
            time_s: self.time_s,
            position_m: pose.translation.into(),
            heading_rad: beta,
            twist_in_body: twist,
            vertical_velocity_m_per_s: v_world.z,
            chains,
        }
    }

    /// Linear (of the centre of mass) and angular velocity of a robot body,
    /// world frame, from the multibody's own body Jacobian and generalized
    /// velocities (never from the possibly stale `RigidBody` velocities).
    fn body_velocity(&self, body: RigidBodyHandle) -> (Vector, Vector) {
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
        [self.platform]
            .into_iter()
            .chain(self.links)
            .chain(self.wheels)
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
        let sign = if pair.collider1 == first { -1.0 } else { 1.0 };
        let mut out = PairImpulse::default();
        let mut vec = Vector::ZERO;
        for m in pair.solver_manifolds() {
            for pt in &m.points {
                let j = pt.data.impulse;
                let t = pt.data.tangent_impulse.norm();
                if j != 0.0 || t != 0.0 {
                    out.points += 1;
                }
                out.normal_n_s += j;
                out.tangential_n_s += t;
                vec += m.data.normal * (sign * j);
            }
        }
        out.normal_on_first_in_world = vec.into();
        out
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

/// Contact coefficients of a wall.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WallMaterial {
    /// Restitution coefficient.
    pub restitution: f64,
    /// How the wall's and the bumper's restitution combine.
    pub restitution_combine: crate::settings::CombineRule,
    /// Friction coefficient.
    pub friction: f64,
    /// How the wall's and the bumper's friction combine.
    pub friction_combine: crate::settings::CombineRule,
}

/// The rapier version this crate is pinned to (Cargo.toml: `=0.36.1`).
pub const RAPIER_VERSION: &str = "0.36.1";

/// Every engine parameter that can change the simulated physics, as the
/// engine holds them: recorded next to every result.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct EngineRecord {
    /// `rapier3d-f64` version.
    pub rapier: &'static str,
    /// Always "f64" (the `rapier3d-f64` build) with `enhanced-determinism`.
    pub float: &'static str,
    /// Time step (s).
    pub dt_s: f64,
    /// `num_solver_iterations` (substeps).
    pub num_solver_iterations: usize,
    /// `num_internal_stabilization_iterations`.
    pub num_internal_stabilization_iterations: usize,
    /// `num_internal_pgs_iterations`.
    pub num_internal_pgs_iterations: usize,
    /// `contact_softness` (natural frequency Hz, damping ratio).
    pub contact_softness: [f64; 2],
    /// `static_contact_softness` (natural frequency Hz, damping ratio).
    pub static_contact_softness: [f64; 2],
    /// `warmstart_coefficient`.
    pub warmstart_coefficient: f64,
    /// `normalized_allowed_linear_error` (m).
    pub normalized_allowed_linear_error: f64,
    /// `normalized_prediction_distance` (m).
    pub normalized_prediction_distance: f64,
    /// `normalized_max_corrective_velocity` (m/s).
    pub normalized_max_corrective_velocity: f64,
    /// `contact_recycling`.
    pub contact_recycling: bool,
    /// `contact_clustering`.
    pub contact_clustering: bool,
    /// `friction_in_bias_pass`.
    pub friction_in_bias_pass: bool,
    /// `max_ccd_substeps`.
    pub max_ccd_substeps: usize,
    /// `friction_model` (its Debug form).
    pub friction_model: String,
    /// Gravity (m/s²), world frame.
    pub gravity_m_per_s2: [f64; 3],
    /// Multibody DoF damping actually in force (max over DoFs).
    pub max_joint_damping: f64,
    /// The project's own settings.
    pub settings: EngineSettings,
}

impl SimRobot {
    /// What the engine is running with.
    #[must_use]
    pub fn engine_record(&self) -> EngineRecord {
        let ip = &self.world.integration_parameters;
        let (mb, _) = self.multibody();
        EngineRecord {
            rapier: RAPIER_VERSION,
            float: "f64, enhanced-determinism",
            dt_s: ip.dt,
            num_solver_iterations: ip.num_solver_iterations,
            num_internal_stabilization_iterations: ip.num_internal_stabilization_iterations,
            num_internal_pgs_iterations: ip.num_internal_pgs_iterations,
            contact_softness: [
                ip.contact_softness.natural_frequency,
                ip.contact_softness.damping_ratio,
            ],
            static_contact_softness: [
                ip.static_contact_softness.natural_frequency,
                ip.static_contact_softness.damping_ratio,
            ],
            warmstart_coefficient: ip.warmstart_coefficient,
            normalized_allowed_linear_error: ip.normalized_allowed_linear_error,
            normalized_prediction_distance: ip.normalized_prediction_distance,
            normalized_max_corrective_velocity: ip.normalized_max_corrective_velocity,
            contact_recycling: ip.contact_recycling,
            contact_clustering: ip.contact_clustering,
            friction_in_bias_pass: ip.friction_in_bias_pass,
            max_ccd_substeps: ip.max_ccd_substeps,
            friction_model: format!("{:?}", ip.friction_model),
            gravity_m_per_s2: self.world.gravity.into(),
            max_joint_damping: mb.damping().iter().fold(0.0, |m: f64, x| m.max(x.abs())),
            settings: self.settings,
        }
    }
}
