//! The analytic model at the paper's named configurations: Section 5's
//! inertia matrices (exact and without wheel dynamics) and the impulse
//! geometry of Figs. 8–11 (e = 0.8, 1 m/s, every 15°), kept as a snapshot.
//! The hard checks beside it: the incomplete inertia is Section 5's
//! diag(5, 5, 0.025), and the exact impulse exceeds the incomplete one in
//! every direction.

use std::fmt::Write;

use caster_model::kinematics::actuator_condition;
use caster_model::operational::operational_inertia;
use caster_model::{
    PAPER_CONFIGURATIONS_DEG, RobotParams, WallContact, WheelDynamics, deg_to_rad, impulse,
};
use caster_tests::snapshot::sig;
use caster_tests::{MODEL_SNAPSHOT, snapshots_dir};
use nalgebra::{Vector2, Vector3};

/// Impulse-geometry step (degrees), as the issue on Section 5 asks.
const DIRECTION_STEP_DEG: u32 = 15;

#[test]
fn paper_configurations_match_their_snapshot() {
    let p = RobotParams::default();
    let mut t = String::new();
    let _ = writeln!(t, "robot: {}", serde_json::to_string(&p).unwrap());
    for cfg in PAPER_CONFIGURATIONS_DEG {
        let phi = deg_to_rad(&cfg);
        let _ = writeln!(t, "\nconfiguration_deg: {cfg:?}");
        let cond = actuator_condition(&p, &phi);
        let _ = writeln!(
            t,
            "actuator_condition: {}",
            if cond.is_finite() {
                sig(cond, 4, 0.0)
            } else {
                "inf (singular)".to_owned()
            }
        );
        for (name, w) in [
            ("inertia_exact", WheelDynamics::Included),
            ("inertia_incomplete", WheelDynamics::Ignored),
        ] {
            let i = operational_inertia(&p, &phi, w);
            let rows: Vec<String> = (0..3)
                .map(|r| {
                    format!(
                        "[{}, {}, {}]",
                        sig(i[(r, 0)], 6, 1e-12),
                        sig(i[(r, 1)], 6, 1e-12),
                        sig(i[(r, 2)], 6, 1e-12)
                    )
                })
                .collect();
            let _ = writeln!(t, "{name}: [{}]", rows.join(", "));
        }
        let _ = writeln!(
            t,
            "impulse_e0.8_1m_per_s (direction_deg: exact, incomplete N·s):"
        );
        for k in 0..(360 / DIRECTION_STEP_DEG) {
            let a = f64::from(k * DIRECTION_STEP_DEG).to_radians();
            let n = Vector2::new(-a.cos(), -a.sin()); // wall faces the travel
            let c = WallContact {
                contact_in_body: -n * 0.15,
                normal_in_body: n,
                restitution: 0.8,
            };
            let u = Vector3::new(a.cos(), a.sin(), 0.0);
            let ex = impulse::impulse(&p, &phi, &u, &c, WheelDynamics::Included).unwrap();
            let inc = impulse::impulse(&p, &phi, &u, &c, WheelDynamics::Ignored).unwrap();
            assert!(
                ex.impulse_n_s > inc.impulse_n_s,
                "{cfg:?} at {}°",
                k * DIRECTION_STEP_DEG
            );
            let _ = writeln!(
                t,
                "  {:>3}: {}, {}",
                k * DIRECTION_STEP_DEG,
                sig(ex.impulse_n_s, 6, 1e-12),
                sig(inc.impulse_n_s, 6, 1e-12)
            );
        }
        let inc = operational_inertia(&p, &phi, WheelDynamics::Ignored);
        assert_eq!(
            inc,
            nalgebra::Matrix3::from_diagonal(&Vector3::new(
                5.0,
                5.0,
                p.platform_inertia_vertical_kg_m2()
            ))
        );
    }
    insta::with_settings!({
        snapshot_path => snapshots_dir(),
        prepend_module_to_snapshot => false,
        omit_expression => true,
        description => "the analytic model at the paper's configurations",
    }, {
        insta::assert_snapshot!(MODEL_SNAPSHOT, t);
    });
}
