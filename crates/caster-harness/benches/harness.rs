//! End-to-end costs (release): one wall scene placed at rest from scratch
//! (the default), settled from scratch (the reference) and from a shared
//! robot at rest; the same engine work without the harness (the harness's
//! own share is the difference); one engine step at the impact settings
//! (the floor is the scene's rolling steps times it); and every shipped
//! scene (the sweep benchmarks are `caster-sweep`'s); and every subject
//! built side by side on one scene, and the Rapier subjects on every scene.
//!
//! `cargo bench -p caster-harness --bench harness` (with `--features
//! mujoco`, the MuJoCo subject's rows too)

use std::path::Path;

use caster_registry::{
    NoObserver, Phase, RapierImpulseJoints, RapierMultibody, RapierUrdfF32, RestCache, Scene,
    SceneObserver, Start, StepRecord, Subject, SubjectFilter, load_scenes, run_scene,
    run_scene_cached, run_scene_observed, run_scene_on, run_scenes, run_subjects,
};
use caster_sim::{CombineRule, Placement, SimRobot, WallMaterial};
use criterion::measurement::WallTime;
use criterion::{BenchmarkGroup, Criterion, criterion_group, criterion_main};

const SCENE: &str = "fig09-oblique30-harness";

fn root() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

/// Counts the engine steps of a scene once it rolls (settling's excluded).
#[derive(Default)]
struct Steps(usize);

impl SceneObserver<RapierMultibody> for Steps {
    fn step(&mut self, _robot: &RapierMultibody, step: &StepRecord) {
        if step.phase != Phase::Settle {
            self.0 += 1;
        }
    }
}

/// The robot of `scene`, built touching the ground at the impact step.
fn built(scene: &Scene) -> SimRobot {
    SimRobot::with_bumper(
        &scene.robot,
        &scene.engine,
        &Placement {
            position_m: [0.0; 2],
            heading_rad: 0.0,
            phi_rad: caster_model::deg_to_rad(&scene.approach.phi_deg),
        },
        scene.wall.bumper_offset_m,
    )
    .expect("valid scene")
}

/// The engine work of a placed scene without the harness: build, place at
/// rest, wall, twist, and as many steps as the scene takes.
fn engine_only(scene: &Scene, impact_steps: usize) -> f64 {
    let mut robot = built(scene);
    robot.place_at_rest().expect("rests");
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
    let impact_steps = steps.0;
    eprintln!("{SCENE}: {impact_steps} engine steps from rolling to the end of the impact");
    let mut settled = scene.clone();
    settled.run.start = Start::Settle;

    let mut g = c.benchmark_group("wall_scene");
    g.bench_function("end_to_end", |b| b.iter(|| run_scene(SCENE, &scene)));
    g.bench_function("end_to_end_settled", |b| {
        b.iter(|| run_scene(SCENE, &settled));
    });
    let cache = RestCache::<RapierMultibody>::for_subject(1);
    let _ = run_scene_cached(SCENE, &scene, &cache);
    g.bench_function("from_robot_at_rest", |b| {
        b.iter(|| run_scene_cached(SCENE, &scene, &cache));
    });
    g.bench_function("engine_only_same_steps", |b| {
        b.iter(|| engine_only(&scene, impact_steps));
    });
    g.bench_function("build", |b| b.iter(|| built(&scene)));
    let mut rolling = built(&scene);
    rolling.place_at_rest().expect("rests");
    rolling.set_twist(&scene.twist_in_body());
    g.bench_function("one_rolling_step", |b| {
        b.iter_batched_ref(
            || rolling.clone(),
            |r| r.step().expect("finite"),
            criterion::BatchSize::SmallInput,
        );
    });
    g.finish();

    // Every subject built side by side, in one run: one scene from scratch
    // (coming to rest included: the impulse-joint, the URDF-loaded f32 and
    // the MuJoCo robots settle in place for 1 s) and from a robot at rest.
    let mut g = c.benchmark_group("subject");
    subject_rows::<RapierMultibody>(&mut g, &scene);
    subject_rows::<RapierImpulseJoints>(&mut g, &scene);
    subject_rows::<RapierUrdfF32>(&mut g, &scene);
    #[cfg(feature = "mujoco")]
    subject_rows::<caster_registry::Mujoco>(&mut g, &scene);
    g.finish();

    let mut g = c.benchmark_group("validate");
    g.sample_size(10);
    g.bench_function("all_scenes_2_threads", |b| {
        b.iter(|| run_scenes(&scenes, 2))
    });
    g.bench_function("all_scenes_every_subject_2_threads", |b| {
        b.iter(|| run_subjects(&scenes, 2, SubjectFilter::All))
    });
    g.finish();
}

/// One subject's two rows: the scene from scratch, and from a robot at rest
/// (its rest cache filled before it is timed).
fn subject_rows<S: Subject>(g: &mut BenchmarkGroup<'_, WallTime>, scene: &Scene) {
    g.bench_function(format!("{}/end_to_end", S::NAME), |b| {
        b.iter(|| run_scene_on::<S>(SCENE, scene, &mut NoObserver));
    });
    let cache = RestCache::<S>::for_subject(1);
    let _ = run_scene_cached(SCENE, scene, &cache);
    g.bench_function(format!("{}/from_robot_at_rest", S::NAME), |b| {
        b.iter(|| run_scene_cached(SCENE, scene, &cache));
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
