//! Newton, child-process subjects: Newton 1.9.0 (on NVIDIA Warp 1.20.1,
//! CPU device, float32) behind `adapters/newton/caster_newton.py`, one
//! subject per rigid solver that can run the robot, the solver the
//! adapter's one argument. All the harness needs of each is an
//! [`Adapter`]: its name and how to start it (`docs/engines.md`, "Newton").

use caster_process::{Adapter, AdapterCommand, ProcessSubject};

use crate::python::PythonAdapter;

/// The Newton release the adapter is installed and measured at.
pub const NEWTON_VERSION: &str = "1.9.0";
/// The name of the subject of Newton's Steel solver.
pub const NEWTON_STEEL_NAME: &str = "newton-steel";

/// Newton's solver `ARG` (its name in `caster_newton.py`'s `SOLVERS`).
fn newton_command(solver: &str) -> Result<AdapterCommand, String> {
    let mut command = PythonAdapter {
        python_var: "CASTER_NEWTON_PYTHON",
        adapter_var: "CASTER_NEWTON_ADAPTER",
        default_python: "target/newton-1.9.0/bin/python",
        script: "adapters/newton/caster_newton.py",
        engine: "newton 1.9.0",
        install: "scripts/install-newton.sh",
    }
    .command()?;
    command.args.push(solver.to_owned());
    Ok(command)
}

/// Newton's `SolverSteel`: reduced coordinates (a factored joint-space
/// mass matrix), contacts as projected Gauss–Seidel rows in impulse space.
#[derive(Debug, Clone, Copy)]
pub struct NewtonSteelAdapter;

/// The subject of Newton's Steel solver.
pub type NewtonSteel = ProcessSubject<NewtonSteelAdapter>;

impl Adapter for NewtonSteelAdapter {
    const NAME: &'static str = NEWTON_STEEL_NAME;
    const ENGINE_BOUNCE_BY: &'static str = "the engine (Newton Steel's restitution: the mean of the two shapes' coefficients, both the wall's, applied above 0.5 m/s of approach)";
    const MEASURED_BECAUSE: &'static str = "measured, not judged: Newton 1.9.0's Steel solver runs as a child process on Warp's CPU device in float32, as it comes and at the best of its own settings; its gaps and their causes are in docs/engines.md";

    /// `$CASTER_NEWTON_PYTHON` (else `target/newton-1.9.0/bin/python`,
    /// where `scripts/install-newton.sh` puts it) running
    /// `$CASTER_NEWTON_ADAPTER` (else the repository's
    /// `adapters/newton/caster_newton.py`) with the argument `steel`.
    fn command() -> Result<AdapterCommand, String> {
        newton_command("steel")
    }
}
