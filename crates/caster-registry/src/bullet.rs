//! Bullet, the first child-process subject: PyBullet 3.2.7 (Featherstone
//! `btMultiBody`) through `adapters/bullet/caster_bullet.py`, which speaks
//! the subject protocol (`docs/subject-protocol.md`). All the harness needs
//! of it is this [`Adapter`]: its name and how to start it.

use caster_process::{Adapter, AdapterCommand, ProcessSubject};

use crate::python::PythonAdapter;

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
    const ENGINE_BOUNCE_BY: &'static str = "the engine (Bullet's restitution: the wall's coefficient times the bumper's, a velocity target in the contact solve, above its restitution velocity threshold)";
    const MEASURED_BECAUSE: &'static str = "measured, not judged: Bullet runs as a child process (PyBullet 3.2.7), as it comes and at the best of its own settings (docs/engines.md, \"Defaults and best\"); its gaps and their causes are in docs/engines.md";

    /// `$CASTER_BULLET_PYTHON` (else `target/pybullet-3.2.7/bin/python`,
    /// where `scripts/install-pybullet.sh` puts it) running
    /// `$CASTER_BULLET_ADAPTER` (else the repository's
    /// `adapters/bullet/caster_bullet.py`).
    fn command() -> Result<AdapterCommand, String> {
        PythonAdapter {
            python_var: "CASTER_BULLET_PYTHON",
            adapter_var: "CASTER_BULLET_ADAPTER",
            default_python: "target/pybullet-3.2.7/bin/python",
            script: "adapters/bullet/caster_bullet.py",
            engine: "PyBullet 3.2.7",
            install: "scripts/install-pybullet.sh",
        }
        .command()
    }
}
