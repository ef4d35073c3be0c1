//! # caster-sim-f32
//!
//! The three-caster robot as a robotics user builds it: exported as URDF
//! (`caster-export`), loaded with Rapier's own loader (`rapier3d-urdf`) into
//! Rapier's single-precision build (`rapier3d`, f32) as a multibody. The
//! loader exists only for the f32 build. This is the `rapier-urdf-f32`
//! subject of the harness: the same robot as `caster-sim`'s f64 multibody,
//! reached through a file, a loader and seven digits. See `docs/engines.md`.
//!
//! What the URDF cannot say is added after loading, as a user must
//! (`docs/export.md`): the colliders' groups (the bumper touches only walls,
//! the wheels only the ground), their friction, the ground, and, for a
//! held-level root, the hold (a joint from a fixed anchor to the platform
//! that locks roll and pitch, as in `caster-sim`). The multibody's default
//! DoF damping is replaced by the setting's (0 by default), as in
//! `caster-sim`. Everything read back comes from the engine: generalized
//! velocities, body Jacobians, stored mass properties, solver impulses,
//! converted to f64 only when read.
#![warn(missing_docs)]

use caster_export::{ExportSpec, RobotDescription};
use caster_model::RobotParams;
use caster_model::kinematics::CHAINS;
use caster_sim::{CombineRule, EngineSettings, Placement, RootMode, SimError};
use rapier3d::prelude::*;

mod drive;
mod load;
mod read;
mod rest;

pub use rest::F32_REST_BALANCE_TOL;
mod subject;

pub use subject::RapierUrdfF32;

use load::{Loaded, insert_ground, load, new_world, restore_inertia};

/// How long the loaded robot is stepped at rest before a scene (s), without
/// advancing the clock: it is loaded touching the ground, and Rapier's soft
/// contacts carry the weight only once sunk (`docs/simulation.md`). Only a
/// robot on cylinder wheels settles (ball wheels are placed, `rest.rs`);
/// measured in `tests/urdf_f32.rs`, a step at rest afterwards moves the
/// platform by less than `REST_DRIFT_TOL` there.
pub const F32_REST_SETTLE_S: f64 = 1.0;

/// Where the loaded bodies' inertia tensors come from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Inertia {
    /// Re-set from the file's `<inertial>` principal moments after loading
    /// (the default): `rapier3d-urdf` decomposes every `<inertia>` with
    /// parry's `MassProperties::with_inertia_matrix`, which permutes the
    /// principal axes of tensors below about 1e-5 kg·m², the steering
    /// link's among them (`docs/upstream/parry-small-inertia-eigenvectors.md`).
    #[default]
    FromFile,
    /// As the loader set them: what a user gets today.
    AsLoaded,
}

/// The rapier version of the f32 build (Cargo.toml: `=0.36.1`, the f64
/// build's).
pub const RAPIER_F32_VERSION: &str = "0.36.1";

/// Collision group of the ground.
const GROUND_GROUP: Group = Group::GROUP_1;
/// Collision group of the walls.
const WALL_GROUP: Group = Group::GROUP_2;
/// Collision group of the wheels.
const WHEEL_GROUP: Group = Group::GROUP_3;
/// Collision group of the bumper.
const BUMPER_GROUP: Group = Group::GROUP_4;

/// Indices into the multibody's generalized velocity.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct DofLayout {
    /// First platform DoF: `[vx, vy, vz, ωz]` held level, `[v; ω]` free (world).
    platform: usize,
    steer: [usize; CHAINS],
    spin: [usize; CHAINS],
}

/// The robot loaded from its URDF into an f32 Rapier world.
pub struct UrdfRobot {
    world: PhysicsWorld,
    params: RobotParams,
    settings: EngineSettings,
    platform: RigidBodyHandle,
    links: [RigidBodyHandle; CHAINS],
    wheels: [RigidBodyHandle; CHAINS],
    /// The bumper's colliders (one ball, or a rounded triangle's six parts).
    bumper: Vec<ColliderHandle>,
    /// The ground collider.
    ground: ColliderHandle,
    /// The wheels' colliders.
    wheel_colliders: [ColliderHandle; CHAINS],
    /// The wall colliders, in the order added.
    walls: Vec<ColliderHandle>,
    bumper_radius_m: f64,
    bumper_centre_in_body_m: [f64; 2],
    phi0_rad: [f64; CHAINS],
    dofs: DofLayout,
    time_s: f64,
    push_pending: bool,
    /// The URDF text it was loaded from.
    urdf: String,
    /// Where its inertia tensors come from.
    inertia: Inertia,
}

impl UrdfRobot {
    /// Export the robot `caster-sim` would build from these inputs as URDF,
    /// load it with `rapier3d-urdf` as a multibody at `placement`, and add
    /// what URDF cannot say; the inertia tensors re-set from the file
    /// ([`Inertia::FromFile`]).
    ///
    /// # Errors
    /// Invalid parameters or settings, a file the loader refuses, or a joint
    /// Rapier refuses ([`SimError::Joint`]).
    pub fn build(
        params: &RobotParams,
        settings: &EngineSettings,
        placement: &Placement,
        bumper_centre_in_body_m: [f64; 2],
    ) -> Result<Self, SimError> {
        Self::build_with(
            params,
            settings,
            placement,
            bumper_centre_in_body_m,
            Inertia::FromFile,
        )
    }

    /// [`UrdfRobot::build`] with the inertia tensors from `inertia`.
    ///
    /// # Errors
    /// As [`UrdfRobot::build`].
    pub fn build_with(
        params: &RobotParams,
        settings: &EngineSettings,
        placement: &Placement,
        bumper_centre_in_body_m: [f64; 2],
        inertia: Inertia,
    ) -> Result<Self, SimError> {
        let spec = ExportSpec {
            params,
            settings,
            placement,
            bumper_centre_in_body_m,
        };
        let description = RobotDescription::new(&spec, "the rapier-urdf-f32 subject")?;
        let urdf = caster_export::to_urdf(&description);
        let mut world = new_world(settings);
        let loaded = load(&mut world, &urdf, &description)?;
        if inertia == Inertia::FromFile {
            restore_inertia(&mut world, &loaded, &description);
        }
        let ground = insert_ground(&mut world, settings);
        let mut robot = Self {
            world,
            params: *params,
            settings: *settings,
            platform: loaded.bodies[0],
            links: [loaded.bodies[1], loaded.bodies[2], loaded.bodies[3]],
            wheels: [loaded.bodies[4], loaded.bodies[5], loaded.bodies[6]],
            bumper: loaded.bumper.clone(),
            ground,
            wheel_colliders: loaded.wheel_colliders,
            walls: Vec::new(),
            bumper_radius_m: caster_sim::SimRobot::bumper_radius(
                params,
                settings,
                bumper_centre_in_body_m,
            ),
            bumper_centre_in_body_m,
            phi0_rad: placement.phi_rad,
            dofs: DofLayout {
                platform: 0,
                steer: [0; CHAINS],
                spin: [0; CHAINS],
            },
            time_s: 0.0,
            push_pending: false,
            urdf,
            inertia,
        };
        robot.set_materials(&loaded);
        if settings.root == RootMode::HeldLevel {
            robot.hold_level(placement)?;
        }
        robot.finish_build()?;
        Ok(robot)
    }

    /// The URDF text the robot was loaded from.
    #[must_use]
    pub fn urdf(&self) -> &str {
        &self.urdf
    }

    /// The wheels' and the bumper's groups and coefficients: what the
    /// simulated robot's colliders have and URDF cannot carry.
    fn set_materials(&mut self, loaded: &Loaded) {
        let s = self.settings;
        for h in &loaded.bumper {
            let Some(c) = self.world.colliders.get_mut(*h) else {
                continue;
            };
            c.set_friction(0.0);
            c.set_friction_combine_rule(CoefficientCombineRule::Min);
            c.set_restitution(0.0);
            c.set_restitution_combine_rule(CoefficientCombineRule::Max);
            c.set_collision_groups(InteractionGroups::new(
                BUMPER_GROUP,
                WALL_GROUP,
                InteractionTestMode::And,
            ));
        }
        for &h in &loaded.wheel_colliders {
            if let Some(c) = self.world.colliders.get_mut(h) {
                c.set_friction(s.wheel_friction as Real);
                c.set_friction_combine_rule(combine(s.friction_combine));
                c.set_restitution(0.0);
                c.set_restitution_combine_rule(CoefficientCombineRule::Min);
                c.set_collision_groups(InteractionGroups::new(
                    WHEEL_GROUP,
                    GROUND_GROUP,
                    InteractionTestMode::And,
                ));
            }
        }
    }

    /// Hold the platform level: a joint from a fixed anchor leaving x, y, z
    /// and yaw free, in world axes (the initial heading in frame 2), as
    /// `caster-sim` does.
    fn hold_level(&mut self, placement: &Placement) -> Result<(), SimError> {
        let [x0, y0] = placement.position_m;
        let z_p = self.params.platform_height_m();
        let anchor = self.world.insert_body(RigidBodyBuilder::fixed());
        let joint = GenericJointBuilder::new(JointAxesMask::ANG_X | JointAxesMask::ANG_Y)
            .local_frame1(Pose::from_translation(v3(x0, y0, z_p)))
            .local_frame2(Pose::from_rotation(Rotation::from_rotation_z(
                -placement.heading_rad as Real,
            )))
            .contacts_enabled(false);
        self.world
            .insert_multibody_joint(anchor, self.platform, joint)
            .map(|_| ())
            .ok_or(SimError::Joint("anchor → platform (loaded multibody)"))
    }

    /// Mass properties from the loaded inertials, the setting's DoF damping,
    /// the kinematics up to date, and where each joint's DoF sits.
    fn finish_build(&mut self) -> Result<(), SimError> {
        for h in self.bodies() {
            let colliders = &self.world.colliders;
            if let Some(rb) = self.world.bodies.get_mut(h) {
                rb.recompute_mass_properties_from_colliders(colliders);
            }
        }
        let damping = self.settings.joint_damping as Real;
        let ids: Vec<usize> = self
            .bodies()
            .iter()
            .map(|&h| self.link_id(h))
            .collect::<Result<_, _>>()?;
        let bodies = &mut self.world.bodies;
        let (mb, _) = multibody_mut_of(&mut self.world.multibody_joints, self.platform)?;
        mb.damping_mut().fill(damping);
        mb.forward_kinematics(bodies, true);
        mb.update_rigid_bodies(bodies, true);
        let assembly = |id: usize| -> Result<usize, SimError> {
            Ok(mb
                .link(id)
                .ok_or(SimError::Joint("link lookup"))?
                .assembly_id())
        };
        self.dofs = DofLayout {
            platform: assembly(ids[0])?,
            steer: [assembly(ids[1])?, assembly(ids[2])?, assembly(ids[3])?],
            spin: [assembly(ids[4])?, assembly(ids[5])?, assembly(ids[6])?],
        };
        Ok(())
    }

    fn link_id(&self, body: RigidBodyHandle) -> Result<usize, SimError> {
        self.world
            .multibody_joints
            .rigid_body_link(body)
            .map(|l| l.id)
            .ok_or(SimError::Joint("body is not in the multibody"))
    }

    /// The seven bodies: platform, links, wheels.
    fn bodies(&self) -> [RigidBodyHandle; 7] {
        let [l1, l2, l3] = self.links;
        let [w1, w2, w3] = self.wheels;
        [self.platform, l1, l2, l3, w1, w2, w3]
    }

    fn multibody(&self) -> &Multibody {
        let link = self
            .world
            .multibody_joints
            .rigid_body_link(self.platform)
            .copied()
            .expect("the platform is in the multibody (checked at build)");
        self.world
            .multibody_joints
            .get_multibody(link.multibody)
            .expect("multibody exists (checked at build)")
    }

    fn multibody_mut(&mut self) -> &mut Multibody {
        multibody_mut_of(&mut self.world.multibody_joints, self.platform)
            .expect("checked at build")
            .0
    }

    /// The robot parameters it was built from.
    #[must_use]
    pub fn params(&self) -> &RobotParams {
        &self.params
    }

    /// The engine settings in force.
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
}

impl Clone for UrdfRobot {
    /// A copy that continues exactly as the original would (as
    /// `caster_sim::SimRobot`'s: the pipelines hold only workspace buffers).
    fn clone(&self) -> Self {
        let w = &self.world;
        let world = PhysicsWorld {
            gravity: w.gravity,
            integration_parameters: w.integration_parameters,
            physics_pipeline: PhysicsPipeline::new(),
            collision_pipeline: CollisionPipeline::new(),
            islands: w.islands.clone(),
            broad_phase: w.broad_phase.clone(),
            narrow_phase: w.narrow_phase.clone(),
            bodies: w.bodies.clone(),
            colliders: w.colliders.clone(),
            impulse_joints: w.impulse_joints.clone(),
            multibody_joints: w.multibody_joints.clone(),
            soft_bodies: w.soft_bodies.clone(),
            ccd_solver: CCDSolver::new(),
        };
        Self {
            world,
            params: self.params,
            settings: self.settings,
            platform: self.platform,
            links: self.links,
            wheels: self.wheels,
            bumper: self.bumper.clone(),
            ground: self.ground,
            wheel_colliders: self.wheel_colliders,
            walls: self.walls.clone(),
            bumper_radius_m: self.bumper_radius_m,
            bumper_centre_in_body_m: self.bumper_centre_in_body_m,
            phi0_rad: self.phi0_rad,
            dofs: self.dofs,
            time_s: self.time_s,
            push_pending: self.push_pending,
            urdf: self.urdf.clone(),
            inertia: self.inertia,
        }
    }
}

impl std::fmt::Debug for UrdfRobot {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("UrdfRobot")
            .field("time_s", &self.time_s)
            .field("settings", &self.settings)
            .field("bumper_radius_m", &self.bumper_radius_m)
            .finish_non_exhaustive()
    }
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

/// The f32 engine's combine rule.
fn combine(rule: CombineRule) -> CoefficientCombineRule {
    match rule {
        CombineRule::Average => CoefficientCombineRule::Average,
        CombineRule::Min => CoefficientCombineRule::Min,
        CombineRule::Multiply => CoefficientCombineRule::Multiply,
        CombineRule::Max => CoefficientCombineRule::Max,
    }
}

/// An f32 vector from f64 components (the one place numbers go into the
/// engine).
fn v3(x: f64, y: f64, z: f64) -> Vector {
    Vector::new(x as Real, y as Real, z as Real)
}

/// An f64 triple from an f32 vector (the one place numbers come out).
fn out3(v: Vector) -> [f64; 3] {
    [v.x.into(), v.y.into(), v.z.into()]
}
