//! The subjects the harness knows, in one place: their names (built,
//! available here, or known), a name turned into its type
//! ([`with_subject`]), which are judged and why the others are not, and
//! the list `caster subject list` prints.

use caster_mujoco::MUJOCO_NAME;
use caster_sim::{RapierImpulseJoints, RapierMultibody};
use caster_sim_f32::RapierUrdfF32;
use caster_subject::{DrawnSubject, EngineBounce, Subject, SubjectFacts};

use crate::avian::{AVIAN_NAME, AVIAN_VERSION, Avian};
use crate::bullet::{BULLET_NAME, Bullet, PYBULLET_VERSION};
use crate::dart::{DART_NAME, DARTPY_VERSION, Dart};
use crate::drake::{DRAKE_NAME, Drake, PYDRAKE_VERSION};
use crate::mujoco_python::{MUJOCO_PYTHON_NAME, MUJOCO_PYTHON_VERSION, MujocoPython};
use crate::mujoco_warp::{MUJOCO_WARP_NAME, MUJOCO_WARP_VERSION, MujocoWarp};
use crate::newton::{NEWTON_STEEL_NAME, NEWTON_VERSION, NewtonSteel};
use crate::rapier_release::{
    RAPIER_RELEASE_IMPULSE_NAME, RAPIER_RELEASE_MULTIBODY_NAME, RapierReleaseImpulseJoints,
    RapierReleaseMultibody,
};

/// Every subject the harness knows, built or not, available or not.
pub const KNOWN_SUBJECTS: [&str; 13] = [
    RapierMultibody::NAME,
    RapierImpulseJoints::NAME,
    RapierUrdfF32::NAME,
    MUJOCO_NAME,
    BULLET_NAME,
    DART_NAME,
    DRAKE_NAME,
    AVIAN_NAME,
    MUJOCO_PYTHON_NAME,
    RAPIER_RELEASE_MULTIBODY_NAME,
    RAPIER_RELEASE_IMPULSE_NAME,
    // Last, so that every earlier subject keeps its index (a sweep's
    // `subject` axis stores it).
    NEWTON_STEEL_NAME,
    MUJOCO_WARP_NAME,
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

/// The child-process subjects the harness knows (available or not) that
/// speak the subject protocol.
pub const PROCESS_SUBJECTS: [&str; 7] = [
    BULLET_NAME,
    DART_NAME,
    DRAKE_NAME,
    AVIAN_NAME,
    MUJOCO_PYTHON_NAME,
    NEWTON_STEEL_NAME,
    MUJOCO_WARP_NAME,
];

/// The subjects that run only when named (`--subject NAME`, a scene's
/// `engine.subject`, a sweep's `subject` axis), never in a run of every
/// subject: `mujoco-python` is the in-process `mujoco` subject's engine
/// through another door, and the Rapier release subjects are the Rapier
/// subjects' own source built against another release
/// ([`crate::rapier_release`]), there to run other releases (`caster
/// history`): in a run of every subject they would only repeat a column.
/// `newton-steel` steps at about 4 ms a step from Python on this CPU
/// (Warp's kernel launches; measured: a full `caster validate` of it takes
/// 4.6 min on two cores), too slow for the engines table's run until it
/// runs batched (`docs/engines.md`, "Newton"); `mujoco-warp` likewise, at
/// about 12 ms a step (its split step on Warp's CPU device).
pub const NAMED_ONLY: [&str; 5] = [
    MUJOCO_PYTHON_NAME,
    NEWTON_STEEL_NAME,
    MUJOCO_WARP_NAME,
    RAPIER_RELEASE_MULTIBODY_NAME,
    RAPIER_RELEASE_IMPULSE_NAME,
];

/// The subjects whose adapter is a child process, of either wire: the
/// subject protocol's ([`PROCESS_SUBJECTS`]) and the Rapier release
/// subjects' ([`caster_process::remote`]).
pub fn child_process_subjects() -> impl Iterator<Item = &'static str> {
    PROCESS_SUBJECTS
        .into_iter()
        .chain([RAPIER_RELEASE_MULTIBODY_NAME, RAPIER_RELEASE_IMPULSE_NAME])
}

/// Every subject that can run here, in the order runs use: the built
/// in-process ones ([`SUBJECTS`]), then each child-process subject whose
/// adapter answered its handshake ([`crate::process::availability`],
/// found once per process), but for those that run only when named
/// ([`NAMED_ONLY`]).
#[must_use]
pub fn subjects() -> Vec<&'static str> {
    let mut out = SUBJECTS.to_vec();
    out.extend(PROCESS_SUBJECTS.iter().filter(|s| {
        !NAMED_ONLY.contains(s) && matches!(crate::process::availability(s), Some(Ok(_)))
    }));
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
                _ if NAMED_ONLY.contains(&name) => match crate::process::availability(name) {
                    Some(Ok(engine)) => (engine, Ok(format!("child process, run only when named (`--subject {name}`)"))),
                    Some(Err(why)) if name == MUJOCO_PYTHON_NAME => (format!("mujoco {MUJOCO_PYTHON_VERSION} (Python)"), Err(why)),
                    Some(Err(why)) => ("rapier (any release from 0.33.0)".to_owned(), Err(why)),
                    None => (String::new(), Err("unknown".to_owned())),
                },
                _ if PROCESS_SUBJECTS.contains(&name) => match crate::process::availability(name) {
                    Some(Ok(engine)) => (engine, Ok("child process (docs/subject-protocol.md)".to_owned())),
                    Some(Err(why)) if name == DART_NAME => (format!("dartpy {DARTPY_VERSION}"), Err(why)),
                    Some(Err(why)) if name == DRAKE_NAME => (format!("drake {PYDRAKE_VERSION}"), Err(why)),
                    Some(Err(why)) if name == AVIAN_NAME => (format!("avian3d {AVIAN_VERSION}"), Err(why)),
                    Some(Err(why)) if name == NEWTON_STEEL_NAME => (format!("newton {NEWTON_VERSION}"), Err(why)),
                    Some(Err(why)) if name == MUJOCO_WARP_NAME => (format!("mujoco-warp {MUJOCO_WARP_VERSION}"), Err(why)),
                    Some(Err(why)) => (format!("pybullet {PYBULLET_VERSION}"), Err(why)),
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
        return f.run::<caster_mujoco::Mujoco>();
    }
    if name == BULLET_NAME {
        return f.run::<Bullet>();
    }
    if name == DART_NAME {
        return f.run::<Dart>();
    }
    if name == DRAKE_NAME {
        return f.run::<Drake>();
    }
    if name == AVIAN_NAME {
        return f.run::<Avian>();
    }
    if name == MUJOCO_PYTHON_NAME {
        return f.run::<MujocoPython>();
    }
    if name == NEWTON_STEEL_NAME {
        return f.run::<NewtonSteel>();
    }
    if name == MUJOCO_WARP_NAME {
        return f.run::<MujocoWarp>();
    }
    if name == RAPIER_RELEASE_MULTIBODY_NAME {
        return f.run::<RapierReleaseMultibody>();
    }
    if name == RAPIER_RELEASE_IMPULSE_NAME {
        return f.run::<RapierReleaseImpulseJoints>();
    }
    if name == RapierImpulseJoints::NAME {
        f.run::<RapierImpulseJoints>()
    } else if name == RapierUrdfF32::NAME {
        f.run::<RapierUrdfF32>()
    } else {
        f.run::<RapierMultibody>()
    }
}

/// The facts of the subject named `name` ([`with_subject`]'s pick; any
/// other name is the multibody's). Known whether or not it is built: an
/// unbuilt MuJoCo is the multibody's type here, so its facts are its own.
#[must_use]
pub fn facts_of(name: &str) -> SubjectFacts {
    /// The facts of the subject [`with_subject`] picks.
    struct FactsOf;
    impl ForSubject for FactsOf {
        type Out = SubjectFacts;
        fn run<S: DrawnSubject + 'static>(self) -> SubjectFacts {
            SubjectFacts::of::<S>()
        }
    }
    if name == MUJOCO_NAME && !SUBJECTS.contains(&MUJOCO_NAME) {
        return MUJOCO_FACTS;
    }
    with_subject(name, FactsOf)
}

/// The MuJoCo subject's facts, for a build without it (its reports can
/// still be read, and its snapshots recognised); a test checks them
/// against the built subject's.
const MUJOCO_FACTS: SubjectFacts = SubjectFacts {
    name: MUJOCO_NAME,
    engine_bounce: EngineBounce::Exact,
    judged: false,
    measured_because: Some(caster_mujoco::MUJOCO_MEASURED_BECAUSE),
};

/// Every known subject's facts, in [`KNOWN_SUBJECTS`] order: what the
/// harness's summaries and tables take.
#[must_use]
pub fn known_facts() -> Vec<SubjectFacts> {
    KNOWN_SUBJECTS.iter().map(|n| facts_of(n)).collect()
}

/// What the subject named `name` has its own bounce judged against
/// ([`Subject::ENGINE_BOUNCE`]; any other name is the multibody's).
#[must_use]
pub fn engine_bounce_of(name: &str) -> EngineBounce {
    facts_of(name).engine_bounce
}

/// Whether a subject's verdicts decide `caster validate`'s exit status
/// ([`Subject::JUDGED`]). A measured subject runs every scene, is
/// snapshotted, summarized and reported scene by scene with its failures,
/// but a failure is its measured gap, not a broken build
/// (`docs/engines.md` gives the cause).
#[must_use]
pub fn is_judged(subject: &str) -> bool {
    KNOWN_SUBJECTS.contains(&subject) && facts_of(subject).judged
}

/// Why a measured subject is not judged, for reports
/// ([`Subject::MEASURED_BECAUSE`]).
#[must_use]
pub fn measured_because(subject: &str) -> Option<&'static str> {
    if !KNOWN_SUBJECTS.contains(&subject) {
        return None;
    }
    facts_of(subject).measured_because
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_known_subject_has_its_own_facts_and_only_the_multibody_is_judged() {
        let facts = known_facts();
        let names: Vec<&str> = facts.iter().map(|f| f.name).collect();
        assert_eq!(names, KNOWN_SUBJECTS);
        let judged: Vec<&str> = facts.iter().filter(|f| f.judged).map(|f| f.name).collect();
        assert_eq!(judged, [RapierMultibody::NAME]);
        for f in facts.iter().filter(|f| !f.judged) {
            let why = f.measured_because.unwrap_or_default();
            assert!(why.starts_with("measured, not judged"), "{}: {why}", f.name);
        }
    }

    #[test]
    fn a_name_outside_the_registry_is_neither_judged_nor_explained() {
        assert!(!is_judged("no-such-engine"));
        assert_eq!(measured_because("no-such-engine"), None);
    }

    #[cfg(feature = "mujoco")]
    #[test]
    fn mujoco_facts_known_without_the_engine_are_the_built_subjects() {
        assert_eq!(MUJOCO_FACTS, SubjectFacts::of::<caster_mujoco::Mujoco>());
    }
}
