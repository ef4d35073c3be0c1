//! MuJoCo Warp, a child-process subject: the PyPI wheel `mujoco-warp`
//! 4.2.0 on NVIDIA Warp's CPU device (float32) behind
//! `adapters/mujoco/caster_mujoco_warp.py`, which is the MuJoCo C
//! adapter's robot, settings and split steps with MuJoCo Warp stepping
//! (`docs/engines.md`, "MuJoCo Warp"). Its interpreter also runs the C
//! adapter on the MuJoCo C release MuJoCo Warp is built with, so the two
//! can be held to each other (`tests/tests/mujoco_warp.rs`). It runs only
//! when named: a step costs about 12 ms from Python on this CPU.

use std::time::Duration;

use caster_process::{Adapter, AdapterCommand, ProcessSubject};

use crate::python::PythonAdapter;

/// The name of the MuJoCo Warp subject.
pub const MUJOCO_WARP_NAME: &str = "mujoco-warp";
/// The release its install script installs.
pub const MUJOCO_WARP_VERSION: &str = "4.2.0";
/// The deadline of its `build` and `rest` replies (s), above the
/// protocol's 60 s: it settles as MuJoCo C does, 1 s at the scene's step
/// (4000 steps at 0.25 ms), and a step on Warp's CPU device costs 5–12 ms
/// here (measured: 60 s was too short for three of five scenes).
pub const SETTLE_TIMEOUT_S: f64 = 300.0;
/// Its settings profiles are the `mujoco` subject's: the same options by
/// the same names (`settings/mujoco.space.toml`, `.best.toml`).
pub const PROFILES_OF: &str = caster_mujoco::MUJOCO_NAME;

/// MuJoCo Warp, through `adapters/mujoco/caster_mujoco_warp.py`.
#[derive(Debug, Clone, Copy)]
pub struct MujocoWarpAdapter;

/// The MuJoCo Warp subject.
pub type MujocoWarp = ProcessSubject<MujocoWarpAdapter>;

impl Adapter for MujocoWarpAdapter {
    const NAME: &'static str = MUJOCO_WARP_NAME;
    const ENGINE_BOUNCE_BY: &'static str = "the engine (MuJoCo Warp's wall contact, a spring-damper with the damping ratio mapped from e, as MuJoCo C's)";
    const MEASURED_BECAUSE: &'static str = "measured, not judged: MuJoCo Warp 4.2.0 runs as a child process on Warp's CPU device in float32, on the MuJoCo C adapter's robot and settings; its contacts are soft and it has no coefficient of restitution (docs/engines.md)";

    /// `$CASTER_MUJOCO_WARP_PYTHON` (else
    /// `target/mujoco-warp-4.2.0/bin/python`, where
    /// `scripts/install-mujoco-warp.sh` puts it) running
    /// `$CASTER_MUJOCO_WARP_ADAPTER` (else the repository's
    /// `adapters/mujoco/caster_mujoco_warp.py`).
    fn command() -> Result<AdapterCommand, String> {
        PythonAdapter {
            python_var: "CASTER_MUJOCO_WARP_PYTHON",
            adapter_var: "CASTER_MUJOCO_WARP_ADAPTER",
            default_python: "target/mujoco-warp-4.2.0/bin/python",
            script: "adapters/mujoco/caster_mujoco_warp.py",
            engine: "mujoco-warp 4.2.0",
            install: "scripts/install-mujoco-warp.sh",
        }
        .command()
        .map(|mut c| {
            c.start_timeout = Duration::from_secs_f64(SETTLE_TIMEOUT_S);
            c
        })
    }
}
