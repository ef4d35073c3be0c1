//! MuJoCo's free-root gap is the relaxed friction law
//! (`docs/upstream/mujoco-separating-contact-friction.md`), on the example
//! `mujoco_relaxed_friction`: on Fig. 8 head-on, free root, at every wheel
//! friction of the example's series, MuJoCo's compression impulse is within
//! a few tenths of a per cent of the spatial model's under the convex
//! relaxation of Coulomb's law, while it is up to 6 % from the model's
//! under Coulomb's law itself.
#![cfg(feature = "mujoco")]

#[path = "../examples/mujoco_relaxed_friction.rs"]
mod example;

use std::path::Path;

use caster_registry::Scene;
use example::{MU_SERIES, compressions};

/// MuJoCo against the relaxed law's hard limit: what is left is MuJoCo's
/// softness, −0.12 % at μ = 0 where the two laws are the same, and −0.12 %
/// to −0.36 % over the series (measured 2026-12-17); 0.5 % leaves room
/// for neither law's being a coincidence of one number.
const RELAXED_AGREEMENT_REL: f64 = 0.005;
/// From μ = 0.3 up, Coulomb's law is at least this far below MuJoCo (1.95 %
/// at 0.3, 5.9 % at 1000): the gap the relaxed law explains.
const COULOMB_GAP_REL: f64 = 0.015;

#[test]
fn on_fig_8_head_on_mujoco_follows_the_relaxed_law_not_coulombs() {
    let base = Scene::from_file(Path::new(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../scenes/freeroot-mu100-fig08-headon-harness.toml"
    )))
    .unwrap();
    for mu in MU_SERIES {
        let mut scene = base.clone();
        scene.engine.wheel_friction = mu;
        let c = compressions(&format!("fig08 μ {mu}"), &scene).unwrap();
        let vs_relaxed = c.mujoco_n_s / c.relaxed_n_s - 1.0;
        assert!(
            vs_relaxed.abs() < RELAXED_AGREEMENT_REL,
            "{c:?}: {vs_relaxed:+.4}"
        );
        if mu >= 0.3 {
            let vs_coulomb = c.mujoco_n_s / c.coulomb_n_s - 1.0;
            assert!(vs_coulomb > COULOMB_GAP_REL, "{c:?}: {vs_coulomb:+.4}");
        }
    }
}
