//! Chain kinematics (Eqs. 10–21): the inverse Jacobians invert the Jacobians,
//! the wheel heading and steering rates add up to the platform's yaw rate, and
//! the Hessians are the derivatives they claim to be.

mod common;

use caster_model::RobotParams;
use caster_model::kinematics::{
    self, CHAINS, SingularPhi3, actuator_condition, actuator_hessian, actuator_jacobian,
    actuator_kinematics, actuator_singular_phi3, chain_hessian, chain_inverse_hessian,
    chain_jacobian, chain_jacobian_inverse, chain_jacobian_inverse_as_printed,
    chain_jacobian_inverse_dphi,
};
use common::{CLOSED_FORM_REL_TOL, FD_REL_TOL, FD_STEP, angles, params, rel_diff, twists};
use nalgebra::{Matrix3, Vector3};
use proptest::prelude::*;

proptest! {
    #![proptest_config(common::config("kinematics"))]
    /// Eqs. (13)–(15) are the matrix inverses of Eqs. (10)–(12).
    #[test]
    fn inverse_jacobian_inverts_jacobian(p in params(), phi in angles()) {
        for i in 0..CHAINS {
            let j = chain_jacobian(&p, i, phi[i]);
            let g = chain_jacobian_inverse(&p, i, phi[i]);
            let numeric = j.try_inverse().expect("det = d·r > 0");
            prop_assert!(rel_diff(g.as_slice(), numeric.as_slice(), 1.0) < CLOSED_FORM_REL_TOL);
            prop_assert!(rel_diff((g * j).as_slice(), Matrix3::identity().as_slice(), 1.0) < CLOSED_FORM_REL_TOL);
        }
    }

    /// Eqs. (7)–(9): η̇_i + φ̇_i = ω for every chain and every twist.
    #[test]
    fn heading_and_steering_rates_add_to_yaw_rate(p in params(), phi in angles(), u in twists()) {
        for rates in kinematics::chain_rates(&p, &phi, &u) {
            prop_assert!((rates[0] + rates[2] - u.z).abs() < CLOSED_FORM_REL_TOL * (1.0 + rates.amax()));
        }
    }

    /// Eq. (16): the Hessian is the φ-derivative of the Jacobian (central differences).
    #[test]
    fn hessian_is_jacobian_derivative(p in params(), phi in angles()) {
        for i in 0..CHAINS {
            let fd = (chain_jacobian(&p, i, phi[i] + FD_STEP) - chain_jacobian(&p, i, phi[i] - FD_STEP)) / (2.0 * FD_STEP);
            let h = chain_hessian(&p, i, phi[i]);
            for m in 0..3 {
                let col: Vec<f64> = (0..3).map(|j| h.planes[m][(j, 2)]).collect();
                let fd_row: Vec<f64> = (0..3).map(|j| fd[(m, j)]).collect();
                prop_assert!(rel_diff(&col, &fd_row, 1.0) < FD_REL_TOL);
                // the Jacobian depends on the steering angle only
                for j in 0..3 { for k in 0..2 { prop_assert_eq!(h.planes[m][(j, k)], 0.0); } }
            }
            let dg = chain_jacobian_inverse_dphi(&p, i, phi[i]);
            let fd_g = (chain_jacobian_inverse(&p, i, phi[i] + FD_STEP) - chain_jacobian_inverse(&p, i, phi[i] - FD_STEP)) / (2.0 * FD_STEP);
            prop_assert!(rel_diff(dg.as_slice(), fd_g.as_slice(), 1.0) < FD_REL_TOL);
        }
    }

    /// Eq. (17): φ̈ = [G_u^φ] u̇ + uᵀ[H_uu^φ]u equals d/dt of φ̇ = G(φ(t)) u(t),
    /// differentiated numerically along the motion.
    #[test]
    fn inverse_hessian_gives_joint_accelerations(p in params(), phi in angles(), u in twists(), udot in twists()) {
        for i in 0..CHAINS {
            let rates = chain_jacobian_inverse(&p, i, phi[i]) * u;
            let along = |t: f64| chain_jacobian_inverse(&p, i, phi[i] + rates[2] * t) * (u + udot * t);
            // step in time so that the steering angle moves by at most FD_STEP
            let dt = FD_STEP / rates[2].abs().max(1.0);
            let fd = (along(dt) - along(-dt)) / (2.0 * dt);
            let h = chain_inverse_hessian(&p, i, phi[i]);
            let analytic = chain_jacobian_inverse(&p, i, phi[i]) * udot + h.quadratic(&u);
            prop_assert!(rel_diff(analytic.as_slice(), fd.as_slice(), 1.0) < FD_REL_TOL,
                "chain {i}: {analytic:?} vs {fd:?}");
            // and the forward relation u̇ = J φ̈ + φ̇ᵀ H φ̇ closes the loop
            let back = chain_jacobian(&p, i, phi[i]) * analytic + chain_hessian(&p, i, phi[i]).quadratic(&rates);
            prop_assert!(rel_diff(back.as_slice(), udot.as_slice(), 1.0) < CLOSED_FORM_REL_TOL * 1e2);
        }
    }

    /// Eqs. (18)–(21): the actuator rows and planes are those of θ1, θ2, φ3.
    #[test]
    fn actuator_kinematics_pick_theta1_theta2_phi3(p in params(), phi in angles(), u in twists(), udot in twists()) {
        let ga = actuator_jacobian(&p, &phi);
        let rates = kinematics::chain_rates(&p, &phi, &u);
        let expected = Vector3::new(rates[0][1], rates[1][1], rates[2][2]);
        prop_assert!(rel_diff((ga * u).as_slice(), expected.as_slice(), 1.0) < CLOSED_FORM_REL_TOL);
        let acc: Vec<Vector3<f64>> = (0..CHAINS)
            .map(|i| chain_jacobian_inverse(&p, i, phi[i]) * udot + chain_inverse_hessian(&p, i, phi[i]).quadratic(&u))
            .collect();
        let expected_acc = Vector3::new(acc[0][1], acc[1][1], acc[2][2]);
        let eq19 = ga * udot + actuator_hessian(&p, &phi).quadratic(&u);
        prop_assert!(rel_diff(eq19.as_slice(), expected_acc.as_slice(), 1.0) < CLOSED_FORM_REL_TOL);
    }

    /// The closed-form singular φ3 make [G_u^a] singular, and the checked
    /// constructor refuses them.
    #[test]
    fn singular_phi3_are_roots_of_the_actuator_determinant(p in params(), phi1 in -3.1..3.1f64, phi2 in -3.1..3.1f64) {
        let SingularPhi3::At(roots) = actuator_singular_phi3(&p, phi1, phi2) else { return Ok(()) };
        for phi3 in roots {
            let phi = [phi1, phi2, phi3];
            let ga = actuator_jacobian(&p, &phi);
            let scale = ga.row(0).norm() * ga.row(1).norm() * ga.row(2).norm();
            prop_assert!(ga.determinant().abs() < 1e-12 * scale, "det {} scale {}", ga.determinant(), scale);
            prop_assert!(actuator_kinematics(&p, &phi).is_err());
        }
    }
}

/// Eq. (14) as printed is not the inverse of Eq. (11): its first row carries
/// `+ (l/2) r cos φ2` where the inverse has `−`; Eqs. (13) and (15) are right (errata E1).
#[test]
fn printed_eq14_is_not_an_inverse_but_eqs13_and_15_are() {
    let p = RobotParams::default();
    let phi = 0.3_f64;
    for i in 0..CHAINS {
        let printed = chain_jacobian_inverse_as_printed(&p, i, phi);
        let err = (printed * chain_jacobian(&p, i, phi) - Matrix3::identity()).amax();
        if i == 1 {
            // The defect is l·cos φ2 / d in the (η̇, ω) entry: order 1, not rounding.
            let expected = p.l_m * phi.cos() / p.d_m;
            assert!(
                (err - expected).abs() < 1e-12 * expected,
                "error {err}, expected {expected}"
            );
        } else {
            assert!(err < 1e-14, "chain {i}: {err}");
        }
    }
}

/// At the paper's own Fig. 8 configuration (0°, 0°, 0°) wheels 1 and 2 roll
/// side by side along x, so θ̇1 = θ̇2 for every twist: the actuator set
/// (θ1, θ2, φ3) is singular there (rows 1 and 2 of [G_u^a] coincide).
#[test]
fn all_zero_steering_is_an_actuator_singularity() {
    let p = RobotParams::default();
    let ga = actuator_jacobian(&p, &[0.0; 3]);
    assert_eq!(ga.row(0), ga.row(1));
    assert!(actuator_condition(&p, &[0.0; 3]).is_infinite());
    let err = actuator_kinematics(&p, &[0.0; 3]).expect_err("must be singular");
    assert!(err.to_string().contains("actuator Jacobian"), "{err}");
    assert_eq!(
        actuator_singular_phi3(&p, 0.0, 0.0),
        SingularPhi3::Always,
        "φ1 = φ2 = 0 is singular for every φ3"
    );
}

/// Approaching a singular φ3, the condition number grows like 1/distance.
#[test]
fn condition_number_grows_near_the_singularity() {
    let p = RobotParams::default();
    let (phi1, phi2) = (0.7, -1.1);
    let SingularPhi3::At(roots) = actuator_singular_phi3(&p, phi1, phi2) else {
        panic!("expected isolated singular φ3 at φ1 = 0.7, φ2 = -1.1");
    };
    let c = |eps: f64| actuator_condition(&p, &[phi1, phi2, roots[0] + eps]);
    let (c1, c2) = (c(1e-3), c(1e-5));
    // condition ∝ 1/eps: two decades closer, two decades worse (within 5 %)
    assert!((c2 / c1 / 100.0 - 1.0).abs() < 0.05, "{c1} -> {c2}");
}

proptest! {
    #![proptest_config(common::config("kinematics_steady"))]

    /// The steady-turn steering angles give φ̇ = 0 on every chain for the
    /// rotation about the chosen centre, and the chosen sense.
    #[test]
    fn steady_turn_steering_keeps_phi_constant(p in params(), px in -2.0..2.0f64, py in -2.0..2.0f64, w in -3.0..3.0f64, trailing in proptest::bool::ANY) {
        prop_assume!(w.abs() > 1e-3);
        let sense = if trailing { kinematics::CasterSense::Trailing } else { kinematics::CasterSense::Leading };
        let Ok(phi) = kinematics::steering_for_rotation_about(&p, [px, py], w, sense) else {
            // only refused when the centre is within d of an axis
            let near_an_axis = (0..CHAINS).any(|i| {
                let [ax, ay] = p.steering_axis_in_body(i);
                (ax - px).hypot(ay - py) < p.d_m
            });
            prop_assert!(near_an_axis);
            return Ok(());
        };
        let u = Vector3::new(w * py, -w * px, w); // ω k × (C − P)
        for (i, r) in kinematics::chain_rates(&p, &phi, &u).iter().enumerate() {
            prop_assert!(r[2].abs() < CLOSED_FORM_REL_TOL * (1.0 + r.amax()), "chain {i}: φ̇ = {}", r[2]);
            // sense: e · v_A < 0 for trailing
            let [ax, ay] = p.steering_axis_in_body(i);
            let (s, c) = phi[i].sin_cos();
            let e_dot_va = c * (-w * (ay - py)) - s * (w * (ax - px));
            prop_assert_eq!(e_dot_va < 0.0, trailing, "chain {} sense", i);
        }
    }

    /// Straight-line steering rolls every wheel along the motion with φ̇ = 0.
    #[test]
    fn straight_line_steering_keeps_phi_constant(dir in -3.2..3.2f64, speed in 0.1..2.0f64) {
        let p = RobotParams::default();
        let phi = kinematics::steering_for_translation(dir, kinematics::CasterSense::Trailing);
        let u = Vector3::new(speed * dir.cos(), speed * dir.sin(), 0.0);
        for r in kinematics::chain_rates(&p, &phi, &u) {
            prop_assert!(r[2].abs() < 1e-12 && r[0].abs() < 1e-12);
            prop_assert!((r[1] + speed / p.r_m).abs() < 1e-9, "trailing wheels roll backwards along e: θ̇ = {}", r[1]);
        }
    }
}
