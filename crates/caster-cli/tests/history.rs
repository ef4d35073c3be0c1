//! `caster history` as a process (each release runs this binary's
//! `validate` in a process of its own): the same release twice moves
//! nothing, and what history cannot run is refused before anything runs.

use std::path::{Path, PathBuf};
use std::process::Command;

/// The repository root: `caster history` runs from it (its install
/// scripts and environments).
fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn caster(args: &[&str]) -> (i32, String, String) {
    let o = Command::new(env!("CARGO_BIN_EXE_caster"))
        .args(args)
        .current_dir(root())
        .output()
        .expect("run caster");
    (
        o.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&o.stdout).into_owned(),
        String::from_utf8_lossy(&o.stderr).into_owned(),
    )
}

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("caster-history-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("a temporary folder");
    dir
}

#[test]
fn history_refuses_a_linked_subject_and_a_release_not_installed() {
    let (code, _, err) = caster(&["history", "--subject", "mujoco", "--versions", "3.17.0"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("`mujoco` runs the one release this build has"),
        "{err}"
    );
    let (code, _, err) = caster(&["history", "--subject", "drake", "--versions", "0.0.1"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("drake 0.0.1 is not installed")
            && err.contains("DRAKE_VERSION=0.0.1 scripts/install-drake.sh"),
        "{err}"
    );
}

/// The pinned Drake twice, on one scene: both runs compared, nothing
/// moved, the page and the plot written (where Drake is installed; CI
/// installs it and sets `CASTER_REQUIRE_DRAKE`).
#[test]
fn the_same_release_twice_moves_nothing() {
    let pinned = caster_registry::drake::PYDRAKE_VERSION;
    let python = root().join(format!("target/drake-{pinned}/bin/python"));
    if !python.exists() {
        assert!(
            std::env::var_os("CASTER_REQUIRE_DRAKE").is_none(),
            "CASTER_REQUIRE_DRAKE is set but {} is missing",
            python.display()
        );
        eprintln!("skipped: Drake {pinned} is not installed here");
        return;
    }
    let dir = temp("twice");
    let scenes = dir.join("scenes");
    std::fs::create_dir_all(&scenes).expect("the scene folder");
    std::fs::copy(
        root().join("scenes/fig08-headon-plastic.toml"),
        scenes.join("fig08-headon-plastic.toml"),
    )
    .expect("a shipped scene");
    let twice = format!("{pinned},{pinned}");
    let (code, out, err) = caster(&[
        "history",
        scenes.to_str().expect("UTF-8"),
        "--subject",
        "drake",
        "--versions",
        &twice,
        "--out",
        dir.join("runs").to_str().expect("UTF-8"),
        "--doc",
        dir.join("doc").to_str().expect("UTF-8"),
    ]);
    assert_eq!(code, 0, "{out}\n{err}");
    let page = std::fs::read_to_string(dir.join("doc/drake.md")).expect("the page");
    assert!(
        page.contains(&format!(
            "## {pinned} → {pinned}\n\n2 scene runs compared: none moved."
        )),
        "{page}"
    );
    let svg = std::fs::read_to_string(dir.join("doc/drake.svg")).expect("the plot");
    assert!(
        svg.starts_with("<svg") && svg.contains("scenes within the targets"),
        "{svg}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
