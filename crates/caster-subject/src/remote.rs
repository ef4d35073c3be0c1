//! A [`Subject`](crate::Subject) in another process, call for call: the wire of a subject
//! whose adapter is this repository's own engine code compiled against
//! another release of its engine (`adapters/rapier`, the Rapier subjects at
//! any published `rapier3d-f64`).
//!
//! The subject protocol (`docs/subject-protocol.md`) describes a robot by
//! its URDF and reads bodies back, for engines the harness does not link.
//! An adapter built from the in-process subject's own source needs none of
//! that: each [`Subject`](crate::Subject) call goes over as it is ([`Call`]), the adapter
//! makes the same call on its own subject and answers with every read the
//! trait offers ([`View`]), so the harness reads the numbers the subject
//! computed, not numbers recomputed from bodies. Floats travel as JSON in
//! shortest round-trip form and are parsed exactly (`serde_json`'s
//! `float_roundtrip`): at the release the harness links, the remote subject
//! is the in-process one bit for bit (`tests/tests/rapier_release.rs`).
//!
//! One adapter process holds many instances: a clone of a remote subject
//! is a clone in the adapter ([`Call::Clone`]), numbered by the adapter.
//! Messages are one JSON object a line: a [`Request`] in, a [`Reply`] out.

use caster_model::RobotParams;
use serde::{Deserialize, Serialize};

use crate::mujoco::MujocoSettings;
use crate::profile::EngineOptions;
use crate::settings::{CombineRule, EngineSettings, RootMode};
use crate::state::{
    PairImpulse, Placement, RestFailure, RestRecord, SimError, SimState, WallMaterial,
};
use crate::subject::{BuildSpec, DrawnSubject, MAX_WALLS};

/// The version of this wire; the handshake must agree on it.
pub const REMOTE_VERSION: u32 = 1;

/// A [`BuildSpec`] that owns its parts, as it travels.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct OwnedBuildSpec {
    /// [`BuildSpec::robot`].
    pub robot: RobotParams,
    /// [`BuildSpec::settings`].
    pub settings: EngineSettings,
    /// [`BuildSpec::placement`].
    pub placement: Placement,
    /// [`BuildSpec::bumper_offset_m`].
    pub bumper_offset_m: [f64; 2],
    /// [`BuildSpec::mujoco`].
    pub mujoco: MujocoSettings,
    /// [`BuildSpec::options`].
    pub options: EngineOptions,
}

impl OwnedBuildSpec {
    /// The spec's parts, owned.
    #[must_use]
    pub fn of(spec: &BuildSpec<'_>) -> Self {
        Self {
            robot: *spec.robot,
            settings: *spec.settings,
            placement: *spec.placement,
            bumper_offset_m: spec.bumper_offset_m,
            mujoco: *spec.mujoco,
            options: spec.options.clone(),
        }
    }

    /// The spec, borrowing these parts.
    #[must_use]
    pub fn spec(&self) -> BuildSpec<'_> {
        BuildSpec {
            robot: &self.robot,
            settings: &self.settings,
            placement: &self.placement,
            bumper_offset_m: self.bumper_offset_m,
            mujoco: &self.mujoco,
            options: &self.options,
        }
    }
}

/// One [`Subject`](crate::Subject) call (or an instance's birth and death).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Call {
    /// The handshake: which subject the harness wants, and the wire's version.
    Hello {
        /// The subject's name ([`Subject::NAME`](crate::Subject::NAME) on the adapter's side).
        subject: String,
        /// [`REMOTE_VERSION`].
        version: u32,
    },
    /// [`Subject::build`](crate::Subject::build): a new instance.
    Build(Box<OwnedBuildSpec>),
    /// `Clone::clone` of the instance: a new instance.
    Clone,
    /// The instance is dropped.
    Drop,
    /// [`Subject::step`](crate::Subject::step).
    Step,
    /// [`Subject::place_at_rest`](crate::Subject::place_at_rest).
    PlaceAtRest,
    /// [`Subject::stop`](crate::Subject::stop).
    Stop,
    /// [`Subject::set_dt`](crate::Subject::set_dt).
    SetDt {
        /// Time step (s).
        dt_s: f64,
    },
    /// [`Subject::set_bumper_restitution`](crate::Subject::set_bumper_restitution).
    SetBumperRestitution {
        /// Coefficient of restitution.
        restitution: f64,
        /// How it combines with the wall's.
        combine: CombineRule,
    },
    /// [`Subject::add_wall`](crate::Subject::add_wall).
    AddWall {
        /// A point of the wall's face (m).
        point_m: [f64; 2],
        /// Its inward normal, world.
        normal_in_world: [f64; 2],
        /// Its coefficients.
        material: Material,
    },
    /// [`Subject::set_twist`](crate::Subject::set_twist).
    SetTwist {
        /// `[vx, vy, ω]`, platform frame.
        twist_in_body: [f64; 3],
    },
    /// [`Subject::push_platform`](crate::Subject::push_platform).
    PushPlatform {
        /// Impulse (N·s), world.
        impulse_in_world: [f64; 3],
        /// Where it acts (m), world.
        point_in_world: [f64; 3],
    },
}

/// [`WallMaterial`] as it travels.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Material {
    /// [`WallMaterial::restitution`].
    pub restitution: f64,
    /// [`WallMaterial::restitution_combine`].
    pub restitution_combine: CombineRule,
    /// [`WallMaterial::friction`].
    pub friction: f64,
    /// [`WallMaterial::friction_combine`].
    pub friction_combine: CombineRule,
}

impl From<&WallMaterial> for Material {
    fn from(m: &WallMaterial) -> Self {
        Self {
            restitution: m.restitution,
            restitution_combine: m.restitution_combine,
            friction: m.friction,
            friction_combine: m.friction_combine,
        }
    }
}

impl From<Material> for WallMaterial {
    fn from(m: Material) -> Self {
        Self {
            restitution: m.restitution,
            restitution_combine: m.restitution_combine,
            friction: m.friction,
            friction_combine: m.friction_combine,
        }
    }
}

/// A call to one instance (0 for `hello` and `build`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Request {
    /// The instance the call is for.
    pub instance: u32,
    /// The call.
    pub call: Call,
}

/// Every read of an instance, after each call that may change it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct View {
    /// [`Subject::time_s`](crate::Subject::time_s).
    pub time_s: f64,
    /// [`Subject::state`](crate::Subject::state).
    pub state: SimState,
    /// [`Subject::kinetic_energy_j`](crate::Subject::kinetic_energy_j).
    pub kinetic_energy_j: f64,
    /// [`Subject::wheel_slip_m_per_s`](crate::Subject::wheel_slip_m_per_s).
    pub wheel_slip_m_per_s: [[f64; 2]; 3],
    /// [`Subject::bumper_radius_m`](crate::Subject::bumper_radius_m).
    pub bumper_radius_m: f64,
    /// [`Subject::wall_impulse`](crate::Subject::wall_impulse) of each wall.
    pub walls: [PairImpulse; MAX_WALLS],
    /// [`Subject::wheel_ground_impulses`](crate::Subject::wheel_ground_impulses).
    pub wheels: [PairImpulse; 3],
    /// [`DrawnSubject::body_poses`]: platform, links, wheels, each
    /// `[x, y, z, qx, qy, qz, qw]`.
    pub poses: [[f64; 7]; 7],
    /// [`Subject::engine_record`](crate::Subject::engine_record): its headline, root and record.
    pub engine: RemoteEngine,
}

/// An [`crate::EngineReport`] as it travels (its headline keys are the
/// receiving side's constant).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RemoteEngine {
    /// [`crate::EngineReport::headline`].
    pub headline: String,
    /// [`crate::EngineReport::root`].
    pub root: RootMode,
    /// [`crate::EngineReport::record`].
    pub record: serde_json::Value,
}

/// What went wrong, as it travels: a rest failure keeps its kind (the
/// harness tells them apart), anything else its message.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RemoteError {
    /// [`SimError::Rest`].
    Rest(RestFailure),
    /// Any other error, by its message.
    Other(String),
}

impl From<&SimError> for RemoteError {
    fn from(e: &SimError) -> Self {
        match e {
            SimError::Rest(f) => Self::Rest(*f),
            other => Self::Other(other.to_string()),
        }
    }
}

impl From<RemoteError> for SimError {
    fn from(e: RemoteError) -> Self {
        match e {
            RemoteError::Rest(f) => Self::Rest(f),
            RemoteError::Other(message) => Self::Remote(message),
        }
    }
}

/// What a call gives back.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct Answer {
    /// The new instance (`build`, `clone`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub instance: Option<u32>,
    /// The instance's reads after the call.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub view: Option<Box<View>>,
    /// `place_at_rest`'s record.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub rest: Option<RestRecord>,
    /// `hello`: the engine's version as the adapter was built.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub engine_version: Option<String>,
}

/// A reply: the answer, or the call's error.
pub type Reply = Result<Answer, RemoteError>;

/// The view of a subject: every read the trait offers.
#[must_use]
pub fn view_of<S: DrawnSubject>(s: &S) -> View {
    let (platform, links, wheels) = s.body_poses();
    let pose = |p: crate::Pose| {
        let q = p.rotation;
        let t = p.translation;
        [t.x, t.y, t.z, q.x, q.y, q.z, q.w]
    };
    let record = s.engine_record();
    View {
        time_s: s.time_s(),
        state: s.state(),
        kinetic_energy_j: s.kinetic_energy_j(),
        wheel_slip_m_per_s: s.wheel_slip_m_per_s(),
        bumper_radius_m: s.bumper_radius_m(),
        walls: std::array::from_fn(|k| s.wall_impulse(k)),
        wheels: s.wheel_ground_impulses(),
        poses: [
            pose(platform),
            pose(links[0]),
            pose(links[1]),
            pose(links[2]),
            pose(wheels[0]),
            pose(wheels[1]),
            pose(wheels[2]),
        ],
        engine: RemoteEngine {
            headline: record.headline(),
            root: record.root(),
            record: record.record().clone(),
        },
    }
}

mod serve;
pub use serve::{Server, serve};
