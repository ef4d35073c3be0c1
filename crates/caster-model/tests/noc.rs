//! The natural orthogonal complement (Sec. 3.1) is the same dynamics as
//! Eqs. (52)–(53) and the Lagrangian model wherever J_p can be inverted, and
//! it breaks down exactly on the actuator singularity, where the
//! operational-space model stays finite.

mod common;

use caster_model::kinematics::{SingularPhi3, actuator_condition, actuator_singular_phi3};
use caster_model::noc::{NocModel, jp_condition};
use caster_model::operational::operational_inertia;
use caster_model::{Formulation, ModelError, RobotParams, WheelDynamics, formulation, joint_space};
use common::{CLOSED_FORM_REL_TOL, angles, params, rel_diff, twists};
use proptest::prelude::*;

/// Configurations with condition numbers up to this are "away from the
/// singularity"; the agreement bound below is scaled by the condition number.
const WELL_CONDITIONED: f64 = 1e4;

proptest! {
    #![proptest_config(common::config("noc"))]

    /// GᵀMG (Eq. 26) equals [G_a^*]ᵀ[I_uu][G_a^*] (Eq. 53).
    #[test]
    fn noc_inertia_equals_eq53(p in params(), phi in angles()) {
        prop_assume!(actuator_condition(&p, &phi) < WELL_CONDITIONED);
        let noc = NocModel::new(&p, &phi).unwrap();
        let eq53 = joint_space::joint_space_inertia(&p, &phi, WheelDynamics::Included).unwrap();
        prop_assert!(rel_diff(noc.inertia().as_slice(), eq53.as_slice(), 1e-9) < CLOSED_FORM_REL_TOL * noc.jp_condition,
            "{} vs {}", noc.inertia(), eq53);
    }

    /// τ = GᵀMG φ̈_a + Gᵀ(MĠ + WMG)φ̇_a (Eqs. 26–27) equals the Lagrangian
    /// model's actuator torques.
    #[test]
    fn noc_torque_equals_lagrangian(p in params(), phi in angles(), rates in twists(), acc in twists()) {
        prop_assume!(actuator_condition(&p, &phi) < WELL_CONDITIONED);
        let rates = rates * 10.0;
        let noc = NocModel::new(&p, &phi).unwrap();
        let lagr = formulation::actuator_torque(Formulation::Lagrangian, &p, &phi, &rates, &acc, WheelDynamics::Included).unwrap();
        let got = noc.torque(&rates, &acc);
        prop_assert!(rel_diff(got.as_slice(), lagr.as_slice(), 1e-3) < CLOSED_FORM_REL_TOL * noc.jp_condition,
            "{got:?} vs {lagr:?}");
    }

    /// J_p (Eq. 23) is singular exactly where the actuator Jacobian is: both
    /// condition numbers blow up together at the closed-form singular φ3.
    #[test]
    fn jp_is_singular_where_actuators_are(p in params(), phi1 in -3.1..3.1f64, phi2 in -3.1..3.1f64) {
        let SingularPhi3::At(roots) = actuator_singular_phi3(&p, phi1, phi2) else { return Ok(()) };
        for phi3 in roots {
            let near = [phi1, phi2, phi3 + 1e-6];
            prop_assert!(jp_condition(&p, &near) > 1e4, "J_p cond {}", jp_condition(&p, &near));
            prop_assert!(actuator_condition(&p, &near) > 1e4);
            let far = [phi1, phi2, phi3 + 0.5];
            if actuator_condition(&p, &far) < 1e3 {
                prop_assert!(jp_condition(&p, &far) < 1e6);
            }
        }
    }
}

/// At (0°, 0°, 0°) (the paper's Fig. 8) J_p is exactly singular: the
/// orthogonal complement refuses, while [I_uu] and the impulse are fine.
#[test]
fn noc_refuses_the_fig8_configuration() {
    let p = RobotParams::default();
    let err = NocModel::new(&p, &[0.0; 3]).unwrap_err();
    assert!(matches!(err, ModelError::Singular { .. }), "{err}");
    assert!(err.to_string().contains("J_p"), "{err}");
    let i = operational_inertia(&p, &[0.0; 3], WheelDynamics::Included);
    assert!(i.iter().all(|x| x.is_finite()) && i.determinant() > 0.0);
}

/// Walking towards a singular φ3, the joint-space inertia of the orthogonal
/// complement grows like 1/ε² (it maps actuator rates that the
/// configuration can barely produce), while [I_uu] barely changes.
#[test]
fn joint_space_inertia_blows_up_operational_does_not() {
    let p = RobotParams::default();
    let (phi1, phi2) = (0.7, -1.1);
    let SingularPhi3::At(roots) = actuator_singular_phi3(&p, phi1, phi2) else {
        panic!("expected isolated singular φ3");
    };
    let at = |eps: f64| [phi1, phi2, roots[0] + eps];
    let noc_norm = |eps: f64| NocModel::new(&p, &at(eps)).unwrap().inertia().norm();
    let (n1, n2) = (noc_norm(1e-2), noc_norm(1e-3));
    // one decade closer, two decades larger (1/ε²), within 10 %
    assert!((n2 / n1 / 100.0 - 1.0).abs() < 0.1, "{n1} -> {n2}");
    let op = |eps: f64| operational_inertia(&p, &at(eps), WheelDynamics::Included).norm();
    assert!((op(1e-3) / op(1e-2) - 1.0).abs() < 1e-3);
    assert!(NocModel::new(&p, &at(0.0)).is_err());
}
