//! Measurements behind the defaults in `docs/simulation.md`: free rolling of
//! the simulated robot at a steady spin about C and a straight coast, for
//! ball and cylinder wheels, root held level or free, and a few engine
//! settings. `cargo run --release -p caster-sim --example measure`

#![expect(clippy::unwrap_used)] // a measurement script: a panic is its failure report
use caster_model::RobotParams;
use caster_model::kinematics::{
    CasterSense, steering_for_rotation_about, steering_for_translation,
};
use caster_sim::{EngineSettings, Placement, RootMode, SimRobot, WheelShape};

struct Run {
    slip_max: f64,
    ke_drift_max: f64,
    phi_drift_deg: f64,
    twist_end: [f64; 3],
}

fn run(settings: &EngineSettings, phi: [f64; 3], twist: [f64; 3], duration: f64) -> Run {
    let params = RobotParams::default();
    let mut r = SimRobot::new(
        &params,
        settings,
        &Placement {
            position_m: [0.0; 2],
            heading_rad: 0.0,
            phi_rad: phi,
        },
    )
    .unwrap();
    r.settle(0.3).unwrap();
    r.set_twist(&twist);
    let ke0 = r.kinetic_energy_j();
    let phi0 = r.phi_rad();
    let (mut slip_max, mut ke_drift_max, mut phi_drift) = (0.0f64, 0.0f64, 0.0f64);
    let n = (duration / settings.dt_s).round() as usize;
    for _ in 0..n {
        r.step().unwrap();
        for s in r.wheel_slip_m_per_s() {
            slip_max = slip_max.max(s[0].hypot(s[1]));
        }
        ke_drift_max = ke_drift_max.max((r.kinetic_energy_j() / ke0 - 1.0).abs());
        for (a, b) in r.phi_rad().iter().zip(&phi0) {
            phi_drift = phi_drift.max((a - b).abs().to_degrees());
        }
    }
    Run {
        slip_max,
        ke_drift_max,
        phi_drift_deg: phi_drift,
        twist_end: r.state().twist_in_body,
    }
}

fn main() {
    let params = RobotParams::default();
    let spin =
        steering_for_rotation_about(&params, [0.0, 0.0], 2.0, CasterSense::Trailing).unwrap();
    let straight = steering_for_translation(0.0, CasterSense::Trailing);
    let cases = [
        ("spin about C, ω = 2 rad/s", spin, [0.0, 0.0, 2.0]),
        ("straight coast, 0.5 m/s", straight, [0.5, 0.0, 0.0]),
    ];
    println!(
        "| motion | wheels | root | dt, substeps | max slip (mm/s) | max KE drift (%) | max φ drift (°) | twist after 1 s |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    for (name, phi, twist) in cases {
        for shape in [WheelShape::Ball, WheelShape::Cylinder] {
            for root in [RootMode::HeldLevel, RootMode::Free] {
                for (dt, sub) in [(1e-3, 4), (1e-3, 16)] {
                    let s = EngineSettings {
                        wheel_shape: shape,
                        root,
                        dt_s: dt,
                        substeps: sub,
                        ..EngineSettings::default()
                    };
                    let m = run(&s, phi, twist, 1.0);
                    println!(
                        "| {name} | {shape:?} | {root:?} | {dt}, {sub} | {:.4} | {:.4} | {:.4} | ({:.4}, {:.4}, {:.4}) |",
                        m.slip_max * 1e3,
                        m.ke_drift_max * 100.0,
                        m.phi_drift_deg,
                        m.twist_end[0],
                        m.twist_end[1],
                        m.twist_end[2]
                    );
                }
            }
        }
    }
}
