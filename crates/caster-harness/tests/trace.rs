//! A trace observed on a real run: its summed wall impulse ends at the
//! impulse the report measured, it starts no earlier than its lead before
//! the first contact, and observing changes nothing the run computes.

use caster_harness::trace::{TRACE_LEAD_S, TRACE_POINTS, TraceObserver};
use caster_registry::{Scene, run_scene, run_scene_observed};

/// The trace's numbers are `f32`: seven digits.
const F32_REL: f64 = 1e-6;

#[test]
fn a_trace_ends_at_the_measured_impulse_and_starts_before_the_contact() {
    let id = "fig08-headon-plastic";
    let path = format!("{}/../../scenes/{id}.toml", env!("CARGO_MANIFEST_DIR"));
    let scene = Scene::from_file(std::path::Path::new(&path)).expect("a shipped scene");
    let mut observer = TraceObserver::default();
    let observed = run_scene_observed(id, &scene, &mut observer);
    let plain = run_scene(id, &scene);
    assert_eq!(
        serde_json::to_value(&observed).expect("serializes"),
        serde_json::to_value(&plain).expect("serializes"),
        "observing changed the report"
    );
    let t = observer.trace();
    assert!(
        t.is_consistent() && t.time_s.len() <= TRACE_POINTS + 1,
        "{}",
        t.time_s.len()
    );
    let measured = observed.sim.as_ref().expect("an impact").impulse_n_s;
    let last = f64::from(*t.wall_impulse_n_s.last().expect("points"));
    assert!(
        (last - measured).abs() <= F32_REL * measured,
        "{last} vs {measured}"
    );
    // It starts at the lead before the first contact, or at the first
    // step after rest when the robot is placed closer to the wall than
    // that (as here: the scene starts at contact, and its plastic impact
    // takes one step, so the trace is that step).
    let first_contact = t
        .wall_impulse_n_s
        .iter()
        .position(|j| *j > 0.0)
        .expect("a contact");
    let lead = f64::from(t.time_s[first_contact] - t.time_s[0]);
    assert!(lead <= TRACE_LEAD_S + scene.engine.dt_s, "lead {lead} s");
    assert!(
        f64::from(t.time_s[0]) <= scene.engine.dt_s * 1.5,
        "starts at {} s",
        t.time_s[0]
    );
}
