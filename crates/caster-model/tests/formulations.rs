//! The paper's operational-space model and the independent constrained
//! Lagrangian model describe the same robot: the same joint rates, the same
//! kinetic energy, the same inertia at C and the same forces — once the
//! rolling terms the paper drops (errata E3) are restored. As printed, the
//! paper's force misses exactly those terms, which vanish when p = 0.

mod common;

use caster_model::bodies::kinetic_energy_of_bodies;
use caster_model::kinematics::{CHAINS, chain_jacobian_inverse};
use caster_model::lagrangian::LagrangianModel;
use caster_model::operational::{
    chain_inertia, chain_power_array, operational_force, operational_inertia, platform_inertia,
};
use caster_model::{ChainPower, Formulation, RobotParams, WheelDynamics, formulation};
use common::{CLOSED_FORM_REL_TOL, angles, params, rel_diff, twists};
use nalgebra::{Matrix3, Vector3};
use proptest::prelude::*;

fn lagrangian(
    p: &RobotParams,
    phi: &[f64; 3],
    wheels: WheelDynamics,
) -> (LagrangianModel, caster_model::lagrangian::Coords) {
    (
        LagrangianModel::new(p, wheels),
        LagrangianModel::coordinates(phi, [0.0; 3]),
    )
}

proptest! {
    #![proptest_config(common::config("formulations"))]

    /// Eqs. (13)–(15) give the joint rates the rolling constraints give.
    #[test]
    fn joint_rates_agree(p in params(), phi in angles(), u in twists()) {
        let paper = formulation::chain_rates(Formulation::Paper, &p, &phi, &u).unwrap();
        let lagr = formulation::chain_rates(Formulation::Lagrangian, &p, &phi, &u).unwrap();
        for i in 0..CHAINS {
            prop_assert!(rel_diff(paper[i].as_slice(), lagr[i].as_slice(), 1.0) < CLOSED_FORM_REL_TOL);
        }
    }

    /// Eq. (45) equals SᵀMS of the constrained Lagrangian, with and without wheels.
    #[test]
    fn operational_inertia_agrees(p in params(), phi in angles()) {
        for wheels in [WheelDynamics::Included, WheelDynamics::Ignored] {
            let paper = operational_inertia(&p, &phi, wheels);
            let (model, q) = lagrangian(&p, &phi, wheels);
            let lagr = model.operational_inertia(&q).unwrap();
            prop_assert!(rel_diff(paper.as_slice(), lagr.as_slice(), 1.0) < CLOSED_FORM_REL_TOL,
                "{wheels:?}: {paper} vs {lagr}");
        }
    }

    /// ½ uᵀ[I_uu]u = Σ over the seven bodies of Eq. (28) = ½ q̇ᵀMq̇.
    #[test]
    fn kinetic_energy_agrees(p in params(), phi in angles(), u in twists()) {
        let from_inertia = 0.5 * u.dot(&(operational_inertia(&p, &phi, WheelDynamics::Included) * u));
        let from_bodies = kinetic_energy_of_bodies(&p, &phi, &u);
        let (model, q) = lagrangian(&p, &phi, WheelDynamics::Included);
        let from_lagrangian = model.kinetic_energy(&q, &model.rates_for_twist(&q, &u).unwrap());
        prop_assert!(rel_diff(&[from_inertia], &[from_bodies], 1e-12) < CLOSED_FORM_REL_TOL);
        prop_assert!(rel_diff(&[from_inertia], &[from_lagrangian], 1e-12) < CLOSED_FORM_REL_TOL);
    }

    /// The effective inertia is a property of the configuration in the body
    /// frame: it does not depend on where the robot is or which way it faces.
    #[test]
    fn lagrangian_inertia_is_frame_invariant(p in params(), phi in angles(), x in -5.0..5.0f64, y in -5.0..5.0f64, beta in -3.2..3.2f64) {
        let model = LagrangianModel::new(&p, WheelDynamics::Included);
        let at_origin = model.operational_inertia(&LagrangianModel::coordinates(&phi, [0.0; 3])).unwrap();
        let moved = model.operational_inertia(&LagrangianModel::coordinates(&phi, [x, y, beta])).unwrap();
        prop_assert!(rel_diff(at_origin.as_slice(), moved.as_slice(), 1.0) < CLOSED_FORM_REL_TOL);
    }

    /// Eq. (44) with the rolling terms restored equals the Lagrangian force.
    #[test]
    fn corrected_operational_force_agrees(p in params(), phi in angles(), u in twists(), udot in twists()) {
        for wheels in [WheelDynamics::Included, WheelDynamics::Ignored] {
            let paper = operational_force(&p, &phi, &u, &udot, wheels, ChainPower::Corrected);
            let (model, q) = lagrangian(&p, &phi, wheels);
            let lagr = model.operational_force(&q, &u, &udot).unwrap();
            prop_assert!(rel_diff(paper.as_slice(), lagr.as_slice(), 1.0) < CLOSED_FORM_REL_TOL,
                "{wheels:?}: {paper:?} vs {lagr:?}");
        }
    }

    /// As printed ([P_φφφ] = 0), Eq. (44) misses exactly Σ_i [G_u^φ]ᵀ c_i with
    /// c_i = (−m₂ p r η̇θ̇, m₂ p r η̇², 0): the difference to the Lagrangian force
    /// is that term and nothing else.
    #[test]
    fn printed_operational_force_misses_only_the_rolling_terms(p in params(), phi in angles(), u in twists(), udot in twists()) {
        let printed = operational_force(&p, &phi, &u, &udot, WheelDynamics::Included, ChainPower::AsPrinted);
        let (model, q) = lagrangian(&p, &phi, WheelDynamics::Included);
        let lagr = model.operational_force(&q, &u, &udot).unwrap();
        let k = p.link_mass_kg * p.p_m * p.r_m;
        let mut missing = Vector3::zeros();
        for i in 0..CHAINS {
            let g = chain_jacobian_inverse(&p, i, phi[i]);
            let rates = g * u;
            let c = Vector3::new(-k * rates[0] * rates[1], k * rates[0] * rates[0], 0.0);
            missing += g.transpose() * c;
        }
        let scale = lagr.amax().max(printed.amax()).max(1.0);
        prop_assert!(((lagr - printed) - missing).amax() < CLOSED_FORM_REL_TOL * scale);
    }

    /// With the link's centre of mass on the wheel axis (p = 0) the printed
    /// equations are exact.
    #[test]
    fn printed_force_is_exact_when_p_is_zero(p in params(), phi in angles(), u in twists(), udot in twists()) {
        let p = RobotParams { p_m: 0.0, ..p };
        let printed = operational_force(&p, &phi, &u, &udot, WheelDynamics::Included, ChainPower::AsPrinted);
        let (model, q) = lagrangian(&p, &phi, WheelDynamics::Included);
        let lagr = model.operational_force(&q, &u, &udot).unwrap();
        prop_assert!(rel_diff(printed.as_slice(), lagr.as_slice(), 1.0) < CLOSED_FORM_REL_TOL);
    }

    /// Without wheel dynamics the force is the platform's body-frame
    /// Newton–Euler equation: m(v̇ + ω × v), I ω̇.
    #[test]
    fn incomplete_force_is_platform_newton_euler(p in params(), phi in angles(), u in twists(), udot in twists()) {
        let m = p.platform_mass_kg;
        let expected = Vector3::new(m * (udot.x - u.z * u.y), m * (udot.y + u.z * u.x), p.platform_inertia_vertical_kg_m2() * udot.z);
        for f in [Formulation::Paper, Formulation::Lagrangian] {
            let got = formulation::operational_force(f, &p, &phi, &u, &udot, WheelDynamics::Ignored).unwrap();
            prop_assert!(rel_diff(got.as_slice(), expected.as_slice(), 1.0) < CLOSED_FORM_REL_TOL);
        }
    }

    /// Joint-space torques (Eq. 52, from Eqs. 53–54) equal the Lagrangian
    /// model's actuator torques, away from the actuator singularity.
    #[test]
    fn joint_space_torque_agrees(p in params(), phi in angles(), rates in twists(), acc in twists()) {
        prop_assume!(caster_model::kinematics::actuator_condition(&p, &phi) < 1e4);
        let rates = rates * 10.0; // wheel rates of tens of rad/s
        let paper = formulation::actuator_torque(Formulation::Paper, &p, &phi, &rates, &acc, WheelDynamics::Included).unwrap();
        let lagr = formulation::actuator_torque(Formulation::Lagrangian, &p, &phi, &rates, &acc, WheelDynamics::Included).unwrap();
        // Eq. (51) route: the same torques from T_u
        let ak = caster_model::kinematics::actuator_kinematics(&p, &phi).unwrap();
        let u = ak.jacobian_inverse * rates;
        let udot = ak.jacobian_inverse * (acc - ak.hessian.quadratic(&u));
        let via_tu = caster_model::joint_space::actuator_torque_for_twist(&p, &phi, &u, &udot, WheelDynamics::Included, ChainPower::Corrected).unwrap();
        prop_assert!(rel_diff(paper.as_slice(), lagr.as_slice(), 1e-3) < CLOSED_FORM_REL_TOL * ak.condition,
            "{paper:?} vs {lagr:?}");
        prop_assert!(rel_diff(paper.as_slice(), via_tu.as_slice(), 1e-3) < CLOSED_FORM_REL_TOL * ak.condition);
    }
}

/// Eq. (40) at Table 1: the printed `3/2 m₁ r²` equals `m₁r² + I_spin` because
/// Table 1's spin inertia is that of a uniform disc.
#[test]
fn chain_inertia_matches_printed_eq40_at_table1() {
    let p = RobotParams::default();
    let i = chain_inertia(&p);
    let (m1, m2, r, pp) = (p.wheel_mass_kg, p.link_mass_kg, p.r_m, p.p_m);
    let printed_theta = 1.5 * m1 * r * r + m2 * r * r;
    assert!((i[(1, 1)] - printed_theta).abs() < 1e-18);
    let printed_eta = m2 * pp * pp + p.wheel_inertia_kg_m2[2] + p.link_inertia_kg_m2[2];
    assert_eq!(i[(0, 0)], printed_eta);
    assert_eq!(i[(2, 2)], 0.0);
    assert_eq!(chain_power_array(&p, ChainPower::AsPrinted).max_abs(), 0.0);
}

/// Section 5's incomplete model: `diag(5, 5, 0.025)` for any configuration.
#[test]
fn incomplete_inertia_is_sections5_matrix() {
    let p = RobotParams::default();
    let expected = Matrix3::from_diagonal(&Vector3::new(5.0, 5.0, 0.025));
    for cfg in caster_model::PAPER_CONFIGURATIONS_DEG {
        let got = operational_inertia(&p, &caster_model::deg_to_rad(&cfg), WheelDynamics::Ignored);
        assert!((got - expected).amax() < 1e-15, "{got}");
        assert_eq!(got, platform_inertia(&p));
    }
}

/// What `caster validate` runs first: every cross-check at Table 1 over the
/// paper's configurations and the 30° grid agrees within its tolerance, and
/// counts every case it compared.
#[test]
fn every_cross_check_passes_at_table_1() {
    use caster_model::crosscheck::{AGREEMENT_REL_TOL, configurations, model_checks};
    let checks = model_checks(&caster_model::RobotParams::default()).unwrap();
    assert_eq!(checks.len(), 7);
    let configs = configurations().len();
    for c in &checks {
        assert!(
            c.passed,
            "{}: {} > {}",
            c.name, c.worst_rel_diff, AGREEMENT_REL_TOL
        );
        assert!(c.cases > 0 && c.worst_rel_diff.is_finite(), "{}", c.name);
    }
    // inertia with and without wheels: one case per configuration
    assert_eq!(checks[0].cases, configs);
    assert_eq!(checks[1].cases, configs);
}
