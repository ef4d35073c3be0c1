//! Scene files are data with clear errors, and the harness measures the
//! physics it claims: a plastic impact leaves the contact at rest with the
//! exact model's impulse, the harness's bounce leaves it at −e times its
//! approach speed, and the engine's own restitution bounces with the
//! wheels-sliding mass (the two-mass explanation).
#![expect(clippy::unwrap_used)] // tests unwrap: a panic is the failure report

use caster_registry::{RestitutionMode, Scene, run_scene};

const BASE: &str =
    "description = \"test\"\n[approach]\nphi_deg = [0, 0, 0]\nspeed_m_per_s = 1.0\n[wall]\n";
const ENGINE: &str =
    "[engine]\ndt_s = 0.00025\nstabilization_iterations = 16\nwheel_friction = 1000.0\n";

fn scene(wall: &str) -> Scene {
    Scene::from_toml_str(&format!("{BASE}{wall}{ENGINE}"), "test.toml").unwrap()
}

fn err(text: &str) -> String {
    Scene::from_toml_str(text, "bad.toml")
        .unwrap_err()
        .to_string()
}

#[test]
fn bad_scene_files_name_file_line_column_and_key() {
    // unknown key
    let e = err(&format!(
        "{BASE}restitution = 0.0\nrestitutoin_mode = \"engine\"\n"
    ));
    assert!(
        e.starts_with("bad.toml:7:1:") && e.contains("restitutoin_mode"),
        "{e}"
    );
    // wrong type
    let e = err(
        "description = \"t\"\n[approach]\nphi_deg = [0, 0, 0]\nspeed_m_per_s = \"fast\"\n[wall]\n",
    );
    assert!(
        e.starts_with("bad.toml:4:") && e.contains("speed_m_per_s") || e.contains("string"),
        "{e}"
    );
    // out of range, checked while parsing
    let e = err(&format!(
        "{BASE}restitution = 1.5\nrestitution_mode = \"harness\"\n"
    ));
    assert!(
        e.starts_with("bad.toml:6:") && e.contains("[0, 1]") && e.contains("1.5"),
        "{e}"
    );
    let e = err(&format!("{BASE}incidence_deg = 85.0\n"));
    assert!(e.contains("bad.toml:6:") && e.contains("incidence"), "{e}");
    // robot and engine sections are checked by their own types, located by key
    let e = err(&format!(
        "{BASE}restitution = 0.0\n[robot]\nl_m = 0.2\nd_m = 0.0\n"
    ));
    assert!(
        e.starts_with("bad.toml:9:1:") && e.contains("robot.d_m") && e.contains("expected"),
        "{e}"
    );
    let e = err(&format!(
        "{BASE}restitution = 0.0\n[engine]\nsubsteps = 0\n"
    ));
    assert!(
        e.starts_with("bad.toml:8:1:") && e.contains("engine.substeps"),
        "{e}"
    );
    // a bounce needs a mode, a plastic impact must not have one
    let e = err(&format!("{BASE}restitution = 0.8\n"));
    assert!(
        e.contains("restitution_mode") && e.contains("harness"),
        "{e}"
    );
    let e = err(&format!(
        "{BASE}restitution = 0.0\nrestitution_mode = \"engine\"\n"
    ));
    assert!(e.contains("plastic"), "{e}");
    // missing section
    let e = err("description = \"t\"\n[approach]\nphi_deg = [0, 0, 0]\nspeed_m_per_s = 1.0\n");
    assert!(e.contains("wall"), "{e}");
}

#[test]
fn the_run_table_says_how_the_robot_comes_to_rest() {
    use caster_registry::Start;
    let placed = scene("restitution = 0.0\n");
    assert_eq!(placed.run.start, Start::Place, "placing is the default");
    let settled = Scene::from_toml_str(
        &format!("{BASE}restitution = 0.0\n{ENGINE}[run]\nstart = \"settle\"\nsettle_s = 0.1\n"),
        "t.toml",
    )
    .unwrap();
    assert_eq!(
        (settled.run.start, settled.run.settle_s()),
        (Start::Settle, 0.1)
    );
    // a settling key without settling would be silently ignored: refused
    let e = err(&format!("{BASE}restitution = 0.0\n[run]\nsettle_s = 0.1\n"));
    assert!(
        e.starts_with("bad.toml:8:1:")
            && e.contains("run.settle_s")
            && e.contains("start = \"settle\""),
        "{e}"
    );
    let e = err(&format!(
        "{BASE}restitution = 0.0\n[run]\nsettle_dt_s = 0.002\n"
    ));
    assert!(e.contains("run.settle_dt_s"), "{e}");
    // an unknown way to come to rest
    let e = err(&format!(
        "{BASE}restitution = 0.0\n[run]\nstart = \"drop\"\n"
    ));
    assert!(
        e.starts_with("bad.toml:8:") && e.contains("place") && e.contains("settle"),
        "{e}"
    );
    // cylinder wheels cannot be placed: the error says to settle them
    let e = err(&format!(
        "{BASE}restitution = 0.0\n[engine]\nwheel_shape = \"cylinder\"\n"
    ));
    assert!(
        e.starts_with("bad.toml:8:1:") && e.contains("engine.wheel_shape") && e.contains("settle"),
        "{e}"
    );
    let ok = format!(
        "{BASE}restitution = 0.0\n[engine]\nwheel_shape = \"cylinder\"\n[run]\nstart = \"settle\"\n"
    );
    assert!(Scene::from_toml_str(&ok, "t.toml").is_ok());
}

#[test]
fn every_shipped_scene_parses() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes");
    let scenes = caster_registry::load_scenes(&dir).unwrap();
    assert!(scenes.len() >= 40, "{} scenes", scenes.len());
    for (id, s) in &scenes {
        // no scene holds expected numbers: only setup and tolerances
        assert!(!s.description.is_empty(), "{id}");
    }
}

/// Tolerance for the head-on Fig. 8 plastic impact: the casters roll along
/// the impact and no wheel needs a lateral impulse. Measured 4.7e-5
/// relative: the wheels are set spinning for rolling at radius `r`, the
/// soft contact rolls them at `r` less its rest depth, and the first step's
/// friction corrects the difference while the wall pushes (a settled robot
/// measured 4e-16: its contact lever arms, frozen at the first touch, hide
/// the difference for that step). 1e-4 flags any regression in the solve.
const HEAD_ON_PLASTIC_REL: f64 = 1e-4;

#[test]
fn plastic_head_on_impact_matches_the_exact_model() {
    let r = run_scene("plastic", &scene("restitution = 0.0\n"));
    assert!(r.passed, "{:?}", r.failures);
    let sim = r.sim.as_ref().unwrap();
    let exact = r.analytic.as_ref().unwrap();
    // (0°, 0°, 0°) head-on along x: m = m_pl + 3 (m₁ + I_spin/r² + m₂) = 7.4 kg
    assert!((exact.effective_mass_kg - 7.4).abs() < 1e-12);
    assert!(
        (sim.impulse_n_s / exact.impulse_n_s - 1.0).abs() < HEAD_ON_PLASTIC_REL,
        "{} vs {}",
        sim.impulse_n_s,
        exact.impulse_n_s
    );
    assert!(sim.effective_restitution.abs() < 1e-3);
    assert_eq!(sim.harness_impulse_n_s, 0.0);
    // the model without wheel dynamics sees the platform alone: 5 kg
    assert!((r.incomplete.as_ref().unwrap().impulse_n_s - 5.0).abs() < 1e-12);
}

#[test]
fn harness_bounce_leaves_minus_e_of_the_approach() {
    let r = run_scene(
        "harness",
        &scene("incidence_deg = 30.0\nrestitution = 0.8\nrestitution_mode = \"harness\"\n"),
    );
    assert!(r.passed, "{:?}", r.failures);
    let sim = r.sim.unwrap();
    assert!(
        (sim.effective_restitution - 0.8).abs() < 5e-3,
        "{}",
        sim.effective_restitution
    );
    assert!((sim.harness_impulse_n_s - 0.8 * sim.engine_impulse_n_s).abs() < 1e-12);
    assert!(r.bounce_applied_by.contains("harness"));
}

#[test]
fn engine_restitution_bounces_with_the_wheels_sliding_mass() {
    let r = run_scene(
        "engine",
        &scene("restitution = 0.8\nrestitution_mode = \"engine\"\n"),
    );
    assert_eq!(r.restitution_mode, RestitutionMode::Engine);
    let two = r.two_mass.as_ref().unwrap();
    // the sliding mass is smaller: the wheels' spin inertia is not dragged along
    assert!(two.free_mass_kg < two.rolling_mass_kg);
    let gap = r.impulse_rel_error.unwrap();
    assert!(
        gap < -0.01,
        "the engine's bounce is short of the exact model: {gap}"
    );
    assert!(
        r.two_mass_rel_error.unwrap().abs() < 5e-3,
        "{:?}",
        r.two_mass_rel_error
    );
    assert!(r.passed, "{:?}", r.failures);
}

#[test]
fn a_scene_that_cannot_finish_fails_with_the_reason() {
    let mut s = scene("restitution = 0.0\n");
    s.wall.gap_steps = 1000.0; // the wall 0.25 m away at 1 m/s ...
    s.run.time_limit_s = 0.05; // ... and only 5 cm of travel allowed
    let r = run_scene("short", &s);
    assert!(!r.passed);
    assert!(
        r.failures[0].contains("no complete impact"),
        "{:?}",
        r.failures
    );
}

#[test]
fn the_same_scene_gives_the_same_report_bit_for_bit() {
    let s = scene("incidence_deg = -45.0\nrestitution = 0.5\nrestitution_mode = \"harness\"\n");
    let a = serde_json::to_string(&run_scene("a", &s)).unwrap();
    let b = serde_json::to_string(&run_scene("a", &s)).unwrap();
    assert_eq!(a, b);
}

/// Settling once and running every scene of a configuration from copies is
/// an optimisation, not an approximation: the reports equal those of scenes
/// settled from scratch, bit for bit (compared as shortest-round-trip JSON),
/// for each restitution mode and an off-centre bumper, whichever scene
/// settled the shared robot.
#[test]
fn a_shared_settled_robot_gives_the_same_reports_bit_for_bit() {
    use caster_registry::{RapierMultibody, RestCache, rest_key, run_scene_cached};
    let walls = [
        "restitution = 0.8\nrestitution_mode = \"engine\"\nincidence_deg = 20.0\n",
        "restitution = 0.8\nrestitution_mode = \"harness\"\n",
        "restitution = 0.0\nincidence_deg = -35.0\n",
    ];
    let scenes: Vec<Scene> = walls.iter().map(|w| scene(w)).collect();
    let key = rest_key(&scenes[0]);
    assert!(
        scenes.iter().all(|s| rest_key(s) == key),
        "the three scenes share one settled robot"
    );
    let offcentre = scene("restitution = 0.0\nbumper_offset_m = [0.03, 0.0]\n");
    assert_ne!(
        rest_key(&offcentre),
        key,
        "the bumper offset is part of the key"
    );
    let cache = RestCache::<RapierMultibody>::for_subject(4);
    for (i, s) in scenes.iter().chain([&offcentre]).enumerate() {
        let id = format!("s{i}");
        let fresh = serde_json::to_string(&run_scene(&id, s)).unwrap();
        let cached = serde_json::to_string(&run_scene_cached(&id, s, &cache)).unwrap();
        assert!(fresh.contains("\"passed\":true"), "{fresh}");
        assert_eq!(fresh, cached, "scene {i}");
    }
    assert_eq!((cache.misses(), cache.hits()), (2, 2));
}

/// A scene's `[mujoco]` table is MuJoCo's alone: the Rapier multibody's
/// report is the same with or without it (bit for bit, as JSON), and a
/// value MuJoCo refuses is refused where the scene is read, by key.
#[test]
fn the_mujoco_table_reaches_no_rapier_subject_and_is_checked_by_key() {
    let plain = scene("restitution = 0.0\n");
    let with = Scene::from_toml_str(
        &format!(
            "{BASE}restitution = 0.0\n{ENGINE}[mujoco]\nwall_timeconst_steps = 8\nimpratio = 10\n"
        ),
        "test.toml",
    )
    .unwrap();
    assert_ne!(plain.mujoco, with.mujoco);
    let json = |s: &Scene| {
        let r = run_scene("s", s);
        serde_json::to_string(&r.sim).unwrap()
    };
    assert_eq!(json(&plain), json(&with));
    let e = err(&format!(
        "{BASE}restitution = 0.0\n{ENGINE}[mujoco]\nwall_timeconst_steps = 1\n"
    ));
    assert!(
        e.starts_with("bad.toml:12:1:") && e.contains("mujoco.wall_timeconst_steps = 1"),
        "{e}"
    );
    let e = err(&format!(
        "{BASE}restitution = 0.0\n{ENGINE}[mujoco]\nwall_solimp = [0.9, 1.5, 0.001, 0.5, 2]\n"
    ));
    assert!(
        e.contains("mujoco.wall_solimp") && e.contains("in [0.0001, 0.9999]"),
        "{e}"
    );
    // MuJoCo would clamp an impedance above its 0.9999 without a word.
    let e = err(&format!(
        "{BASE}restitution = 0.0\n{ENGINE}[mujoco]\nwall_solimp = [0.99999, 0.99, 0.001, 0.5, 2]\n"
    ));
    assert!(
        e.contains("mujoco.wall_solimp") && e.contains("MuJoCo's impedance range"),
        "{e}"
    );
}

/// On MuJoCo the table is in force: a softer wall (eight steps, not two)
/// moves the plastic impulse, and the record's wall `solref` is the softer
/// damper's (`−B`, `B = 2/τ`: 1000 at τ = 2 ms, 4000 at 0.5 ms).
#[cfg(feature = "mujoco")]
#[test]
fn the_mujoco_table_is_in_force_on_mujoco() {
    use caster_registry::{Mujoco, NoObserver, run_scene_on};
    let plain = scene("restitution = 0.0\n");
    let mut soft = plain.clone();
    soft.mujoco.wall_timeconst_steps = 8.0;
    let run = |s: &Scene| run_scene_on::<Mujoco>("s", s, &mut NoObserver);
    let (a, b) = (run(&plain), run(&soft));
    let impulse = |r: &caster_registry::SceneReport| r.sim.as_ref().unwrap().impulse_n_s;
    let (ja, jb) = (impulse(&a), impulse(&b));
    assert!(ja != jb, "{ja} N·s either way");
    let record = |r: &caster_registry::SceneReport| serde_json::to_string(&r.engine).unwrap();
    assert!(
        record(&a).contains("\"wall_solref\":[-0.0,-4000.0]"),
        "{}",
        record(&a)
    );
    assert!(
        record(&b).contains("\"wall_solref\":[-0.0,-1000.0]"),
        "{}",
        record(&b)
    );
}
