//! # caster-harness
//!
//! Wall-collision validation scenes: the analytic model (`caster-model`) and
//! a simulated robot side by side. The only crate that knows the scene file
//! format. See `docs/scenes.md` and `docs/validation.md`.
//!
//! A scene run is a pipeline of small parts, each tested on its own:
//!
//! | module | part |
//! |---|---|
//! | [`scene`] | the scene file, parsed and checked, errors located at file:line:column |
//! | `caster-subject` | the engine boundary: the [`Subject`] trait the run drives (no engine here: the registry, `caster-registry`, names them) |
//! | [`rest`] | how the robot comes to rest, placed or settled (the specification's serialized form is the cache key) and the cache |
//! | [`episode`] | the impact episode as a state machine (approaching, in contact, pushed, done) |
//! | [`predict`] | pure: the model's predictions, the measurement, the errors |
//! | [`judge`] | pure: the verdict |
//! | [`cylinder`] | the reference for cylinder wheels on a free root, or why an impact has none |
//! | [`run`] | the pipeline end to end, with observers for recordings |
//! | [`report`] | what a scene reports |
//! | [`batch`], [`validation`] | many scenes in parallel and their summary |
//!
//! Durations become step counts with [`caster_subject::steps`].
//!
//! ```no_run
//! use caster_harness::{NoObserver, Scene, run_scene_on};
//! # fn run<S: caster_harness::Subject>() -> Result<(), caster_harness::SceneError> {
//! let scene = Scene::from_file("scenes/fig08-headon-plastic.toml".as_ref())?;
//! let report = run_scene_on::<S>("fig08-headon-plastic", &scene, &mut NoObserver);
//! println!("passed: {}", report.passed);
//! # Ok(()) }
//! ```
#![warn(missing_docs)]

mod assess;
pub mod batch;
pub mod consistency;
pub mod cylinder;
pub mod episode;
pub mod error;
pub mod group;
pub mod halves;
pub mod judge;
mod observer;
pub mod predict;
pub mod report;
pub mod rest;
pub mod run;
pub mod scene;
pub mod spatial;
pub mod summary;
pub mod table;
pub mod trace;
pub mod validation;

pub use caster_subject::{
    BuildSpec, DrawnSubject, EngineBounce, EngineReport, Precision, Subject, SubjectFacts,
};
pub use consistency::ImpactResiduals;
pub use error::RunError;
pub use report::{
    CornerImpact, JudgedBy, LaterImpact, Measured, Phase, Prediction, Reference, ReferenceModel,
    RestReport, SceneReport, StepRecord, TwoMass, WallGeometry,
};
pub use rest::{RestCache, RestMethod, RestSpec, rest_key};
pub use run::{
    NoObserver, SceneObserver, run_scene_cached, run_scene_cached_observed, run_scene_on,
};
pub use scene::{RestitutionMode, Scene, SceneError, Start, scene_files};
pub use table::{engines_table, headline_table};
pub use validation::{
    ValidationReport, in_parallel, load_scenes, run_scenes_on, run_scenes_with, scene_id,
};
