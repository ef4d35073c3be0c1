//! A point impact on a frictionless wall (Eqs. 55–62): the contact leaves at
//! −e times its approach speed, the impulse equals the change of generalized
//! momentum, the energy lost is ½(1−e²)m_n v_n², and the constrained impulse
//! equations of the Lagrangian model (never forming [I_uu]) agree.

mod common;

use caster_model::impulse::{UNIT_NORMAL_TOLERANCE, impulse_for_inertia};
use caster_model::operational::operational_inertia;
use caster_model::{Formulation, ModelError, RobotParams, WallContact, WheelDynamics, formulation};
use common::{CLOSED_FORM_REL_TOL, angles, params, rel_diff, twists};
use nalgebra::{Vector2, Vector3};
use proptest::prelude::*;

/// A contact on the platform's rim (radius 0.1–0.2 m) facing a wall whose
/// normal points back at the robot, with e in [0, 1].
fn contacts() -> impl Strategy<Value = WallContact> {
    (-3.2..3.2f64, 0.1..0.2f64, -1.2..1.2f64, 0.0..=1.0f64).prop_map(|(angle, radius, tilt, e)| {
        let rho = Vector2::new(angle.cos(), angle.sin()) * radius;
        let n = -Vector2::new((angle + tilt).cos(), (angle + tilt).sin());
        WallContact {
            contact_in_body: rho,
            normal_in_body: n,
            restitution: e,
        }
    })
}

/// Turn a twist into one that drives the contact into the wall (at least
/// 1 cm/s), so that no generated case is rejected.
fn approaching(c: &WallContact, u: Vector3<f64>) -> Vector3<f64> {
    let w = c.wrench_direction();
    let u = if w.dot(&u) > 0.0 { -u } else { u };
    let v_n = w.dot(&u);
    if v_n < -1e-2 {
        u
    } else {
        u - w * ((1e-2 + v_n) / w.norm_squared())
    }
}

proptest! {
    #![proptest_config(common::config("impulse"))]

    /// Newton's law (Eq. 55) at the contact, momentum (Eq. 58) and energy.
    #[test]
    fn impulse_obeys_restitution_momentum_and_energy(p in params(), phi in angles(), u in twists(), c in contacts()) {
        let u = approaching(&c, u);
        let inertia = operational_inertia(&p, &phi, WheelDynamics::Included);
        let r = impulse_for_inertia(&inertia, &u, &c).unwrap();
        let w = c.wrench_direction();
        let after = Vector3::from(r.twist_after);
        // Newton: v_n⁺ = −e v_n⁻
        let v_after = w.dot(&after);
        prop_assert!((v_after + c.restitution * r.normal_velocity_before_m_per_s).abs() < CLOSED_FORM_REL_TOL * (1.0 + u.amax()) * 10.0);
        // momentum: [I_uu] Δu = w F̂
        let dp = inertia * (after - u);
        prop_assert!(rel_diff(dp.as_slice(), (w * r.impulse_n_s).as_slice(), 1e-9) < CLOSED_FORM_REL_TOL * 10.0);
        // energy: ½uᵀIu − ½u⁺ᵀIu⁺ = ½(1−e²) m_n v_n²
        let ke = |x: &Vector3<f64>| 0.5 * x.dot(&(inertia * x));
        prop_assert!(rel_diff(&[ke(&u) - ke(&after)], &[r.energy_lost_j], ke(&u)) < CLOSED_FORM_REL_TOL * 10.0);
        prop_assert!(r.impulse_n_s >= 0.0 && r.energy_lost_j >= -1e-15);
    }

    /// The Lagrangian KKT impulse equals Eq. (62) (and the energy it reports
    /// comes from ½q̇ᵀMq̇, not from the formula).
    #[test]
    fn kkt_impulse_agrees_with_eq62(p in params(), phi in angles(), u in twists(), c in contacts()) {
        let u = approaching(&c, u);
        for wheels in [WheelDynamics::Included, WheelDynamics::Ignored] {
            let a = formulation::impulse(Formulation::Paper, &p, &phi, &u, &c, wheels).unwrap();
            let b = formulation::impulse(Formulation::Lagrangian, &p, &phi, &u, &c, wheels).unwrap();
            prop_assert!(rel_diff(&[a.impulse_n_s], &[b.impulse_n_s], 1e-9) < CLOSED_FORM_REL_TOL);
            prop_assert!(rel_diff(&[a.effective_mass_kg], &[b.effective_mass_kg], 1e-9) < CLOSED_FORM_REL_TOL);
            prop_assert!(rel_diff(&a.twist_after, &b.twist_after, 1.0) < CLOSED_FORM_REL_TOL * 10.0);
            let scale = a.energy_lost_j.abs().max(0.5 * u.norm_squared() * p.platform_mass_kg);
            prop_assert!((a.energy_lost_j - b.energy_lost_j).abs() < CLOSED_FORM_REL_TOL * 10.0 * scale);
        }
    }

    /// The wheels only add inertia: the exact impulse is never smaller than the
    /// incomplete model's for a contact line through C.
    #[test]
    fn wheels_add_effective_mass(p in params(), phi in angles(), heading in -3.2..3.2f64) {
        let n = Vector2::new(heading.cos(), heading.sin());
        let c = WallContact { contact_in_body: -n * 0.15, normal_in_body: n, restitution: 0.8 };
        let u = Vector3::new(-n.x, -n.y, 0.0);
        let exact = formulation::impulse(Formulation::Paper, &p, &phi, &u, &c, WheelDynamics::Included).unwrap();
        let incomplete = formulation::impulse(Formulation::Paper, &p, &phi, &u, &c, WheelDynamics::Ignored).unwrap();
        prop_assert!(exact.impulse_n_s > incomplete.impulse_n_s);
        // through C the incomplete model sees the platform mass alone: F̂ = (1+e) m v
        prop_assert!((incomplete.impulse_n_s - 1.8 * p.platform_mass_kg).abs() < 1e-12);
    }
}

/// e = 1 conserves kinetic energy; e = 0 leaves the contact at rest along n.
#[test]
fn elastic_and_plastic_limits() {
    let p = RobotParams::default();
    let phi = caster_model::deg_to_rad(&[60.0, 135.0, 315.0]);
    let u = Vector3::new(0.2, -1.0, 0.3);
    let inertia = operational_inertia(&p, &phi, WheelDynamics::Included);
    let ke = |x: &Vector3<f64>| 0.5 * x.dot(&(inertia * x));
    for (e, check) in [(1.0, "elastic"), (0.0, "plastic")] {
        let c = WallContact {
            contact_in_body: Vector2::new(0.03, -0.15),
            normal_in_body: Vector2::new(0.0, 1.0),
            restitution: e,
        };
        let r = impulse_for_inertia(&inertia, &u, &c).unwrap();
        let after = Vector3::from(r.twist_after);
        if e == 1.0 {
            assert!((ke(&after) - ke(&u)).abs() < 1e-14, "{check}");
            assert_eq!(r.energy_lost_j, 0.0);
        } else {
            assert!(c.wrench_direction().dot(&after).abs() < 1e-15, "{check}");
        }
    }
}

/// Bad input is refused with a message that says what was wrong.
#[test]
fn bad_contacts_are_refused() {
    let p = RobotParams::default();
    let inertia = operational_inertia(&p, &[0.0; 3], WheelDynamics::Included);
    let u = Vector3::new(1.0, 0.0, 0.0);
    let good = WallContact {
        contact_in_body: Vector2::new(0.15, 0.0),
        normal_in_body: Vector2::new(-1.0, 0.0),
        restitution: 0.8,
    };
    assert!(impulse_for_inertia(&inertia, &u, &good).is_ok());

    let receding = impulse_for_inertia(&inertia, &(-u), &good).unwrap_err();
    assert!(
        matches!(receding, ModelError::NotApproaching { normal_velocity_m_per_s } if normal_velocity_m_per_s == 1.0)
    );

    let not_unit = WallContact {
        normal_in_body: Vector2::new(-1.0, 1.0),
        ..good
    };
    let err = impulse_for_inertia(&inertia, &u, &not_unit).unwrap_err();
    assert!(
        err.to_string().contains("normal") && err.to_string().contains("unit"),
        "{err}"
    );
    let almost_unit = WallContact {
        normal_in_body: Vector2::new(-(1.0 + 0.5 * UNIT_NORMAL_TOLERANCE), 0.0),
        ..good
    };
    assert!(impulse_for_inertia(&inertia, &u, &almost_unit).is_ok());

    for e in [-0.1, 1.5, f64::NAN] {
        let bad_e = WallContact {
            restitution: e,
            ..good
        };
        let err = impulse_for_inertia(&inertia, &u, &bad_e).unwrap_err();
        assert!(err.to_string().contains("restitution"), "{err}");
    }
}
