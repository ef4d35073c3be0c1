//! MuJoCo's midphase and a world geom moved after compiling, on the example
//! `moved_geom_midphase` (`docs/upstream/mujoco-moved-geom-midphase.md`):
//! with the midphase on, the moved box is never met and the body slides on
//! untouched; with it off, the body stops at the box. This is why the
//! `mujoco` subject turns the midphase off (`caster-mujoco`, `configure`).
#![cfg(feature = "mujoco")]

#[path = "../examples/moved_geom_midphase.rs"]
mod example;

use example::{SPEED_M_PER_S, run};

/// The untouched body keeps its speed exactly (no gravity, no contact,
/// Euler integration of a free body: nothing changes it).
const UNTOUCHED_TOL_M_PER_S: f64 = 1e-12;

#[test]
fn with_the_midphase_on_the_moved_box_is_never_met() {
    for two_geoms in [false, true] {
        let o = run(two_geoms, true).unwrap();
        assert_eq!(o.steps_in_contact, 0, "{o:?}");
        assert!((o.final_speed_m_per_s - SPEED_M_PER_S).abs() < UNTOUCHED_TOL_M_PER_S);
    }
}

#[test]
fn with_the_midphase_off_the_body_stops_at_the_box() {
    for two_geoms in [false, true] {
        let o = run(two_geoms, false).unwrap();
        assert!(o.steps_in_contact > 0, "{o:?}");
        // Stopped, or bounced back by the soft contact: no longer sliding on.
        assert!(o.final_speed_m_per_s < 0.5 * SPEED_M_PER_S, "{o:?}");
    }
}
