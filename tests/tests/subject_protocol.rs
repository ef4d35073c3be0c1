//! The subject protocol's failure behaviour and conformance
//! (`docs/subject-protocol.md`): every deliberately broken adapter ends as
//! the protocol says (the reason and the child's stderr in the message,
//! the child reaped, the other scenes unaffected), the conformance suite
//! fails each of them with a named check, and passes the Bullet adapter
//! where PyBullet is installed.

use std::time::{Duration, Instant};

use caster_model::RobotParams;
use caster_process::check::check_adapter;
use caster_process::{AdapterCommand, ProcessRobot};
use caster_registry::{Adapter, NoObserver, ProcessSubject, RapierMultibody, Scene, run_scene_on};
use caster_sim::{EngineSettings, Placement, RootMode};

/// A deadline short enough for the tests, long enough for a loaded
/// machine to start a small Rust binary and answer its handshake.
const TEST_TIMEOUT: Duration = Duration::from_millis(1500);

fn broken(mode: &str) -> AdapterCommand {
    AdapterCommand::new(env!("CARGO_BIN_EXE_caster-broken-adapter"), &[mode])
        .with_timeout(TEST_TIMEOUT)
}

fn build(command: &AdapterCommand) -> Result<ProcessRobot, String> {
    let settings = EngineSettings {
        root: RootMode::Free,
        ..EngineSettings::default()
    };
    let placement = Placement {
        position_m: [0.0, 0.0],
        heading_rad: 0.0,
        phi_rad: [0.0; 3],
    };
    ProcessRobot::build(
        &RobotParams::default(),
        &settings,
        &placement,
        [0.0, 0.0],
        command,
    )
    .map_err(|e| e.to_string())
}

/// Build with a broken adapter: the error, and how long it took.
fn fails_with(mode: &str) -> (String, Duration) {
    let start = Instant::now();
    let err = build(&broken(mode))
        .err()
        .unwrap_or_else(|| panic!("mode {mode} built a robot"));
    (err, start.elapsed())
}

#[test]
fn a_crashing_adapter_ends_with_its_exit_status_and_stderr() {
    let (err, _) = fails_with("crash");
    assert!(err.contains("the adapter exited during `build`"), "{err}");
    assert!(err.contains("exit status: 3"), "{err}");
    assert!(
        err.contains("crashing on purpose"),
        "the child's stderr is in the message: {err}"
    );
}

#[test]
fn a_hanging_adapter_times_out_and_is_killed() {
    let (err, took) = fails_with("hang");
    assert!(err.contains("did not answer `build` within 1.5 s"), "{err}");
    assert!(err.contains("hanging on purpose"), "{err}");
    // The deadline, the kill and the reaping, with room for a loaded machine.
    assert!(took < TEST_TIMEOUT * 4, "took {took:?}");
}

#[test]
fn a_garbage_line_is_not_taken_for_a_reply() {
    let (err, _) = fails_with("garbage");
    assert!(err.contains("not a protocol reply"), "{err}");
    assert!(
        err.contains("this is not a protocol reply"),
        "the line is quoted: {err}"
    );
}

#[test]
fn another_protocol_version_is_refused_at_the_handshake() {
    let (err, _) = fails_with("version");
    assert!(
        err.contains(&format!(
            "speaks protocol version 99; this harness speaks {}",
            caster_process::PROTOCOL_VERSION
        )),
        "{err}"
    );
}

#[test]
fn a_nan_in_a_reply_is_named() {
    let (err, _) = fails_with("nan");
    assert!(err.contains("non-finite number"), "{err}");
}

#[test]
fn a_slow_adapter_times_out() {
    let (err, took) = fails_with("slow");
    assert!(err.contains("did not answer `build` within"), "{err}");
    assert!(
        took < Duration::from_secs(2) + TEST_TIMEOUT * 2,
        "took {took:?}"
    );
}

#[test]
fn a_refusal_carries_the_adapters_reason() {
    let (err, _) = fails_with("refuse");
    assert!(
        err.contains("the adapter refused `build`: refused on purpose"),
        "{err}"
    );
}

#[test]
fn a_program_that_does_not_exist_cannot_be_started() {
    let command = AdapterCommand::new("/nonexistent/adapter", &[]);
    let err = build(&command).err().unwrap_or_default();
    assert!(err.contains("could not be started"), "{err}");
}

#[test]
fn the_conformance_suite_fails_every_broken_adapter_by_name() {
    for (mode, first_failed) in [
        ("crash", "rest-stays-at-rest"),
        ("garbage", "handshake"),
        ("version", "handshake"),
        ("nan", "rest-stays-at-rest"),
        ("refuse", "rest-stays-at-rest"),
    ] {
        let checks = check_adapter(&broken(mode));
        let failed: Vec<&str> = checks
            .iter()
            .filter(|c| !c.passed)
            .map(|c| c.name)
            .collect();
        assert_eq!(failed.first(), Some(&first_failed), "{mode}: {checks:?}");
        assert!(
            checks.iter().all(|c| !c.detail.is_empty()),
            "{mode}: every check says why"
        );
    }
}

/// The crashing adapter as a subject of the harness.
struct Crashing;
impl Adapter for Crashing {
    const NAME: &'static str = "crashing";
    const ENGINE_BOUNCE_BY: &'static str = "nobody";
    fn command() -> Result<AdapterCommand, String> {
        Ok(broken("crash"))
    }
}

const SCENE: &str = "freeroot-mu030-fig08-headon-harness";

fn scene() -> Scene {
    let path = caster_tests::scenes_dir().join(format!("{SCENE}.toml"));
    Scene::from_file(&path).unwrap_or_else(|e| panic!("{e}"))
}

#[test]
fn a_broken_subject_fails_its_scene_and_leaves_the_next_one_alone() {
    let scene = scene();
    let broken = run_scene_on::<ProcessSubject<Crashing>>(SCENE, &scene, &mut NoObserver);
    assert!(!broken.passed);
    let why = broken.failures.join("; ");
    assert!(why.contains("the child-process subject failed"), "{why}");
    assert!(why.contains("crashing on purpose"), "{why}");
    let after = run_scene_on::<RapierMultibody>(SCENE, &scene, &mut NoObserver);
    assert!(after.passed, "{:?}", after.failures);
}

#[test]
fn the_bullet_adapter_passes_the_conformance_suite_where_installed() {
    passes_the_conformance_suite(
        "bullet",
        "CASTER_REQUIRE_BULLET",
        caster_registry::BulletAdapter::command(),
    );
}

#[test]
fn the_dart_adapter_passes_the_conformance_suite_where_installed() {
    passes_the_conformance_suite(
        "dart",
        "CASTER_REQUIRE_DART",
        caster_registry::DartAdapter::command(),
    );
}

#[test]
fn the_drake_adapter_passes_the_conformance_suite_where_installed() {
    passes_the_conformance_suite(
        "drake",
        "CASTER_REQUIRE_DRAKE",
        caster_registry::DrakeAdapter::command(),
    );
}

/// The checks Avian fails, each for a reason of the engine's
/// (`docs/engines.md`, "The Avian subject";
/// `docs/upstream/avian-xpbd-light-link-jitter.md`): its XPBD joints do
/// not hold Table 1's 0.05 kg steering links still between the 5 kg
/// platform and the 0.5 kg wheels (they jitter at about 10 rad/s), and the
/// held-level robot's kinetic energy at a set twist is 1.9e-4 off the
/// model's because the settled links are out of place.
const AVIAN_FAILS: [(&str, &str); 3] = [
    ("rest-stays-at-rest", "Free root"),
    ("rest-stays-at-rest", "HeldLevel root"),
    ("twist-energy", "HeldLevel root"),
];

#[test]
fn the_avian_adapter_passes_every_check_but_those_its_xpbd_joints_fail() {
    let command = match caster_registry::AvianAdapter::command() {
        Ok(c) => c,
        Err(why) => {
            assert!(
                std::env::var_os("CASTER_REQUIRE_AVIAN").is_none(),
                "CASTER_REQUIRE_AVIAN is set but the avian subject is not available: {why}"
            );
            eprintln!("skipped: the avian subject is not available here: {why}");
            return;
        }
    };
    let checks = check_adapter(&command);
    for c in &checks {
        let known = AVIAN_FAILS
            .iter()
            .any(|(name, root)| c.name == *name && c.detail.starts_with(root));
        eprintln!(
            "{} {}: {}",
            if c.passed { "pass" } else { "FAIL" },
            c.name,
            c.detail
        );
        // A known failure that passes is news too: the docs say otherwise.
        assert_eq!(
            c.passed,
            !known,
            "{} ({}): {}",
            c.name,
            if known {
                "expected to fail"
            } else {
                "expected to pass"
            },
            c.detail
        );
    }
    assert!(checks.len() >= 7);
}

/// Every check of the suite passes on the adapter `command` starts; CI
/// installs each engine and sets its `require` variable, and there its
/// absence fails.
fn passes_the_conformance_suite(
    name: &str,
    require: &str,
    command: Result<caster_process::AdapterCommand, String>,
) {
    let command = match command {
        Ok(c) => c,
        Err(why) => {
            assert!(
                std::env::var_os(require).is_none(),
                "{require} is set but the {name} subject is not available: {why}"
            );
            eprintln!("skipped: the {name} subject is not available here: {why}");
            return;
        }
    };
    let checks = check_adapter(&command);
    for c in &checks {
        eprintln!(
            "{} {}: {}",
            if c.passed { "pass" } else { "FAIL" },
            c.name,
            c.detail
        );
    }
    assert!(checks.iter().all(|c| c.passed), "{checks:#?}");
    assert!(checks.len() >= 5);
}

#[test]
fn subject_list_names_every_subject_with_its_availability() {
    for args in [
        &["subject", "list"][..],
        &["validate", "--subject", "list"][..],
    ] {
        let o = caster_tests::caster(args);
        assert_eq!(o.code, 0, "{}{}", o.stdout, o.stderr);
        for s in caster_registry::KNOWN_SUBJECTS {
            assert!(o.stdout.contains(s), "{s} missing:\n{}", o.stdout);
        }
        assert!(
            o.stdout.contains("judged") && o.stdout.contains("measured"),
            "{}",
            o.stdout
        );
        for process in caster_registry::PROCESS_SUBJECTS {
            let line = o
                .stdout
                .lines()
                .find(|l| l.split_whitespace().next() == Some(process))
                .unwrap_or_default();
            let available = caster_registry::subjects().contains(&process);
            assert_eq!(line.contains("yes:"), available, "{line}");
        }
    }
}

#[test]
fn subject_check_lists_what_a_broken_adapter_failed_and_exits_non_zero() {
    let o = caster_tests::caster(&[
        "subject",
        "check",
        env!("CARGO_BIN_EXE_caster-broken-adapter"),
        "refuse",
    ]);
    assert_eq!(o.code, 1, "{}{}", o.stdout, o.stderr);
    assert!(o.stdout.contains("pass  handshake"), "{}", o.stdout);
    assert!(
        o.stdout.contains("FAIL  rest-stays-at-rest"),
        "{}",
        o.stdout
    );
    assert!(o.stderr.contains("the adapter failed"), "{}", o.stderr);
    let o = caster_tests::caster(&["subject", "check", "--timeout-s", "0", "x"]);
    assert_eq!(o.code, 2, "{}{}", o.stdout, o.stderr);
    assert!(o.stderr.contains("--timeout-s 0"), "{}", o.stderr);
}

/// A request sent ahead (pipelined) is answered in order, and its failure
/// comes with the next request's reply, named by its own `op`: here the
/// adapter refuses everything after the handshake, and the wait for
/// `record` returns the refusal of the `set_dt` sent before it.
#[test]
fn a_deferred_requests_failure_comes_with_the_next_reply_and_names_it() {
    use caster_process::Connection;
    use caster_process::wire::Request;
    let mut conn = Connection::start(&broken("refuse")).unwrap_or_else(|e| panic!("{e}"));
    conn.defer(&Request::SetDt { dt_s: 1e-3 })
        .unwrap_or_else(|e| panic!("{e}"));
    let err = conn
        .request(&Request::Record, TEST_TIMEOUT)
        .err()
        .map(|e| e.to_string())
        .unwrap_or_default();
    assert!(err.contains("`set_dt`"), "{err}");
    assert!(err.contains("refused on purpose"), "{err}");
}

/// Packed readings are the JSON readings, bit for bit: the same Bullet
/// robot placed at rest, set rolling and stepped reads the same numbers
/// whichever form the adapter sends (where PyBullet is installed).
#[test]
fn bullet_readings_are_the_same_packed_and_as_json() {
    let Ok(command) = caster_registry::BulletAdapter::command() else {
        assert!(
            std::env::var_os("CASTER_REQUIRE_BULLET").is_none(),
            "CASTER_REQUIRE_BULLET is set but the bullet subject is not available"
        );
        eprintln!("skipped: the bullet subject is not available here");
        return;
    };
    let run = |packed: bool| {
        let mut robot =
            build(&command.clone().with_packed_readings(packed)).unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(robot.hello().packed_readings, packed);
        robot.place_at_rest().unwrap_or_else(|e| panic!("{e}"));
        robot.set_twist(&[0.3, -0.1, 0.2]);
        robot.step_n(20).unwrap_or_else(|e| panic!("{e}"));
        format!("{:?}", robot.readings())
    };
    let (packed, json) = (run(true), run(false));
    assert!(packed.contains("bodies"), "{packed}");
    assert_eq!(packed, json);
}

/// `caster sensitivity --subject bullet` varies the settings that reach
/// Bullet and only those: its table has the scenes as stated and a time
/// step varied, over every scene given, and no row of Rapier's solver
/// settings, which the adapter is never sent (where PyBullet is installed;
/// elsewhere it is refused, exit 2, saying why).
#[test]
fn sensitivity_on_bullet_varies_only_what_reaches_bullet() {
    let dir = std::env::temp_dir().join(format!("caster-sens-bullet-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap_or_else(|e| panic!("{e}"));
    let from = caster_tests::scenes_dir().join(format!("{SCENE}.toml"));
    std::fs::copy(&from, dir.join(format!("{SCENE}.toml"))).unwrap_or_else(|e| panic!("{e}"));
    let dir_arg = dir.to_string_lossy().into_owned();
    let o = caster_tests::caster(&["sensitivity", &dir_arg, "--subject", "bullet"]);
    std::fs::remove_dir_all(&dir).unwrap_or_else(|e| panic!("{e}"));
    if !caster_registry::subjects().contains(&"bullet") {
        assert!(
            std::env::var_os("CASTER_REQUIRE_BULLET").is_none(),
            "CASTER_REQUIRE_BULLET is set but the bullet subject is not available"
        );
        assert_eq!(o.code, 2, "{}{}", o.stdout, o.stderr);
        assert!(o.stderr.contains("not available"), "{}", o.stderr);
        return;
    }
    assert_eq!(o.code, 0, "{}{}", o.stdout, o.stderr);
    let rows: Vec<&str> = o.stdout.lines().filter(|l| l.starts_with("| ")).collect();
    let row = |label: &str| rows.iter().find(|l| l.starts_with(&format!("| {label} |")));
    for label in ["as the scenes state", "dt_s = 0.001"] {
        let r = row(label).unwrap_or_else(|| panic!("no `{label}` row:\n{}", o.stdout));
        assert!(r.contains("/1 |"), "one scene run: {r}");
    }
    for rapier_only in ["substeps", "stabilization_iterations", "pgs_iterations"] {
        assert!(
            !rows.iter().any(|l| l.contains(rapier_only)),
            "{rapier_only} varied on bullet:\n{}",
            o.stdout
        );
    }
}
