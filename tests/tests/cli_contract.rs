//! The `caster model` and `caster validate` commands print what the model
//! library computes, in the documented JSON shapes, accept negative values in
//! both `--flag v` and `--flag=v` forms, and refuse bad input with exit code 2
//! and a message naming what was wrong.

use caster_model::{Formulation, RobotParams, WallContact, WheelDynamics, formulation};
use nalgebra::{Vector2, Vector3};
use serde_json::Value;

use caster_tests::caster;

fn json(args: &[&str]) -> Value {
    let o = caster(args);
    assert_eq!(o.code, 0, "caster {args:?} failed: {}", o.stderr);
    serde_json::from_str(&o.stdout).unwrap_or_else(|e| panic!("not JSON ({e}): {}", o.stdout))
}

/// A shipped scene that runs in a fraction of a second.
const SHIPPED_PLASTIC_SCENE: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../scenes/fig08-headon-plastic.toml"
);

fn num(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

/// JSON floats are printed shortest-round-trip, so the CLI's numbers are the
/// library's bit for bit.
#[test]
fn inertia_json_is_the_library_value_for_both_formulations_and_models() {
    let params = RobotParams::default();
    let phi = caster_model::deg_to_rad(&[60.0, 135.0, 315.0]);
    for (f, flag) in [
        (Formulation::Paper, "paper"),
        (Formulation::Lagrangian, "lagrangian"),
    ] {
        for (w, extra) in [
            (WheelDynamics::Included, None),
            (WheelDynamics::Ignored, Some("--no-wheels")),
        ] {
            let mut args = vec![
                "model",
                "inertia",
                "--phi-deg",
                "60,135,315",
                "--json",
                "--formulation",
                flag,
            ];
            args.extend(extra);
            let v = json(&args);
            let expected = formulation::inertia(f, &params, &phi, w).unwrap();
            for r in 0..3 {
                for c in 0..3 {
                    assert_eq!(
                        num(&v["inertia"][r][c]),
                        expected[(r, c)],
                        "{flag} {w:?} ({r},{c})"
                    );
                }
            }
        }
    }
}

#[test]
fn rates_accept_negative_values_in_both_flag_forms() {
    let a = json(&[
        "model",
        "rates",
        "--phi-deg",
        "-30,45,10",
        "--twist",
        "-1,0,0.5",
        "--json",
    ]);
    let b = json(&[
        "model",
        "rates",
        "--phi-deg=-30,45,10",
        "--twist=-1,0,0.5",
        "--json",
    ]);
    assert_eq!(a["chains"], b["chains"]);
    let expected = formulation::chain_rates(
        Formulation::Paper,
        &RobotParams::default(),
        &caster_model::deg_to_rad(&[-30.0, 45.0, 10.0]),
        &Vector3::new(-1.0, 0.0, 0.5),
    )
    .unwrap();
    let chains = a["chains"].as_array().unwrap();
    assert_eq!(chains.len(), 3);
    for (i, c) in chains.iter().enumerate() {
        assert_eq!(num(&c["eta_dot"]), expected[i][0]);
        assert_eq!(num(&c["theta_dot"]), expected[i][1]);
        assert_eq!(num(&c["phi_dot"]), expected[i][2]);
    }
}

#[test]
fn impulse_json_has_the_documented_fields() {
    let v = json(&[
        "model",
        "impulse",
        "--phi-deg",
        "45,45,45",
        "--twist",
        "0,-1,0",
        "--normal",
        "0,1",
        "--contact",
        "0.02,-0.15",
        "--restitution",
        "0.5",
        "--json",
    ]);
    let contact = WallContact {
        contact_in_body: Vector2::new(0.02, -0.15),
        normal_in_body: Vector2::new(0.0, 1.0),
        restitution: 0.5,
    };
    let r = formulation::impulse(
        Formulation::Paper,
        &RobotParams::default(),
        &caster_model::deg_to_rad(&[45.0; 3]),
        &Vector3::new(0.0, -1.0, 0.0),
        &contact,
        WheelDynamics::Included,
    )
    .unwrap();
    assert_eq!(num(&v["impulse_n_s"]), r.impulse_n_s);
    assert_eq!(num(&v["effective_mass_kg"]), r.effective_mass_kg);
    let after: Vec<f64> = v["twist_after"]
        .as_array()
        .unwrap()
        .iter()
        .map(num)
        .collect();
    assert_eq!(after, r.twist_after.to_vec());
}

#[test]
fn default_restitution_is_0_8() {
    let with_default = json(&[
        "model",
        "impulse",
        "--phi-deg",
        "0,0,0",
        "--twist",
        "-1,0,0",
        "--normal",
        "1,0",
        "--contact",
        "-0.15,0",
        "--json",
    ]);
    assert_eq!(num(&with_default["restitution"]), 0.8);
    // Head-on at (0°,0°,0°): all wheels roll along x, m = 5 + 3(1.5 m₁ + m₂) = 7.4 kg
    assert!((num(&with_default["impulse_n_s"]) - 1.8 * 7.4).abs() < 1e-12);
}

#[test]
fn tables_are_printed_without_json() {
    let o = caster(&["model", "inertia", "--phi-deg", "0,0,0"]);
    assert_eq!(o.code, 0);
    assert!(
        o.stdout.contains("[I_uu]") && o.stdout.contains("7.40000000"),
        "{}",
        o.stdout
    );
}

#[test]
fn bad_input_exits_2_and_says_what_was_wrong() {
    for (args, needle) in [
        (
            &["model", "inertia", "--phi-deg", "0,0"][..],
            "expected 3 comma-separated numbers",
        ),
        (
            &["model", "inertia", "--phi-deg", "0,x,0"][..],
            "`x` is not a number",
        ),
        (
            &[
                "model",
                "inertia",
                "--phi-deg",
                "0,0,0",
                "--formulation",
                "euler",
            ][..],
            "unknown formulation",
        ),
        (&["model", "inertia", "--bogus"][..], "--bogus"),
        (
            &[
                "model",
                "impulse",
                "--phi-deg",
                "0,0,0",
                "--twist",
                "-1,0,0",
                "--normal",
                "1,1",
                "--contact",
                "0,0",
            ][..],
            "unit",
        ),
        (
            &[
                "model",
                "impulse",
                "--phi-deg",
                "0,0,0",
                "--twist",
                "-1,0,0",
                "--normal",
                "1,0",
                "--contact",
                "0,0",
                "--restitution",
                "1.5",
            ][..],
            "restitution",
        ),
        (
            &[
                "model",
                "inertia",
                "--phi-deg",
                "0,0,0",
                "--params",
                "/nonexistent/robot.toml",
            ][..],
            "/nonexistent/robot.toml",
        ),
    ] {
        let o = caster(args);
        assert_eq!(o.code, 2, "{args:?}: {}{}", o.stdout, o.stderr);
        assert!(
            o.stderr.contains(needle),
            "{args:?}: stderr does not mention {needle:?}: {}",
            o.stderr
        );
    }
}

#[test]
fn refused_computations_exit_1() {
    // receding from the wall: no impact
    let o = caster(&[
        "model",
        "impulse",
        "--phi-deg",
        "0,0,0",
        "--twist",
        "1,0,0",
        "--normal",
        "1,0",
        "--contact",
        "-0.15,0",
    ]);
    assert_eq!(o.code, 1);
    assert!(o.stderr.contains("not approaching"), "{}", o.stderr);
    // the orthogonal complement at its singularity
    let o = caster(&[
        "model",
        "torque",
        "--phi-deg",
        "0,0,0",
        "--rates",
        "1,1,0",
        "--accelerations",
        "0,0,0",
        "--formulation",
        "noc",
    ]);
    assert_eq!(o.code, 1);
    assert!(o.stderr.contains("singular"), "{}", o.stderr);
}

#[test]
fn params_file_errors_name_file_key_and_line() {
    let dir = std::env::temp_dir().join(format!("caster-cli-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let bad = dir.join("robot.toml");
    std::fs::write(&bad, "d_m = 0.02\nwheel_raduis_m = 0.03\n").unwrap();
    let o = caster(&[
        "model",
        "inertia",
        "--phi-deg",
        "0,0,0",
        "--params",
        bad.to_str().unwrap(),
    ]);
    assert_eq!(o.code, 2);
    assert!(
        o.stderr.contains("robot.toml")
            && o.stderr.contains("wheel_raduis_m")
            && o.stderr.contains("line 2"),
        "{}",
        o.stderr
    );
    let good = dir.join("good.toml");
    std::fs::write(&good, "platform_mass_kg = 6.0\n").unwrap();
    let v = json(&[
        "model",
        "inertia",
        "--phi-deg",
        "0,0,0",
        "--no-wheels",
        "--json",
        "--params",
        good.to_str().unwrap(),
    ]);
    assert_eq!(num(&v["inertia"][0][0]), 6.0);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The model cross-checks of `caster validate` all pass (the scenes are
/// exercised by the harness's own tests and by CI's `caster validate`).
#[test]
fn validate_model_checks_pass() {
    let o = caster(&["validate", "--model-only"]);
    assert_eq!(o.code, 0, "{}{}", o.stdout, o.stderr);
    assert!(o.stdout.contains("All checks passed"), "{}", o.stdout);
    assert_eq!(o.stdout.matches(" pass\n").count(), 7, "{}", o.stdout);
}

/// The exit codes are distinct: 2 for bad input, 3 when an output cannot be
/// written (here the report folder's parent is a file), 1 for a failed check.
#[test]
fn an_output_that_cannot_be_written_exits_3_and_bad_input_2() {
    let dir = std::env::temp_dir().join(format!("caster-exit-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let blocker = dir.join("a-file");
    std::fs::write(&blocker, "").unwrap();
    let out = blocker.join("out");
    let o = caster(&["validate", "--model-only", "--out", out.to_str().unwrap()]);
    assert_eq!(o.code, 0, "--model-only writes no report: {}", o.stderr);
    let scene = caster_tests::scenes_dir().join("fig08-headon-plastic.toml");
    let json = blocker.join("report.json");
    let o = caster(&[
        "run",
        scene.to_str().unwrap(),
        "--json",
        json.to_str().unwrap(),
    ]);
    assert_eq!(o.code, caster_cli::EXIT_IO, "{}", o.stderr);
    assert!(
        o.stderr.contains("cannot create") || o.stderr.contains("cannot write"),
        "{}",
        o.stderr
    );
    let o = caster(&["run", dir.join("missing.toml").to_str().unwrap()]);
    assert_eq!(o.code, caster_cli::EXIT_USAGE, "{}", o.stderr);
    assert!(
        o.stderr.contains("missing.toml: cannot read"),
        "{}",
        o.stderr
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `caster validate DIR` runs the scenes of a folder and writes both reports;
/// a bad scene file stops the run with exit code 2 and names file, line and key.
#[test]
fn validate_runs_a_scene_folder_and_refuses_bad_scenes() {
    let dir = std::env::temp_dir().join(format!("caster-validate-{}", std::process::id()));
    let scenes = dir.join("scenes");
    std::fs::create_dir_all(&scenes).unwrap();
    std::fs::write(
        scenes.join("plastic.toml"),
        "description = \"t\"\n[approach]\nphi_deg = [0, 0, 0]\nspeed_m_per_s = 1.0\n[wall]\nrestitution = 0.0\n[engine]\ndt_s = 0.00025\nstabilization_iterations = 16\nwheel_friction = 1000.0\n",
    )
    .unwrap();
    let out = dir.join("out");
    let table = dir.join("engines.md");
    let o = caster(&[
        "validate",
        scenes.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--engines-table",
        table.to_str().unwrap(),
    ]);
    assert_eq!(o.code, 0, "{}{}", o.stdout, o.stderr);
    let v: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    assert_eq!(v["passed"], Value::Bool(true));
    // The engines table has a column per subject that ran, and its first
    // cell is the summary's held-level figure, computed apart.
    let table = std::fs::read_to_string(&table).unwrap();
    for s in caster_registry::SUBJECTS {
        assert!(table.contains(&format!("`{s}`")), "{table}");
    }
    let stats = &v["summary"]["exact_impulse"];
    let first = format!(
        "| held level, plastic + harness: impulse vs exact | {:.3} % / {:.3} % |",
        stats["median_abs"].as_f64().unwrap() * 100.0,
        stats["worst_abs"].as_f64().unwrap() * 100.0
    );
    assert!(table.contains(&first), "{first}\n{table}");
    assert!(
        table.contains("| scenes within their tolerances | 1 of 1 |"),
        "{table}"
    );
    let scene = &v["scenes"][0];
    for key in ["scene", "passed", "restitution_mode", "impulse_rel_error"] {
        assert!(!scene[key].is_null(), "report lacks {key}: {scene}");
    }
    for path in [
        ["analytic", "impulse_n_s"],
        ["incomplete", "impulse_n_s"],
        ["sim", "impulse_n_s"],
        ["analytic", "twist_after"],
        ["sim", "twist_after"],
        ["sim", "effective_restitution"],
        ["engine", "dt_s"],
    ] {
        assert!(!scene[path[0]][path[1]].is_null(), "report lacks {path:?}");
    }
    assert!(
        std::fs::read_to_string(out.join("report.md"))
            .unwrap()
            .contains("| plastic |")
    );
    // Every subject ran the scene; the impulse-joint subject is measured:
    // its report and summary are there, its gap does not fail the run.
    let subjects: Vec<&str> = v["scenes"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r["subject"].as_str().unwrap())
        .collect();
    // (`mujoco` too when built with `--features mujoco`.) A measured
    // subject runs twice, as its engine comes and at its best.
    let expected: Vec<&str> = caster_registry::subjects()
        .into_iter()
        .flat_map(|s| {
            let n = if caster_registry::is_judged(s) { 1 } else { 2 };
            std::iter::repeat_n(s, n)
        })
        .collect();
    assert_eq!(subjects, expected);
    assert_eq!(v["summary"]["scenes"], 1);
    assert_eq!(v["measured"][0]["subject"], "rapier-impulse-joints");
    assert_eq!(v["measured"][0]["profile"], "defaults");
    assert_eq!(v["measured"][0]["summary"]["scenes"], 1);
    assert_eq!(v["measured"][1]["profile"], "best");
    assert_eq!(v["measured"][3]["subject"], "rapier-urdf-f32");
    assert_eq!(v["measured"][3]["profile"], "best");
    assert_eq!(v["measured"][3]["summary"]["passed"], 1);
    let md = std::fs::read_to_string(out.join("report.md")).unwrap();
    assert!(md.contains("| plastic@rapier-impulse-joints |"), "{md}");
    assert!(
        md.contains("| plastic@rapier-impulse-joints+defaults |"),
        "{md}"
    );
    // One subject, or a name that is not one.
    let o = caster(&[
        "validate",
        scenes.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--subject",
        "rapier-impulse-joints",
    ]);
    assert_eq!(o.code, 0, "{}{}", o.stdout, o.stderr);
    let v: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    assert_eq!(v["scenes"].as_array().unwrap().len(), 2);
    assert_eq!(v["scenes"][0]["subject"], "rapier-impulse-joints");
    assert_eq!(v["scenes"][0]["profile"]["profile"], "defaults");
    assert_eq!(v["scenes"][1]["profile"]["profile"], "best");
    let o = caster(&[
        "validate",
        scenes.to_str().unwrap(),
        "--subject",
        "no-such-engine",
    ]);
    assert_eq!(o.code, 2, "{}{}", o.stdout, o.stderr);
    assert!(
        o.stderr.contains("unknown subject `no-such-engine`")
            && o.stderr.contains("rapier-impulse-joints"),
        "{}",
        o.stderr
    );
    // A subject the harness knows but this build leaves out says how to
    // build it, asked for by name or by a scene.
    if !caster_registry::SUBJECTS.contains(&"mujoco") {
        let o = caster(&["validate", scenes.to_str().unwrap(), "--subject", "mujoco"]);
        assert_eq!(o.code, 2, "{}{}", o.stdout, o.stderr);
        assert!(
            o.stderr.contains("`mujoco` is not built") && o.stderr.contains("--features mujoco"),
            "{}",
            o.stderr
        );
        let only = dir.join("only-mujoco");
        std::fs::create_dir_all(&only).unwrap();
        std::fs::write(
            only.join("m.toml"),
            "description = \"t\"\n[approach]\nphi_deg = [0, 0, 0]\nspeed_m_per_s = 1.0\n[wall]\nrestitution = 0.0\n[engine]\nsubject = \"mujoco\"\n",
        )
        .unwrap();
        let o = caster(&[
            "validate",
            only.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(o.code, 2, "{}{}", o.stdout, o.stderr);
        assert!(
            o.stderr.contains("m.toml") && o.stderr.contains("--features mujoco"),
            "{}",
            o.stderr
        );
    }

    std::fs::write(scenes.join("typo.toml"), "description = \"t\"\n[approach]\nphi_deg = [0, 0, 0]\nspeed_m_per_s = 1.0\nsped = 2.0\n[wall]\nrestitution = 0.0\n").unwrap();
    let o = caster(&[
        "validate",
        scenes.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.code, 2, "{}{}", o.stdout, o.stderr);
    assert!(
        o.stderr.contains("typo.toml:5:") && o.stderr.contains("sped"),
        "{}",
        o.stderr
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `caster validate --model-only` runs no scenes, so an option that writes
/// or changes scene results is bad usage with it, not silently ignored.
#[test]
fn validate_model_only_refuses_the_options_of_scenes() {
    for option in [
        &["--engines-table", "t.md"][..],
        &["--markdown", "t.md"],
        &["--rrd"],
        &["--start", "settle"],
    ] {
        let mut args = vec!["validate", "--model-only"];
        args.extend_from_slice(option);
        let o = caster(&args);
        assert_eq!(o.code, 2, "{option:?}: {}{}", o.stdout, o.stderr);
        assert!(
            o.stderr.contains("--model-only") && o.stderr.contains(option[0]),
            "{option:?}: {}",
            o.stderr
        );
    }
}

/// `caster frontier` needs the twelve scenes of Figs. 8–11 and a sane
/// repeat count, and says which is wrong with exit code 2.
#[test]
fn frontier_refuses_a_folder_without_its_scenes_and_bad_repeats() {
    let dir = std::env::temp_dir().join(format!("caster-frontier-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::copy(SHIPPED_PLASTIC_SCENE, dir.join("fig08-headon-plastic.toml")).unwrap();
    let o = caster(&["frontier", dir.to_str().unwrap()]);
    assert_eq!(o.code, 2, "{}{}", o.stdout, o.stderr);
    assert!(
        o.stderr.contains("fig08-headon-harness") && o.stderr.contains("Figs. 8–11"),
        "{}",
        o.stderr
    );
    let o = caster(&["frontier", "--repeats", "0"]);
    assert_eq!(o.code, 2, "{}{}", o.stdout, o.stderr);
    assert!(o.stderr.contains("--repeats 0"), "{}", o.stderr);
    // The sensitivity study varies one named subject.
    for (subject, says) in [
        ("all", "name it"),
        ("no-such-engine", "unknown subject `no-such-engine`"),
    ] {
        let o = caster(&["sensitivity", dir.to_str().unwrap(), "--subject", subject]);
        assert_eq!(o.code, 2, "{}{}", o.stdout, o.stderr);
        assert!(o.stderr.contains(says), "{}", o.stderr);
    }
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `caster run` shows first what a scene is judged against: for a free
/// root the spatial model, its impulse and twist, with the simulated
/// error from it; the planar model comes after, named as the planar model.
#[test]
fn run_shows_a_free_root_scenes_own_reference_first() {
    let scene = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../scenes/freeroot-mu060-fig09-oblique30-harness.toml"
    );
    let o = caster(&["run", scene]);
    assert_eq!(o.code, 0, "{}{}", o.stdout, o.stderr);
    let lines: Vec<&str> = o.stdout.lines().collect();
    let at = |prefix: &str| {
        lines
            .iter()
            .position(|l| l.trim_start().starts_with(prefix))
            .unwrap_or_else(|| panic!("no line `{prefix}`:\n{}", o.stdout))
    };
    let judged = at("judged against:");
    assert!(
        lines[judged].contains("the impulse by the spatial model (Coulomb μ = 0.6)"),
        "{}",
        lines[judged]
    );
    let reference = at("impulse, reference (N·s)");
    let planar = at("impulse, planar model (N·s)");
    assert!(judged < reference && reference < planar, "{}", o.stdout);
    assert!(at("twist after, reference") < planar, "{}", o.stdout);
    assert!(!o.stdout.contains("exact model"), "{}", o.stdout);
    // The planar momentum line says it is not judged; the residuals'
    // momentum, in the 12 velocities, is, and every law has its line.
    assert!(
        lines[at("impulse from the momentum change")]
            .contains("not judged, the residuals' momentum is"),
        "{}",
        o.stdout
    );
    let residuals = at("residuals of the impact");
    for (k, law) in caster_registry::consistency::IMPACT_LAWS.iter().enumerate() {
        if *law == caster_registry::consistency::ImpactLaw::MaximumDissipation {
            continue;
        }
        assert!(
            lines[residuals + 1..]
                .iter()
                .any(|l| l.trim_start().starts_with(law.name())),
            "law {k} {}:\n{}",
            law.name(),
            o.stdout
        );
    }
    // The reference line's impulse is the spatial model's, as the JSON says.
    let json = std::env::temp_dir().join(format!("caster-ref-{}.json", std::process::id()));
    let o = caster(&["run", scene, "--json", json.to_str().unwrap()]);
    assert_eq!(o.code, 0, "{}{}", o.stdout, o.stderr);
    let v: Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    std::fs::remove_file(&json).unwrap();
    assert_eq!(v["reference"]["impulse_model"], "spatial");
    assert_eq!(
        v["reference"]["impulse_n_s"], v["spatial"]["wall_impulse_n_s"],
        "{}",
        v["reference"]
    );
}

/// `caster run` on a repeated-impact scene prints every later impact in
/// order, each with its wall, verdict, reference and residuals; the JSON
/// carries the same impacts, their reference impulses as printed.
#[test]
fn run_shows_every_impact_of_a_repeated_impact_scene() {
    let scene = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../scenes/repeat-fig11-headon-harness.toml"
    );
    let json = std::env::temp_dir().join(format!("caster-repeat-{}.json", std::process::id()));
    let o = caster(&[
        "run",
        scene,
        "--subject",
        "rapier-multibody",
        "--json",
        json.to_str().unwrap(),
    ]);
    assert_eq!(o.code, 0, "{}{}", o.stdout, o.stderr);
    let v: Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    std::fs::remove_file(&json).unwrap();
    let later = v["later_impacts"].as_array().cloned().unwrap_or_default();
    assert_eq!(later.len(), 2, "{}", v["later_impacts"]);
    let lines: Vec<&str> = o.stdout.lines().collect();
    let mut from = 0;
    for (l, wall) in later.iter().zip([2, 1]) {
        let k = l["impact"].as_u64().unwrap_or_default();
        let head = format!("impact {k} (wall {wall}) at t = ");
        let at = lines[from..]
            .iter()
            .position(|line| line.trim_start().starts_with(&head))
            .unwrap_or_else(|| panic!("no line `{head}`:\n{}", o.stdout))
            + from;
        assert!(lines[at].ends_with(": pass"), "{}", lines[at]);
        let reference = format!(
            "{:.6}",
            l["reference"]["impulse_n_s"].as_f64().unwrap_or_default()
        );
        assert!(
            lines[at + 1].contains(&reference),
            "{} vs {reference}",
            lines[at + 1]
        );
        assert!(
            lines[at..]
                .iter()
                .any(|line| line.trim_start().starts_with("momentum")),
            "{}",
            o.stdout
        );
        from = at + 1;
    }
}

/// `caster run` prints one scene's table and exits 0 when it passes; a scene
/// file with an out-of-range value exits 2 naming file, line and key.
#[test]
fn run_prints_a_scene_and_refuses_a_bad_one() {
    let scene = SHIPPED_PLASTIC_SCENE;
    let json = std::env::temp_dir().join(format!("caster-run-{}.json", std::process::id()));
    let o = caster(&["run", scene, "--json", json.to_str().unwrap()]);
    assert_eq!(o.code, 0, "{}{}", o.stdout, o.stderr);
    assert!(
        o.stdout.contains("impulse, exact model") && o.stdout.contains("result: pass"),
        "{}",
        o.stdout
    );
    let v: Value = serde_json::from_str(&std::fs::read_to_string(&json).unwrap()).unwrap();
    assert_eq!(v["scene"], "fig08-headon-plastic");
    assert_eq!(v["rest"]["start"], "place", "placed by default");
    assert_eq!(v["rest"]["placed"]["contacts"].as_array().unwrap().len(), 3);
    std::fs::remove_file(&json).unwrap();
    assert!(
        o.stdout.contains("at rest: placed (wheel loads"),
        "{}",
        o.stdout
    );
    // the settling reference on request, and a bad value refused
    let o = caster(&["run", scene, "--start", "settle"]);
    assert_eq!(o.code, 0, "{}{}", o.stdout, o.stderr);
    assert!(
        o.stdout.contains("at rest: settled for 0.3 s"),
        "{}",
        o.stdout
    );
    let o = caster(&["run", scene, "--start", "drop"]);
    assert_eq!(o.code, 2, "{}", o.stderr);
    assert!(
        o.stderr.contains("place") && o.stderr.contains("settle"),
        "{}",
        o.stderr
    );

    let bad = std::env::temp_dir().join(format!("caster-bad-{}.toml", std::process::id()));
    std::fs::write(
        &bad,
        "description = \"t\"\n[approach]\nphi_deg = [0, 0, 0]\nspeed_m_per_s = -1.0\n[wall]\n",
    )
    .unwrap();
    let o = caster(&["run", bad.to_str().unwrap()]);
    assert_eq!(o.code, 2);
    assert!(
        o.stderr.contains(":4:") && o.stderr.contains("speed_m_per_s") && o.stderr.contains("> 0"),
        "{}",
        o.stderr
    );
    std::fs::remove_file(&bad).unwrap();
}

/// `caster run --rrd` writes a recording the viewer can read, and says where;
/// `--rrd` and `--spawn` exclude each other.
#[test]
fn run_writes_a_recording() {
    let scene = SHIPPED_PLASTIC_SCENE;
    let rrd = std::env::temp_dir().join(format!("caster-run-{}.rrd", std::process::id()));
    let o = caster(&["run", scene, "--rrd", rrd.to_str().unwrap()]);
    assert_eq!(o.code, 0, "{}{}", o.stdout, o.stderr);
    assert!(o.stdout.contains("Recording:"), "{}", o.stdout);
    let bytes = std::fs::read(&rrd).unwrap();
    assert!(
        bytes.len() > 10_000 && bytes.starts_with(b"RRF2"),
        "{} bytes, starts {:?}",
        bytes.len(),
        &bytes[..4.min(bytes.len())]
    );
    std::fs::remove_file(&rrd).unwrap();
    let o = caster(&["run", scene, "--rrd", "x.rrd", "--spawn"]);
    assert_eq!(o.code, 2, "{}", o.stderr);
}

/// A scene outside its tolerances fails `caster validate` with exit code 1,
/// and the report says which check failed; the other scenes still run.
#[test]
fn validate_exits_1_when_a_scene_fails_its_tolerances() {
    let dir = std::env::temp_dir().join(format!("caster-validate-fail-{}", std::process::id()));
    let scenes = dir.join("scenes");
    std::fs::create_dir_all(&scenes).unwrap();
    let base = std::fs::read_to_string(SHIPPED_PLASTIC_SCENE).unwrap();
    std::fs::write(scenes.join("a-ok.toml"), &base).unwrap();
    // Fig. 9 head-on agrees to ~0.05 %, not to 1e-9: this tolerance must fail.
    // (Fig. 8 head-on would not do: there the engine matches to rounding.)
    let fig09 = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../scenes/fig09-headon-plastic.toml"
    ))
    .unwrap();
    std::fs::write(
        scenes.join("b-strict.toml"),
        format!("{fig09}\n[tolerances]\nimpulse_rel = 1e-9\n"),
    )
    .unwrap();
    let out = dir.join("out");
    let o = caster(&[
        "validate",
        scenes.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--subject",
        "rapier-multibody",
    ]);
    assert_eq!(o.code, 1, "{}{}", o.stdout, o.stderr);
    assert!(o.stderr.contains("1 of 2 scenes failed"), "{}", o.stderr);
    let v: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("report.json")).unwrap()).unwrap();
    assert_eq!(v["passed"], Value::Bool(false));
    assert_eq!(v["scenes"][0]["passed"], Value::Bool(true));
    assert_eq!(v["scenes"][1]["passed"], Value::Bool(false));
    assert!(
        v["scenes"][1]["failures"][0]
            .as_str()
            .unwrap()
            .contains("impulse"),
        "{}",
        v["scenes"][1]["failures"]
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `caster reproduce` writes the data others can plot, the figures and a
/// recording; the numbers table puts the paper's published matrices beside
/// ours. (Coarse grids and no 60 s tracking runs, to keep the test short.)
#[test]
fn reproduce_writes_data_figures_and_the_numbers_table() {
    let dir = std::env::temp_dir().join(format!("caster-reproduce-{}", std::process::id()));
    let (out, figs, md) = (
        dir.join("data"),
        dir.join("figures"),
        dir.join("numbers.md"),
    );
    let o = caster(&[
        "reproduce",
        "--no-tracking",
        "--scan-step-deg",
        "30",
        "--direction-step-deg",
        "90",
        "--out",
        out.to_str().unwrap(),
        "--figures",
        figs.to_str().unwrap(),
        "--markdown",
        md.to_str().unwrap(),
    ]);
    assert_eq!(o.code, 0, "{}{}", o.stdout, o.stderr);
    for f in [
        "circle.json",
        "forces.csv",
        "impulse_geometry.csv",
        "singularity.csv",
        "reproduce.rrd",
    ] {
        assert!(out.join(f).is_file(), "missing {f}");
    }
    for f in [
        "fig04_forces_with_wheels.svg",
        "fig08_impulse_geometry.svg",
        "fig11_impulse_geometry.svg",
        "singularity_map.svg",
    ] {
        assert!(
            std::fs::read_to_string(figs.join(f))
                .unwrap()
                .starts_with("<svg"),
            "{f}"
        );
    }
    let circle: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("circle.json")).unwrap()).unwrap();
    assert_eq!(circle["radius_m"], 1.0);
    assert_eq!(circle["inertia_incomplete"][1][1], 5.0);
    let table = std::fs::read_to_string(&md).unwrap();
    assert!(
        table.contains("| I[11] | 7.5379 |") && table.contains("| I[22] | 0.0397 |"),
        "{table}"
    );
    let forces = std::fs::read_to_string(out.join("forces.csv")).unwrap();
    assert_eq!(
        forces.lines().count(),
        602,
        "header + 601 samples over 60 s"
    );
    assert_eq!(caster(&["reproduce", "--radius", "-1"]).code, 2);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// `--threads 0` would be a run with no worker: every command that takes
/// it refuses it (and anything not a whole number) before doing any work.
#[test]
fn zero_threads_is_refused_by_every_command_that_takes_threads() {
    let sweep = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../scenes/sweeps/engine-steering.toml"
    );
    for cmd in [
        vec!["validate", "--model-only"],
        vec!["sensitivity"],
        vec!["reproduce", "--no-tracking"],
        vec!["sweep", sweep],
    ] {
        for bad in ["0", "-1", "two"] {
            let flag = format!("--threads={bad}");
            let mut args = cmd.clone();
            args.push(&flag);
            let o = caster(&args);
            assert_eq!(o.code, 2, "caster {args:?}: {}", o.stderr);
            assert!(
                o.stderr.contains("--threads"),
                "caster {args:?}: {}",
                o.stderr
            );
            assert!(
                o.stdout.is_empty(),
                "caster {args:?} did work: {}",
                o.stdout
            );
        }
    }
}

/// The singularity scan holds (360/step)³ rows: a step below
/// `MIN_SCAN_STEP_DEG` is refused before any work (1° would be 4.7e7 rows).
#[test]
fn a_scan_too_fine_to_hold_is_refused() {
    let o = caster(&["reproduce", "--no-tracking", "--scan-step-deg", "1"]);
    assert_eq!(o.code, 2, "{}", o.stderr);
    assert!(
        o.stderr.contains("--scan-step-deg 1: expected at least 5"),
        "{}",
        o.stderr
    );
    assert!(o.stdout.is_empty());
}

/// `caster model impulse --spatial`: the spatial model's JSON equals the
/// library's answer for the same inputs, `--bumper-height` moves the
/// contact, and a spatial option without `--spatial` is bad usage.
#[test]
fn spatial_impulse_json_is_the_library_answer() {
    use caster_model::spatial::{
        self, FrictionLaw, Root, SpatialGeometry, SpatialModel, SpatialWallContact,
    };
    let args = [
        "model",
        "impulse",
        "--spatial",
        "--phi-deg",
        "0,0,0",
        "--twist",
        "0,1,0",
        "--normal",
        "0,-1",
        "--contact",
        "0,0.3",
        "--mu",
        "0.6",
        "--bumper-height",
        "0.05",
        "--json",
    ];
    let v = json(&args);
    let params = RobotParams {
        bumper_height_m: Some(0.05),
        ..RobotParams::default()
    };
    let model = SpatialModel::new(&params, &SpatialGeometry::of(&params), &[0.0; 3]).unwrap();
    let nu = model
        .rolling_velocity(&Vector3::new(0.0, 1.0, 0.0))
        .unwrap();
    let contact = SpatialWallContact::at_bumper_height(
        &params,
        &WallContact {
            contact_in_body: Vector2::new(0.0, 0.3),
            normal_in_body: Vector2::new(0.0, -1.0),
            restitution: 0.8,
        },
    );
    let r = spatial::impact(
        &model,
        &nu,
        &contact,
        Root::Free,
        FrictionLaw::Coulomb { mu: 0.6 },
    )
    .unwrap();
    assert_eq!(num(&v["impact"]["wall_impulse_n_s"]), r.wall_impulse_n_s);
    assert_eq!(num(&v["impact"]["law"]["mu"]), 0.6);
    assert_eq!(
        num(&v["inputs"]["contact_point_in_body_m"][2]),
        contact.point_in_body.z
    );
    assert!((contact.point_in_body.z + 0.02).abs() < 1e-15);
    assert_eq!(v["impact"]["wheels"].as_array().map(Vec::len), Some(3));
    let o = caster(&[
        "model",
        "impulse",
        "--phi-deg",
        "0,0,0",
        "--twist",
        "0,1,0",
        "--normal",
        "0,-1",
        "--contact",
        "0,0.3",
        "--mu",
        "0.6",
    ]);
    assert_eq!(o.code, 2, "{}", o.stderr);
    let o = caster(&[
        "model",
        "impulse",
        "--spatial",
        "--phi-deg",
        "0,0,0",
        "--twist",
        "0,1,0",
        "--normal",
        "0,-1",
        "--contact",
        "0,0.3",
        "--mu",
        "-1",
    ]);
    assert_eq!(o.code, 2, "{}", o.stderr);
    assert!(o.stderr.contains("mu"), "{}", o.stderr);
}

/// `caster export` writes the robot as URDF or MJCF: to stdout or a file,
/// the same bytes every time, from Table 1, a parameters file or a scene
/// (whose steering angles become the joints' zero); bad input exits 2 and
/// names what was wrong.
#[test]
fn export_writes_urdf_and_mjcf_and_refuses_bad_input() {
    let dir = std::env::temp_dir().join(format!("caster-export-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    for (format, root) in [
        ("urdf", "<robot name=\"caster\">"),
        ("mjcf", "<mujoco model=\"caster\">"),
    ] {
        let o = caster(&["export", format]);
        assert_eq!(o.code, 0, "{}", o.stderr);
        assert!(o.stdout.contains(root), "{}", o.stdout);
        assert!(o.stdout.contains("Table 1"), "{}", o.stdout);
        let again = caster(&["export", format]);
        assert_eq!(o.stdout, again.stdout, "{format}: not deterministic");
        let path = dir.join(format!("robot.{format}"));
        let o = caster(&["export", format, "--out", path.to_str().unwrap()]);
        assert_eq!(o.code, 0, "{}", o.stderr);
        assert_eq!(std::fs::read_to_string(&path).unwrap(), again.stdout);
    }
    // A scene's robot: its steering angles (45° in Fig. 9) are the joints' zero.
    let scene = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../scenes/fig09-oblique-45-plastic.toml"
    );
    let o = caster(&["export", "urdf", "--scene", scene]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    assert!(
        o.stdout.contains("scene fig09-oblique-45-plastic.toml"),
        "{}",
        o.stdout
    );
    assert!(
        o.stdout.contains("rpy=\"0 0 -0.7853981633974483\""),
        "{}",
        o.stdout
    );
    // A parameters file: its numbers reach the file.
    let params = dir.join("params.toml");
    std::fs::write(&params, "wheel_mass_kg = 0.75\n").unwrap();
    let o = caster(&["export", "mjcf", "--params", params.to_str().unwrap()]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    assert!(o.stdout.contains("mass=\"0.75\""), "{}", o.stdout);
    // Bad input.
    let o = caster(&["export", "sdf"]);
    assert_eq!(o.code, 2, "{}", o.stderr);
    assert!(o.stderr.contains("sdf"), "{}", o.stderr);
    std::fs::write(&params, "wheel_mass_kg = -1.0\n").unwrap();
    let o = caster(&["export", "urdf", "--params", params.to_str().unwrap()]);
    assert_eq!(o.code, 2, "{}", o.stderr);
    assert!(o.stderr.contains("wheel_mass_kg"), "{}", o.stderr);
    let o = caster(&[
        "export",
        "urdf",
        "--scene",
        dir.join("missing.toml").to_str().unwrap(),
    ]);
    assert_eq!(o.code, 2, "{}", o.stderr);
    assert!(o.stderr.contains("missing.toml"), "{}", o.stderr);
    let o = caster(&[
        "export",
        "urdf",
        "--scene",
        scene,
        "--params",
        params.to_str().unwrap(),
    ]);
    assert_eq!(o.code, 2, "{}", o.stderr);
    let _ = std::fs::remove_dir_all(&dir);
}

/// A measured subject runs under a settings profile, said in the run's
/// header; `--set` gives one option over it (a `custom` profile), and
/// what cannot be set is refused as bad input.
#[test]
fn run_takes_a_measured_subjects_profile_and_refuses_what_it_cannot_set() {
    let o = caster(&[
        "run",
        SHIPPED_PLASTIC_SCENE,
        "--subject",
        "rapier-urdf-f32",
        "--settings",
        "defaults",
    ]);
    assert!(
        o.stdout
            .contains("settings profile defaults: none (the engine's defaults)"),
        "{}",
        o.stdout
    );
    let o = caster(&[
        "run",
        SHIPPED_PLASTIC_SCENE,
        "--subject",
        "rapier-urdf-f32",
        "--set",
        "substeps=8",
    ]);
    assert!(
        o.stdout.contains("settings profile custom:"),
        "{}",
        o.stdout
    );
    assert!(o.stdout.contains("substeps = 8"), "{}", o.stdout);
    for (args, expected) in [
        (
            &["--subject", "rapier-urdf-f32", "--set", "wheel_friction=10"][..],
            "not one of the engine settings a profile may set",
        ),
        (
            &["--subject", "rapier-urdf-f32", "--set", "substeps"][..],
            "expected NAME=VALUE",
        ),
        (
            &["--set", "substeps=8"][..],
            "the judged subject and runs as the scene states",
        ),
    ] {
        let mut all = vec!["run", SHIPPED_PLASTIC_SCENE];
        all.extend(args);
        let o = caster(&all);
        assert_eq!(o.code, 2, "{args:?}: {}", o.stderr);
        assert!(o.stderr.contains(expected), "{args:?}: {}", o.stderr);
    }
}

#[test]
fn tune_refuses_the_judged_subject_and_an_unknown_space() {
    let o = caster(&["tune", "--subject", "rapier-multibody"]);
    assert_eq!(o.code, 2, "{}", o.stderr);
    assert!(
        o.stderr.contains("has no settings profiles"),
        "{}",
        o.stderr
    );
    let o = caster(&[
        "tune",
        "--subject",
        "rapier-urdf-f32",
        "--space",
        "/nonexistent/space.toml",
    ]);
    assert_eq!(o.code, 2, "{}", o.stderr);
    assert!(o.stderr.contains("/nonexistent/space.toml"), "{}", o.stderr);
    // MuJoCo through Python runs the in-process subject's profiles: tuning
    // it would write a file no subject reads.
    if matches!(
        caster_registry::process::availability("mujoco-python"),
        Some(Ok(_))
    ) {
        let o = caster(&["tune", "--subject", "mujoco-python"]);
        assert_eq!(o.code, 2, "{}", o.stderr);
        assert!(o.stderr.contains("tune `mujoco`"), "{}", o.stderr);
    }
    let o = caster(&["validate", "--settings", "worst"]);
    assert_eq!(o.code, 2, "{}", o.stderr);
    assert!(
        o.stderr.contains("expected `best`, `defaults` or `both`"),
        "{}",
        o.stderr
    );
}

/// A run of measured subjects only judges nothing: it never says "All
/// checks passed", and names each measured subject's count instead.
#[test]
fn validate_of_a_measured_subject_alone_does_not_claim_all_checks_passed() {
    let dir = std::env::temp_dir().join(format!("caster-measured-only-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    std::fs::copy(SHIPPED_PLASTIC_SCENE, dir.join("fig08-headon-plastic.toml")).unwrap();
    let out = dir.join("out");
    let o = caster(&[
        "validate",
        dir.to_str().unwrap(),
        "--subject",
        "rapier-urdf-f32",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.code, 0, "{}", o.stderr);
    assert!(!o.stdout.contains("All checks passed"), "{}", o.stdout);
    assert!(o.stdout.contains("no judged subject ran"), "{}", o.stdout);
    assert!(
        o.stdout.contains("rapier-urdf-f32 defaults:"),
        "{}",
        o.stdout
    );
    assert!(o.stdout.contains("rapier-urdf-f32 best:"), "{}", o.stdout);
    let _ = std::fs::remove_dir_all(&dir);
}

/// `caster validate` prints one screen, whatever the number of scenes: a
/// line per subject, the judged subject's summary and at most a few worst
/// scenes per subject (every scene's row is in `report.md`, and printed
/// with `--verbose`).
#[test]
fn validate_prints_one_screen_and_the_full_table_only_when_asked() {
    let base = std::env::temp_dir().join(format!("caster-screen-{}", std::process::id()));
    let scenes = caster_tests::scenes_dir();
    let ids = [
        "fig08-headon-plastic",
        "fig09-headon-plastic",
        "fig10-headon-plastic",
        "fig11-headon-plastic",
        "fig08-oblique-45-plastic",
        "fig09-oblique-45-plastic",
    ];
    let mut lines = Vec::new();
    for n in [2, 6] {
        let dir = base.join(format!("n{n}"));
        std::fs::create_dir_all(&dir).unwrap();
        for id in &ids[..n] {
            std::fs::copy(
                scenes.join(format!("{id}.toml")),
                dir.join(format!("{id}.toml")),
            )
            .unwrap();
        }
        let out = dir.join("out");
        let o = caster(&[
            "validate",
            dir.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(o.code, 0, "{}", o.stderr);
        assert!(
            o.stdout.lines().count() <= 60,
            "{} lines:\n{}",
            o.stdout.lines().count(),
            o.stdout
        );
        // A per-scene row: its id, then its bounce.
        let row = "| fig08-headon-plastic | plastic |";
        assert!(!o.stdout.contains(row), "{}", o.stdout);
        let md = std::fs::read_to_string(out.join("report.md")).unwrap();
        assert!(md.contains(row), "{md}");
        lines.push(o.stdout.lines().count());
        if n == 2 {
            let v = caster(&[
                "validate",
                dir.to_str().unwrap(),
                "--out",
                out.to_str().unwrap(),
                "--verbose",
            ]);
            assert!(
                v.stdout.contains("| fig08-headon-plastic |"),
                "{}",
                v.stdout
            );
        }
    }
    // Three times the scenes, the same screen (but for the worst lines,
    // which name at most three scenes a subject).
    assert!(lines[1] <= lines[0] + 8, "{lines:?}");
    let _ = std::fs::remove_dir_all(&base);
}
