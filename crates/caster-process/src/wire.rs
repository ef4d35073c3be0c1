//! The messages of the subject protocol, version [`PROTOCOL_VERSION`]
//! (`docs/subject-protocol.md`): one JSON object a line each way.
//!
//! A request is `{"id": n, "op": "...", ...}`; its reply is
//! `{"id": n, "ok": true, ...}` or `{"id": n, "ok": false, "error": "..."}`.
//! Every reply that follows a change of state carries the [`Readings`], so
//! a read never needs a round trip of its own.

use std::collections::BTreeMap;

use caster_sim::{PairImpulse, RootMode};
use caster_subject::EngineOptions;
use serde::{Deserialize, Serialize};

/// The protocol version this harness speaks; `hello` must answer it.
pub const PROTOCOL_VERSION: u32 = 4;

/// A request, without its id (the [`crate::Connection`] numbers them).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "op", rename_all = "snake_case")]
pub enum Request {
    /// The handshake: the harness's protocol version, and that it takes
    /// packed readings (`crate::packed`).
    Hello {
        /// [`PROTOCOL_VERSION`].
        protocol: u32,
        /// The harness takes `readings_packed` in place of `readings`.
        packed_readings: bool,
    },
    /// Build (or rebuild: the world is reset) the robot from its URDF.
    Build(Box<BuildRequest>),
    /// Bring the robot, built touching the ground, to rest on its wheels
    /// without advancing the clock.
    Rest,
    /// Advance `n` time steps.
    Step {
        /// Steps.
        n: u32,
    },
    /// Set the generalized velocities (positions kept).
    SetVelocity {
        /// Platform frame origin's velocity and the platform's angular
        /// velocity in the platform's frame, then each steering joint's
        /// rate, then each wheel joint's (12 for the robot).
        nu: Vec<f64>,
    },
    /// Every velocity to zero, positions kept.
    Stop,
    /// Change the time step.
    SetDt {
        /// Time step (s).
        dt_s: f64,
    },
    /// Place, move or remove the walls: the list replaces every wall
    /// (empty: none), at most [`caster_subject::MAX_WALLS`] of them; the
    /// readings' `walls` follow its order (since version 3).
    Wall {
        /// The walls, in order.
        walls: Vec<WallRequest>,
    },
    /// Apply an impulse to the platform during the next step.
    Push {
        /// Impulse (N·s), world frame.
        impulse_in_world: [f64; 3],
        /// Where it acts, world frame (m).
        point_in_world: [f64; 3],
    },
    /// Every engine setting in force.
    Record,
    /// The state, as an opaque value `restore` takes back.
    Save,
    /// Return to a saved state.
    Restore {
        /// What `save` gave.
        state: serde_json::Value,
    },
    /// Exit (the reply comes first).
    Bye,
}

impl Request {
    /// The request's `op`, for messages.
    #[must_use]
    pub fn op(&self) -> &'static str {
        match self {
            Self::Hello { .. } => "hello",
            Self::Build(_) => "build",
            Self::Rest => "rest",
            Self::Step { .. } => "step",
            Self::SetVelocity { .. } => "set_velocity",
            Self::Stop => "stop",
            Self::SetDt { .. } => "set_dt",
            Self::Wall { .. } => "wall",
            Self::Push { .. } => "push",
            Self::Record => "record",
            Self::Save => "save",
            Self::Restore { .. } => "restore",
            Self::Bye => "bye",
        }
    }
}

/// Everything the adapter needs to build the robot.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BuildRequest {
    /// The URDF text `caster export urdf` writes for this robot.
    pub urdf: String,
    /// The MJCF text `caster export mjcf` writes for the same robot, sent
    /// only to an adapter whose handshake lists `mjcf` in `descriptions`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mjcf: Option<String>,
    /// Free 6-DoF platform, or held level (roll and pitch locked).
    pub root: RootMode,
    /// Where the platform frame starts.
    pub pose: RootPose,
    /// Time step (s).
    pub dt_s: f64,
    /// Gravity, along −z (m/s²).
    pub gravity_m_per_s2: f64,
    /// The wheel–ground friction coefficient, as the scene states it.
    pub ground_friction: f64,
    /// Viscous damping of every steering and wheel joint (N·m·s/rad).
    pub joint_damping: f64,
    /// Which links carry the bumper and the wheels (contact filtering).
    pub roles: Roles,
    /// The links whose poses and velocities every reading carries, in order.
    pub bodies: Vec<String>,
    /// The steering joints, chain by chain.
    pub steering_joints: Vec<String>,
    /// The wheel joints, chain by chain.
    pub wheel_joints: Vec<String>,
    /// The engine's own settings the run's profile sets, by the names the
    /// adapter's `hello` lists (since version 4): every option left out is
    /// at the engine's default, and the adapter refuses a name it does not
    /// take.
    pub options: EngineOptions,
}

/// The root link's starting pose.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct RootPose {
    /// The platform frame's origin (`C` at the steering-joint height), world (m).
    pub position_m: [f64; 3],
    /// Heading about z (rad).
    pub heading_rad: f64,
}

/// Contact roles: the bumper touches only walls, each wheel only the ground.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Roles {
    /// The link that carries the bumper.
    pub bumper: String,
    /// The wheel links.
    pub wheels: Vec<String>,
}

/// The wall as the adapter builds it: a half-space and its coefficients,
/// already combined with the bumper's.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct WallRequest {
    /// A point of the wall's face (m).
    pub point_m: [f64; 2],
    /// Its inward normal (towards the robot), world.
    pub normal_in_world: [f64; 2],
    /// Coefficient of restitution of the bumper–wall contact.
    pub restitution: f64,
    /// Friction coefficient of the bumper–wall contact.
    pub friction: f64,
}

/// The reply to `hello`.
#[derive(Debug, Clone, PartialEq, Default, Deserialize, Serialize)]
pub struct Hello {
    /// The adapter's protocol version.
    pub protocol: u32,
    /// The engine's name.
    pub engine: String,
    /// The engine's version.
    pub version: String,
    /// The adapter's own name and version.
    #[serde(default)]
    pub adapter: String,
    /// The roots it can build (`free`, `held_level`).
    #[serde(default)]
    pub roots: Vec<RootMode>,
    /// How it comes to rest: `placed` (from its contact law) or `settled`.
    #[serde(default)]
    pub rest: String,
    /// It sends packed readings (`readings_packed`) from now on; an adapter
    /// that does not know them leaves this out and sends `readings`.
    #[serde(default)]
    pub packed_readings: bool,
    /// Every engine option the adapter takes in `build`, each with the
    /// engine's default (`null`: the engine without the setting, such as a
    /// rigid contact; since version 4).
    #[serde(default)]
    pub options: BTreeMap<String, serde_json::Value>,
    /// The robot descriptions the adapter reads besides the URDF, each
    /// then sent in `build` too ([`DESCRIPTIONS`]).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub descriptions: Vec<String>,
    /// The engine's floating-point precision: `float64` (left out) or
    /// `float32` (Warp's, Newton's), which sets the conformance suite's
    /// rounding tolerances.
    #[serde(default)]
    pub precision: Precision,
}

pub use caster_subject::Precision;

/// The robot descriptions besides the URDF an adapter can ask for in its
/// handshake: `mjcf`, the file `caster export mjcf` writes (MuJoCo's own
/// format, so that a MuJoCo adapter compiles exactly the model the
/// in-process `mujoco` subject compiles).
pub const DESCRIPTIONS: [&str; 1] = ["mjcf"];

/// A body's frame and its origin's velocity, world frame.
#[derive(Debug, Clone, Copy, PartialEq, Deserialize, Serialize)]
pub struct BodyReading {
    /// Frame origin (m).
    pub position_m: [f64; 3],
    /// Frame orientation, quaternion `(x, y, z, w)`.
    pub orientation_xyzw: [f64; 4],
    /// Velocity of the frame origin (m/s).
    pub velocity_m_per_s: [f64; 3],
    /// Angular velocity (rad/s).
    pub angular_velocity_rad_per_s: [f64; 3],
}

/// The impulses of one step between two bodies (first: the robot's).
#[derive(Debug, Clone, Copy, PartialEq, Default, Deserialize, Serialize)]
pub struct ImpulseReading {
    /// Sum of the normal impulses (N·s).
    pub normal_n_s: f64,
    /// Sum of the tangential impulses' magnitudes (N·s).
    pub tangential_n_s: f64,
    /// Contact points that carried impulse.
    pub points: usize,
    /// The normal impulse on the robot's body, world (N·s).
    pub normal_on_first_in_world: [f64; 3],
    /// The tangential (friction) impulse on the robot's body, world, the
    /// vector sum over the points (N·s; since version 2).
    pub tangential_on_first_in_world: [f64; 3],
    /// The moment of both on the robot's body about the world origin,
    /// `Σ r × (P_n + P_t)` with `r` each point's position on the robot
    /// (N·m·s; since version 2).
    pub moment_on_first_about_origin_in_world: [f64; 3],
}

impl From<ImpulseReading> for PairImpulse {
    fn from(r: ImpulseReading) -> Self {
        Self {
            normal_n_s: r.normal_n_s,
            normal_on_first_in_world: r.normal_on_first_in_world,
            tangential_on_first_in_world: r.tangential_on_first_in_world,
            moment_on_first_about_origin_in_world: r.moment_on_first_about_origin_in_world,
            tangential_n_s: r.tangential_n_s,
            points: r.points,
        }
    }
}

/// What the adapter reads of its world after a request that changes it.
#[derive(Debug, Clone, PartialEq, Default, Deserialize, Serialize)]
pub struct Readings {
    /// Simulated time since the build (s).
    pub time_s: f64,
    /// The bodies of [`BuildRequest::bodies`], in that order.
    pub bodies: Vec<BodyReading>,
    /// Steering joint positions (rad, from the file's zero).
    pub steering_rad: Vec<f64>,
    /// Steering joint rates (rad/s).
    pub steering_rate_rad_per_s: Vec<f64>,
    /// Wheel joint rates (rad/s).
    pub wheel_rate_rad_per_s: Vec<f64>,
    /// Kinetic energy of every body, from the engine's own masses (J).
    pub kinetic_energy_j: f64,
    /// The last step's bumper–wall impulses, one per wall of the last
    /// `wall` request in its order, [`caster_subject::MAX_WALLS`] of them
    /// (zero for a wall not placed; since version 3).
    pub walls: Vec<ImpulseReading>,
    /// The last step's wheel–ground impulses, wheel by wheel.
    pub wheels: Vec<ImpulseReading>,
}

/// How the adapter came to rest (the reply to `rest`).
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
pub struct RestReply {
    /// `placed` or `settled`.
    pub method: String,
    /// Steps it took (settled) or 0.
    #[serde(default)]
    pub steps: usize,
    /// How far the platform went down (m).
    pub platform_drop_m: f64,
    /// Roll and pitch at rest (rad).
    pub platform_tilt_rad: [f64; 2],
}
