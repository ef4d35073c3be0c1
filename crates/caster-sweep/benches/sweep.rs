//! The 10 000-point analytic sweep on one and two threads, and the
//! 288-scene `engine-steering` Rapier sweep on two (release).
//!
//! `cargo bench -p caster-sweep --bench sweep`

use std::path::Path;
use std::sync::atomic::AtomicBool;

use caster_sweep::{RunOptions, Shard, SweepPlan, run_sweep};
use criterion::{Criterion, criterion_group, criterion_main};

fn root() -> &'static Path {
    Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
}

fn bench(c: &mut Criterion) {
    let plan = SweepPlan::from_file(&root().join("scenes/sweeps/analytic-random-10k.toml"))
        .expect("shipped sweep");
    let dir = std::env::temp_dir().join(format!("caster-bench-sweep-{}", std::process::id()));
    let cancel = AtomicBool::new(false);
    let engine = SweepPlan::from_file(&root().join("scenes/sweeps/engine-steering.toml"))
        .expect("shipped sweep");
    let mut g = c.benchmark_group("sweep");
    g.sample_size(10);
    let runs = [
        ("analytic_random_10k_1_threads", &plan, 1),
        ("analytic_random_10k_2_threads", &plan, 2),
        ("engine_steering_288_2_threads", &engine, 2),
    ];
    for (name, plan, threads) in runs {
        g.bench_function(name, |b| {
            b.iter(|| {
                let o = run_sweep(
                    plan,
                    &RunOptions {
                        shard: Shard::WHOLE,
                        threads,
                        out_dir: &dir,
                        fresh: true,
                        cancel: &cancel,
                    },
                    &mut |_, _, _| {},
                )
                .expect("runs");
                assert!(o.complete);
            });
        });
    }
    g.finish();
    let _ = std::fs::remove_dir_all(&dir);
}

criterion_group!(benches, bench);
criterion_main!(benches);
