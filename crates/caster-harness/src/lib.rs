//! # caster-harness
//!
//! Wall-collision validation scenes: the analytic model (`caster-model`) and
//! the Rapier robot (`caster-sim`) side by side. The only crate that knows the
//! scene file format. See `docs/scenes.md` and `docs/validation.md`.
#![warn(missing_docs)]

pub mod report;
pub mod run;
pub mod scene;

pub use report::{ValidationReport, load_scenes, run_scenes, run_scenes_with, scene_id};
pub use run::{
    NoObserver, Phase, SceneObserver, SceneReport, SettleCache, StepRecord, WallGeometry,
    run_scene, run_scene_cached, run_scene_observed, settle_key,
};
pub use scene::{RestitutionMode, Scene, SceneError, scene_files};
