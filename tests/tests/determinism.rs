//! Results are deterministic: the same scene gives the same unrounded report
//! (every f64, via JSON's shortest round trip) twice in one process, on one
//! worker thread or several, and in a fresh process.
#![expect(clippy::unwrap_used)] // tests unwrap: a panic is the failure report

use caster_registry::{Scene, load_scenes, run_scene, run_scenes};
use caster_tests::scenes_dir;

/// One scene of each restitution mode, and one that spins the robot.
const SCENES: [&str; 4] = [
    "fig11-oblique-45-harness",
    "fig09-headon-engine",
    "fig10-headon-plastic",
    "offcentre-fig09-harness",
];
const CHILD_ENV: &str = "CASTER_DETERMINISM_CHILD";
const BEGIN: &str = "<<<report>>>";
const END: &str = "<<<end>>>";

fn load(id: &str) -> Scene {
    Scene::from_file(&scenes_dir().join(format!("{id}.toml"))).unwrap()
}

fn report_json(id: &str) -> String {
    serde_json::to_string(&run_scene(id, &load(id))).unwrap()
}

/// In a child process (re-executing this test binary), print the reports.
#[test]
fn child_prints_reports() {
    if std::env::var(CHILD_ENV).is_err() {
        return; // only meaningful when spawned by `fresh_process_gives_the_same_reports`
    }
    for id in SCENES {
        println!("{BEGIN}{}{END}", report_json(id));
    }
}

#[test]
fn same_process_twice_gives_the_same_reports() {
    for id in SCENES {
        assert_eq!(report_json(id), report_json(id), "{id}");
    }
}

#[test]
fn thread_count_does_not_change_reports() {
    let scenes: Vec<_> = load_scenes(&scenes_dir())
        .unwrap()
        .into_iter()
        .filter(|(id, _)| SCENES.contains(&id.as_str()))
        .collect();
    let one: Vec<String> = run_scenes(&scenes, 1)
        .iter()
        .map(|r| serde_json::to_string(r).unwrap())
        .collect();
    let two: Vec<String> = run_scenes(&scenes, 2)
        .iter()
        .map(|r| serde_json::to_string(r).unwrap())
        .collect();
    assert_eq!(one, two);
}

#[test]
fn fresh_process_gives_the_same_reports() {
    let exe = std::env::current_exe().unwrap();
    let out = std::process::Command::new(exe)
        .args([
            "--exact",
            "child_prints_reports",
            "--nocapture",
            "--test-threads",
            "1",
        ])
        .env(CHILD_ENV, "1")
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let stdout = String::from_utf8(out.stdout).unwrap();
    let child: Vec<&str> = stdout
        .split(BEGIN)
        .skip(1)
        .map(|s| s.split(END).next().unwrap())
        .collect();
    assert_eq!(child.len(), SCENES.len(), "{stdout}");
    for (id, c) in SCENES.iter().zip(child) {
        assert_eq!(report_json(id), c, "{id}: the fresh process differs");
    }
}
