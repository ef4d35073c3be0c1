//! The subjects the harness knows, in one place: their names (built,
//! available here, or known), a name turned into its type
//! ([`with_subject`]), which are judged and why the others are not, and
//! the list `caster subject list` prints.

use crate::engine::{
    DrawnSubject, EngineBounce, MUJOCO_NAME, RapierImpulseJoints, RapierMultibody, RapierUrdfF32,
    Subject,
};

/// Every subject the harness knows, built or not, available or not.
pub const KNOWN_SUBJECTS: [&str; 5] = [
    RapierMultibody::NAME,
    RapierImpulseJoints::NAME,
    RapierUrdfF32::NAME,
    MUJOCO_NAME,
    crate::process::BULLET_NAME,
];

/// The names of every in-process subject that is built, in the order runs use.
#[cfg(not(feature = "mujoco"))]
pub const SUBJECTS: [&str; 3] = [
    RapierMultibody::NAME,
    RapierImpulseJoints::NAME,
    RapierUrdfF32::NAME,
];

/// The names of every in-process subject that is built, in the order runs use.
#[cfg(feature = "mujoco")]
pub const SUBJECTS: [&str; 4] = [
    RapierMultibody::NAME,
    RapierImpulseJoints::NAME,
    RapierUrdfF32::NAME,
    MUJOCO_NAME,
];

/// The child-process subjects the harness knows (available or not).
pub const PROCESS_SUBJECTS: [&str; 1] = [crate::process::BULLET_NAME];

/// Every subject that can run here, in the order runs use: the built
/// in-process ones ([`SUBJECTS`]), then each child-process subject whose
/// adapter answered its handshake ([`crate::process::availability`],
/// found once per process).
#[must_use]
pub fn subjects() -> Vec<&'static str> {
    let mut out = SUBJECTS.to_vec();
    out.extend(
        PROCESS_SUBJECTS
            .iter()
            .filter(|s| matches!(crate::process::availability(s), Some(Ok(_)))),
    );
    out
}

/// One subject as `caster validate --subject list` prints it.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SubjectInfo {
    /// Its name.
    pub name: &'static str,
    /// Its engine and version (`rapier 0.36.1`, `pybullet 3.2.7`).
    pub engine: String,
    /// Whether its verdicts decide the exit status.
    pub judged: bool,
    /// `Ok(how it runs)` or `Err(why it cannot run here)`.
    pub available: Result<String, String>,
}

/// Every subject the harness knows, with its engine, whether it is judged
/// and whether it can run here.
#[must_use]
pub fn subject_list() -> Vec<SubjectInfo> {
    KNOWN_SUBJECTS
        .iter()
        .map(|&name| {
            let rapier = format!("rapier {}", caster_sim::RAPIER_VERSION);
            let (engine, available) = match name {
                MUJOCO_NAME => (
                    format!("mujoco {}", caster_mujoco::MUJOCO_VERSION),
                    if SUBJECTS.contains(&MUJOCO_NAME) {
                        Ok("in process (cargo feature `mujoco`)".to_owned())
                    } else {
                        Err("not built: build with `--features mujoco` after `scripts/install-mujoco.sh`".to_owned())
                    },
                ),
                _ if PROCESS_SUBJECTS.contains(&name) => match crate::process::availability(name) {
                    Some(Ok(engine)) => (engine, Ok("child process (docs/subject-protocol.md)".to_owned())),
                    Some(Err(why)) => (format!("pybullet {}", crate::process::PYBULLET_VERSION), Err(why)),
                    None => (String::new(), Err("unknown".to_owned())),
                },
                RapierUrdfF32::NAME => (format!("{rapier} (f32, from the URDF)"), Ok("in process".to_owned())),
                _ => (format!("{rapier} (f64)"), Ok("in process".to_owned())),
            };
            SubjectInfo {
                name,
                engine,
                judged: is_judged(name),
                available,
            }
        })
        .collect()
}

/// Something to do with one subject's type: [`with_subject`] calls `run`
/// with the type a subject's name stands for, so that code which runs any
/// subject names them in one place.
pub trait ForSubject {
    /// What it gives.
    type Out;
    /// Do it with subject `S`.
    fn run<S: DrawnSubject + 'static>(self) -> Self::Out;
}

/// Call `f` with the subject named `name` (one of [`subjects`]; any other
/// name is the multibody, the judged subject).
pub fn with_subject<F: ForSubject>(name: &str, f: F) -> F::Out {
    #[cfg(feature = "mujoco")]
    if name == MUJOCO_NAME {
        return f.run::<crate::mujoco::Mujoco>();
    }
    if name == crate::process::BULLET_NAME {
        return f.run::<crate::process::Bullet>();
    }
    if name == RapierImpulseJoints::NAME {
        f.run::<RapierImpulseJoints>()
    } else if name == RapierUrdfF32::NAME {
        f.run::<RapierUrdfF32>()
    } else {
        f.run::<RapierMultibody>()
    }
}

/// What the subject named `name` has its own bounce judged against
/// ([`Subject::ENGINE_BOUNCE`]; any other name is the multibody's).
#[must_use]
pub fn engine_bounce_of(name: &str) -> EngineBounce {
    /// The constant of the subject [`with_subject`] picks.
    struct BounceOf;
    impl ForSubject for BounceOf {
        type Out = EngineBounce;
        fn run<S: DrawnSubject + 'static>(self) -> EngineBounce {
            S::ENGINE_BOUNCE
        }
    }
    with_subject(name, BounceOf)
}

/// Whether a subject's verdicts decide `caster validate`'s exit status.
/// A measured subject runs every scene, is snapshotted, summarized and
/// reported scene by scene with its failures, but a failure is its
/// measured gap, not a broken build (`docs/engines.md` gives the cause).
#[must_use]
pub fn is_judged(subject: &str) -> bool {
    subject == RapierMultibody::NAME
}

/// Why a measured subject is not judged, for reports.
#[must_use]
pub fn measured_because(subject: &str) -> Option<&'static str> {
    match subject {
        RapierImpulseJoints::NAME => Some(
            "measured, not judged: Rapier's impulse joints do not converge through the 0.05 kg steering link in a one-step impact (the wheels slide; the error moves from -20 % to +3 % with the solver's iterations; docs/engines.md)",
        ),
        MUJOCO_NAME => Some(
            "measured, not judged: MuJoCo's contacts are soft and it has no coefficient of restitution (the bounce is a spring-damper whose damping ratio is mapped from e); docs/engines.md gives its gaps and their causes",
        ),
        crate::process::BULLET_NAME => Some(
            "measured, not judged: Bullet runs as a child process (PyBullet 3.2.7); its rigid contacts are solved with position correction and a velocity-threshold restitution, and its gaps and their causes are in docs/engines.md",
        ),
        RapierUrdfF32::NAME => Some(
            "measured, not judged: within every target on the shipped scenes (docs/engines.md), but only with its inertia re-set from the file after loading (rapier3d-urdf permutes the steering link's principal axes: docs/upstream/parry-small-inertia-eigenvectors.md); the run's verdict stays the multibody's",
        ),
        _ => None,
    }
}
