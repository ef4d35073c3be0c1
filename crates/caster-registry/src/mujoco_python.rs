//! MuJoCo through its Python bindings, a child-process subject: any PyPI
//! release of the wheel `mujoco` behind `adapters/mujoco/caster_mujoco.py`,
//! which compiles the MJCF the harness sends (the handshake asks for it)
//! and steps it exactly as the in-process `mujoco` subject does
//! (`caster-mujoco`). It exists to run other releases than the one the
//! in-process subject links (`caster history`, `docs/regression-gate.md`);
//! at that release the two agree (`tests/tests/mujoco_python.rs`), so it
//! runs only when named (`--subject mujoco-python`) and the engines table
//! keeps one MuJoCo column.

use caster_process::{Adapter, AdapterCommand, ProcessSubject};

use crate::python::PythonAdapter;

/// The name of the MuJoCo-through-Python subject.
pub const MUJOCO_PYTHON_NAME: &str = "mujoco-python";
/// The release its install script installs unless told another: the one
/// the in-process `mujoco` subject links.
pub const MUJOCO_PYTHON_VERSION: &str = caster_mujoco::MUJOCO_VERSION;
/// The settings profiles it runs are the `mujoco` subject's
/// (`settings/mujoco.space.toml`, `.best.toml`): the same options by the
/// same names, so one profile sets both alike.
pub const PROFILES_OF: &str = caster_mujoco::MUJOCO_NAME;

/// MuJoCo (the PyPI wheel `mujoco`), through `adapters/mujoco/caster_mujoco.py`.
#[derive(Debug, Clone, Copy)]
pub struct MujocoPythonAdapter;

/// The MuJoCo-through-Python subject.
pub type MujocoPython = ProcessSubject<MujocoPythonAdapter>;

impl Adapter for MujocoPythonAdapter {
    const NAME: &'static str = MUJOCO_PYTHON_NAME;
    const ENGINE_BOUNCE_BY: &'static str =
        "the engine (MuJoCo's wall contact, a spring-damper with the damping ratio mapped from e)";
    const MEASURED_BECAUSE: &'static str = "measured, not judged: MuJoCo run through its Python bindings at any PyPI release, as the in-process `mujoco` subject runs it; its contacts are soft and it has no coefficient of restitution (docs/engines.md)";

    /// `$CASTER_MUJOCO_PYTHON` (else `target/mujoco-python-3.17.0/bin/python`,
    /// where `scripts/install-mujoco-python.sh` puts it) running
    /// `$CASTER_MUJOCO_ADAPTER` (else the repository's
    /// `adapters/mujoco/caster_mujoco.py`).
    fn command() -> Result<AdapterCommand, String> {
        PythonAdapter {
            python_var: "CASTER_MUJOCO_PYTHON",
            adapter_var: "CASTER_MUJOCO_ADAPTER",
            default_python: "target/mujoco-python-3.17.0/bin/python",
            script: "adapters/mujoco/caster_mujoco.py",
            engine: "the PyPI wheel mujoco",
            install: "scripts/install-mujoco-python.sh",
        }
        .command()
    }
}
