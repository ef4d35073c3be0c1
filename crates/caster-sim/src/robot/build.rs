//! Building the robot: the world, the ground, the platform and its bumper,
//! the hold that keeps it level, and each caster chain, in that order (the
//! order fixes the engine's handles and so its results).

use super::*;

impl SimRobot {
    /// Platform centre height above the ground: the steering-joint height `r + h` (m).
    #[must_use]
    pub fn platform_height_m(params: &RobotParams) -> f64 {
        params.platform_height_m()
    }

    /// The bumper radius: the farthest any wheel or link can reach from the
    /// bumper centre, at any steering angle, plus the clearance (m)
    /// (`bumper::ball_radius_m`).
    #[must_use]
    pub fn bumper_radius(
        params: &RobotParams,
        settings: &EngineSettings,
        bumper_centre_in_body_m: [f64; 2],
    ) -> f64 {
        crate::bumper::ball_radius_m(params, settings, bumper_centre_in_body_m)
    }

    /// Cylinder wheel width: the paper gives none; `r` (a wheel as wide as its
    /// radius), documented in `docs/simulation.md` (`bumper::wheel_width_m`).
    #[must_use]
    pub fn wheel_width_m(params: &RobotParams) -> f64 {
        crate::bumper::wheel_width_m(params)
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
    pub fn with_bumper(
        params: &RobotParams,
        settings: &EngineSettings,
        placement: &Placement,
        bumper_centre_in_body_m: [f64; 2],
    ) -> Result<Self, SimError> {
        Self::build(
            params,
            settings,
            placement,
            bumper_centre_in_body_m,
            Joints::Multibody,
        )
    }

    /// Build the robot, its bodies joined as `joints` says: the same bodies,
    /// masses, colliders and joint frames either way.
    ///
    /// # Errors
    /// Invalid parameters or settings, or a joint Rapier refuses.
    pub fn build(
        params: &RobotParams,
        settings: &EngineSettings,
        placement: &Placement,
        bumper_centre_in_body_m: [f64; 2],
        joints: Joints,
    ) -> Result<Self, SimError> {
        params.validate()?;
        settings.validate()?;
        let mut world = new_world(settings);
        let ground = insert_ground(&mut world, settings);
        let (platform, world_from_platform) =
            insert_platform(&mut world, params, settings, placement);
        let bumper_geometry = Bumper::new(params, settings, bumper_centre_in_body_m)?;
        let bumper = insert_bumper(&mut world, platform, &bumper_geometry);
        if settings.root == RootMode::HeldLevel {
            hold_level(
                &mut world,
                (joints, joint_softness(settings)),
                platform,
                placement,
                Self::platform_height_m(params),
            )?;
        }
        let mut links = [platform; CHAINS];
        let mut wheels = [platform; CHAINS];
        let mut wheel_colliders = [bumper; CHAINS];
        for i in 0..CHAINS {
            let chain = Chain {
                params,
                settings,
                joints,
                i,
                phi_rad: placement.phi_rad[i],
                world_from_platform,
            };
            (links[i], wheels[i], wheel_colliders[i]) = chain.insert(&mut world, platform)?;
        }
        let mut robot = Self {
            world,
            params: *params,
            settings: *settings,
            joints,
            platform,
            links,
            wheels,
            ground,
            bumper,
            wheel_colliders,
            bumper_geometry,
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
        for h in self.bodies() {
            let colliders = &self.world.colliders;
            if let Some(rb) = self.world.bodies.get_mut(h) {
                rb.recompute_mass_properties_from_colliders(colliders);
            }
        }
        if self.joints == Joints::Impulse {
            return Ok(());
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
            compat::assembly_id(mb, id).ok_or(SimError::Joint("link lookup"))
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
}

/// An empty world with gravity and the integration parameters of `settings`.
fn new_world(settings: &EngineSettings) -> PhysicsWorld {
    let mut world = PhysicsWorld::new();
    world.gravity = v3(0.0, 0.0, -settings.gravity_m_per_s2);
    let ip = &mut world.integration_parameters;
    ip.dt = settings.dt_s;
    ip.num_solver_iterations = settings.substeps;
    ip.num_internal_stabilization_iterations = settings.stabilization_iterations;
    ip.num_internal_pgs_iterations = settings.pgs_iterations;
    compat::set_contact_recycling(ip, settings.contact_recycling);
    apply_solver_options(ip, settings);
    world
}

/// Rapier's optional solver settings the scene or a settings profile set
/// (each left at Rapier's default when `None`).
fn apply_solver_options(ip: &mut IntegrationParameters, settings: &EngineSettings) {
    let soft = compat::static_softness_mut(ip);
    if let Some(hz) = settings.static_contact_frequency_hz {
        soft.natural_frequency = hz;
    }
    if let Some(zeta) = settings.static_contact_damping_ratio {
        soft.damping_ratio = zeta;
    }
    if let Some(w) = settings.warmstart_coefficient {
        ip.warmstart_coefficient = w;
    }
    if let Some(model) = settings.friction_model {
        ip.friction_model = match model {
            crate::settings::FrictionModel::Simplified => {
                rapier3d_f64::dynamics::FrictionModel::Simplified
            }
            crate::settings::FrictionModel::Coulomb => {
                rapier3d_f64::dynamics::FrictionModel::Coulomb
            }
        };
    }
    if let Some(x) = settings.allowed_linear_error {
        ip.normalized_allowed_linear_error = x;
    }
    if let Some(x) = settings.max_corrective_velocity {
        ip.normalized_max_corrective_velocity = x;
    }
    if let Some(x) = settings.prediction_distance {
        ip.normalized_prediction_distance = x;
    }
}

/// The impulse joints' softness when the settings change Rapier's default
/// (`None`: the joint keeps its own).
pub(super) fn joint_softness(settings: &EngineSettings) -> Option<SpringCoefficients<f64>> {
    if settings.joint_frequency_hz.is_none() && settings.joint_damping_ratio.is_none() {
        return None;
    }
    let mut soft = SpringCoefficients::joint_defaults();
    if let Some(hz) = settings.joint_frequency_hz {
        soft.natural_frequency = hz;
    }
    if let Some(zeta) = settings.joint_damping_ratio {
        soft.damping_ratio = zeta;
    }
    Some(soft)
}

/// The ground: top face at z = 0, no parent body, touching only wheels.
fn insert_ground(world: &mut PhysicsWorld, settings: &EngineSettings) -> ColliderHandle {
    world.insert_collider(
        ColliderBuilder::cuboid(1000.0, 1000.0, 0.5)
            .translation(v3(0.0, 0.0, -0.5))
            .friction(settings.wheel_friction)
            .friction_combine_rule(settings.friction_combine.to_rapier())
            .restitution(0.0)
            .restitution_combine_rule(CoefficientCombineRule::Min)
            .collision_groups(InteractionGroups::new(
                GROUND_GROUP,
                WHEEL_GROUP,
                InteractionTestMode::And,
            )),
        None,
    )
}

/// The platform at its placement, centre of mass on the vertical through
/// `C` at `RobotParams::platform_com_offset_m` (at `C` by default); its
/// roll and pitch inertia is the setting's, or that of a uniform disc.
fn insert_platform(
    world: &mut PhysicsWorld,
    params: &RobotParams,
    settings: &EngineSettings,
    placement: &Placement,
) -> (RigidBodyHandle, Pose) {
    let z_p = SimRobot::platform_height_m(params);
    let [x0, y0] = placement.position_m;
    let world_from_platform = Pose::from_parts(v3(x0, y0, z_p), rot_z(placement.heading_rad));
    let m_pl = params.platform_mass_kg;
    let i_rp = settings
        .platform_roll_pitch_inertia_kg_m2
        .unwrap_or_else(|| params.platform_inertia_roll_pitch_kg_m2());
    let platform = world.insert_body(
        RigidBodyBuilder::dynamic()
            .pose(world_from_platform)
            .can_sleep(false)
            .additional_mass_properties(MassProperties::new(
                v3(0.0, 0.0, params.platform_com_offset_m()),
                m_pl,
                v3(i_rp, i_rp, params.platform_inertia_vertical_kg_m2()),
            )),
    );
    (platform, world_from_platform)
}

/// The massless bumper on the platform (ball or rounded triangle), touching
/// only walls; its centre (and so its contact with a vertical wall) at the
/// bumper height.
fn insert_bumper(
    world: &mut PhysicsWorld,
    platform: RigidBodyHandle,
    bumper: &Bumper,
) -> ColliderHandle {
    world.insert_collider(
        ColliderBuilder::new(bumper.shape())
            .position(bumper.pose_in_body())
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
    )
}

/// Insert a joint of the formulation `joints` from `parent` to `child`;
/// `what` names it in errors. On impulse joints a DoF damping becomes a
/// velocity motor with target zero on the free axis (the multibody's damping
/// is set in `finish_build`), and the settings' softness, if any, replaces
/// Rapier's.
fn join(
    world: &mut PhysicsWorld,
    (joints, softness): (Joints, Option<SpringCoefficients<f64>>),
    (parent, child): (RigidBodyHandle, RigidBodyHandle),
    joint: GenericJointBuilder,
    (damping, what): (f64, &'static str),
) -> Result<(), SimError> {
    match joints {
        Joints::Multibody => world
            .insert_multibody_joint(parent, child, joint)
            .map(|_| ())
            .ok_or(SimError::Joint(what)),
        Joints::Impulse => {
            let joint = if damping > 0.0 {
                joint.motor_velocity(JointAxis::AngX, 0.0, damping)
            } else {
                joint
            };
            let joint = match softness {
                Some(soft) => joint.softness(soft),
                None => joint,
            };
            world.insert_impulse_joint(parent, child, joint);
            Ok(())
        }
    }
}

/// Hold the platform level: a joint to a fixed anchor leaves x, y, z and
/// yaw free, in world axes (the initial heading sits in frame 2).
fn hold_level(
    world: &mut PhysicsWorld,
    joints: (Joints, Option<SpringCoefficients<f64>>),
    platform: RigidBodyHandle,
    placement: &Placement,
    z_p: f64,
) -> Result<(), SimError> {
    let [x0, y0] = placement.position_m;
    let anchor = world.insert_body(RigidBodyBuilder::fixed());
    let joint = GenericJointBuilder::new(JointAxesMask::ANG_X | JointAxesMask::ANG_Y)
        .local_frame1(Pose::from_translation(v3(x0, y0, z_p)))
        .local_frame2(Pose::from_rotation(rot_z(-placement.heading_rad)))
        .contacts_enabled(false);
    join(
        world,
        joints,
        (anchor, platform),
        joint,
        (0.0, "anchor → platform"),
    )
}

/// One caster chain: a steering link on a revolute about the vertical at
/// `A_i`, and a wheel on a revolute about its axle.
struct Chain<'a> {
    params: &'a RobotParams,
    settings: &'a EngineSettings,
    joints: Joints,
    i: usize,
    phi_rad: f64,
    world_from_platform: Pose,
}

impl Chain<'_> {
    /// Insert the link, its steering joint, the wheel, its collider and its
    /// spin joint, in that order.
    fn insert(
        &self,
        world: &mut PhysicsWorld,
        platform: RigidBodyHandle,
    ) -> Result<(RigidBodyHandle, RigidBodyHandle, ColliderHandle), SimError> {
        let params = self.params;
        let (d, p, h) = (params.d_m, params.p_m, params.h_m);
        // Joint frames: the free axis of a revolute is the frame's local x.
        let x_to_minus_z = Rotation::from_rotation_y(std::f64::consts::FRAC_PI_2);
        let x_to_y = rot_z(std::f64::consts::FRAC_PI_2);
        let [ax, ay] = params.steering_axis_in_body(self.i);
        let phi = self.phi_rad;
        let platform_from_link = Pose::from_parts(v3(ax, ay, 0.0), rot_z(-phi))
            * Pose::from_translation(v3(d - p, 0.0, -h / 2.0));
        let [l_along, l_across, l_vert] = params.link_inertia_kg_m2;
        let link = world.insert_body(
            RigidBodyBuilder::dynamic()
                .pose(self.world_from_platform * platform_from_link)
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
        let damping = self.settings.joint_damping;
        join(
            world,
            (self.joints, joint_softness(self.settings)),
            (platform, link),
            steer,
            (damping, "platform → link"),
        )?;
        let link_from_wheel = Pose::from_translation(v3(p, 0.0, -h / 2.0));
        let wheel = world.insert_body(
            RigidBodyBuilder::dynamic()
                .pose(self.world_from_platform * platform_from_link * link_from_wheel)
                .can_sleep(false)
                .additional_mass_properties(MassProperties::new(
                    Vector::ZERO,
                    params.wheel_mass_kg,
                    Vector::from(params.wheel_inertia_kg_m2),
                )),
        );
        let collider = world.insert_collider(self.wheel_collider(), Some(wheel));
        let spin = GenericJointBuilder::new(JointAxesMask::LOCKED_REVOLUTE_AXES)
            .local_frame1(Pose::from_parts(v3(p, 0.0, -h / 2.0), x_to_y))
            .local_frame2(Pose::from_rotation(x_to_y))
            .contacts_enabled(false);
        join(
            world,
            (self.joints, joint_softness(self.settings)),
            (link, wheel),
            spin,
            (damping, "link → wheel"),
        )?;
        Ok((link, wheel, collider))
    }

    /// The wheel's massless collider (ball or cylinder), touching only the ground.
    fn wheel_collider(&self) -> ColliderBuilder {
        let r = self.params.r_m;
        let shape = match self.settings.wheel_shape {
            WheelShape::Ball => ColliderBuilder::ball(r),
            // parry's cylinder axis is local y: the axle.
            WheelShape::Cylinder => {
                ColliderBuilder::cylinder(0.5 * SimRobot::wheel_width_m(self.params), r)
            }
        };
        shape
            .density(0.0)
            .friction(self.settings.wheel_friction)
            .friction_combine_rule(self.settings.friction_combine.to_rapier())
            .restitution(0.0)
            .restitution_combine_rule(CoefficientCombineRule::Min)
            .collision_groups(InteractionGroups::new(
                WHEEL_GROUP,
                GROUND_GROUP,
                InteractionTestMode::And,
            ))
    }
}
