//! The subject protocol's overhead, measured: every shipped scene on the
//! `bullet` subject from scratch (no rest cache), one thread, and for each
//! scene its wall time, the time Bullet itself spent (the adapter's
//! `engine_s`), the round trips and the requests. The overhead beyond the
//! engine is the wall time less the engine's: the harness's own work (the
//! references, the judging), and the protocol's share, the round trips
//! less the engine's time (the pipe, JSON both ways, the adapter's Python).
//!
//! ```sh
//! scripts/install-pybullet.sh
//! cargo run --release -p caster-harness --example protocol_overhead
//! ```

use std::time::Instant;

use caster_registry::{Bullet, NoObserver, load_scenes, run_scene_on};

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v.get(v.len() / 2).copied().unwrap_or(f64::NAN)
}

fn main() {
    if let Some(Err(why)) = caster_registry::process::availability("bullet") {
        eprintln!("the bullet subject is not available: {why}");
        std::process::exit(2);
    }
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes");
    let scenes = match load_scenes(&dir) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("{e}");
            std::process::exit(2);
        }
    };
    // One scene first, so that the child is started and PyBullet imported.
    if let Some((id, scene)) = scenes.first() {
        let _ = run_scene_on::<Bullet>(id, scene, &mut NoObserver);
    }
    let _ = caster_process::stats::take();
    let (mut wall, mut engine, mut beyond, mut per_request, mut requests, mut pipe) = (
        Vec::new(),
        Vec::new(),
        Vec::new(),
        Vec::new(),
        Vec::new(),
        Vec::new(),
    );
    let mut round_trips = Vec::new();
    for (id, scene) in &scenes {
        let start = Instant::now();
        let _ = run_scene_on::<Bullet>(id, scene, &mut NoObserver);
        let w = start.elapsed().as_secs_f64();
        let s = caster_process::stats::take();
        wall.push(w * 1e3);
        engine.push(s.engine_s * 1e3);
        beyond.push((w - s.engine_s) * 1e3);
        per_request.push(s.overhead_s() / s.round_trips.max(1) as f64 * 1e6);
        pipe.push(s.overhead_s() * 1e3);
        requests.push(s.requests as f64);
        round_trips.push(s.round_trips as f64);
    }
    println!(
        "{} scenes on bullet, from scratch, one thread (medians over scenes):",
        scenes.len()
    );
    println!("  wall time per scene           {:8.2} ms", median(wall));
    println!("  Bullet's own time per scene   {:8.2} ms", median(engine));
    println!("  beyond the engine per scene   {:8.2} ms", median(beyond));
    println!(
        "  of which the protocol's        {:8.2} ms (waits for replies less the engine's time)",
        median(pipe)
    );
    println!("  requests per scene            {:8.0}", median(requests));
    println!(
        "  round trips per scene         {:8.0} (requests sent ahead are answered with the next)",
        median(round_trips)
    );
    println!(
        "  round trip beyond the engine  {:8.1} µs per round trip",
        median(per_request)
    );
    caster_process::pool::drain();
}
