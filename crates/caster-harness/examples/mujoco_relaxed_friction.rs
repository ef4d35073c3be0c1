//! MuJoCo's free-root gap against the relaxed contact law
//! (`docs/upstream/mujoco-separating-contact-friction.md`): for each scene,
//! the wall's compression impulse that MuJoCo gives, the spatial model's
//! under Coulomb's law (what the scene is judged by), and the spatial
//! model's under the convex relaxation of Coulomb's law that MuJoCo's
//! contact solves in its hard limit (`caster_model::spatial::relaxed`,
//! which every free-root report carries as `spatial.relaxed`).
//!
//! With `--mu-series SCENE` the scene is run at a series of wheel
//! frictions instead.
//!
//! `cargo run -p caster-harness --features mujoco --example mujoco_relaxed_friction -- scenes/freeroot-mu100-*-harness.toml`

use std::path::Path;

use caster_registry::{Mujoco, NoObserver, Scene, run_scene_on};

/// The wheel frictions of `--mu-series`.
pub const MU_SERIES: [f64; 7] = [0.0, 0.1, 0.3, 0.6, 1.0, 1.5, 1000.0];

/// One scene's three compression impulses (N·s).
#[derive(Debug, Clone)]
pub struct Compressions {
    /// The wheels' friction coefficient.
    pub mu: f64,
    /// MuJoCo's: the engine's wall impulse (the harness adds the bounce).
    pub mujoco_n_s: f64,
    /// The spatial model's under Coulomb's law (the scene's reference).
    pub coulomb_n_s: f64,
    /// The spatial model's under the relaxed law, at the same state.
    pub relaxed_n_s: f64,
    /// Coulomb's contact modes, in order.
    pub coulomb_modes: String,
    /// Each wheel under the relaxed law: `F` free (no impulse), `R` rolling
    /// (contact velocity zero), `G` gliding off (leaving the ground at μ
    /// times its sliding speed), `S` sliding.
    pub relaxed_wheels: String,
}

/// Run `scene` (plastic or harness bounce, free root) on MuJoCo and
/// compute its three compression impulses.
///
/// # Errors
/// The scene failing to run, or a model refusing it (the message).
pub fn compressions(label: &str, scene: &Scene) -> Result<Compressions, String> {
    let report = run_scene_on::<Mujoco>(label, scene, &mut NoObserver);
    let sim = report
        .sim
        .as_ref()
        .ok_or_else(|| format!("{label}: {:?}", report.failures))?;
    let spatial = report.spatial.as_ref().ok_or("no spatial prediction")?;
    Ok(Compressions {
        mu: scene.engine.wheel_friction,
        mujoco_n_s: sim.engine_impulse_n_s,
        coulomb_n_s: spatial.impact.compression_impulse_n_s,
        relaxed_n_s: spatial.relaxed.compression_n_s,
        coulomb_modes: spatial.impact.modes.join(" → "),
        relaxed_wheels: spatial.relaxed.wheels.clone(),
    })
}

fn row(label: &str, scene: &Scene) -> Result<(), String> {
    let c = compressions(label, scene)?;
    let pct = |x: f64, of: f64| 100.0 * (x / of - 1.0);
    println!(
        "| {label} | {} | {:.5} | {:.5} | {:.5} | {:+.2} % | {:+.2} % | {:+.2} % | {} | {} |",
        c.mu,
        c.mujoco_n_s,
        c.coulomb_n_s,
        c.relaxed_n_s,
        pct(c.mujoco_n_s, c.coulomb_n_s),
        pct(c.relaxed_n_s, c.coulomb_n_s),
        pct(c.mujoco_n_s, c.relaxed_n_s),
        c.coulomb_modes,
        c.relaxed_wheels,
    );
    Ok(())
}

#[cfg_attr(
    test,
    expect(
        dead_code,
        reason = "a test that includes this file has its own entry points"
    )
)]
fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    println!(
        "| scene | μ | MuJoCo compression (N·s) | Coulomb (N·s) | relaxed (N·s) | MuJoCo vs Coulomb | relaxed vs Coulomb | MuJoCo vs relaxed | Coulomb modes | relaxed wheels |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|");
    if args.first().map(String::as_str) == Some("--mu-series") {
        let path = args.get(1).ok_or("usage: --mu-series SCENE.toml")?;
        let base = Scene::from_file(Path::new(path))?;
        for mu in MU_SERIES {
            let mut scene = base.clone();
            scene.engine.wheel_friction = mu;
            row(&format!("{path} at μ = {mu}"), &scene)?;
        }
        return Ok(());
    }
    for path in &args {
        let scene = Scene::from_file(Path::new(path))?;
        row(path, &scene)?;
    }
    Ok(())
}
