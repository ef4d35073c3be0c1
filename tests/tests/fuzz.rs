//! Property-based fuzzing of the inputs: the scene and sweep parsers on
//! documents mutated from the shipped files (a key dropped, duplicated or
//! retyped, a number perturbed, the text truncated) and on random bytes, and
//! the command line on argument lists drawn from its own vocabulary. The
//! property: a clean refusal or a valid input, never a panic, never a hang
//! (each case runs under a watchdog), and a valid input within its work
//! budget. A bounded number of cases runs in CI (`FUZZ_CASES`); failures
//! persist in `proptest-regressions/` and are committed.
#![expect(clippy::unwrap_used)] // tests unwrap: a panic is the failure report

use std::path::{Path, PathBuf};
use std::sync::{LazyLock, mpsc};
use std::time::Duration;

use caster_registry::Scene;
use caster_registry::scene::budget::Work;
use caster_sweep::{MAX_POINTS, SweepPlan};
use proptest::prelude::*;

/// Cases per property in CI: each parse takes well under a millisecond,
/// each command-line case a few (the whole file runs in seconds). A longer
/// run: `CASTER_FUZZ_CASES=100000 cargo test -p caster-tests --test fuzz`.
const FUZZ_CASES: u32 = 512;

fn cases() -> u32 {
    std::env::var("CASTER_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(FUZZ_CASES)
}

/// A case still running after this is a hang (a parse takes microseconds;
/// the slowest command drawn, a model query in the dev profile, milliseconds).
const HANG_LIMIT: Duration = Duration::from_secs(20);

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

static SCENES: LazyLock<Vec<String>> = LazyLock::new(|| shipped("scenes"));
static SWEEPS: LazyLock<Vec<String>> = LazyLock::new(|| shipped("scenes/sweeps"));

fn shipped(dir: &str) -> Vec<String> {
    let mut files: Vec<_> = std::fs::read_dir(root().join(dir))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    files.sort();
    files
        .iter()
        .map(|p| std::fs::read_to_string(p).unwrap())
        .collect()
}

/// Run `f` on its own thread; a panic or a hang fails the case.
fn guarded<T: Send + 'static>(what: &str, f: impl FnOnce() -> T + Send + 'static) -> T {
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        let _ = tx.send(f());
    });
    match rx.recv_timeout(HANG_LIMIT) {
        Ok(v) => v,
        Err(mpsc::RecvTimeoutError::Timeout) => panic!("hang: {what}"),
        Err(mpsc::RecvTimeoutError::Disconnected) => panic!("panic: {what}"),
    }
}

/// Values a retyped key may take: other types, non-finite, huge, negative.
const VALUES: &[&str] = &[
    "\"text\"",
    "true",
    "[]",
    "[1, 2]",
    "{}",
    "{ x = 1 }",
    "nan",
    "inf",
    "-inf",
    "1e308",
    "-1e308",
    "0",
    "-1",
    "1e-320",
    "99999999999999999999",
    "1979-05-27",
    "0x10",
    "''",
];

#[derive(Debug, Clone)]
enum Mutation {
    DropLine(usize),
    DuplicateLine(usize),
    Retype(usize, usize),
    ScaleNumber(usize, f64),
    Truncate(usize),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    prop_oneof![
        any::<usize>().prop_map(Mutation::DropLine),
        any::<usize>().prop_map(Mutation::DuplicateLine),
        (any::<usize>(), 0..VALUES.len()).prop_map(|(l, v)| Mutation::Retype(l, v)),
        (
            any::<usize>(),
            prop_oneof![Just(0.0), Just(-1.0), Just(1e9), Just(1e-9), -1e3..1e3f64]
        )
            .prop_map(|(l, k)| Mutation::ScaleNumber(l, k)),
        any::<usize>().prop_map(Mutation::Truncate),
    ]
}

/// `text` with the mutations applied (line numbers modulo the line count).
fn mutate(text: &str, mutations: &[Mutation]) -> String {
    let mut lines: Vec<String> = text.lines().map(str::to_owned).collect();
    for m in mutations {
        if lines.is_empty() {
            break;
        }
        let n = lines.len();
        match *m {
            Mutation::DropLine(i) => {
                lines.remove(i % n);
            }
            Mutation::DuplicateLine(i) => {
                let l = lines[i % n].clone();
                lines.insert(i % n, l);
            }
            Mutation::Retype(i, v) => {
                if let Some((key, _)) = lines[i % n].split_once('=') {
                    lines[i % n] = format!("{key}= {}", VALUES[v]);
                }
            }
            Mutation::ScaleNumber(i, k) => {
                if let Some((key, value)) = lines[i % n].split_once('=')
                    && let Ok(x) = value.trim().parse::<f64>()
                {
                    lines[i % n] = format!("{key}= {:?}", x * k);
                }
            }
            Mutation::Truncate(at) => {
                let joined = lines.join("\n");
                let mut cut = at % (joined.len() + 1);
                while !joined.is_char_boundary(cut) {
                    cut -= 1;
                }
                lines = joined[..cut].lines().map(str::to_owned).collect();
            }
        }
    }
    lines.join("\n")
}

/// A scene text: refused cleanly, or valid and within its budget.
fn check_scene(text: String) {
    let what = format!("scene {text:?}");
    guarded(&what, move || {
        match Scene::from_toml_str(&text, "fuzz.toml") {
            Ok(scene) => {
                Work::of(&scene.run, &scene.engine).check().unwrap();
            }
            Err(e) => assert!(e.to_string().starts_with("fuzz.toml"), "{e}"),
        }
    });
}

/// A sweep text: refused cleanly, or valid with its first and last points'
/// scenes valid scene files in their own right.
fn check_sweep(text: String) {
    let what = format!("sweep {text:?}");
    guarded(&what, move || {
        match SweepPlan::from_toml_str(&text, "fuzz.toml", "fuzz") {
            Ok(plan) => {
                assert!(plan.total >= 1 && plan.total <= MAX_POINTS);
                for i in [0, plan.total - 1] {
                    let toml = plan.scene_toml(&plan.point(i)).unwrap();
                    let scene = Scene::from_toml_str(&toml, "point.toml");
                    assert!(scene.is_ok(), "point {i}: {scene:?}\n{toml}");
                }
            }
            Err(e) => assert!(e.to_string().starts_with("fuzz.toml"), "{e}"),
        }
    });
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases()))]

    #[test]
    fn a_mutated_scene_is_refused_cleanly_or_valid(
        pick in any::<prop::sample::Index>(),
        mutations in prop::collection::vec(mutation(), 1..4),
    ) {
        check_scene(mutate(pick.get::<String>(SCENES.as_slice()), &mutations));
    }

    #[test]
    fn a_mutated_sweep_is_refused_cleanly_or_valid(
        pick in any::<prop::sample::Index>(),
        mutations in prop::collection::vec(mutation(), 1..4),
    ) {
        check_sweep(mutate(pick.get::<String>(SWEEPS.as_slice()), &mutations));
    }

    #[test]
    fn random_bytes_are_refused_cleanly(bytes in prop::collection::vec(any::<u8>(), 0..512)) {
        let text = String::from_utf8_lossy(&bytes).into_owned();
        check_scene(text.clone());
        check_sweep(text);
    }

    #[test]
    fn random_toml_like_text_is_refused_cleanly(text in "[a-z_\\[\\]=\\.\" 0-9\\n{},-]{0,200}") {
        check_scene(text.clone());
        check_sweep(text);
    }
}

/// The command line's vocabulary: every cheap subcommand (no scene runs),
/// its flags, and values of every kind.
const WORDS: &[&str] = &[
    "model",
    "inertia",
    "rates",
    "impulse",
    "force",
    "torque",
    "singularity",
    "sweep",
    "scene",
    "merge",
    "run",
    "export",
    "urdf",
    "mjcf",
    "help",
    "--help",
    "--version",
    "--phi-deg",
    "--twist",
    "--normal",
    "--contact",
    "--restitution",
    "--formulation",
    "--json",
    "--no-wheels",
    "--point",
    "--params",
    "--rates",
    "--accels",
    "--twist-rate",
    "--start",
    "--subject",
    "rapier-impulse-joints",
    "rapier-urdf-f32",
    "all",
    "0",
    "-1",
    "1e400",
    "nan",
    "0,0,0",
    "60,135,315",
    "1,0",
    "-1,0",
    "0.5",
    "1,2",
    "a,b,c",
    "paper",
    "lagrangian",
    "noc",
    "paper-as-printed",
    "settle",
    "place",
    "",
    "--",
    "-",
    "=",
    "--phi-deg=1,2,3",
    "--restitution=-0.5",
    "18446744073709551616",
    "/nonexistent/file.toml",
];

fn argv() -> impl Strategy<Value = Vec<String>> {
    let word = prop_oneof![
        8 => prop::sample::select(WORDS).prop_map(str::to_owned),
        1 => "[ -~]{0,12}",
    ];
    prop::collection::vec(word, 0..8)
}

/// File arguments that reach the parsers: `run` gets a corpus scene
/// (refused before any step), `sweep` becomes `sweep scene` on a shipped
/// sweep (printed, not run). Never a valid scene to `run`, never
/// `validate`, `reproduce` or a sweep run: those run the engine, and no
/// word writes a file (`--out` is left out of the vocabulary).
fn with_files(mut args: Vec<String>, file: usize) -> Vec<String> {
    let sweeps = [
        root().join("scenes/sweeps/engine-steering.toml"),
        root().join("scenes/sweeps/analytic-random-10k.toml"),
        root().join("tests/malformed/sweeps/settle-forever.toml"),
    ];
    let scene = root().join("tests/malformed/scenes/settle-forever.toml");
    match args.first().map(String::as_str) {
        Some("run") => args.insert(1, scene.display().to_string()),
        Some("sweep") => {
            let sweep = sweeps[file % sweeps.len()].display().to_string();
            args.splice(1..1, ["scene".to_owned(), sweep]);
        }
        _ => {}
    }
    args
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(cases()))]

    #[test]
    fn any_argument_list_exits_with_a_documented_code(args in argv(), file in any::<usize>()) {
        let args = with_files(args, file);
        let what = format!("caster {args:?}");
        let (code, stderr) = guarded(&what, move || {
            let o = caster_tests::caster(&args);
            (o.code, o.stderr)
        });
        prop_assert!([0, 1, 2, 3].contains(&code), "{what}: exit {code}");
        prop_assert!(code == 0 || !stderr.trim().is_empty(), "{what}: exit {code} with nothing said");
    }
}
