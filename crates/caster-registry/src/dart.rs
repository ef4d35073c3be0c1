//! DART, a child-process subject: DART 6.20.0 through dartpy (its
//! `Skeleton` from the URDF, its boxed-LCP contact solver) and
//! `adapters/dart/caster_dart.py`, which speaks the subject protocol
//! (`docs/subject-protocol.md`). All the harness needs of it is this
//! [`Adapter`]: its name and how to start it.

use caster_process::{Adapter, AdapterCommand, ProcessSubject};

use crate::python::PythonAdapter;

/// The name of the DART subject.
pub const DART_NAME: &str = "dart";
/// The dartpy version the adapter is installed and measured at.
pub const DARTPY_VERSION: &str = "6.20.0";

/// DART (dartpy 6.20.0), through `adapters/dart/caster_dart.py`.
#[derive(Debug, Clone, Copy)]
pub struct DartAdapter;

/// The DART subject.
pub type Dart = ProcessSubject<DartAdapter>;

impl Adapter for DartAdapter {
    const NAME: &'static str = DART_NAME;
    const ENGINE_BOUNCE_BY: &'static str = "the engine (DART's restitution: the wall's coefficient times the bumper's, a velocity target in its LCP above 0.1 m/s of approach)";
    const MEASURED_BECAUSE: &'static str = "measured, not judged: DART runs as a child process (dartpy 6.20.0), as it comes and at the best of its own settings; its friction is a pyramid (two directions each boxed by μ), not Coulomb's cone, and its gaps and their causes are in docs/engines.md";

    /// `$CASTER_DART_PYTHON` (else `target/dartpy-6.20.0/bin/python`,
    /// where `scripts/install-dart.sh` puts it) running
    /// `$CASTER_DART_ADAPTER` (else the repository's
    /// `adapters/dart/caster_dart.py`).
    fn command() -> Result<AdapterCommand, String> {
        PythonAdapter {
            python_var: "CASTER_DART_PYTHON",
            adapter_var: "CASTER_DART_ADAPTER",
            default_python: "target/dartpy-6.20.0/bin/python",
            script: "adapters/dart/caster_dart.py",
            engine: "dartpy 6.20.0",
            install: "scripts/install-dart.sh",
        }
        .command()
    }
}
