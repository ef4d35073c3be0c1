//! `--settings` and `--set`: which settings profile a measured subject runs
//! under, and options given for one run (`docs/engines.md`, "Defaults and
//! best").

use caster_registry::{
    EngineOptions, OptionValue, Profile, ProfileRecord, Profiles, Scene, configure_with, is_judged,
};
use clap::Args;

use crate::CliError;

/// `--settings` of a command that runs one profile.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum ProfileArg {
    /// The best configuration `caster tune` found (`settings/<subject>.best.toml`).
    Best,
    /// The engine as it comes.
    Defaults,
}

impl From<ProfileArg> for Profile {
    fn from(p: ProfileArg) -> Self {
        match p {
            ProfileArg::Best => Self::Best,
            ProfileArg::Defaults => Self::Defaults,
        }
    }
}

/// A measured subject's settings for one run.
#[derive(Debug, Args)]
pub struct OneProfileArgs {
    /// A measured subject's settings profile: `best` (what `caster tune`
    /// chose) or `defaults` (the engine as it comes). The judged subject
    /// has none: it runs as the scene states.
    #[arg(long, value_enum, default_value = "best")]
    pub settings: ProfileArg,
    /// Set one of the engine's own options over the profile's, as
    /// `NAME=VALUE` (VALUE a number, `true`/`false`, a name, or a JSON list
    /// such as `[1e6, 3e3]`); repeatable. The subject's space file
    /// (`settings/<subject>.space.toml`) lists its options.
    #[arg(long = "set", value_name = "NAME=VALUE", value_parser = parse_set)]
    pub set: Vec<(String, OptionValue)>,
}

/// One `--set NAME=VALUE`.
///
/// # Errors
/// No `=`, an empty name, or a value that is not finite (clap prints it).
pub fn parse_set(text: &str) -> Result<(String, OptionValue), String> {
    let Some((name, value)) = text.split_once('=') else {
        return Err(format!("`{text}`: expected NAME=VALUE"));
    };
    let name = name.trim();
    if name.is_empty() {
        return Err(format!("`{text}`: expected a name before `=`"));
    }
    let value = value.trim();
    let parsed = serde_json::from_str::<OptionValue>(value)
        .unwrap_or_else(|_| OptionValue::Text(value.to_owned()));
    if !parsed.is_finite() {
        return Err(format!("`{text}`: expected a finite value"));
    }
    Ok((name.to_owned(), parsed))
}

impl OneProfileArgs {
    /// `scene` configured for `subject` under these arguments: as stated
    /// for the judged subject (which takes neither flag), else the
    /// profile's options with each `--set` over them (then a `custom`
    /// profile).
    ///
    /// # Errors
    /// A flag given for the judged subject, the settings files unreadable,
    /// or an option the subject's engine refuses.
    pub fn configure(&self, scene: &Scene, subject: &str) -> Result<Scene, CliError> {
        if is_judged(subject) {
            if !self.set.is_empty() || self.settings != ProfileArg::Best {
                return Err(CliError::usage(format!(
                    "--settings/--set: `{subject}` is the judged subject and runs as the scene states; profiles are for measured subjects"
                )));
            }
            return Ok(scene.clone());
        }
        let profiles = Profiles::shipped().map_err(|e| CliError::usage(e.to_string()))?;
        let profile = Profile::from(self.settings);
        let base = profiles
            .of(subject)
            .map_or_else(EngineOptions::none, |p| p.options(profile));
        let record = if self.set.is_empty() {
            ProfileRecord {
                profile,
                options: base,
            }
        } else {
            ProfileRecord {
                profile: Profile::Custom,
                options: self.set.iter().fold(base, |o, (k, v)| o.with(k, v.clone())),
            }
        };
        configure_with(scene, subject, record).map_err(|e| CliError::usage(e.to_string()))
    }
}
