//! A probe of the wall contact alone: what restitution MuJoCo gives for
//! the restitution asked (`examples/restitution.rs` prints the table in
//! `docs/engines.md`; `tests/mujoco.rs` holds it to the asked value).

use caster_model::RobotParams;
use caster_sim::{CombineRule, EngineSettings, Placement, RootMode, SimError, WallMaterial};

use crate::{MujocoRobot, MujocoSettings};

/// MuJoCo's restitution for `e` asked, wall time constant `steps` (the
/// rest as [`MujocoSettings::default`]): the robot held level at Table 1's
/// parameters with its casters at 0, at rest, set rolling head-on into a
/// wall at 1 m/s (0.25 ms steps); the platform's velocity after the wall
/// impulse ends over the approach's, and the steps the impulse lasted.
///
/// # Errors
/// As the robot's build and step.
pub fn head_on_bounce(steps: f64, e: f64) -> Result<(f64, usize), SimError> {
    let settings = EngineSettings {
        root: RootMode::HeldLevel,
        dt_s: 0.00025,
        ..EngineSettings::default()
    };
    let mujoco = MujocoSettings {
        wall_timeconst_steps: steps,
        ..MujocoSettings::default()
    };
    let placement = Placement {
        position_m: [0.0, 0.0],
        heading_rad: 0.0,
        phi_rad: [0.0; 3],
    };
    let mut robot = MujocoRobot::build(
        &RobotParams::default(),
        &settings,
        &placement,
        [0.0, 0.0],
        &mujoco,
    )?;
    robot.place_at_rest()?;
    robot.set_bumper_restitution(e, CombineRule::Max)?;
    let front = robot.state().position_m[0] + robot.bumper_radius_m();
    let wall = WallMaterial {
        restitution: e,
        restitution_combine: CombineRule::Max,
        friction: 0.0,
        friction_combine: CombineRule::Max,
    };
    robot.add_wall([front + 1e-4, 0.0], [-1.0, 0.0], &wall)?;
    let v_before = 1.0;
    robot.set_twist(&[v_before, 0.0, 0.0]);
    let mut in_contact = 0;
    for _ in 0..4000 {
        robot.step()?;
        if robot.wall_impulse(0).normal_n_s > 0.0 {
            in_contact += 1;
        } else if in_contact > 0 {
            break;
        }
    }
    Ok((-robot.state().twist_in_body[0] / v_before, in_contact))
}
