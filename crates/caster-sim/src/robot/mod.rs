//! The seven-body robot in Rapier, built from [`RobotParams`]: one
//! multibody, or seven rigid bodies on impulse joints ([`Joints`]; the
//! second formulation's reads and writes are in `impulse.rs`).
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
//!   ground; a bumper on the platform (a ball, or a rounded triangle
//!   containing that ball: [`crate::bumper`]), large enough that no wheel or
//!   link reaches a wall first, touches only walls. Links have no collider.

use caster_model::RobotParams;
use caster_model::kinematics::CHAINS;
use rapier3d_f64::prelude::*;

use crate::bumper::Bumper;
use crate::settings::{EngineSettings, Joints, RootMode, WheelShape};

mod build;
mod compat;
mod drive;
mod impulse;
mod read;
mod record;
mod rest;

pub use caster_subject::{
    ChainState, PLACE_CYLINDER, PairImpulse, Placement, RestContact, RestFailure, RestRecord,
    SimError, SimState, StateReads, WallMaterial,
};
pub use impulse::{
    IMPULSE_REST_SETTLE_S, IMPULSE_SAG_S, IMPULSE_SETTLE_COARSE_DT_S, IMPULSE_SETTLE_FINE_STEPS,
    IMPULSE_SETTLE_STABILIZATION_ITERATIONS,
};
pub use record::{EngineRecord, RAPIER_VERSION, with_rapier_defaults};
pub use rest::{
    REST_BALANCE_TOL, REST_WARM_START_STEPS, RestPoint, RestSolution, rest_compliance_m_per_n,
    solve_rest_equations,
};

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

/// The robot in a Rapier world.
pub struct SimRobot {
    /// The Rapier world (public so that tests and the harness can inspect it).
    pub world: PhysicsWorld,
    params: RobotParams,
    settings: EngineSettings,
    joints: Joints,
    platform: RigidBodyHandle,
    links: [RigidBodyHandle; CHAINS],
    wheels: [RigidBodyHandle; CHAINS],
    /// The ground collider.
    pub ground: ColliderHandle,
    /// The bumper collider.
    pub bumper: ColliderHandle,
    /// The wheel colliders.
    pub wheel_colliders: [ColliderHandle; CHAINS],
    bumper_geometry: Bumper,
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
            // Releases before 0.36 have neither the collision pipeline nor
            // soft bodies in their world (adapters/rapier/build-engine.rs).
            #[cfg(not(rapier_before_0_36))]
            collision_pipeline: rapier3d_f64::prelude::CollisionPipeline::new(),
            islands: w.islands.clone(),
            broad_phase: w.broad_phase.clone(),
            narrow_phase: w.narrow_phase.clone(),
            bodies: w.bodies.clone(),
            colliders: w.colliders.clone(),
            impulse_joints: w.impulse_joints.clone(),
            multibody_joints: w.multibody_joints.clone(),
            #[cfg(not(rapier_before_0_36))]
            soft_bodies: w.soft_bodies.clone(),
            ccd_solver: rapier3d_f64::prelude::CCDSolver::new(),
        };
        Self {
            world,
            params: self.params,
            settings: self.settings,
            joints: self.joints,
            platform: self.platform,
            links: self.links,
            wheels: self.wheels,
            ground: self.ground,
            bumper: self.bumper,
            wheel_colliders: self.wheel_colliders,
            bumper_geometry: self.bumper_geometry,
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
            .field("bumper_geometry", &self.bumper_geometry)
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
    fn link_id(set: &MultibodyJointSet, body: RigidBodyHandle) -> Result<usize, SimError> {
        set.rigid_body_link(body)
            .map(|l| l.id)
            .ok_or(SimError::Joint("body is not in the multibody"))
    }

    /// The seven bodies: platform, links, wheels (the build order).
    fn bodies(&self) -> [RigidBodyHandle; 7] {
        let [l1, l2, l3] = self.links;
        let [w1, w2, w3] = self.wheels;
        [self.platform, l1, l2, l3, w1, w2, w3]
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

    /// Bumper radius: its inscribed circle's (m).
    #[must_use]
    pub fn bumper_radius_m(&self) -> f64 {
        self.bumper_geometry.radius_m
    }

    /// Bumper centre, body frame (m).
    #[must_use]
    pub fn bumper_centre_in_body_m(&self) -> [f64; 2] {
        self.bumper_geometry.centre_xy_m()
    }

    /// The bumper's outline and where it is.
    #[must_use]
    pub fn bumper_geometry(&self) -> &Bumper {
        &self.bumper_geometry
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

    /// How the bodies are joined.
    #[must_use]
    pub fn joints(&self) -> Joints {
        self.joints
    }

    /// World pose of a body of the robot, from the multibody's forward
    /// kinematics (or the rigid body's own pose on impulse joints).
    fn body_pose(&self, body: RigidBodyHandle) -> Pose {
        if self.joints == Joints::Impulse {
            return *self.world.bodies[body].position();
        }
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
        if self.joints == Joints::Impulse {
            return self.phi_rad_impulse();
        }
        let (mb, _) = self.multibody();
        std::array::from_fn(|i| {
            let id = Self::link_id(&self.world.multibody_joints, self.links[i])
                .expect("link in multibody");
            self.phi0_rad[i] + mb.link(id).expect("link exists").joint().coords()[3]
        })
    }
}

/// A combine rule in Rapier's terms.
pub(crate) trait ToRapier {
    /// Rapier's rule of the same name.
    fn to_rapier(self) -> CoefficientCombineRule;
}

impl ToRapier for crate::settings::CombineRule {
    fn to_rapier(self) -> CoefficientCombineRule {
        use crate::settings::CombineRule as R;
        match self {
            R::Average => CoefficientCombineRule::Average,
            R::Min => CoefficientCombineRule::Min,
            R::Multiply => CoefficientCombineRule::Multiply,
            R::Max => CoefficientCombineRule::Max,
        }
    }
}
