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

/// `caster validate` on one MuJoCo release through `mujoco-python`, with
/// the interpreter of `version`'s environment.
fn validate_on(version: &str, scenes: &Path, out: &Path, baseline: Option<&Path>) -> (i32, String) {
    let release = Release {
        subject: "mujoco-python",
        settings: "defaults",
        program_var: "CASTER_MUJOCO_PYTHON",
        program: root().join(format!("target/mujoco-python-{version}/bin/python")),
    };
    release.validate(scenes, out, baseline)
}

/// A fresh folder `name` holding a folder `scenes` with the one shipped
/// scene `scene`: (the folder, its scenes).
fn one_scene(name: &str, scene: &str) -> (PathBuf, PathBuf) {
    let dir = temp(name);
    let scenes = dir.join("scenes");
    std::fs::create_dir_all(&scenes).expect("the scene folder");
    std::fs::copy(
        root().join(format!("scenes/{scene}.toml")),
        scenes.join(format!("{scene}.toml")),
    )
    .expect("a shipped scene");
    (dir, scenes)
}

/// One release of a subject that runs any: its program in its folder.
struct Release {
    subject: &'static str,
    settings: &'static str,
    program_var: &'static str,
    program: PathBuf,
}

impl Release {
    /// `caster validate` of `scenes` on this release.
    fn validate(&self, scenes: &Path, out: &Path, baseline: Option<&Path>) -> (i32, String) {
        let release = self;
        let mut args = vec![
            "validate".to_owned(),
            scenes.display().to_string(),
            "--subject".to_owned(),
            release.subject.to_owned(),
            "--settings".to_owned(),
            release.settings.to_owned(),
            "--out".to_owned(),
            out.display().to_string(),
        ];
        if let Some(b) = baseline {
            args.extend(["--baseline".to_owned(), b.display().to_string()]);
        }
        let o = Command::new(env!("CARGO_BIN_EXE_caster"))
            .args(&args)
            .env(release.program_var, &release.program)
            .current_dir(root())
            .output()
            .expect("run caster");
        let text = format!(
            "{}{}",
            String::from_utf8_lossy(&o.stdout),
            String::from_utf8_lossy(&o.stderr)
        );
        (o.status.code().unwrap_or(-1), text)
    }
}

/// A real regression between two releases fails the gate, naming the
/// scene: MuJoCo 3.3.0's native convex collision detection moved the
/// contact of the bumper's edge on the wall, and the corner scene's impulse
/// error with it, from −0.94 % to −1.48 % at MuJoCo's defaults
/// (`docs/upstream/mujoco-native-ccd-contact-point.md`); 3.2.7 against
/// itself passes. Where both releases are installed (CI installs them and
/// sets `CASTER_REQUIRE_MUJOCO_RELEASES`).
#[test]
fn the_gate_fails_on_the_release_that_moved_a_scene_and_passes_on_the_same_release() {
    let (old, new) = ("3.2.7", "3.3.0");
    let missing: Vec<&str> = [old, new]
        .into_iter()
        .filter(|v| {
            !root()
                .join(format!("target/mujoco-python-{v}/bin/python"))
                .exists()
        })
        .collect();
    if !missing.is_empty() {
        assert!(
            std::env::var_os("CASTER_REQUIRE_MUJOCO_RELEASES").is_none(),
            "CASTER_REQUIRE_MUJOCO_RELEASES is set but mujoco {missing:?} is not installed"
        );
        eprintln!("skipped: mujoco {missing:?} not installed here");
        return;
    }
    let scene = "freeroot-mu060-corner-fig09-offaxis-harness";
    let (dir, scenes) = one_scene("mujoco-gate", scene);
    let baseline = dir.join("old");
    let (code, text) = validate_on(old, &scenes, &baseline, None);
    assert_eq!(
        code, 0,
        "a measured subject's failures decide nothing: {text}"
    );
    let report = baseline.join("report.json");
    let (code, text) = validate_on(new, &scenes, &dir.join("new"), Some(&report));
    assert_eq!(code, 1, "{text}");
    assert!(
        text.contains("1 regressed") && text.contains(scene) && text.contains("-0.9369 %"),
        "{text}"
    );
    let (code, text) = validate_on(old, &scenes, &dir.join("again"), Some(&report));
    assert_eq!(code, 0, "{text}");
    assert!(text.contains("no regression"), "{text}");
    let _ = std::fs::remove_dir_all(&dir);
}

/// The Rapier release adapter of `version` (`scripts/install-rapier.sh`).
fn rapier(version: &str) -> Release {
    Release {
        subject: "rapier-release-multibody",
        settings: "both",
        program_var: "CASTER_RAPIER_ADAPTER",
        program: root().join(format!(
            "target/rapier-{version}/target/release/caster-rapier"
        )),
    }
}

/// The gate on Rapier's releases: 0.35.0 and 0.35.1 count the previous
/// step's warm-start impulse again in every contact's reported impulse
/// (fixed in 0.35.2; `docs/upstream/rapier-0.35.1-warm-start-impulse-counted-twice.md`),
/// so a corner scene whose bounce is Rapier's passes on the linked 0.36.1
/// and fails on 0.35.1, impulse +42 % from the two-mass explanation, and
/// the gate names it; 0.35.1 against itself passes. Where both adapters
/// are built (CI builds them and sets `CASTER_REQUIRE_RAPIER_RELEASES`).
#[test]
fn the_gate_fails_on_rapier_0_35_1_against_the_linked_release_and_passes_on_itself() {
    let (linked, old) = (rapier("0.36.1"), rapier("0.35.1"));
    if !(linked.program.exists() && old.program.exists()) {
        assert!(
            std::env::var_os("CASTER_REQUIRE_RAPIER_RELEASES").is_none(),
            "CASTER_REQUIRE_RAPIER_RELEASES is set but an adapter is missing: {} or {}",
            linked.program.display(),
            old.program.display()
        );
        eprintln!("skipped: the Rapier 0.36.1 and 0.35.1 adapters are not both built here");
        return;
    }
    let scene = "corner-fig09-offaxis-engine";
    let (dir, scenes) = one_scene("rapier-gate", scene);
    let baseline = dir.join("linked");
    let (code, text) = linked.validate(&scenes, &baseline, None);
    assert_eq!(code, 0, "{text}");
    let report = baseline.join("report.json");
    let (code, text) = old.validate(&scenes, &dir.join("old"), Some(&report));
    assert_eq!(code, 1, "{text}");
    assert!(
        text.contains("1 regressed") && text.contains(scene) && text.contains("0.36.1 → 0.35.1"),
        "{text}"
    );
    let again = dir.join("old").join("report.json");
    let (code, text) = old.validate(&scenes, &dir.join("again"), Some(&again));
    assert_eq!(code, 0, "{text}");
    assert!(text.contains("no regression"), "{text}");
    let _ = std::fs::remove_dir_all(&dir);
}
