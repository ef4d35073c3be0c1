//! Whether each child-process subject can run here: its adapter started and
//! greeted once per process.

use std::sync::OnceLock;

use caster_process::availability_of;

static BULLET: OnceLock<Result<String, String>> = OnceLock::new();
static DART: OnceLock<Result<String, String>> = OnceLock::new();
static DRAKE: OnceLock<Result<String, String>> = OnceLock::new();
static AVIAN: OnceLock<Result<String, String>> = OnceLock::new();
static MUJOCO_PYTHON: OnceLock<Result<String, String>> = OnceLock::new();

/// The child-process subjects whose adapter this process has started to
/// ask whether it can run (a probe costs an interpreter's start and its
/// engine's import: half a second for Drake), in
/// [`crate::PROCESS_SUBJECTS`] order.
#[must_use]
pub fn probed() -> Vec<&'static str> {
    [
        (crate::bullet::BULLET_NAME, &BULLET),
        (crate::dart::DART_NAME, &DART),
        (crate::drake::DRAKE_NAME, &DRAKE),
        (crate::avian::AVIAN_NAME, &AVIAN),
        (crate::mujoco_python::MUJOCO_PYTHON_NAME, &MUJOCO_PYTHON),
    ]
    .into_iter()
    .filter(|(_, cell)| cell.get().is_some())
    .map(|(name, _)| name)
    .collect()
}

/// Whether the child-process subject called `name` can run here (its
/// adapter started and greeted once per process), or `None` for a subject
/// that is not a child process.
#[must_use]
pub fn availability(name: &str) -> Option<Result<String, String>> {
    match name {
        crate::bullet::BULLET_NAME => {
            Some(availability_of::<crate::bullet::BulletAdapter>(&BULLET))
        }
        crate::dart::DART_NAME => Some(availability_of::<crate::dart::DartAdapter>(&DART)),
        crate::drake::DRAKE_NAME => Some(availability_of::<crate::drake::DrakeAdapter>(&DRAKE)),
        crate::avian::AVIAN_NAME => Some(availability_of::<crate::avian::AvianAdapter>(&AVIAN)),
        crate::mujoco_python::MUJOCO_PYTHON_NAME => {
            Some(availability_of::<crate::mujoco_python::MujocoPythonAdapter>(&MUJOCO_PYTHON))
        }
        _ => None,
    }
}
