//! Workspace-level acceptance tests live in `tests/tests/`:
//!
//! - `cli_contract.rs`: the `caster` command line's documented contract,
//!   driven in process through `caster_cli::run`;
//! - `snapshots.rs`: every scene's rounded report under insta, one file per
//!   scene in `snapshots/`, and no snapshot file that no test uses;
//! - `model_snapshots.rs`: the analytic model at the paper's named configurations;
//! - `determinism.rs`: the same scene gives the same unrounded report, bit for
//!   bit, twice in one process, on one thread or two, and in a fresh process.
//!
//! The library holds what they share: the repository's folders and the
//! snapshot text format ([`snapshot`]), which only the tests use.
//!
//! See `docs/testing.md`.

pub mod snapshot;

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
