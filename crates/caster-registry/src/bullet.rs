//! Bullet, the first child-process subject: PyBullet 3.2.7 (Featherstone
//! `btMultiBody`) through `adapters/bullet/caster_bullet.py`, which speaks
//! the subject protocol (`docs/subject-protocol.md`). All the harness needs
//! of it is this [`Adapter`]: its name and how to start it.

use std::path::PathBuf;
use std::sync::OnceLock;

use caster_process::{Adapter, AdapterCommand, ProcessSubject, availability_of};

/// The name of the Bullet subject.
pub const BULLET_NAME: &str = "bullet";
/// The PyBullet version the adapter is installed and measured at.
pub const PYBULLET_VERSION: &str = "3.2.7";

/// Bullet (PyBullet 3.2.7, Featherstone `btMultiBody`), through
/// `adapters/bullet/caster_bullet.py`.
#[derive(Debug, Clone, Copy)]
pub struct BulletAdapter;

/// The Bullet subject.
pub type Bullet = ProcessSubject<BulletAdapter>;

impl Adapter for BulletAdapter {
    const NAME: &'static str = BULLET_NAME;
    const ENGINE_BOUNCE_BY: &'static str = "the engine (Bullet's restitution: the wall's coefficient times the bumper's, a velocity target in the contact solve)";
    const MEASURED_BECAUSE: &'static str = "measured, not judged: Bullet runs as a child process (PyBullet 3.2.7); its rigid contacts are solved with position correction and a velocity-threshold restitution, and its gaps and their causes are in docs/engines.md";

    /// `$CASTER_BULLET_PYTHON` (else `target/pybullet-3.2.7/bin/python`,
    /// where `scripts/install-pybullet.sh` puts it) running
    /// `$CASTER_BULLET_ADAPTER` (else the repository's
    /// `adapters/bullet/caster_bullet.py`).
    fn command() -> Result<AdapterCommand, String> {
        let repo = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
        let python = std::env::var_os("CASTER_BULLET_PYTHON").map_or_else(
            || repo.join(format!("target/pybullet-{PYBULLET_VERSION}/bin/python")),
            PathBuf::from,
        );
        let script = std::env::var_os("CASTER_BULLET_ADAPTER").map_or_else(
            || repo.join("adapters/bullet/caster_bullet.py"),
            PathBuf::from,
        );
        if !python.exists() {
            return Err(format!(
                "no Python with PyBullet {PYBULLET_VERSION} at {} (run scripts/install-pybullet.sh, or set CASTER_BULLET_PYTHON)",
                python.display()
            ));
        }
        if !script.exists() {
            return Err(format!(
                "no Bullet adapter at {} (set CASTER_BULLET_ADAPTER)",
                script.display()
            ));
        }
        let script = script.to_string_lossy().into_owned();
        Ok(AdapterCommand::new(python, &["-u", &script]))
    }
}

/// Whether the child-process subject called `name` can run here (`None`
/// for a subject that is not a child process).
#[must_use]
pub fn availability(name: &str) -> Option<Result<String, String>> {
    static BULLET: OnceLock<Result<String, String>> = OnceLock::new();
    match name {
        BULLET_NAME => Some(availability_of::<BulletAdapter>(&BULLET)),
        _ => None,
    }
}
