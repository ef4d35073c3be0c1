//! Whether each child-process subject can run here: its adapter started and
//! greeted once per process.

use std::sync::OnceLock;

use caster_process::availability_of;

/// Whether the child-process subject called `name` can run here (its
/// adapter started and greeted once per process), or `None` for a subject
/// that is not a child process.
#[must_use]
pub fn availability(name: &str) -> Option<Result<String, String>> {
    static BULLET: OnceLock<Result<String, String>> = OnceLock::new();
    static DART: OnceLock<Result<String, String>> = OnceLock::new();
    static DRAKE: OnceLock<Result<String, String>> = OnceLock::new();
    static AVIAN: OnceLock<Result<String, String>> = OnceLock::new();
    match name {
        crate::bullet::BULLET_NAME => {
            Some(availability_of::<crate::bullet::BulletAdapter>(&BULLET))
        }
        crate::dart::DART_NAME => Some(availability_of::<crate::dart::DartAdapter>(&DART)),
        crate::drake::DRAKE_NAME => Some(availability_of::<crate::drake::DrakeAdapter>(&DRAKE)),
        crate::avian::AVIAN_NAME => Some(availability_of::<crate::avian::AvianAdapter>(&AVIAN)),
        _ => None,
    }
}
