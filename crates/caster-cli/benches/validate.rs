//! The full `caster validate` (release): the model cross-checks on 1728
//! configurations and every shipped scene, reports written, as a user runs
//! it. `cargo bench -p caster-cli --bench validate`

use criterion::{Criterion, criterion_group, criterion_main};

fn bench(c: &mut Criterion) {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");
    let scenes = format!("{root}/scenes");
    let out = std::env::temp_dir().join(format!("caster-bench-validate-{}", std::process::id()));
    let out_s = out.display().to_string();
    let mut g = c.benchmark_group("validate");
    g.sample_size(10);
    g.bench_function("caster_validate_full", |b| {
        b.iter(|| {
            let (mut o, mut e) = (Vec::new(), Vec::new());
            let code = caster_cli::run(
                [
                    "caster",
                    "validate",
                    scenes.as_str(),
                    "--out",
                    out_s.as_str(),
                ],
                &mut o,
                &mut e,
            );
            assert_eq!(code, 0, "{}", String::from_utf8_lossy(&e));
        });
    });
    g.finish();
    let _ = std::fs::remove_dir_all(&out);
}

criterion_group!(benches, bench);
criterion_main!(benches);
