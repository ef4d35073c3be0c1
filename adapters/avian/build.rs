//! Tells the adapter which avian3d release it is built against: the
//! version cargo resolved (this workspace's `Cargo.lock`, or the one
//! `scripts/install-avian.sh` writes beside the manifest it generates for
//! another release), as `CASTER_AVIAN_VERSION` for the handshake and the
//! record.

use std::path::Path;

fn main() {
    let manifest = std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets CARGO_MANIFEST_DIR");
    let lock_path = Path::new(&manifest).join("Cargo.lock");
    println!("cargo::rerun-if-changed={}", lock_path.display());
    let lock = std::fs::read_to_string(&lock_path).expect("the workspace has a Cargo.lock");
    let version = avian_version(&lock).expect("Cargo.lock resolves avian3d");
    println!("cargo::rustc-env=CASTER_AVIAN_VERSION={version}");
}

/// The version of `avian3d` in a `Cargo.lock`.
fn avian_version(lock: &str) -> Option<String> {
    let mut lines = lock.lines();
    while let Some(line) = lines.next() {
        if line.trim() == "name = \"avian3d\"" {
            let v = lines.next()?.trim().strip_prefix("version = \"")?;
            return Some(v.trim_end_matches('"').to_owned());
        }
    }
    None
}
