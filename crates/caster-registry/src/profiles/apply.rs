//! A scene configured for one subject's settings profile: the engine's
//! tables reset to the engine's own defaults, then the profile's options
//! set, the scene's physics kept.

use caster_harness::Scene;
use caster_harness::scene::SceneError;
use caster_subject::{EngineOptions, MujocoSettings, Profile, ProfileRecord};
use serde::Serialize;
use serde::de::DeserializeOwned;

use super::{OptionTarget, Profiles, target_of};

/// Why a settings profile cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ProfileError {
    /// A settings file that cannot be read or is not valid, with where.
    #[error(transparent)]
    File(SceneError),
    /// An option value the engine's table refuses.
    #[error("{subject}'s `{option}` = {value}: {why}")]
    Option {
        /// The subject.
        subject: String,
        /// The option.
        option: String,
        /// Its value.
        value: String,
        /// What was expected.
        why: String,
    },
    /// A profile asked of a subject that has none (the judged subject runs
    /// as the scenes state).
    #[error(
        "`{subject}` has no `{profile}` profile: only measured subjects have profiles (the judged subject runs as the scenes state)"
    )]
    NoProfile {
        /// The subject.
        subject: String,
        /// The profile.
        profile: Profile,
    },
}

/// `scene` as subject `subject` runs it under `profile`: unchanged for
/// `as_stated`; otherwise the engine's table (Rapier's solver fields of
/// `[engine]`, MuJoCo's `[mujoco]`) reset to the engine's own defaults and
/// the profile's options written over them, or, for a child process, the
/// options passed to its adapter. The profile is recorded in the scene for
/// its report.
///
/// # Errors
/// [`ProfileError::NoProfile`] for a subject without profiles, or
/// [`ProfileError::Option`] for a value the engine's table refuses.
pub fn configure(
    scene: &Scene,
    subject: &str,
    profile: Profile,
    profiles: &Profiles,
) -> Result<Scene, ProfileError> {
    if profile == Profile::AsStated {
        return Ok(scene.clone());
    }
    let Some(files) = profiles.of(subject) else {
        return Err(ProfileError::NoProfile {
            subject: subject.to_owned(),
            profile,
        });
    };
    configure_with(
        scene,
        subject,
        ProfileRecord {
            profile,
            options: files.options(profile),
        },
    )
}

/// `scene` as subject `subject` runs it with the options of `record`
/// (a profile's, or options given for one run: [`Profile::Custom`]), over
/// the engine's defaults, as [`configure`] does.
///
/// # Errors
/// As [`configure`].
pub fn configure_with(
    scene: &Scene,
    subject: &str,
    record: ProfileRecord,
) -> Result<Scene, ProfileError> {
    let Some(target) = target_of(subject) else {
        return Err(ProfileError::NoProfile {
            subject: subject.to_owned(),
            profile: record.profile,
        });
    };
    let options = record.options;
    let profile = record.profile;
    if let Some(name) = outside(target, &options) {
        return Err(ProfileError::Option {
            subject: subject.to_owned(),
            option: name.to_owned(),
            value: options
                .get(name)
                .map(ToString::to_string)
                .unwrap_or_default(),
            why: format!(
                "not one of the engine settings a profile may set ({})",
                allowed(target).join(", ")
            ),
        });
    }
    let mut out = scene.clone();
    match target {
        OptionTarget::RapierSolver => {
            let reset = caster_sim::with_rapier_defaults(&scene.engine);
            out.engine = set_fields(&reset, &options, subject)?;
            out.engine.validate().map_err(|e| invalid(subject, &e))?;
        }
        OptionTarget::Mujoco => {
            if !scene.mujoco.is_default() {
                return Err(ProfileError::Option {
                    subject: subject.to_owned(),
                    option: "[mujoco]".to_owned(),
                    value: "a scene's table".to_owned(),
                    why: "MuJoCo's settings are its settings profile's (settings/mujoco.space.toml and .best.toml; `caster run --set NAME=VALUE` for one run): remove the scene's [mujoco] table".to_owned(),
                });
            }
            out.mujoco = set_fields(&MujocoSettings::mujoco_defaults(), &options, subject)?;
            out.mujoco.validate().map_err(|e| invalid(subject, &e))?;
        }
        OptionTarget::Adapter => {}
    }
    out.profile = ProfileRecord { profile, options };
    Ok(out)
}

/// The names an in-process subject's options may take (none listed: a
/// child-process adapter, which refuses what it does not take itself).
fn allowed(target: OptionTarget) -> &'static [&'static str] {
    match target {
        OptionTarget::RapierSolver => &super::RAPIER_SOLVER_OPTIONS,
        OptionTarget::Mujoco => &super::MUJOCO_OPTIONS,
        OptionTarget::Adapter => &[],
    }
}

/// The first option outside [`allowed`] (a scene's physics, or a typo).
fn outside(target: OptionTarget, options: &EngineOptions) -> Option<&str> {
    let names = allowed(target);
    if names.is_empty() {
        return None;
    }
    options.iter().map(|(k, _)| k).find(|k| !names.contains(k))
}

/// A table checked after its options were set, refused.
fn invalid(subject: &str, e: &caster_subject::SettingsError) -> ProfileError {
    ProfileError::Option {
        subject: subject.to_owned(),
        option: e.field.to_owned(),
        value: e.value.clone(),
        why: format!("expected {}", e.expected),
    }
}

/// `table` with each option written to its field of the same name (every
/// name is one of the table's fields: the space's names are checked
/// against the allowed lists when it is read).
fn set_fields<T: Serialize + DeserializeOwned>(
    table: &T,
    options: &EngineOptions,
    subject: &str,
) -> Result<T, ProfileError> {
    let refused = |option: &str, value: String, why: String| ProfileError::Option {
        subject: subject.to_owned(),
        option: option.to_owned(),
        value,
        why,
    };
    let mut value = serde_json::to_value(table)
        .map_err(|e| refused("", String::new(), format!("unserializable table: {e}")))?;
    let Some(fields) = value.as_object_mut() else {
        return Err(refused(
            "",
            String::new(),
            "the table is not a table".to_owned(),
        ));
    };
    for (name, v) in options.iter() {
        let json =
            serde_json::to_value(v).map_err(|e| refused(name, v.to_string(), e.to_string()))?;
        fields.insert(name.to_owned(), json);
    }
    serde_json::from_value(value).map_err(|e| {
        let name = options
            .iter()
            .map(|(k, _)| k)
            .collect::<Vec<_>>()
            .join(", ");
        refused(
            &name,
            String::new(),
            format!("not accepted by the engine's table: {e}"),
        )
    })
}
