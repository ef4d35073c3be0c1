//! Workspace-level acceptance tests live in `tests/tests/`:
//!
//! - `cli_contract.rs`: the `caster` command line's documented contract,
//!   driven in process through `caster_cli::run`;
//! - `snapshots.rs`: every scene's rounded report under insta, one file per
//!   scene in `snapshots/`, and no snapshot file that no test uses;
//! - `model_snapshots.rs`: the analytic model at the paper's named configurations;
//! - `determinism.rs`: the same scene gives the same unrounded report, bit for
//!   bit, twice in one process, on one thread or two, and in a fresh process;
//! - `malformed.rs`: the malformed-input corpus of `tests/malformed/`;
//! - `fuzz.rs`: property-based fuzzing of the parsers and the command line;
//! - `failing_scenes.rs`: scenes that go wrong in one `validate` run, and
//!   its JUnit file.
//!
//! The library holds what they share: the repository's folders, the
//! command line driven in process ([`caster`]) and the snapshot text format
//! ([`snapshot`]), which only the tests use.
//!
//! See `docs/testing.md`.

pub mod snapshot;

/// What `caster` did, driven in process.
#[derive(Debug)]
pub struct Output {
    /// The exit code.
    pub code: i32,
    /// What it printed on stdout.
    pub stdout: String,
    /// What it printed on stderr.
    pub stderr: String,
}

/// Run `caster ARGS` in process (`caster_cli::run`): a panic is the
/// test's failure, as it would be the user's.
///
/// # Panics
/// If the command prints what is not UTF-8.
#[must_use]
pub fn caster<S: AsRef<str>>(args: &[S]) -> Output {
    let (mut out, mut err) = (Vec::new(), Vec::new());
    let code = caster_cli::run(
        std::iter::once("caster").chain(args.iter().map(AsRef::as_ref)),
        &mut out,
        &mut err,
    );
    let text = |b: Vec<u8>| String::from_utf8(b).unwrap_or_else(|e| panic!("not UTF-8: {e}"));
    Output {
        code,
        stdout: text(out),
        stderr: text(err),
    }
}

use std::path::PathBuf;

/// The repository root.
#[must_use]
pub fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// `scenes/`.
#[must_use]
pub fn scenes_dir() -> PathBuf {
    root().join("scenes")
}

/// `snapshots/`.
#[must_use]
pub fn snapshots_dir() -> PathBuf {
    root().join("snapshots")
}

/// The name of the analytic model's snapshot.
pub const MODEL_SNAPSHOT: &str = "model-paper-configurations";
