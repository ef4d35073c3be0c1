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
//! | [`engine`] | the engine boundary: the [`Subject`] trait the run drives, and the Rapier multibody |
//! | [`rest`] | how the robot comes to rest, placed or settled (the specification's serialized form is the cache key) and the cache |
//! | [`episode`] | the impact episode as a state machine (approaching, in contact, pushed, done) |
//! | [`predict`] | pure: the model's predictions, the measurement, the errors |
//! | [`judge`] | pure: the verdict |
//! | [`run`] | the pipeline end to end, with observers for recordings |
//! | [`report`] | what a scene reports |
//! | [`validation`] | many scenes in parallel and their summary |
//!
//! Durations become step counts with [`caster_sim::steps`].
//!
//! ```no_run
//! use caster_harness::{Scene, run_scene};
//! let scene = Scene::from_file("scenes/fig08-headon-plastic.toml".as_ref())?;
//! let report = run_scene("fig08-headon-plastic", &scene);
//! println!("passed: {}", report.passed);
//! # Ok::<(), caster_harness::SceneError>(())
//! ```
#![warn(missing_docs)]

pub mod batch;
pub mod engine;
pub mod episode;
pub mod error;
pub mod judge;
#[cfg(feature = "mujoco")]
pub mod mujoco;
pub mod predict;
pub mod process;
pub mod registry;
pub mod report;
pub mod rest;
pub mod run;
pub mod scene;
pub mod spatial;
pub mod summary;
pub mod table;
pub mod validation;

pub use engine::{
    BuildSpec, DrawnSubject, EngineBounce, MUJOCO_NAME, RapierImpulseJoints, RapierMultibody,
    RapierUrdfF32, Subject,
};
pub use error::RunError;
#[cfg(feature = "mujoco")]
pub use mujoco::Mujoco;
pub use process::{Adapter, Bullet, BulletAdapter, ProcessRecord, ProcessSubject};
pub use registry::{
    ForSubject, KNOWN_SUBJECTS, PROCESS_SUBJECTS, SUBJECTS, SubjectInfo, engine_bounce_of,
    is_judged, measured_because, subject_list, subjects, with_subject,
};
pub use report::{
    EngineReport, Measured, Phase, Prediction, RestReport, SceneReport, StepRecord, TwoMass,
    WallGeometry,
};
pub use rest::{RestCache, RestMethod, RestSpec, rest_key};
pub use run::{
    NoObserver, SceneObserver, run_scene, run_scene_as, run_scene_cached, run_scene_observed,
    run_scene_on,
};
pub use scene::{RestitutionMode, Scene, SceneError, Start, scene_files};
pub use table::engines_table;
pub use validation::{
    SubjectFilter, ValidationReport, load_scenes, run_scenes, run_scenes_with, run_subjects,
    run_subjects_with, scene_id,
};
