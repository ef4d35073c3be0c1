//! Other releases of the subjects' engines: where each one's environment
//! lives and how to install it, for `caster history` and for an engine's
//! own CI (`docs/regression-gate.md`).
//!
//! Each install script takes a version (`DRAKE_VERSION=1.50.0
//! scripts/install-drake.sh`) and puts it in a folder of its own,
//! `target/<prefix>-<version>`, beside the pinned one: a Python subject's
//! virtual environment, or a Rust adapter's build (the Rapier release
//! subjects', Avian's). The
//! subject runs that release when its program variable names the folder's
//! program (the environment's Python, the adapter's binary).

use std::path::{Path, PathBuf};

/// One subject's release environments.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ReleaseEnvironment {
    /// The subject.
    pub subject: &'static str,
    /// The release the project pins (its engines table's).
    pub pinned: &'static str,
    /// The variable that names the program the subject runs (an
    /// interpreter, or an adapter's binary).
    pub program_var: &'static str,
    /// That program's path inside the release's folder.
    pub program: &'static str,
    /// The variable the install script reads the version from.
    pub version_var: &'static str,
    /// The environment's folder under `target/` is `<prefix>-<version>`.
    pub prefix: &'static str,
    /// The install script.
    pub install: &'static str,
}

/// A Python subject's program in its environment.
const PYTHON: &str = "bin/python";

/// The subjects that can run any release of their engine (any PyPI
/// release; any `rapier3d-f64` from 0.33.0; avian3d 0.5 to 0.7).
pub const RELEASE_ENVIRONMENTS: [ReleaseEnvironment; 7] = [
    ReleaseEnvironment {
        subject: crate::BULLET_NAME,
        pinned: "3.2.7",
        program: PYTHON,
        program_var: "CASTER_BULLET_PYTHON",
        version_var: "PYBULLET_VERSION",
        prefix: "pybullet",
        install: "scripts/install-pybullet.sh",
    },
    ReleaseEnvironment {
        subject: crate::DART_NAME,
        pinned: "6.20.0",
        program: PYTHON,
        program_var: "CASTER_DART_PYTHON",
        version_var: "DARTPY_VERSION",
        prefix: "dartpy",
        install: "scripts/install-dart.sh",
    },
    ReleaseEnvironment {
        subject: crate::DRAKE_NAME,
        pinned: crate::drake::PYDRAKE_VERSION,
        program: PYTHON,
        program_var: "CASTER_DRAKE_PYTHON",
        version_var: "DRAKE_VERSION",
        prefix: "drake",
        install: "scripts/install-drake.sh",
    },
    ReleaseEnvironment {
        subject: crate::mujoco_python::MUJOCO_PYTHON_NAME,
        pinned: crate::mujoco_python::MUJOCO_PYTHON_VERSION,
        program: PYTHON,
        program_var: "CASTER_MUJOCO_PYTHON",
        version_var: "MUJOCO_PYTHON_VERSION",
        prefix: "mujoco-python",
        install: "scripts/install-mujoco-python.sh",
    },
    rapier_release(crate::rapier_release::RAPIER_RELEASE_MULTIBODY_NAME),
    rapier_release(crate::rapier_release::RAPIER_RELEASE_IMPULSE_NAME),
    ReleaseEnvironment {
        subject: crate::AVIAN_NAME,
        pinned: crate::avian::AVIAN_VERSION,
        program: "target/release/caster-avian",
        program_var: "CASTER_AVIAN_ADAPTER",
        version_var: "AVIAN_VERSION",
        prefix: "avian",
        install: "scripts/install-avian.sh",
    },
];

/// A Rapier release subject's environment: the workspace
/// `scripts/install-rapier.sh` writes and builds.
const fn rapier_release(subject: &'static str) -> ReleaseEnvironment {
    ReleaseEnvironment {
        subject,
        pinned: caster_sim::RAPIER_VERSION,
        program: "target/release/caster-rapier",
        program_var: crate::rapier_release::ADAPTER_VAR,
        version_var: "RAPIER_VERSION",
        prefix: "rapier",
        install: "scripts/install-rapier.sh",
    }
}

impl ReleaseEnvironment {
    /// The subject's release environments.
    ///
    /// # Errors
    /// A subject that runs one release per build (the in-process Rapier
    /// subjects and MuJoCo link theirs), or no
    /// subject at all: the message says which subjects can.
    pub fn of(subject: &str) -> Result<&'static Self, String> {
        RELEASE_ENVIRONMENTS
            .iter()
            .find(|e| e.subject == subject)
            .ok_or_else(|| {
                let can: Vec<&str> = RELEASE_ENVIRONMENTS.iter().map(|e| e.subject).collect();
                format!(
                    "`{subject}` runs the one release this build has; the subjects that run any release are {}",
                    can.join(", ")
                )
            })
    }

    /// The environment's program for `version`, under `repo`.
    #[must_use]
    pub fn program(&self, repo: &Path, version: &str) -> PathBuf {
        repo.join("target")
            .join(format!("{}-{version}", self.prefix))
            .join(self.program)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The pinned release's environment is where the adapter looks by
    /// default, and a linked subject is refused by name.
    #[test]
    fn the_pinned_release_is_the_default_environment() {
        let drake = ReleaseEnvironment::of("drake").expect("drake runs any release");
        assert_eq!(
            drake.program(Path::new("."), drake.pinned),
            Path::new("./target/drake-1.51.1/bin/python")
        );
        // Each install script reads its version variable, the pinned
        // release its default.
        for env in RELEASE_ENVIRONMENTS {
            let script = Path::new(env!("CARGO_MANIFEST_DIR"))
                .join("../..")
                .join(env.install);
            let text = std::fs::read_to_string(&script).expect("the install script reads");
            let line = format!("version=${{{}:-{}}}", env.version_var, env.pinned);
            assert!(text.contains(&line), "{}: no `{line}`", script.display());
        }
        let e = ReleaseEnvironment::of("mujoco").unwrap_err();
        assert!(
            e.contains("`mujoco`")
                && e.contains("bullet, dart, drake, mujoco-python, rapier-release"),
            "{e}"
        );
    }
}
