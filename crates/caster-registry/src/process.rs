//! Whether each child-process subject can run here: its adapter started and
//! greeted once per process.

use std::sync::OnceLock;

use caster_process::availability_of;
use caster_process::remote::{RemoteKind, remote_version};

use crate::rapier_release::{
    RAPIER_RELEASE_IMPULSE_NAME, RAPIER_RELEASE_MULTIBODY_NAME, ReleaseImpulseJoints,
    ReleaseMultibody,
};

static BULLET: OnceLock<Result<String, String>> = OnceLock::new();
static DART: OnceLock<Result<String, String>> = OnceLock::new();
static DRAKE: OnceLock<Result<String, String>> = OnceLock::new();
static AVIAN: OnceLock<Result<String, String>> = OnceLock::new();
static MUJOCO_PYTHON: OnceLock<Result<String, String>> = OnceLock::new();
static NEWTON_STEEL: OnceLock<Result<String, String>> = OnceLock::new();
static MUJOCO_WARP: OnceLock<Result<String, String>> = OnceLock::new();
static RAPIER_RELEASE_MULTIBODY: OnceLock<Result<String, String>> = OnceLock::new();
static RAPIER_RELEASE_IMPULSE: OnceLock<Result<String, String>> = OnceLock::new();

/// The child-process subjects whose adapter this process has started to
/// ask whether it can run (a probe costs an interpreter's start and its
/// engine's import: half a second for Drake), in
/// [`crate::registry::child_process_subjects`] order.
#[must_use]
pub fn probed() -> Vec<&'static str> {
    [
        (crate::bullet::BULLET_NAME, &BULLET),
        (crate::dart::DART_NAME, &DART),
        (crate::drake::DRAKE_NAME, &DRAKE),
        (crate::avian::AVIAN_NAME, &AVIAN),
        (crate::mujoco_python::MUJOCO_PYTHON_NAME, &MUJOCO_PYTHON),
        (crate::newton::NEWTON_STEEL_NAME, &NEWTON_STEEL),
        (crate::mujoco_warp::MUJOCO_WARP_NAME, &MUJOCO_WARP),
        (RAPIER_RELEASE_MULTIBODY_NAME, &RAPIER_RELEASE_MULTIBODY),
        (RAPIER_RELEASE_IMPULSE_NAME, &RAPIER_RELEASE_IMPULSE),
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
        crate::newton::NEWTON_STEEL_NAME => Some(availability_of::<
            crate::newton::NewtonSteelAdapter,
        >(&NEWTON_STEEL)),
        crate::mujoco_warp::MUJOCO_WARP_NAME => Some(availability_of::<
            crate::mujoco_warp::MujocoWarpAdapter,
        >(&MUJOCO_WARP)),
        RAPIER_RELEASE_MULTIBODY_NAME => {
            Some(release::<ReleaseMultibody>(&RAPIER_RELEASE_MULTIBODY))
        }
        RAPIER_RELEASE_IMPULSE_NAME => {
            Some(release::<ReleaseImpulseJoints>(&RAPIER_RELEASE_IMPULSE))
        }
        _ => None,
    }
}

/// Whether a Rapier release subject's adapter runs here: `rapier X.Y.Z`
/// from its handshake, once per process.
fn release<K: RemoteKind>(
    cell: &'static OnceLock<Result<String, String>>,
) -> Result<String, String> {
    cell.get_or_init(|| remote_version::<K>().map(|v| format!("rapier {v}")))
        .clone()
}
