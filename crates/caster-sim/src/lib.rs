//! # caster-sim
//!
//! The three-caster robot of `caster-model` in Rapier (`rapier3d-f64`):
//! seven bodies — platform, three steering links, three wheels — joined as
//! one multibody or by impulse joints ([`Joints`]), rolling on a ground plane, built from the same [`caster_model::RobotParams`]
//! and keeping no robot constants of its own. Engine settings that change the
//! physics are explicit in [`EngineSettings`]. See `docs/simulation.md`.
#![warn(missing_docs)]

pub mod bumper;
pub mod robot;
pub mod settings;
pub mod steps;

pub use bumper::{Bumper, Outline};
pub use robot::{
    ChainState, EngineRecord, IMPULSE_REST_SETTLE_S, PLACE_CYLINDER, PairImpulse, Placement,
    RAPIER_VERSION, REST_BALANCE_TOL, REST_WARM_START_STEPS, RestContact, RestFailure, RestRecord,
    SimError, SimRobot, SimState, StateReads, WallMaterial,
};
pub use settings::{
    BumperShape, CombineRule, EngineSettings, Joints, RootMode, SettingsError, SubjectChoice,
    WheelShape,
};

/// The engine's collider handle (the bumper's, a wall's).
pub use rapier3d_f64::geometry::ColliderHandle;
/// The engine's pose type (glam `DPose3`), re-exported for drawing.
pub use rapier3d_f64::math::Pose;
/// The engine's rotation type (glam `DQuat`), re-exported for drawing.
pub use rapier3d_f64::math::Rotation;
