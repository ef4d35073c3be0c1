//! # caster-registry
//!
//! The subjects by name, in one place above the harness: every engine the
//! project knows ([`KNOWN_SUBJECTS`]), which are built and which answer
//! here ([`subjects`], [`subject_list`]), a name turned into its type
//! ([`with_subject`]), whether each is judged and why not, and scenes run
//! on subjects named at run time ([`run_subjects`], [`run_scene_as`]).
//!
//! The harness (`caster-harness`) runs a scene on any
//! [`caster_subject::Subject`] and depends on no engine; each engine is a
//! crate that implements the trait (`caster-sim`, `caster-sim-f32`,
//! `caster-mujoco`, `caster-process` for child processes). This crate is
//! where they meet. Adding an engine is a crate with a `Subject` (or, for
//! an engine without Rust bindings, an adapter speaking the subject
//! protocol and an [`caster_process::Adapter`] like [`bullet::BulletAdapter`]),
//! and a line here; the harness does not change.
//!
//! Everything of the harness is re-exported, so that the tools above (the
//! CLI, sweeps, the viewer, the reproduction) name one crate.
#![warn(missing_docs)]

pub mod avian;
pub mod baseline;
pub mod bullet;
pub mod dart;
pub mod drake;
pub mod mujoco_python;
pub mod mujoco_warp;
pub mod newton;
pub mod process;
pub mod profiles;
mod python;
pub mod rapier_release;
pub mod registry;
pub mod releases;
pub mod run;

pub use caster_harness::*;
pub use caster_mujoco::MUJOCO_NAME;
#[cfg(feature = "mujoco")]
pub use caster_mujoco::Mujoco;
pub use caster_process::{Adapter, ProcessRecord, ProcessSubject};
pub use caster_sim::{RapierImpulseJoints, RapierMultibody};
pub use caster_sim_f32::RapierUrdfF32;
pub use caster_subject::{EngineOptions, OptionValue, Profile, ProfileRecord};

pub use avian::{AVIAN_NAME, Avian, AvianAdapter};
pub use baseline::{Baseline, BaselineError, Comparison, Thresholds};
pub use bullet::{BULLET_NAME, Bullet, BulletAdapter};
pub use dart::{DART_NAME, Dart, DartAdapter};
pub use drake::{DRAKE_NAME, Drake, DrakeAdapter};
pub use mujoco_python::{MUJOCO_PYTHON_NAME, MujocoPython, MujocoPythonAdapter};
pub use mujoco_warp::{MUJOCO_WARP_NAME, MujocoWarp, MujocoWarpAdapter};
pub use newton::{NEWTON_STEEL_NAME, NewtonSteel, NewtonSteelAdapter};
pub use profiles::{ProfileError, Profiles, configure, configure_with};
pub use rapier_release::{
    RAPIER_RELEASE_IMPULSE_NAME, RAPIER_RELEASE_MULTIBODY_NAME, RapierReleaseImpulseJoints,
    RapierReleaseMultibody,
};
pub use registry::{
    ForSubject, KNOWN_SUBJECTS, NAMED_ONLY, PROCESS_SUBJECTS, SUBJECTS, SubjectInfo,
    child_process_subjects, engine_bounce_of, facts_of, is_judged, known_facts, measured_because,
    subject_list, subjects, with_subject,
};
pub use releases::{RELEASE_ENVIRONMENTS, ReleaseEnvironment};
pub use run::{
    ProfileChoice, Selection, SubjectFilter, run_scene, run_scene_as, run_scene_observed,
    run_scenes, run_subjects, run_subjects_traced, run_subjects_with,
};

/// The validation report of scene reports, summarized by the known
/// subjects' facts ([`ValidationReport::new`] with [`known_facts`]).
#[must_use]
pub fn validation_report(scenes: Vec<SceneReport>) -> ValidationReport {
    ValidationReport::new(scenes, &known_facts())
}
