//! Drake, a child-process subject: Drake 1.51.1 through pydrake (a discrete
//! `MultibodyPlant` from the URDF, point contact solved by SAP) and
//! `adapters/drake/caster_drake.py`, which speaks the subject protocol
//! (`docs/subject-protocol.md`). All the harness needs of it is this
//! [`Adapter`]: its name and how to start it.

use caster_process::{Adapter, AdapterCommand, ProcessSubject};

use crate::python::PythonAdapter;

/// The name of the Drake subject.
pub const DRAKE_NAME: &str = "drake";
/// The Drake (PyPI `drake`) version the adapter is installed and measured at.
pub const PYDRAKE_VERSION: &str = "1.51.1";

/// Drake (pydrake 1.51.1), through `adapters/drake/caster_drake.py`.
#[derive(Debug, Clone, Copy)]
pub struct DrakeAdapter;

/// The Drake subject.
pub type Drake = ProcessSubject<DrakeAdapter>;

impl Adapter for DrakeAdapter {
    const NAME: &'static str = DRAKE_NAME;
    const ENGINE_BOUNCE_BY: &'static str = "the engine (Drake has no restitution: the adapter maps the wall's e to a Hunt–Crossley dissipation at the bumper's approach speed, exact for a linear spring in continuous time)";
    const MEASURED_BECAUSE: &'static str = "measured, not judged: Drake runs as a child process (pydrake 1.51.1), as it comes and at the best of its own settings; its contact is compliant and has no coefficient of restitution, and its gaps and their causes are in docs/engines.md";

    /// `$CASTER_DRAKE_PYTHON` (else `target/drake-1.51.1/bin/python`,
    /// where `scripts/install-drake.sh` puts it) running
    /// `$CASTER_DRAKE_ADAPTER` (else the repository's
    /// `adapters/drake/caster_drake.py`).
    fn command() -> Result<AdapterCommand, String> {
        PythonAdapter {
            python_var: "CASTER_DRAKE_PYTHON",
            adapter_var: "CASTER_DRAKE_ADAPTER",
            default_python: "target/drake-1.51.1/bin/python",
            script: "adapters/drake/caster_drake.py",
            engine: "pydrake 1.51.1",
            install: "scripts/install-drake.sh",
        }
        .command()
    }
}
