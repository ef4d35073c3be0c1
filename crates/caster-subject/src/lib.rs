//! # caster-subject
//!
//! The engine boundary, low in the graph: the [`Subject`] trait a scene run
//! drives, and every type it speaks (the state read back, contact
//! impulses, engine settings, the rest record, errors, the engine report).
//! The harness depends on this crate and on no engine; each engine's
//! adapter is a crate that implements [`Subject`] (`caster-sim`,
//! `caster-sim-f32`, `caster-mujoco`, `caster-process`), and one registry
//! above the harness (`caster-registry`) maps a subject's name to its type.
//!
//! Its only geometry dependency is parry (the collision library Rapier is
//! built on, no engine): the bumper's outline and where it meets a wall
//! come from parry's contact query ([`bumper`]).
#![warn(missing_docs)]

pub mod bumper;
pub mod mujoco;
pub mod profile;
pub mod remote;
pub mod settings;
pub mod state;
pub mod steps;
pub mod subject;

pub use bumper::{Bumper, Outline};
pub use mujoco::MujocoSettings;
pub use profile::{EngineOptions, OptionValue, Profile, ProfileRecord};
pub use settings::{
    BumperShape, CombineRule, EngineSettings, FrictionModel, Joints, RootMode, SettingsError,
    SubjectChoice, WheelShape,
};
pub use state::{
    ChainState, PLACE_CYLINDER, PairImpulse, Placement, RestContact, RestFailure, RestRecord,
    SimError, SimState, StateReads, WallMaterial, platform_twist_in_body,
};
pub use subject::{
    BuildSpec, DrawnSubject, EngineBounce, EngineReport, MAX_WALLS, Precision, SettingsRecord,
    Subject, SubjectFacts,
};

/// The pose type every subject draws with (glam `DPose3`, parry's).
pub use parry3d_f64::math::Pose;
/// The rotation type of [`Pose`] (glam `DQuat`).
pub use parry3d_f64::math::Rotation;
