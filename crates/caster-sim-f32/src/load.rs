//! Loading the exported URDF into Rapier's f32 build, and what the file
//! cannot carry added after: the bumper's and the wheels' collision groups,
//! the ground, the inertia re-set from the file.

#[allow(clippy::wildcard_imports)]
use super::*;

/// What loading the URDF inserted: the seven bodies in description order,
/// the bumper's and the wheels' colliders.
pub(crate) struct Loaded {
    pub(crate) bodies: [RigidBodyHandle; 7],
    pub(crate) bumper: Vec<ColliderHandle>,
    pub(crate) wheel_colliders: [ColliderHandle; CHAINS],
}

/// Load `urdf` into `world` as a multibody, placed at the description's root
/// pose (the loader's `shift`).
pub(crate) fn load(
    world: &mut PhysicsWorld,
    urdf: &str,
    description: &RobotDescription,
) -> Result<Loaded, SimError> {
    let [x, y, z] = description.root_position_m;
    let options = rapier3d_urdf::UrdfLoaderOptions {
        shift: Pose::from_parts(
            v3(x, y, z),
            Rotation::from_rotation_z(description.root_heading_rad as Real),
        ),
        ..Default::default()
    };
    let (robot, _) = rapier3d_urdf::UrdfRobot::from_str(urdf, options, std::path::Path::new("."))
        .map_err(|_| SimError::Joint("rapier3d-urdf refused the exported URDF"))?;
    let handles = robot.insert_using_multibody_joints(
        &mut world.bodies,
        &mut world.colliders,
        &mut world.multibody_joints,
        rapier3d_urdf::UrdfMultibodyOptions::DISABLE_SELF_CONTACTS,
    );
    let body = |k: usize| -> Result<RigidBodyHandle, SimError> {
        handles
            .links
            .get(k)
            .map(|l| l.body)
            .ok_or(SimError::Joint("a URDF link is missing after loading"))
    };
    let collider = |k: usize| -> Result<ColliderHandle, SimError> {
        handles
            .links
            .get(k)
            .and_then(|l| l.colliders.first())
            .map(|c| c.handle)
            .ok_or(SimError::Joint(
                "a URDF collision shape is missing after loading",
            ))
    };
    if handles.joints.iter().any(|j| j.joint.is_none()) {
        return Err(SimError::Joint(
            "rapier refused a joint of the exported URDF",
        ));
    }
    Ok(Loaded {
        bodies: [
            body(0)?,
            body(1)?,
            body(2)?,
            body(3)?,
            body(4)?,
            body(5)?,
            body(6)?,
        ],
        bumper: bumper_colliders(&handles, description)?,
        wheel_colliders: [collider(4)?, collider(5)?, collider(6)?],
    })
}

/// The platform's colliders, the bumper's parts, as many as the
/// description has.
pub(crate) fn bumper_colliders(
    handles: &rapier3d_urdf::UrdfRobotHandles<Option<MultibodyJointHandle>>,
    description: &RobotDescription,
) -> Result<Vec<ColliderHandle>, SimError> {
    let parts: Vec<ColliderHandle> = handles
        .links
        .first()
        .map(|l| l.colliders.iter().map(|c| c.handle).collect())
        .unwrap_or_default();
    if parts.is_empty() || parts.len() != description.bodies[0].collisions.len() {
        return Err(SimError::Joint(
            "the URDF's bumper parts are not all on the platform after loading",
        ));
    }
    Ok(parts)
}

/// Every body's mass properties from the file's `<inertial>` (mass, centre
/// of mass, principal moments along the link's axes), replacing the
/// loader's decomposition of the same tensor.
pub(crate) fn restore_inertia(
    world: &mut PhysicsWorld,
    loaded: &Loaded,
    description: &RobotDescription,
) {
    for (h, body) in loaded.bodies.iter().zip(&description.bodies) {
        let i = &body.inertial;
        let [cx, cy, cz] = i.com_in_body_m;
        let [ix, iy, iz] = i.principal_inertia_kg_m2;
        if let Some(rb) = world.bodies.get_mut(*h) {
            rb.set_additional_mass_properties(
                MassProperties::new(v3(cx, cy, cz), i.mass_kg as Real, v3(ix, iy, iz)),
                false,
            );
        }
    }
}

/// An empty f32 world with gravity and the integration parameters of
/// `settings` (as `caster-sim`'s).
pub(crate) fn new_world(settings: &EngineSettings) -> PhysicsWorld {
    let mut world = PhysicsWorld::new();
    world.gravity = v3(0.0, 0.0, -settings.gravity_m_per_s2);
    let ip = &mut world.integration_parameters;
    ip.dt = settings.dt_s as Real;
    ip.num_solver_iterations = settings.substeps;
    ip.num_internal_stabilization_iterations = settings.stabilization_iterations;
    ip.num_internal_pgs_iterations = settings.pgs_iterations;
    ip.contact_recycling = settings.contact_recycling;
    apply_solver_options(ip, settings);
    world
}

/// Rapier's optional solver settings the scene or a settings profile set
/// (each left at Rapier's default when `None`), in f32 as `caster-sim`
/// sets them in f64. The impulse joints' softness does not apply: this
/// robot is a multibody.
fn apply_solver_options(ip: &mut IntegrationParameters, settings: &EngineSettings) {
    let soft = &mut ip.static_contact_softness;
    if let Some(hz) = settings.static_contact_frequency_hz {
        soft.natural_frequency = hz as Real;
    }
    if let Some(zeta) = settings.static_contact_damping_ratio {
        soft.damping_ratio = zeta as Real;
    }
    if let Some(w) = settings.warmstart_coefficient {
        ip.warmstart_coefficient = w as Real;
    }
    if let Some(model) = settings.friction_model {
        ip.friction_model = match model {
            caster_sim::settings::FrictionModel::Simplified => {
                rapier3d::dynamics::FrictionModel::Simplified
            }
            caster_sim::settings::FrictionModel::Coulomb => {
                rapier3d::dynamics::FrictionModel::Coulomb
            }
        };
    }
    if let Some(x) = settings.allowed_linear_error {
        ip.normalized_allowed_linear_error = x as Real;
    }
    if let Some(x) = settings.max_corrective_velocity {
        ip.normalized_max_corrective_velocity = x as Real;
    }
    if let Some(x) = settings.prediction_distance {
        ip.normalized_prediction_distance = x as Real;
    }
}

/// The ground: top face at z = 0, touching only wheels (as `caster-sim`'s).
pub(crate) fn insert_ground(world: &mut PhysicsWorld, settings: &EngineSettings) -> ColliderHandle {
    world.insert_collider(
        ColliderBuilder::cuboid(1000.0, 1000.0, 0.5)
            .translation(v3(0.0, 0.0, -0.5))
            .friction(settings.wheel_friction as Real)
            .friction_combine_rule(combine(settings.friction_combine))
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
