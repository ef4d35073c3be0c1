//! What restitution MuJoCo gives for the restitution asked of the mapping:
//! the robot held level, at rest, set rolling head-on into a wall at
//! 1 m/s, for several wall time constants. Prints one row per (τ, e): the
//! damping ratio of the mapping, the textbook restitution of that damping
//! ratio (a contact that may pull), the push-only restitution the mapping
//! inverts, and the one MuJoCo gives (the platform's velocity after the
//! bounce over before).
//!
//! `cargo run -p caster-mujoco --features mujoco --example restitution`

use caster_mujoco::{damping_ratio_for_restitution, head_on_bounce, restitution_for_damping_ratio};
use caster_sim::SimError;

fn main() -> Result<(), SimError> {
    println!(
        "| τ (steps) | e asked | ζ | textbook e at ζ | push-only e at ζ | MuJoCo's e | steps in contact |"
    );
    println!("|---|---|---|---|---|---|---|");
    for steps in [2.0, 8.0] {
        for e in [0.2, 0.5, 0.8, 0.95, 1.0] {
            let (measured, n) = head_on_bounce(steps, e)?;
            let zeta = damping_ratio_for_restitution(e);
            let textbook = if zeta < 1.0 {
                (-zeta * std::f64::consts::PI / (1.0 - zeta * zeta).sqrt()).exp()
            } else {
                0.0
            };
            println!(
                "| {steps} | {e} | {zeta:.4} | {textbook:.4} | {:.4} | {measured:.4} | {n} |",
                restitution_for_damping_ratio(zeta)
            );
        }
    }
    Ok(())
}
