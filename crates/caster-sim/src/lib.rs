//! # caster-sim
//!
//! The three-caster robot of `caster-model` in Rapier (`rapier3d-f64`):
//! seven bodies — platform, three steering links, three wheels — joined as
//! one multibody or by impulse joints ([`Joints`]), rolling on a ground plane, built from the same [`caster_model::RobotParams`]
//! and keeping no robot constants of its own. Engine settings that change the
//! physics are explicit in [`EngineSettings`]. See `docs/simulation.md`.
#![warn(missing_docs)]

pub mod robot;
pub mod subject;

pub use caster_subject::{Bumper, Outline};
pub use caster_subject::{
    BumperShape, CombineRule, EngineSettings, Joints, RootMode, SettingsError, SubjectChoice,
    WheelShape,
};
pub use caster_subject::{
    ChainState, PLACE_CYLINDER, PairImpulse, Placement, RestContact, RestFailure, RestRecord,
    SimError, SimState, StateReads, WallMaterial,
};
/// The boundary's modules, where the rest of this crate's users found them.
pub use caster_subject::{bumper, settings, steps};
pub use robot::{
    EngineRecord, IMPULSE_REST_SETTLE_S, IMPULSE_SAG_S, IMPULSE_SETTLE_COARSE_DT_S,
    IMPULSE_SETTLE_FINE_STEPS, IMPULSE_SETTLE_STABILIZATION_ITERATIONS, RAPIER_VERSION,
    REST_BALANCE_TOL, REST_WARM_START_STEPS, RestPoint, RestSolution, SimRobot,
    rest_compliance_m_per_n, solve_rest_equations, with_rapier_defaults,
};
pub use subject::{HEADLINE_KEYS, RapierImpulseJoints, RapierMultibody};

/// The engine's pose type (glam `DPose3`), re-exported for drawing.
pub use caster_subject::Pose;
/// The engine's rotation type (glam `DQuat`), re-exported for drawing.
pub use caster_subject::Rotation;
/// The engine's collider handle (the bumper's, a wall's).
pub use rapier3d_f64::geometry::ColliderHandle;
