//! One `caster validate` run over a folder where some scenes go wrong in
//! the engine: those end as failed with their reason in the report and the
//! run exits 1, while every other scene finishes with the report it gets
//! alone, bit for bit.
#![expect(clippy::unwrap_used)] // tests unwrap: a panic is the failure report

use std::path::{Path, PathBuf};

use serde_json::Value;

fn caster(args: &[&str]) -> (i32, String) {
    let o = caster_tests::caster(args);
    (o.code, o.stderr)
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
            "the simulation gained energy: kinetic energy grew",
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
    let junit = dir.join("junit.xml");
    let (code, stderr) = caster(&[
        "validate",
        scenes.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--threads",
        "2",
        "--subject",
        "rapier-multibody",
        "--junit",
        junit.to_str().unwrap(),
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

    junit_lists_every_check_and_scene(&std::fs::read_to_string(&junit).unwrap(), reports);
}

/// The JUnit file, read with an XML parser: a test case per model check,
/// per scene and for the median target; the three bad scenes fail with
/// their reasons (measured and allowed values in the message); the suite
/// names the engine and the subject.
fn junit_lists_every_check_and_scene(xml: &str, reports: &[Value]) {
    let doc = roxmltree::Document::parse(xml).unwrap();
    let root = doc.root_element();
    assert_eq!(root.tag_name().name(), "testsuites");
    let suites: Vec<_> = root
        .children()
        .filter(roxmltree::Node::is_element)
        .collect();
    let names: Vec<_> = suites
        .iter()
        .map(|s| s.attribute("name").unwrap())
        .collect();
    assert_eq!(
        names,
        ["model cross-checks", "wall-collision scenes", "summary"]
    );
    fn cases<'a, 'i>(s: &roxmltree::Node<'a, 'i>) -> Vec<roxmltree::Node<'a, 'i>> {
        s.children()
            .filter(|n| n.has_tag_name("testcase"))
            .collect()
    }
    let checks =
        caster_model::crosscheck::model_checks(&caster_model::RobotParams::default()).unwrap();
    assert_eq!(cases(&suites[0]).len(), checks.len());
    let scene_cases = cases(&suites[1]);
    assert_eq!(scene_cases.len(), reports.len());
    assert_eq!(suites[1].attribute("failures"), Some("3"));
    let property = |n: &roxmltree::Node<'_, '_>, key: &str| {
        n.descendants()
            .find(|p| p.has_tag_name("property") && p.attribute("name") == Some(key))
            .and_then(|p| p.attribute("value").map(str::to_owned))
    };
    assert_eq!(
        property(&suites[1], "subject").as_deref(),
        Some("rapier-multibody")
    );
    assert!(
        property(&suites[1], "engine")
            .unwrap()
            .starts_with("rapier3d-f64 ")
    );
    for ((name, _, reason), case) in bad_scenes().iter().zip(&scene_cases) {
        assert_eq!(case.attribute("name"), Some(*name));
        let failure = case.children().find(|n| n.has_tag_name("failure")).unwrap();
        assert!(
            failure.attribute("message").unwrap().contains(reason),
            "{name}"
        );
    }
    // the coarse step's failure says what was measured and what was allowed
    let coarse = scene_cases[1]
        .children()
        .find(|n| n.has_tag_name("failure"))
        .unwrap();
    let text = coarse.text().unwrap();
    assert!(
        text.contains("N·s is") && text.contains("tolerance 0.5 %"),
        "{text}"
    );
    let good = &scene_cases[3];
    assert!(good.children().all(|n| !n.has_tag_name("failure")));
    assert_eq!(
        property(good, "impulse_rel_error")
            .unwrap()
            .parse::<f64>()
            .unwrap(),
        reports[3]["impulse_rel_error"].as_f64().unwrap()
    );
}
