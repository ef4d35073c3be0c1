//! The build script of the `caster-sim` package `scripts/install-rapier.sh`
//! writes: it reads the `rapier3d-f64` release cargo resolved (the
//! workspace's `Cargo.lock`) and tells `caster-sim`'s source which
//! release it compiles against: `CASTER_RAPIER_VERSION` (its
//! `RAPIER_VERSION`) and one `rapier_before_X_Y` cfg per API change
//! (`crates/caster-sim/src/robot/compat.rs`).

use std::path::Path;

/// The releases at which `caster-sim`'s source meets an API change: a
/// release before one gets `rapier_before_<major>_<minor>`.
const API_CHANGES: [(u64, u64); 3] = [(0, 34), (0, 35), (0, 36)];

fn main() {
    let manifest = std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets CARGO_MANIFEST_DIR");
    let lock_path = Path::new(&manifest).join("../Cargo.lock");
    println!("cargo::rerun-if-changed={}", lock_path.display());
    let lock = std::fs::read_to_string(&lock_path).expect("the workspace has a Cargo.lock");
    let version = rapier_version(&lock).expect("Cargo.lock resolves rapier3d-f64");
    println!("cargo::rustc-env=CASTER_RAPIER_VERSION={version}");
    let release = numbers(&version);
    for (major, minor) in API_CHANGES {
        let name = format!("rapier_before_{major}_{minor}");
        println!("cargo::rustc-check-cfg=cfg({name})");
        if release < (major, minor) {
            println!("cargo::rustc-cfg={name}");
        }
    }
}

/// The version of `rapier3d-f64` in a `Cargo.lock`.
fn rapier_version(lock: &str) -> Option<String> {
    let mut lines = lock.lines();
    while let Some(line) = lines.next() {
        if line.trim() == "name = \"rapier3d-f64\"" {
            let v = lines.next()?.trim().strip_prefix("version = \"")?;
            return Some(v.trim_end_matches('"').to_owned());
        }
    }
    None
}

/// `(major, minor)` of a version such as `0.35.0-beta.0`.
fn numbers(version: &str) -> (u64, u64) {
    let mut parts = version.split(['.', '-']).map(|p| p.parse().unwrap_or(0));
    (parts.next().unwrap_or(0), parts.next().unwrap_or(0))
}
