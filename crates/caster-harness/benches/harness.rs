//! End-to-end costs (release): one wall scene settled from scratch and from
//! a shared settled robot, the same engine work without the harness (the
//! harness's own share is the difference), and every shipped scene (the
//! sweep benchmarks are `caster-sweep`'s).
//!
//! `cargo bench -p caster-harness --bench harness`

use std::path::Path;

use caster_harness::{
    RapierMultibody, Scene, SceneObserver, SettleCache, SettleSpec, StepRecord, load_scenes,
    run_scene, run_scene_cached, run_scene_observed, run_scenes,
};
use caster_sim::{CombineRule, EngineSettings, Placement, SimRobot, WallMaterial};
use criterion::{Criterion, criterion_group, criterion_main};

const SCENE: &str = "fig09-oblique30-harness";

fn root() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

/// Counts the engine steps of a scene.
#[derive(Default)]
struct Steps(usize);

impl SceneObserver for Steps {
    fn step(&mut self, _robot: &RapierMultibody, _step: &StepRecord) {
        self.0 += 1;
    }
}

/// The engine work of a scene without the harness: build, settle, wall,
/// twist, and as many steps as the scene takes.
fn engine_only(scene: &Scene, settle_steps: usize, impact_steps: usize) -> f64 {
    let settle = EngineSettings {
        dt_s: scene.run.settle_dt_s,
        ..scene.engine
    };
    let mut robot = SimRobot::with_bumper(
        &scene.robot,
        &settle,
        &Placement {
            position_m: [0.0; 2],
            heading_rad: 0.0,
            phi_rad: caster_model::deg_to_rad(&scene.approach.phi_deg),
        },
        scene.wall.bumper_offset_m,
    )
    .expect("valid scene");
    for _ in 0..settle_steps {
        robot.step().expect("finite");
    }
    robot.stop();
    robot.set_dt(scene.engine.dt_s).expect("valid dt");
    let x = robot.state().position_m[0] - robot.bumper_radius_m() - 1e-4;
    let wall = robot.add_wall(
        [x, 0.0],
        [1.0, 0.0],
        &WallMaterial {
            restitution: 0.0,
            restitution_combine: CombineRule::Max,
            friction: 0.0,
            friction_combine: CombineRule::Max,
        },
    );
    robot.set_twist(&[-1.0, 0.0, 0.0]);
    for _ in 0..impact_steps {
        robot.step().expect("finite");
    }
    robot.pair_impulse(robot.bumper, wall).normal_n_s
}

fn bench(c: &mut Criterion) {
    let scenes = load_scenes(&root().join("scenes")).expect("shipped scenes load");
    let scene = scenes
        .iter()
        .find(|(id, _)| id == SCENE)
        .map(|(_, s)| s.clone())
        .expect("the benchmark scene exists");
    let mut steps = Steps::default();
    let report = run_scene_observed(SCENE, &scene, &mut steps);
    assert!(report.passed, "{:?}", report.failures);
    let settle_steps = usize::try_from(SettleSpec::of(&scene).steps()).expect("a small count");
    let impact_steps = steps.0 - settle_steps;

    let mut g = c.benchmark_group("wall_scene");
    g.bench_function("end_to_end", |b| b.iter(|| run_scene(SCENE, &scene)));
    let cache = SettleCache::new(1);
    let _ = run_scene_cached(SCENE, &scene, &cache);
    g.bench_function("from_settled_robot", |b| {
        b.iter(|| run_scene_cached(SCENE, &scene, &cache));
    });
    g.bench_function("engine_only_same_steps", |b| {
        b.iter(|| engine_only(&scene, settle_steps, impact_steps));
    });
    g.finish();

    let mut g = c.benchmark_group("validate");
    g.sample_size(10);
    g.bench_function("all_scenes_2_threads", |b| {
        b.iter(|| run_scenes(&scenes, 2))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
