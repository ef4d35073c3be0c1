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
use nalgebra::Vector3;
use rapier3d_f64::prelude::*;

use crate::bumper::Bumper;
use crate::settings::{EngineSettings, Joints, RootMode, SettingsError, WheelShape};

mod build;
mod drive;
mod impulse;
mod read;
mod record;
mod rest;

pub use drive::WallMaterial;
pub use impulse::IMPULSE_REST_SETTLE_S;
pub use record::{EngineRecord, RAPIER_VERSION};
pub use rest::{
    PLACE_CYLINDER, REST_BALANCE_TOL, REST_WARM_START_STEPS, RestContact, RestFailure, RestRecord,
};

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
    /// An engine refused the robot's file (the loader's own message).
    #[error("the engine refused the robot: {0}")]
    Load(String),
    /// A child-process subject's adapter failed (it timed out, exited,
    /// wrote what is not the protocol, or refused a request): the
    /// protocol's message, with the child's last stderr lines.
    #[error("the child-process subject failed: {0}")]
    Process(String),
    /// The robot cannot be placed at rest where it stands.
    #[error("cannot place the robot at rest: {0}")]
    Rest(RestFailure),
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
    /// All 12 generalized velocities in the spatial model's coordinates
    /// ([`SimRobot::spatial_velocity`]).
    pub spatial_velocity: [f64; 12],
}

/// What an engine reads of its robot, from which [`SimState`] follows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StateReads {
    /// Simulated time (s).
    pub time_s: f64,
    /// Platform centre `C` in the world (m).
    pub position_m: [f64; 3],
    /// Platform heading `β` (rad).
    pub heading_rad: f64,
    /// Velocity of `C`, world frame (m/s).
    pub velocity_of_c_in_world: [f64; 3],
    /// Platform angular velocity, world frame (rad/s).
    pub angular_velocity_in_world: [f64; 3],
    /// Steering angles `φ` (rad).
    pub phi_rad: [f64; CHAINS],
    /// The 12 spatial velocities (platform body frame, then `φ̇`, `θ̇`).
    pub spatial_velocity: [f64; 12],
}

impl SimState {
    /// The state from an engine's reads: the planar twist is `C`'s velocity
    /// turned into the heading's frame and the yaw rate; each chain's
    /// `η̇ = ω − φ̇` (every subject reads its state this way).
    #[must_use]
    pub fn from_reads(r: &StateReads) -> Self {
        let (s, c) = r.heading_rad.sin_cos();
        let [vx, vy, vz] = r.velocity_of_c_in_world;
        let twist = [
            c * vx + s * vy,
            -s * vx + c * vy,
            r.angular_velocity_in_world[2],
        ];
        let nu = r.spatial_velocity;
        let chains = std::array::from_fn(|i| ChainState {
            phi_rad: r.phi_rad[i],
            eta_dot: twist[2] - nu[6 + i],
            theta_dot: nu[9 + i],
            phi_dot: nu[6 + i],
        });
        Self {
            time_s: r.time_s,
            position_m: r.position_m,
            heading_rad: r.heading_rad,
            twist_in_body: twist,
            vertical_velocity_m_per_s: vz,
            chains,
            spatial_velocity: nu,
        }
    }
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

/// Impulses on several colliders of one body against the same other (a
/// bumper made of several parts against a wall) add up.
impl std::iter::Sum for PairImpulse {
    fn sum<I: Iterator<Item = Self>>(iter: I) -> Self {
        iter.fold(Self::default(), |a, b| Self {
            normal_n_s: a.normal_n_s + b.normal_n_s,
            normal_on_first_in_world: std::array::from_fn(|k| {
                a.normal_on_first_in_world[k] + b.normal_on_first_in_world[k]
            }),
            tangential_n_s: a.tangential_n_s + b.tangential_n_s,
            points: a.points + b.points,
        })
    }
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
