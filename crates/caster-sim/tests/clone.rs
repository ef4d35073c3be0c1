//! A cloned robot is the same experiment: stepped alike, a copy and its
//! original stay bit-identical, through settling, rolling, a wall impact and
//! a harness push. This is what lets the harness settle a configuration once
//! and run every scene that shares it from copies.

use caster_model::RobotParams;
use caster_sim::{CombineRule, EngineSettings, Placement, SimRobot, SimState, WallMaterial};

/// Every number the harness reads from a robot, as bits.
fn fingerprint(robot: &SimRobot) -> Vec<u64> {
    let s: SimState = robot.state();
    let mut v: Vec<f64> = Vec::new();
    v.extend(s.position_m);
    v.push(s.heading_rad);
    v.extend(s.twist_in_body);
    for c in s.chains {
        v.extend([c.phi_rad, c.eta_dot, c.theta_dot, c.phi_dot]);
    }
    v.push(robot.kinetic_energy_j());
    v.push(robot.time_s());
    for w in robot.wheel_slip_m_per_s() {
        v.extend(w);
    }
    v.into_iter().map(f64::to_bits).collect()
}

#[test]
fn a_clone_steps_bit_for_bit_like_its_original() {
    let params = RobotParams::default();
    let settings = EngineSettings::default();
    let mut a = SimRobot::with_bumper(
        &params,
        &settings,
        &Placement {
            position_m: [0.0; 2],
            heading_rad: 0.0,
            phi_rad: [0.3, 1.1, -0.7],
        },
        [0.02, -0.01],
    )
    .unwrap();
    // Mid-settle clone: contacts exist and carry warm-start impulses.
    a.run_for(0.1).unwrap();
    let mut b = a.clone();
    for _ in 0..200 {
        a.step().unwrap();
        b.step().unwrap();
        assert_eq!(fingerprint(&a), fingerprint(&b));
    }
    a.stop();
    b.stop();
    // Settled clone, then the same wall, impact and push on both.
    let mut c = a.clone();
    a.set_dt(2.5e-4).unwrap();
    c.set_dt(2.5e-4).unwrap();
    let material = WallMaterial {
        restitution: 0.8,
        restitution_combine: CombineRule::Max,
        friction: 0.0,
        friction_combine: CombineRule::Max,
    };
    let x = a.state().position_m[0] + a.bumper_radius_m() + 0.02 + 1e-4;
    let wall_a = a.add_wall([x, 0.0], [-1.0, 0.0], &material);
    let wall_c = c.add_wall([x, 0.0], [-1.0, 0.0], &material);
    assert_eq!(wall_a, wall_c);
    a.set_twist(&[1.0, 0.0, 0.0]);
    c.set_twist(&[1.0, 0.0, 0.0]);
    let mut impulse_seen = false;
    for i in 0..400 {
        if i == 100 {
            a.push_platform([-1.0, 0.5, 0.0], [0.0, 0.0, 0.1]);
            c.push_platform([-1.0, 0.5, 0.0], [0.0, 0.0, 0.1]);
        }
        a.step().unwrap();
        c.step().unwrap();
        let (ja, jc) = (
            a.pair_impulse(a.bumper, wall_a),
            c.pair_impulse(c.bumper, wall_c),
        );
        impulse_seen |= ja.normal_n_s > 0.0;
        assert_eq!(ja.normal_n_s.to_bits(), jc.normal_n_s.to_bits(), "step {i}");
        assert_eq!(fingerprint(&a), fingerprint(&c), "step {i}");
    }
    assert!(
        impulse_seen,
        "the robot never reached the wall: the test checked no impact"
    );
}
