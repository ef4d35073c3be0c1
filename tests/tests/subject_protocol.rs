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
use caster_subject::{EngineOptions, Profile};

/// A deadline short enough for the tests, long enough for a loaded
/// machine to start a small Rust binary and answer its handshake.
const TEST_TIMEOUT: Duration = Duration::from_millis(1500);

fn broken(mode: &str) -> AdapterCommand {
    AdapterCommand::new(env!("CARGO_BIN_EXE_caster-broken-adapter"), &[mode])
        .with_timeout(TEST_TIMEOUT)
}

fn build(command: &AdapterCommand) -> Result<ProcessRobot, String> {
    build_with(command, &EngineOptions::none())
}

fn build_with(command: &AdapterCommand, options: &EngineOptions) -> Result<ProcessRobot, String> {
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
        options,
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
fn a_description_the_harness_does_not_write_is_refused_by_name() {
    let (err, _) = fails_with("sdf");
    assert!(
        err.contains("`descriptions` lists `sdf`; the harness writes mjcf besides the URDF"),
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
    // Twice: a refused `build` leaves the reply of the request sent after
    // it still to be read, and the child that goes back to the pool must
    // not hand that stale reply to the next robot (it did: "its id is not
    // 4", found when a MuJoCo release refused every build of a run).
    for _ in 0..2 {
        let (err, _) = fails_with("refuse");
        assert!(
            err.contains("the adapter refused `build`: refused on purpose"),
            "{err}"
        );
    }
}

#[test]
fn an_option_the_adapter_does_not_take_is_refused_by_name_before_the_build() {
    let options = EngineOptions::none().with("no_such_option", caster_subject::OptionValue::Int(1));
    // The broken adapter's handshake lists no option: any is refused, by
    // the harness, before a `build` is sent.
    let err = build_with(&broken("refuse"), &options)
        .err()
        .unwrap_or_default();
    assert!(
        err.contains("has no option `no_such_option`") && !err.contains("refused on purpose"),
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
        let checks = check_adapter(&broken(mode), &EngineOptions::none());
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
    conforms(
        "bullet",
        "CASTER_REQUIRE_BULLET",
        caster_registry::BulletAdapter::command(),
    );
}

#[test]
fn the_dart_adapter_passes_the_conformance_suite_where_installed() {
    conforms(
        "dart",
        "CASTER_REQUIRE_DART",
        caster_registry::DartAdapter::command(),
    );
}

#[test]
fn the_drake_adapter_passes_the_conformance_suite_but_where_its_engine_does_not_converge() {
    conforms(
        "drake",
        "CASTER_REQUIRE_DRAKE",
        caster_registry::DrakeAdapter::command(),
    );
}

#[test]
fn the_avian_adapter_passes_every_check_but_those_its_xpbd_joints_fail() {
    conforms(
        "avian",
        "CASTER_REQUIRE_AVIAN",
        caster_registry::AvianAdapter::command(),
    );
}

#[test]
fn the_mujoco_python_adapter_passes_the_conformance_suite_but_where_a_pyramid_cannot_hold_the_robot()
 {
    conforms(
        "mujoco-python",
        "CASTER_REQUIRE_MUJOCO_PYTHON",
        caster_registry::MujocoPythonAdapter::command(),
    );
}

#[test]
fn the_mujoco_warp_adapter_passes_the_conformance_suite_but_where_a_pyramid_cannot_hold_the_robot()
{
    conforms(
        "mujoco-warp",
        "CASTER_REQUIRE_MUJOCO_WARP",
        caster_registry::MujocoWarpAdapter::command(),
    );
}

#[test]
fn the_newton_steel_adapter_passes_the_conformance_suite_in_float32() {
    conforms(
        "newton-steel",
        "CASTER_REQUIRE_NEWTON",
        caster_registry::NewtonSteelAdapter::command(),
    );
}

/// The checks an adapter fails under a profile, each for a reason of its
/// engine's (`docs/engines.md`; every other check passes, and a listed one
/// that passes fails the test too, since the docs say otherwise):
/// subject, profile, check, the root its detail starts with.
const KNOWN_FAILS: [(&str, Profile, &str, &str); 14] = [
    // Avian's XPBD joints do not hold Table 1's 0.05 kg steering links
    // still between the 5 kg platform and the 0.5 kg wheels
    // (`docs/upstream/avian-xpbd-light-link-jitter.md`), at its 6 substeps
    // nor at its best's 20; at 6 the jittering links also put the kinetic
    // energy of a set twist 1.7e-4 to 4.0e-4 off the model's.
    (
        "avian",
        Profile::Defaults,
        "rest-stays-at-rest",
        "Free root",
    ),
    (
        "avian",
        Profile::Defaults,
        "rest-stays-at-rest",
        "HeldLevel root",
    ),
    ("avian", Profile::Defaults, "twist-energy", "Free root"),
    ("avian", Profile::Defaults, "twist-energy", "HeldLevel root"),
    ("avian", Profile::Best, "rest-stays-at-rest", "Free root"),
    (
        "avian",
        Profile::Best,
        "rest-stays-at-rest",
        "HeldLevel root",
    ),
    // Drake's TAMSI at its best's 1e8 N/m a contact does not converge at
    // the suite's 1 ms step once the bouncing wall is hit ("discrete update
    // solver failed to converge", Drake's own error).
    ("drake", Profile::Best, "deterministic", ""),
    // MuJoCo's default pyramidal cone cannot carry the robot on wheels of
    // friction 1000: its edges' regularization grows with μ², the ground
    // contact is too soft to hold any weight, and the robot sinks through
    // the ground as in free fall (4.9 m in the 1 s settle; docs/engines.md,
    // "Defaults and best"), so it never reaches the suite's wall either.
    (
        "mujoco-python",
        Profile::Defaults,
        "rest-stays-at-rest",
        "Free root",
    ),
    (
        "mujoco-python",
        Profile::Defaults,
        "rest-stays-at-rest",
        "HeldLevel root",
    ),
    ("mujoco-python", Profile::Defaults, "deterministic", ""),
    // MuJoCo Warp runs the same model and settings, so the same.
    (
        "mujoco-warp",
        Profile::Defaults,
        "rest-stays-at-rest",
        "Free root",
    ),
    (
        "mujoco-warp",
        Profile::Defaults,
        "rest-stays-at-rest",
        "HeldLevel root",
    ),
    ("mujoco-warp", Profile::Defaults, "deterministic", ""),
    // Where MuJoCo C and MuJoCo Warp part: the frictionless ball's hit on
    // the wall under the default pyramidal cone is 11 622.9 N·s on MuJoCo
    // Warp 4.2.0 (MuJoCo C 4.2.0: 2.9998 N·s, m·v = 3), after its warning
    // that friction 0 < MJ_MINMU "may cause NaN"; the elliptic cone of the
    // best profile gives 2.9997 N·s (docs/engines.md, "MuJoCo Warp").
    ("mujoco-warp", Profile::Defaults, "plastic-hit-one-body", ""),
];

/// The conformance suite on the adapter `command` starts, built with each
/// of the subject's profiles (defaults, best): every check passes but its
/// [`KNOWN_FAILS`]. CI installs each engine and sets its `require`
/// variable, and there its absence fails.
fn conforms(name: &str, require: &str, command: Result<caster_process::AdapterCommand, String>) {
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
    let profiles = caster_registry::Profiles::shipped().expect("the shipped settings files read");
    let files = profiles.of(name).expect("a measured subject has profiles");
    for profile in Profile::MEASURED {
        let checks = check_adapter(&command, &files.options(profile));
        for c in &checks {
            let known = KNOWN_FAILS.iter().any(|(s, p, check, root)| {
                *s == name && *p == profile && c.name == *check && c.detail.starts_with(root)
            });
            eprintln!(
                "{profile} {} {}: {}",
                if c.passed { "pass" } else { "FAIL" },
                c.name,
                c.detail
            );
            assert_eq!(
                c.passed,
                !known,
                "{name} {profile}: {} ({}): {}",
                c.name,
                if known {
                    "expected to fail"
                } else {
                    "expected to pass"
                },
                c.detail
            );
        }
        assert!(checks.len() >= 7, "{name} {profile}: {checks:#?}");
    }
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
            let available = matches!(caster_registry::process::availability(process), Some(Ok(_)));
            assert_eq!(line.contains("yes:"), available, "{line}");
            // One that runs only when named says so.
            if caster_registry::NAMED_ONLY.contains(&process) && available {
                assert!(line.contains("only when named"), "{line}");
            }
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

/// Each child-process subject's space (`settings/<subject>.space.toml`)
/// lists every option its adapter takes, each with the default the adapter
/// says its engine has (the handshake's `options`; `null` for a setting the
/// engine leaves unset, a space option without `default`), where the
/// adapter is installed.
#[test]
fn each_adapters_options_and_defaults_are_its_spaces() {
    let profiles = caster_registry::Profiles::shipped().unwrap();
    for name in caster_registry::PROCESS_SUBJECTS {
        let command = match name {
            "bullet" => caster_registry::BulletAdapter::command(),
            "dart" => caster_registry::DartAdapter::command(),
            "drake" => caster_registry::DrakeAdapter::command(),
            "avian" => caster_registry::AvianAdapter::command(),
            "mujoco-python" => caster_registry::MujocoPythonAdapter::command(),
            "newton-steel" => caster_registry::NewtonSteelAdapter::command(),
            "mujoco-warp" => caster_registry::MujocoWarpAdapter::command(),
            other => panic!("{other}: a child-process subject this test does not start"),
        };
        let Ok(command) = command else {
            eprintln!("skipped: {name} is not available here");
            continue;
        };
        let conn = caster_process::Connection::start(&command).unwrap();
        let hello = conn.hello().clone();
        conn.close();
        let space = &profiles.of(name).unwrap().space;
        let taken: Vec<&str> = hello.options.keys().map(String::as_str).collect();
        assert_eq!(
            space.engine_options(),
            taken,
            "{name}: the space's options and the adapter's"
        );
        for o in &space.options {
            for (part, _, default) in o.parts(None) {
                let declared = default.map_or(serde_json::Value::Null, |d| {
                    serde_json::to_value(d).unwrap()
                });
                let engine = &hello.options[&part];
                let same = match (declared.as_f64(), engine.as_f64()) {
                    (Some(a), Some(b)) => a == b,
                    _ => &declared == engine,
                };
                assert!(
                    same,
                    "{name}: {part} declared {declared}, the adapter's {engine}"
                );
            }
        }
    }
}
