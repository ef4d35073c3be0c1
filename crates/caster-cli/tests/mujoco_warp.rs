//! MuJoCo Warp against MuJoCo C at the same release and the same settings:
//! the `mujoco-warp` subject and the `mujoco-python` subject run by the
//! same interpreter (`scripts/install-mujoco-warp.sh`: mujoco-warp 4.2.0
//! and the MuJoCo C it is built with, mujoco-core 4.2.0), on the same
//! MJCF, options, settle and split steps; only who steps differs (MuJoCo
//! Warp on Warp's CPU device in float32, MuJoCo C in float64). Each as a
//! `caster validate` process of its own, since the interpreter of
//! `mujoco-python` is read once per process.

use std::path::{Path, PathBuf};
use std::process::Command;

use caster_registry::Adapter;

/// How far MuJoCo Warp's wall impulse may be from MuJoCo C's, relative:
/// float32 against float64 through a soft contact stiffened to the wall's
/// 0.5 ms time constant. Measured 2.9e-5 at most (`fig08-headon-engine`,
/// the engine's own bounce) over these scenes, 9.3e-7 at most without
/// the engine's bounce.
const IMPULSE_AGREEMENT: f64 = 1e-4;
/// The same for the post-impact twist's error from the reference, in its
/// own units (a fraction of the approach speed): measured 5.2e-5.
const TWIST_AGREEMENT: f64 = 1e-4;

/// Held level and free root, the engine's bounce, the harness's and none.
const SCENES: [&str; 5] = [
    "fig08-headon-engine",
    "fig08-headon-plastic",
    "fig09-oblique30-harness",
    "freeroot-fig08-headon-plastic",
    "freeroot-fig09-oblique30-harness",
];

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn temp(name: &str) -> PathBuf {
    let dir =
        std::env::temp_dir().join(format!("caster-mujoco-warp-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("a temporary folder");
    dir
}

/// `caster validate` of `scenes` on `subject` at the best profile, with
/// `mujoco-python`'s interpreter `python`: its report's scene runs.
fn validate(scenes: &Path, subject: &str, python: &Path) -> Vec<serde_json::Value> {
    let out = temp(subject);
    let o = Command::new(env!("CARGO_BIN_EXE_caster"))
        .args(["validate", &scenes.to_string_lossy(), "--subject", subject])
        .args(["--settings", "best", "--out", &out.to_string_lossy()])
        .env("CASTER_MUJOCO_PYTHON", python)
        .current_dir(root())
        .output()
        .expect("run caster");
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
    let text = std::fs::read_to_string(out.join("report.json")).expect("report.json");
    let report: serde_json::Value = serde_json::from_str(&text).expect("JSON");
    report["scenes"].as_array().expect("scenes").clone()
}

fn number(run: &serde_json::Value, path: &str) -> f64 {
    run.pointer(path)
        .and_then(serde_json::Value::as_f64)
        .unwrap_or_else(|| panic!("{} has no {path}", run["scene"]))
}

#[test]
fn mujoco_warp_steps_the_robot_as_mujoco_c_at_the_same_release() {
    let python = match caster_registry::MujocoWarpAdapter::command() {
        Ok(c) => c.program,
        Err(why) => {
            assert!(
                std::env::var_os("CASTER_REQUIRE_MUJOCO_WARP").is_none(),
                "CASTER_REQUIRE_MUJOCO_WARP is set but the subject is not available: {why}"
            );
            eprintln!("skipped: the mujoco-warp subject is not available here: {why}");
            return;
        }
    };
    let scenes = temp("scenes");
    for id in SCENES {
        std::fs::copy(
            root().join(format!("scenes/{id}.toml")),
            scenes.join(format!("{id}.toml")),
        )
        .expect("a shipped scene");
    }
    let warp = validate(&scenes, "mujoco-warp", &python);
    let c = validate(&scenes, "mujoco-python", &python);
    assert_eq!(warp.len(), SCENES.len());
    assert_eq!(c.len(), SCENES.len());
    for (w, c) in warp.iter().zip(&c) {
        let id = &w["scene"];
        assert_eq!(id, &c["scene"]);
        for run in [w, c] {
            assert_eq!(
                run.pointer("/engine/version"),
                Some(&serde_json::json!(
                    caster_registry::mujoco_warp::MUJOCO_WARP_VERSION
                )),
                "{id}: one release on both sides"
            );
        }
        assert_eq!(
            w["passed"], c["passed"],
            "{id}: {} / {}",
            w["failures"], c["failures"]
        );
        let (jw, jc) = (number(w, "/sim/impulse_n_s"), number(c, "/sim/impulse_n_s"));
        let rel = (jw - jc).abs() / jc;
        assert!(
            rel <= IMPULSE_AGREEMENT,
            "{id}: warp {jw} N·s, C {jc} N·s: {rel:e}"
        );
        let (tw, tc) = (number(w, "/twist_rel_error"), number(c, "/twist_rel_error"));
        assert!(
            (tw - tc).abs() <= TWIST_AGREEMENT,
            "{id}: twist error warp {tw}, C {tc}"
        );
        eprintln!("{id}: impulse warp {jw} C {jc} ({rel:.1e}); twist error {tw:.3e} / {tc:.3e}");
    }
}
