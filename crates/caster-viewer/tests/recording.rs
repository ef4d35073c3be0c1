//! A scene's recording holds the robot's entity tree on the `sim_time` and
//! `step` timelines, the wall impulse the harness measured, and the verdict;
//! a `.rrd` written to disk decodes back to the same entities.
#![expect(clippy::unwrap_used)] // tests unwrap: a panic is the failure report

use std::collections::BTreeSet;

use caster_registry::{Scene, run_scene_observed};
use caster_viewer::{Recorder, SIM_TIME, STEP, SceneRecorder, Sink, record_scene};
use rerun::log::{Chunk, LogMsg};

mod common;
use common::{chunks, decode, positions, recording_names, scalars, texts};

const SCENE: &str = "description = \"recording test\"\n[approach]\nphi_deg = [45, 45, 45]\nspeed_m_per_s = 1.0\n[wall]\nincidence_deg = 30.0\nrestitution = 0.8\nrestitution_mode = \"harness\"\n[engine]\ndt_s = 0.00025\nstabilization_iterations = 16\nwheel_friction = 1000.0\n";
/// A wheel the spatial model lifts rises (after the impact) by more than
/// this in the recording; one it keeps on the ground by less than
/// [`STAYS_M`] (the contacts' softness): each a tenth of, or ten times, what
/// the free-root test below measures.
const LIFTED_M: f64 = 3e-4;
/// See [`LIFTED_M`].
const STAYS_M: f64 = 3e-5;
/// The same scene settled (briefly) instead of placed: recordings of the settling steps.
const SETTLED: &str = "[run]\nstart = \"settle\"\nsettle_s = 0.05\n";

/// A recording id is the run's own: the same run, the same id (a file
/// recorded twice opens as one recording); another run of the same scene
/// (another setting), another id (two files open side by side).
#[test]
fn a_recording_id_is_the_same_for_the_same_run_and_differs_between_runs() {
    let scene = Scene::from_toml_str(SCENE, "test.toml").unwrap();
    let settled = Scene::from_toml_str(&format!("{SCENE}{SETTLED}"), "test.toml").unwrap();
    let id = |s: &Scene| caster_viewer::recording_id("s", &format!("{s:?}"));
    assert_eq!(id(&scene), id(&scene.clone()));
    assert_ne!(id(&scene), id(&settled));
    assert!(id(&scene).starts_with("caster-validate/s/"));
}

#[test]
fn a_scene_recording_holds_the_robot_the_impulses_and_the_verdict() {
    let scene = Scene::from_toml_str(SCENE, "test.toml").unwrap();
    let (rec, storage) = Recorder::in_memory("recording-test").unwrap();
    let mut observer = SceneRecorder::new(rec, 0.02);
    let report = run_scene_observed("recording-test", &scene, &mut observer);
    observer.close().unwrap();
    assert!(report.passed, "{:?}", report.failures);
    let chunks = chunks(&storage.take());
    let paths: BTreeSet<String> = chunks.iter().map(|c| c.entity_path().to_string()).collect();
    for p in [
        "/world",
        "/world/ground",
        "/world/wall",
        "/world/robot/platform",
        "/world/robot/platform/body",
        "/world/robot/platform/bumper",
        "/world/robot/link_1",
        "/world/robot/wheel_3",
        "/world/robot/wheel_3/shape",
        "/world/contact/point",
        "/world/contact/impulse_sim",
        "/world/contact/impulse_reference",
        "/world/slip/wheel_2",
        "/plots/twist/vx_sim",
        "/plots/twist/vx_reference",
        "/plots/twist_error/wz",
        "/plots/joint_rates/chain_2/theta_dot",
        "/plots/wall_impulse/cumulative",
        "/plots/energy/kinetic",
        "/log/verdict",
    ] {
        assert!(paths.contains(p), "missing {p}; have {paths:?}");
    }
    // Temporal data is on both timelines; there is no wall-clock timeline.
    for c in chunks.iter().filter(|c| !c.is_static()) {
        let names: BTreeSet<String> = c.timelines().keys().map(ToString::to_string).collect();
        assert_eq!(
            names,
            BTreeSet::from([SIM_TIME.to_owned(), STEP.to_owned()]),
            "{}",
            c.entity_path()
        );
    }
    // The summed wall impulse in the recording is the one the report measured.
    let cumulative = scalars(&chunks, "plots/wall_impulse/cumulative");
    let sim = report.sim.as_ref().unwrap();
    let last = *cumulative.last().unwrap();
    assert!(
        (last - sim.impulse_n_s).abs() < 1e-9,
        "recorded {last} vs report {}",
        sim.impulse_n_s
    );
    // and the predicted impulse is logged beside it: held level, the
    // reference is the exact model, drawn once (no second, planar arrow)
    let exact = report.analytic.as_ref().unwrap().impulse_n_s;
    assert_eq!(
        scalars(&chunks, "plots/wall_impulse/reference"),
        vec![exact]
    );
    assert_eq!(scalars(&chunks, "plots/wall_impulse/exact"), vec![exact]);
    assert!(!paths.contains("/world/contact/impulse_exact"), "{paths:?}");
    assert_eq!(
        texts(
            &chunks,
            "world/contact/impulse_reference/label",
            "Points3D:labels"
        ),
        vec![format!("reference: the exact model {exact:.4} N·s")]
    );
}

/// A free root on real friction: the recording holds each wheel's ground
/// impulse and clearance, the spatial model's prediction beside the engine's
/// (its wall impulse, each wheel's predicted ground impulse) and the wheel
/// it lifts: the recorded clearance of the lifted wheel rises after the
/// impact while a wheel that stays keeps touching.
#[test]
fn a_free_root_recording_shows_the_ground_impulses_and_the_lifted_wheel() {
    let text = SCENE
        .replace(
            "wheel_friction = 1000.0",
            "wheel_friction = 0.6\nroot = \"free\"",
        )
        .replace(
            "phi_deg = [45, 45, 45]",
            "phi_deg = [0, 0, 0]\ndirection_deg = 90.0",
        )
        .replace("incidence_deg = 30.0", "incidence_deg = 0.0");
    let scene = Scene::from_toml_str(&text, "free.toml").unwrap();
    let (rec, storage) = Recorder::in_memory("free-root-test").unwrap();
    let mut observer = SceneRecorder::new(rec, 0.05);
    let report = run_scene_observed("free-root-test", &scene, &mut observer);
    observer.close().unwrap();
    assert!(report.passed, "{:?}", report.failures);
    let spatial = report.spatial.as_ref().unwrap();
    let chunks = chunks(&storage.take());
    let paths: BTreeSet<String> = chunks.iter().map(|c| c.entity_path().to_string()).collect();
    for p in [
        "/plots/ground_impulse/wheel_1/normal",
        "/plots/ground_impulse/wheel_3/tangential",
        "/plots/wheel_clearance_m/wheel_3",
        "/world/ground_impulse/wheel_2",
        "/world/ground_impulse_spatial/wheel_3",
        "/plots/wall_impulse/spatial",
        "/log/spatial",
    ] {
        assert!(paths.contains(p), "missing {p}; have {paths:?}");
    }
    assert_eq!(
        scalars(&chunks, "plots/wall_impulse/spatial"),
        vec![spatial.impact.wall_impulse_n_s]
    );
    // The scene is judged against the spatial model: that is the reference
    // the recording draws and labels, its twist the one the twist error is
    // taken from; the planar model is drawn as what it is.
    let reference = spatial.impact.wall_impulse_n_s;
    assert_eq!(
        scalars(&chunks, "plots/wall_impulse/reference"),
        vec![reference]
    );
    assert_eq!(
        texts(
            &chunks,
            "world/contact/impulse_reference/label",
            "Points3D:labels"
        ),
        vec![format!("reference: the spatial model {reference:.4} N·s")]
    );
    let planar = report.analytic.as_ref().unwrap().impulse_n_s;
    assert_eq!(
        texts(
            &chunks,
            "world/contact/impulse_exact/label",
            "Points3D:labels"
        ),
        vec![format!("planar exact model {planar:.4} N·s")]
    );
    // The two labels are drawn apart (their arrows lie almost on each
    // other): one above the other by a label's height at the view's
    // framing, and the three wheels' labels apart around the robot.
    let at = |path: &str| positions(&chunks, path)[0];
    let (reference_at, planar_at) = (
        at("world/contact/impulse_reference/label"),
        at("world/contact/impulse_exact/label"),
    );
    assert!(
        planar_at[2] - reference_at[2] > 0.03,
        "{reference_at:?} {planar_at:?}"
    );
    let wheels: Vec<[f32; 3]> = (1..=3)
        .map(|k| at(&format!("world/ground_impulse_spatial/wheel_{k}/label")))
        .collect();
    for (i, a) in wheels.iter().enumerate() {
        for b in &wheels[i + 1..] {
            let apart = (a[0] - b[0]).hypot(a[1] - b[1]);
            assert!(apart > 0.2, "wheel labels {apart} m apart: {wheels:?}");
        }
    }
    let twist = scalars(&chunks, "plots/twist/wz_reference");
    assert!(
        !twist.is_empty() && twist.iter().all(|w| *w == spatial.impact.twist_after[2]),
        "{twist:?}"
    );
    let verdict = texts(&chunks, "log/verdict", "TextLog:text");
    assert!(
        verdict
            .iter()
            .any(|t| t.contains("judged against the spatial model")),
        "{verdict:?}"
    );
    // The impact's residuals, every law with its value, as the report has them.
    let residuals = texts(&chunks, "log/residuals", "TextLog:text");
    let rows = report.residuals.as_ref().unwrap().rows();
    assert!(
        residuals.len() == 1 && rows.iter().all(|r| residuals[0].contains(&r.phrase())),
        "{residuals:?}"
    );
    // Fig. 8 head-on along y: the model lifts chain 3, the wall-side wheel,
    // and keeps chains 1 and 2 on the ground.
    let lifted: Vec<bool> = spatial.impact.wheels.iter().map(|w| w.lifted).collect();
    assert_eq!(lifted, vec![false, false, true]);
    let rises = |k: usize| {
        let c = scalars(&chunks, &format!("plots/wheel_clearance_m/wheel_{k}"));
        c.iter().fold(f64::NEG_INFINITY, |m, x| m.max(*x)) - c[0]
    };
    // Measured: wheel 3 rises 0.77 mm at most, wheels 1 and 2 under 3 µm.
    assert!(rises(3) > LIFTED_M, "wheel 3 rises {} m", rises(3));
    for k in [1, 2] {
        assert!(rises(k) < STAYS_M, "wheel {k} rises {} m", rises(k));
    }
}

#[test]
fn an_rrd_file_decodes_back() {
    let scene = Scene::from_toml_str(&format!("{SCENE}{SETTLED}"), "test.toml").unwrap();
    let path = std::env::temp_dir().join(format!("caster-viewer-{}.rrd", std::process::id()));
    let (report, result) = record_scene("rrd-test", &scene, &Sink::File(path.clone()), 0.0);
    result.unwrap();
    assert!(report.passed);
    let msgs = decode(&path);
    let chunks = chunks(&msgs);
    let paths: BTreeSet<String> = chunks.iter().map(|c| c.entity_path().to_string()).collect();
    assert!(
        paths.contains("/world/robot/platform") && paths.contains("/log/verdict"),
        "{paths:?}"
    );
    // the recording's name, which the viewer lists it by
    assert_eq!(recording_names(&chunks), ["rrd-test"]);
    // the default blueprint travels inside the file
    assert!(
        msgs.iter()
            .any(|m| matches!(m, LogMsg::ArrowMsg(store, _) if !store.is_recording())),
        "no blueprint in the file"
    );
    std::fs::remove_file(&path).unwrap();
}

/// A sweep's recording holds one map per mapped error, one point per sweep
/// point, and |error| per point on the `point` timeline equal to the rows'.
#[test]
fn a_sweep_recording_holds_the_map_and_the_rows_errors() {
    use caster_sweep::{Column, RunOptions, Shard, SweepPlan, run_sweep};
    let plan = SweepPlan::from_toml_str(
        "description = \"t\"\ncompare = \"analytic\"\n[sample]\nkind = \"grid\"\n[axes]\nphi1_deg = { from = 0, to = 300, steps = 6 }\nphi2_deg = { values = [0, 90] }\n",
        "t.toml",
        "rec-test",
    )
    .unwrap();
    let dir = std::env::temp_dir().join(format!("caster-viewer-sweep-{}", std::process::id()));
    let cancel = std::sync::atomic::AtomicBool::new(false);
    let rows = run_sweep(
        &plan,
        &RunOptions {
            shard: Shard::WHOLE,
            threads: 1,
            out_dir: &dir,
            fresh: true,
            cancel: &cancel,
        },
        &mut |_, _, _| {},
    )
    .unwrap()
    .rows;
    let path = dir.join("sweep.rrd");
    caster_viewer::record_sweep(
        &plan,
        Shard::WHOLE,
        &rows,
        "summary",
        &Sink::File(path.clone()),
    )
    .unwrap();
    let msgs = decode(&path);
    let chunks = chunks(&msgs);
    assert_eq!(recording_names(&chunks), ["sweep-rec-test"]);
    let part = Shard {
        number: 2,
        count: 3,
    };
    assert_eq!(
        caster_viewer::sweep_recording_name(&plan, part),
        "sweep-rec-test-shard-2-of-3"
    );
    let map: Vec<&Chunk> = chunks
        .iter()
        .filter(|c| c.entity_path().to_string() == "/map/incomplete_rel_error")
        .collect();
    assert!(!map.is_empty(), "no map");
    let n_points: usize = map
        .iter()
        .flat_map(|c| {
            c.iter_component::<rerun::components::Position3D>("Points3D:positions".into())
                .map(|v| v.len())
                .collect::<Vec<_>>()
        })
        .sum();
    assert_eq!(n_points, 12);
    let logged = scalars(&chunks, "plots/sweep/incomplete_rel_error");
    let expected: Vec<f64> = rows
        .iter()
        .map(|r| 100.0 * r.get(Column::IncompleteRel).unwrap().abs())
        .collect();
    assert_eq!(logged, expected);
    std::fs::remove_dir_all(&dir).unwrap();
}

/// A repeated-impact scene's recording draws the second wall and logs each
/// later impact with its wall, verdict and reference; a corner's logs both
/// walls' impulses and, plastic, the exact two-contact model's.
#[test]
fn repeated_and_corner_recordings_show_every_impact_and_both_walls() {
    let repeat = SCENE.replace(
        "[engine]",
        "[repeat]\nimpacts = 3\nsecond_wall_gap_m = 0.05\n[run]\ntime_limit_s = 1.0\n[engine]",
    );
    let corner = SCENE
        .replace("incidence_deg = 30.0", "incidence_deg = 45.0")
        .replace(
            "restitution = 0.8\nrestitution_mode = \"harness\"",
            "restitution = 0.0",
        )
        .replace(
            "phi_deg = [45, 45, 45]",
            "phi_deg = [45, 45, 45]\ndirection_deg = 0.0",
        )
        .replace("[engine]", "[corner]\nangle_deg = -90.0\n[engine]");
    for (name, text, log) in [
        ("repeat", repeat, "log/impacts"),
        ("corner", corner, "log/corner"),
    ] {
        let scene = Scene::from_toml_str(&text, "walls.toml").unwrap_or_else(|e| panic!("{e}"));
        let (rec, storage) = Recorder::in_memory(name).unwrap();
        let mut observer = SceneRecorder::new(rec, 0.0);
        let report = run_scene_observed(name, &scene, &mut observer);
        observer.close().unwrap();
        assert!(report.passed, "{name}: {:?}", report.failures);
        let chunks = chunks(&storage.take());
        let paths: BTreeSet<String> = chunks.iter().map(|c| c.entity_path().to_string()).collect();
        assert!(paths.contains("/world/wall_2"), "{name}: {paths:?}");
        let lines = texts(&chunks, log, "TextLog:text");
        match name {
            "repeat" => {
                assert_eq!(lines.len(), report.later_impacts.len(), "{lines:?}");
                for (line, l) in lines.iter().zip(&report.later_impacts) {
                    let head = format!("impact {} (wall {})", l.impact, l.wall);
                    assert!(line.contains(&head) && line.contains("pass"), "{line}");
                }
            }
            _ => {
                let c = report.corner.as_ref().unwrap();
                let exact = c.exact.as_ref().unwrap();
                let shown = format!(
                    "exact two-contact model ({:.4}, {:.4})",
                    exact.impulses_n_s[0], exact.impulses_n_s[1]
                );
                assert!(lines.len() == 1 && lines[0].contains(&shown), "{lines:?}");
            }
        }
    }
}

/// A cylinder scene whose every end rests before the impact: the recording
/// logs the cylinder model's sticking solution as what it is (a solution,
/// not the reference), with its wall impulse and the simulation's error
/// from it, and plots its impulse; the verdict line says the residuals
/// judge, and why.
#[test]
fn a_cylinder_recording_shows_the_cylinder_model_as_a_solution_not_the_reference() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../scenes/freeroot-cylinder-mu100-fig08-headon-harness.toml");
    let scene = Scene::from_file(&path).unwrap_or_else(|e| panic!("{e}"));
    let (rec, storage) = Recorder::in_memory("cylinder").unwrap();
    let mut observer = SceneRecorder::new(rec, 0.0);
    let report = run_scene_observed("cylinder", &scene, &mut observer);
    observer.close().unwrap();
    let c = report.cylinder.as_ref().unwrap();
    let chunks = chunks(&storage.take());
    let lines = texts(&chunks, "log/cylinder", "TextLog:text");
    let shown = format!("wall impulse {:.5} N·s", c.impact.wall_impulse_n_s);
    assert!(lines.len() == 1 && lines[0].contains(&shown), "{lines:?}");
    assert!(lines[0].contains("not the reference"), "{lines:?}");
    assert_eq!(
        scalars(&chunks, "plots/wall_impulse/cylinder"),
        vec![c.impact.wall_impulse_n_s]
    );
    let verdict = texts(&chunks, "log/verdict", "TextLog:text");
    assert!(
        verdict.len() == 1
            && verdict[0]
                .contains("judged by the impact's residuals (no exact reference: cylinder wheels"),
        "{verdict:?}"
    );
}
