//! One `caster validate` run over a folder where some scenes go wrong in
//! the engine: those end as failed with their reason in the report and the
//! run exits 1, while every other scene finishes with the report it gets
//! alone, bit for bit.
#![expect(clippy::unwrap_used)] // tests unwrap: a panic is the failure report

use std::path::{Path, PathBuf};

use serde_json::Value;

fn caster(args: &[&str]) -> (i32, String) {
    let (mut out, mut err) = (Vec::new(), Vec::new());
    let code = caster_cli::run(
        std::iter::once("caster").chain(args.iter().copied()),
        &mut out,
        &mut err,
    );
    (code, String::from_utf8(err).unwrap())
}

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("caster-failing-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

const BAD: &str = "description = \"goes wrong\"\n[approach]\nphi_deg = [0, 0, 0]\nspeed_m_per_s = SPEED\n[wall]\nrestitution = 0.0\n";

/// The scenes that go wrong, each with the reason its report must give.
fn bad_scenes() -> [(&'static str, String, &'static str); 3] {
    [
        (
            "a-diverges",
            BAD.replace("SPEED", "1e6"),
            "the simulation diverged",
        ),
        (
            "b-too-coarse",
            BAD.replace("SPEED", "1.0") + "[engine]\ndt_s = 0.05\nwheel_friction = 1000.0\n",
            "from the exact model",
        ),
        (
            "c-too-heavy",
            BAD.replace("SPEED", "1.0") + "[engine]\ngravity_m_per_s2 = 1e9\n",
            "while placing the robot at rest",
        ),
    ]
}

fn report(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn scenes_that_go_wrong_fail_with_their_reason_and_the_others_are_untouched() {
    let dir = tmp("validate");
    let scenes = dir.join("scenes");
    std::fs::create_dir_all(&scenes).unwrap();
    for (name, text, _) in bad_scenes() {
        std::fs::write(scenes.join(format!("{name}.toml")), text).unwrap();
    }
    let good = Path::new(env!("CARGO_MANIFEST_DIR")).join("../scenes/fig08-headon-plastic.toml");
    std::fs::copy(&good, scenes.join("d-good.toml")).unwrap();

    let out = dir.join("out");
    let (code, stderr) = caster(&[
        "validate",
        scenes.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--threads",
        "2",
    ]);
    assert_eq!(code, 1, "{stderr}");
    assert!(stderr.contains("3 of 4 scenes failed"), "{stderr}");
    let all = report(&out.join("report.json"));
    let reports = all["scenes"].as_array().unwrap();
    assert_eq!(reports.len(), 4);
    for ((name, _, reason), r) in bad_scenes().iter().zip(reports) {
        assert_eq!(r["scene"], *name);
        assert_eq!(r["passed"], false);
        let failures = r["failures"].as_array().unwrap();
        assert!(
            failures
                .iter()
                .any(|f| f.as_str().unwrap().contains(reason)),
            "{name}: {failures:?}"
        );
    }

    // the good scene's report is the one it gets run alone
    let alone = dir.join("alone.json");
    let (code, stderr) = caster(&[
        "run",
        scenes.join("d-good.toml").to_str().unwrap(),
        "--json",
        alone.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{stderr}");
    assert_eq!(reports[3], report(&alone));
    assert_eq!(reports[3]["passed"], true);
}
