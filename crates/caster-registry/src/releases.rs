//! Other releases of the Python subjects' engines: where each one's
//! environment lives and how to install it, for `caster history` and for
//! an engine's own CI (`docs/regression-gate.md`).
//!
//! Each install script takes a version (`DRAKE_VERSION=1.50.0
//! scripts/install-drake.sh`) and puts it in a virtual environment of its
//! own, `target/<prefix>-<version>`, beside the pinned one; the subject
//! runs it when its interpreter variable names that environment's Python.

use std::path::{Path, PathBuf};

/// One Python subject's release environments.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ReleaseEnvironment {
    /// The subject.
    pub subject: &'static str,
    /// The release the project pins (its engines table's).
    pub pinned: &'static str,
    /// The variable that names the interpreter the subject runs.
    pub python_var: &'static str,
    /// The variable the install script reads the version from.
    pub version_var: &'static str,
    /// The environment's folder under `target/` is `<prefix>-<version>`.
    pub prefix: &'static str,
    /// The install script.
    pub install: &'static str,
}

/// The subjects whose engine any PyPI release of can run.
pub const RELEASE_ENVIRONMENTS: [ReleaseEnvironment; 4] = [
    ReleaseEnvironment {
        subject: crate::BULLET_NAME,
        pinned: "3.2.7",
        python_var: "CASTER_BULLET_PYTHON",
        version_var: "PYBULLET_VERSION",
        prefix: "pybullet",
        install: "scripts/install-pybullet.sh",
    },
    ReleaseEnvironment {
        subject: crate::DART_NAME,
        pinned: "6.20.0",
        python_var: "CASTER_DART_PYTHON",
        version_var: "DARTPY_VERSION",
        prefix: "dartpy",
        install: "scripts/install-dart.sh",
    },
    ReleaseEnvironment {
        subject: crate::DRAKE_NAME,
        pinned: crate::drake::PYDRAKE_VERSION,
        python_var: "CASTER_DRAKE_PYTHON",
        version_var: "DRAKE_VERSION",
        prefix: "drake",
        install: "scripts/install-drake.sh",
    },
    ReleaseEnvironment {
        subject: crate::mujoco_python::MUJOCO_PYTHON_NAME,
        pinned: crate::mujoco_python::MUJOCO_PYTHON_VERSION,
        python_var: "CASTER_MUJOCO_PYTHON",
        version_var: "MUJOCO_PYTHON_VERSION",
        prefix: "mujoco-python",
        install: "scripts/install-mujoco-python.sh",
    },
];

impl ReleaseEnvironment {
    /// The subject's release environments.
    ///
    /// # Errors
    /// A subject that runs one release per build (the Rapier subjects and
    /// MuJoCo link theirs; Avian's adapter is built against one), or no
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

    /// The environment's interpreter for `version`, under `repo`.
    #[must_use]
    pub fn python(&self, repo: &Path, version: &str) -> PathBuf {
        repo.join("target")
            .join(format!("{}-{version}", self.prefix))
            .join("bin")
            .join("python")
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
            drake.python(Path::new("."), drake.pinned),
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
            e.contains("`mujoco`") && e.contains("bullet, dart, drake, mujoco-python"),
            "{e}"
        );
    }
}
