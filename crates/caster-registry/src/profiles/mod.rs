//! Every measured subject's settings profiles: the engine as it comes
//! (`defaults`) and at the best of its own documented settings (`best`),
//! read from the files of `settings/` (`docs/engines.md`, "Defaults and
//! best"):
//!
//! - `settings/<subject>.space.toml`: the engine's settings `caster tune`
//!   searches, each with the engine's default and the values tried
//!   ([`Space`]);
//! - `settings/<subject>.best.toml`: the configuration the search chose,
//!   written by `caster tune --write` ([`BestFile`]).
//!
//! A profile sets engine settings only, never the scene's physics: for a
//! Rapier subject its options are solver fields of the scene's `[engine]`
//! table (the names in [`RAPIER_SOLVER_OPTIONS`]), for MuJoCo fields of its
//! `[mujoco]` table ([`MUJOCO_OPTIONS`]), for a child-process subject the
//! options its adapter lists in its handshake. The judged subject has no
//! profile: it runs as the scenes state.

mod apply;
mod files;

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use caster_subject::{EngineOptions, Profile};

pub use apply::{ProfileError, configure, configure_with};
pub use files::{BestFile, SearchRecord, Space, SpaceOption};

/// How a subject's engine options reach its engine.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum OptionTarget {
    /// Solver fields of the scene's `[engine]` table (the Rapier subjects).
    RapierSolver,
    /// Fields of the scene's `[mujoco]` table.
    Mujoco,
    /// The `options` of a child-process adapter's `build`.
    Adapter,
}

/// The `[engine]` fields a Rapier subject's profile may set: Rapier's
/// solver settings, none of them the scene's physics.
pub const RAPIER_SOLVER_OPTIONS: [&str; 13] = [
    "substeps",
    "stabilization_iterations",
    "pgs_iterations",
    "contact_recycling",
    "static_contact_frequency_hz",
    "static_contact_damping_ratio",
    "warmstart_coefficient",
    "friction_model",
    "joint_frequency_hz",
    "joint_damping_ratio",
    "allowed_linear_error",
    "max_corrective_velocity",
    "prediction_distance",
];

/// The `[mujoco]` fields MuJoCo's profile may set: its contact and solver
/// settings. The wall's damping ratio is not one of them: it is the
/// scene's e, mapped (`docs/engines.md`). The wall's time constant is set
/// in seconds (`wall_timeconst_s`, which MuJoCo's defaults set, so that a
/// time constant in steps would never act).
pub const MUJOCO_OPTIONS: [&str; 7] = [
    "wall_timeconst_s",
    "wall_solimp",
    "ground_solref",
    "ground_solimp",
    "elliptic_cone",
    "impratio",
    "noslip_iterations",
];

/// How subject `subject`'s options reach its engine (`None` for the judged
/// subject and any name outside the registry).
#[must_use]
pub fn target_of(subject: &str) -> Option<OptionTarget> {
    use caster_subject::Subject;
    match subject {
        caster_sim::RapierImpulseJoints::NAME
        | caster_sim_f32::RapierUrdfF32::NAME
        | crate::rapier_release::RAPIER_RELEASE_IMPULSE_NAME => Some(OptionTarget::RapierSolver),
        caster_mujoco::MUJOCO_NAME => Some(OptionTarget::Mujoco),
        s if crate::registry::PROCESS_SUBJECTS.contains(&s) => Some(OptionTarget::Adapter),
        _ => None,
    }
}

/// The subjects with settings profiles: every measured one, in
/// [`crate::KNOWN_SUBJECTS`] order.
#[must_use]
pub fn profiled_subjects() -> Vec<&'static str> {
    crate::KNOWN_SUBJECTS
        .iter()
        .copied()
        .filter(|s| target_of(s).is_some())
        .collect()
}

/// Whose settings files subject `subject` runs: its own, but for
/// `mujoco-python` and `mujoco-warp`, which run the `mujoco` subject's (the
/// same options by the same names: [`crate::mujoco_python::PROFILES_OF`]),
/// and a Rapier
/// release subject, which runs its in-process subject's
/// ([`crate::rapier_release::profiles_of`]).
#[must_use]
pub fn files_of(subject: &str) -> &str {
    if subject == crate::mujoco_python::MUJOCO_PYTHON_NAME {
        crate::mujoco_python::PROFILES_OF
    } else if subject == crate::mujoco_warp::MUJOCO_WARP_NAME {
        crate::mujoco_warp::PROFILES_OF
    } else {
        crate::rapier_release::profiles_of(subject).unwrap_or(subject)
    }
}

/// One subject's space and best configuration.
#[derive(Debug, Clone)]
pub struct SubjectProfiles {
    /// The subject.
    pub subject: &'static str,
    /// Its searched settings.
    pub space: Space,
    /// The configuration the search chose.
    pub best: BestFile,
}

impl SubjectProfiles {
    /// The engine options profile `profile` sets: none for `as_stated`
    /// and `defaults` (every setting at the engine's default), the chosen
    /// ones for `best`; none for `custom`, whose options are given.
    #[must_use]
    pub fn options(&self, profile: Profile) -> EngineOptions {
        match profile {
            Profile::AsStated | Profile::Defaults | Profile::Custom => EngineOptions::none(),
            Profile::Best => self.best.options.clone(),
        }
    }
}

/// Every profiled subject's files, read from one folder.
#[derive(Debug, Clone)]
pub struct Profiles {
    /// The folder read.
    pub dir: PathBuf,
    /// Each subject's, in [`profiled_subjects`] order.
    pub subjects: Vec<SubjectProfiles>,
}

impl Profiles {
    /// Read every profiled subject's space and best file from `dir`.
    ///
    /// # Errors
    /// The first file that cannot be read or is not valid, named with the
    /// key and what was expected.
    pub fn load(dir: &Path) -> Result<Self, ProfileError> {
        let subjects = profiled_subjects()
            .into_iter()
            .map(|subject| {
                let files = files_of(subject);
                let space = Space::load(&files::space_path(dir, files), files)?;
                let best = BestFile::load(&files::best_path(dir, files), files, &space)?;
                Ok(SubjectProfiles {
                    subject,
                    space,
                    best,
                })
            })
            .collect::<Result<Vec<_>, ProfileError>>()?;
        Ok(Self {
            dir: dir.to_owned(),
            subjects,
        })
    }

    /// The repository's own files (`settings/`, or `$CASTER_SETTINGS_DIR`),
    /// read once per process.
    ///
    /// # Errors
    /// As [`Profiles::load`].
    pub fn shipped() -> Result<&'static Self, ProfileError> {
        static SHIPPED: OnceLock<Result<Profiles, ProfileError>> = OnceLock::new();
        SHIPPED
            .get_or_init(|| Self::load(&settings_dir()))
            .as_ref()
            .map_err(Clone::clone)
    }

    /// Subject `subject`'s files (`None` for a subject without profiles).
    #[must_use]
    pub fn of(&self, subject: &str) -> Option<&SubjectProfiles> {
        self.subjects.iter().find(|s| s.subject == subject)
    }
}

/// The folder of the shipped settings files: `$CASTER_SETTINGS_DIR`, else
/// the repository's `settings/`.
#[must_use]
pub fn settings_dir() -> PathBuf {
    std::env::var_os("CASTER_SETTINGS_DIR").map_or_else(
        || PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../settings"),
        PathBuf::from,
    )
}

/// `scene` as `subject` runs it under `profile` with the shipped settings
/// files ([`Profiles::shipped`]): as stated for the judged subject (and for
/// [`Profile::AsStated`]), configured ([`configure`]) for a measured one.
///
/// # Errors
/// The settings files cannot be read, or the profile cannot be applied.
pub fn for_subject(
    scene: &caster_harness::Scene,
    subject: &str,
    profile: Profile,
) -> Result<caster_harness::Scene, ProfileError> {
    if profile == Profile::AsStated || target_of(subject).is_none() {
        return Ok(scene.clone());
    }
    configure(scene, subject, profile, Profiles::shipped()?)
}
