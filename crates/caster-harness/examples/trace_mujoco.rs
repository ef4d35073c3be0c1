//! Print every step of one scene on the `mujoco` subject: phase, wall
//! impulse, harness push, twist, vertical velocity and the largest wheel
//! slip; then the scene's failures. A tool for looking into MuJoCo's soft
//! contacts (how long an impact lasts, what follows it).
//!
//! `cargo run -p caster-harness --features mujoco --example trace_mujoco -- scenes/fig08-headon-plastic.toml`

use caster_registry::{Mujoco, Scene, SceneObserver, StepRecord, Subject, run_scene_on};

struct Print;

impl SceneObserver<Mujoco> for Print {
    fn step(&mut self, robot: &Mujoco, s: &StepRecord) {
        let st = robot.state();
        let [vx, vy, w] = st.twist_in_body;
        let slip = robot
            .wheel_slip_m_per_s()
            .iter()
            .map(|v| v[0].hypot(v[1]))
            .fold(0.0, f64::max);
        println!(
            "{:5} {:?} wall {:.5} N·s push {:.4} N·s twist [{vx:.5} {vy:.5} {w:.5}] vz {:.2e} slip {slip:.4}",
            s.step,
            s.phase,
            s.wall_normal_impulse_n_s,
            s.harness_push_n_s,
            st.vertical_velocity_m_per_s
        );
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let path = std::env::args()
        .nth(1)
        .ok_or("usage: trace_mujoco SCENE.toml")?;
    let scene = Scene::from_file(std::path::Path::new(&path))?;
    let report = run_scene_on::<Mujoco>("trace", &scene, &mut Print);
    println!("failures: {:?}", report.failures);
    Ok(())
}
