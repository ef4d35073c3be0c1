//! The regression gate (`caster validate --baseline`) and a measured
//! subject's own targets deciding the exit status (`--judge-measured`),
//! on real runs: the same build twice is no change, and a baseline in
//! which a scene did better than it does now fails the gate, naming the
//! scene with both numbers.
#![expect(clippy::unwrap_used)] // tests unwrap: a panic is the failure report

use std::path::{Path, PathBuf};

use caster_tests::{caster, scenes_dir};
use serde_json::Value;

/// A plastic scene every subject here meets, and one the f32 subject at
/// its best does not (+155 %: docs/engines.md).
const PASSING: &str = "fig08-headon-plastic";
const FAILING_F32: &str = "corner-fig09-offaxis-engine";
const F32: &str = "rapier-urdf-f32";

/// A folder of shipped scenes under the temporary directory.
fn folder(name: &str, ids: &[&str]) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("caster-gate-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    for id in ids {
        std::fs::copy(
            scenes_dir().join(format!("{id}.toml")),
            dir.join(format!("{id}.toml")),
        )
        .unwrap();
    }
    dir
}

/// `caster validate DIR --subject SUBJECT --settings best --out OUT` and more.
fn validate(dir: &Path, out: &Path, subject: &str, more: &[&str]) -> caster_tests::Output {
    let mut args = vec![
        "validate",
        dir.to_str().unwrap(),
        "--subject",
        subject,
        "--settings",
        "best",
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(more);
    caster(&args)
}

fn read_json(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// The scene's element of a report's `scenes`.
fn scene_of<'a>(report: &'a mut Value, id: &str) -> &'a mut Value {
    report["scenes"]
        .as_array_mut()
        .unwrap()
        .iter_mut()
        .find(|s| s["scene"] == id)
        .unwrap()
}

#[test]
fn the_same_build_twice_passes_the_gate_and_a_better_baseline_fails_it() {
    let dir = folder("twice", &[PASSING, FAILING_F32]);
    let first = dir.join("first");
    let o = validate(&dir, &first, F32, &[]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    let baseline = first.join("report.json");

    // The same build again: every run compared, nothing moved, exit 0.
    let again = validate(
        &dir,
        &dir.join("again"),
        F32,
        &["--baseline", baseline.to_str().unwrap()],
    );
    assert_eq!(again.code, 0, "{}\n{}", again.stdout, again.stderr);
    assert!(
        again.stdout.contains("2 scene runs compared") && again.stdout.contains("no regression"),
        "{}",
        again.stdout
    );
    assert!(dir.join("again").join("baseline.md").is_file());

    // A baseline in which the failing scene passed, and the passing one
    // hit its reference exactly: one verdict and one error regressed.
    let mut better = read_json(&baseline);
    scene_of(&mut better, FAILING_F32)["passed"] = Value::Bool(true);
    let s = scene_of(&mut better, PASSING);
    let exact = s["reference"]["impulse_n_s"].clone();
    let now = s["sim"]["impulse_n_s"].as_f64().unwrap();
    let error_now = (now - exact.as_f64().unwrap()) / exact.as_f64().unwrap();
    s["sim"]["impulse_n_s"] = exact;
    let better_path = dir.join("better.json");
    std::fs::write(&better_path, better.to_string()).unwrap();
    // At a threshold of 0.001 percentage points (1e-5, under the f32
    // subject's error on the passing scene) both regress.
    const TIGHT_PP: f64 = 0.001;
    assert!(
        error_now.abs() > TIGHT_PP / 100.0,
        "the passing scene's error {error_now:e} is no longer above the test's threshold"
    );
    let gated = validate(
        &dir,
        &dir.join("gated"),
        F32,
        &[
            "--baseline",
            better_path.to_str().unwrap(),
            "--baseline-threshold",
            &TIGHT_PP.to_string(),
        ],
    );
    assert_eq!(gated.code, 1, "{}\n{}", gated.stdout, gated.stderr);
    for line in [
        "2 regressed:".to_owned(),
        format!("{FAILING_F32} on {F32} (best): passed → FAILED"),
        format!(
            "{PASSING} on {F32} (best): passed → passed, error +0.0000 % → {:+.4} %",
            error_now * 100.0
        ),
    ] {
        assert!(gated.stdout.contains(&line), "{line}:\n{}", gated.stdout);
    }
    assert!(
        gated
            .stderr
            .contains("2 scene runs regressed against the baseline")
            && gated.stderr.contains(FAILING_F32),
        "{}",
        gated.stderr
    );

    // A threshold wider than the error's growth: only the verdict.
    let wide = validate(
        &dir,
        &dir.join("wide"),
        F32,
        &[
            "--baseline",
            better_path.to_str().unwrap(),
            "--baseline-threshold",
            "50",
        ],
    );
    assert_eq!(wide.code, 1, "{}", wide.stderr);
    assert!(wide.stdout.contains("1 regressed:"), "{}", wide.stdout);
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_bad_baseline_is_bad_input_named_by_file_and_key() {
    let dir = folder("bad", &[PASSING]);
    let bad = dir.join("bad.json");
    std::fs::write(
        &bad,
        r#"{"scenes": [{"scene": "x", "subject": "bullet", "passed": "yes"}]}"#,
    )
    .unwrap();
    let o = validate(
        &dir,
        &dir.join("out"),
        F32,
        &["--baseline", bad.to_str().unwrap()],
    );
    assert_eq!(o.code, 2, "{}", o.stderr);
    assert!(
        o.stderr.contains("bad.json")
            && o.stderr
                .contains("`scenes[0].passed`: expected true or false"),
        "{}",
        o.stderr
    );
    let missing = dir.join("missing.json");
    let o = validate(
        &dir,
        &dir.join("out"),
        F32,
        &["--baseline", missing.to_str().unwrap()],
    );
    assert_eq!(o.code, 2, "{}", o.stderr);
    assert!(o.stderr.contains("missing.json"), "{}", o.stderr);
    let o = validate(
        &dir,
        &dir.join("out"),
        F32,
        &[
            "--baseline",
            bad.to_str().unwrap(),
            "--baseline-threshold",
            "-1",
        ],
    );
    assert_eq!(o.code, 2, "{}", o.stderr);
    let _ = std::fs::remove_dir_all(&dir);
}

/// A measured subject's scenes decide the exit status only when asked;
/// then its passing run says so, and a failing one names the count.
#[test]
fn judge_measured_makes_a_measured_subjects_targets_the_exit_status() {
    let dir = folder("judge", &[PASSING, FAILING_F32]);
    let out = dir.join("out");
    let measured = validate(&dir, &out, F32, &[]);
    assert_eq!(measured.code, 0, "{}", measured.stderr);
    let judged = validate(&dir, &out, F32, &["--judge-measured"]);
    assert_eq!(judged.code, 1, "{}", judged.stdout);
    assert!(
        judged
            .stderr
            .contains(&format!("{F32} best: 1 of 2 scenes outside their targets")),
        "{}",
        judged.stderr
    );
    let passing = folder("judge-pass", &[PASSING]);
    let o = validate(&passing, &passing.join("out"), F32, &["--judge-measured"]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    assert!(
        o.stdout
            .contains("All checks passed, the measured subjects judged by their own targets"),
        "{}",
        o.stdout
    );
    let _ = std::fs::remove_dir_all(&dir);
    let _ = std::fs::remove_dir_all(&passing);
}
