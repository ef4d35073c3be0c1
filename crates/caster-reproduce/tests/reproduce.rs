//! Section 5's inputs are right: Eq. (63) turns the robot once in 60 s from
//! rest to rest; the circle's steering angles keep the configuration constant
//! (φ̇ = 0 along the whole motion); the paper's formulation with errata E3
//! restored gives the Lagrangian forces along the circle; the impulse of the
//! "turning" configuration (240°, 120°, 0°) is the same in every direction,
//! as the paper says of Fig. 10.

use caster_model::kinematics::chain_rates;
use caster_model::{RobotParams, WallContact, WheelDynamics};
use caster_reproduce::{CIRCLE_DURATION_S, beta, circle, circle_motion, forces};
use nalgebra::{Vector2, Vector3};

#[test]
fn eq63_turns_once_from_rest_to_rest() {
    let [b0, w0, _] = beta(0.0);
    let [b1, w1, _] = beta(CIRCLE_DURATION_S);
    assert_eq!((b0, w0), (0.0, 0.0));
    assert!(
        (b1 - std::f64::consts::TAU).abs() < 1e-12 && w1.abs() < 1e-12,
        "{b1} {w1}"
    );
    // rates are the derivatives (central differences, h = 1e-4 s)
    for t in [7.0, 30.0, 51.0] {
        let h = 1e-4;
        let [_, w, a] = beta(t);
        assert!(((beta(t + h)[0] - beta(t - h)[0]) / (2.0 * h) - w).abs() < 1e-9);
        assert!(((beta(t + h)[1] - beta(t - h)[1]) / (2.0 * h) - a).abs() < 1e-9);
    }
}

#[test]
fn circle_configuration_is_constant_along_the_path() {
    let p = RobotParams::default();
    let c = circle(&p, 1.0).unwrap();
    let phi = c.steering_deg.map(f64::to_radians);
    for t in [1.0, 20.0, 45.0] {
        let (u, _) = circle_motion(1.0, t);
        for r in chain_rates(&p, &phi, &u) {
            assert!(r[2].abs() < 1e-12 * (1.0 + r.amax()), "φ̇ = {}", r[2]);
        }
    }
    assert_eq!(
        c.inertia_incomplete,
        [[5.0, 0.0, 0.0], [0.0, 5.0, 0.0], [0.0, 0.0, 0.025]]
    );
}

#[test]
fn corrected_paper_forces_equal_the_lagrangian_along_the_circle() {
    let rows = forces(&RobotParams::default(), 1.0, 1.0).unwrap();
    for r in &rows {
        for k in 0..3 {
            assert!(
                (r.forces[1][k] - r.forces[2][k]).abs() < 1e-12,
                "t = {}: {:?}",
                r.t_s,
                r.forces
            );
        }
    }
    // and the printed chain dynamics (errata E3) is visibly off mid-circle
    let mid = &rows[30];
    assert!(
        (mid.forces[0][0] - mid.forces[2][0]).abs() > 1e-3,
        "{:?}",
        mid.forces
    );
}

#[test]
fn the_turning_configuration_has_a_round_impulse_geometry() {
    let p = RobotParams::default();
    let phi = caster_model::deg_to_rad(&[240.0, 120.0, 0.0]);
    let impulses: Vec<f64> = (0..24)
        .map(|k| {
            let a = f64::from(k * 15).to_radians();
            let n = Vector2::new(-a.cos(), -a.sin());
            let c = WallContact {
                contact_in_body: -n * 0.15,
                normal_in_body: n,
                restitution: 0.8,
            };
            caster_model::impulse::impulse(
                &p,
                &phi,
                &Vector3::new(a.cos(), a.sin(), 0.0),
                &c,
                WheelDynamics::Included,
            )
            .unwrap()
            .impulse_n_s
        })
        .collect();
    let (lo, hi) = impulses
        .iter()
        .fold((f64::INFINITY, 0.0f64), |(l, h), &j| (l.min(j), h.max(j)));
    // The translational block is isotropic (6.4125·1); a small coupling to the
    // yaw (I_xω ≈ −6e-5 kg·m) leaves a variation of ~1e-8 relative. Any real
    // anisotropy (Figs. 8, 9, 11: 14–36 %) is orders of magnitude above 1e-6.
    assert!(hi / lo - 1.0 < 1e-6, "{lo}..{hi}");
}

/// The singularity figure shows `cond J_p` at the φ2 its title names: its
/// data equal the scan's rows at φ2 = 45° on a grid that holds 45° (15°),
/// and on the default 10° grid, which does not, they are computed at 45°
/// exactly (stop 10's figure took the 40° rows and called them 45°).
#[test]
fn the_singularity_figure_is_the_scan_at_the_phi2_its_title_names() {
    use caster_reproduce::{SLICE_PHI2_DEG, singularity_scan, singularity_slice};
    let params = RobotParams::default();
    assert_eq!(SLICE_PHI2_DEG, 45.0);
    let step = 15;
    let scan = singularity_scan(&params, step);
    let slice = singularity_slice(&params, step, SLICE_PHI2_DEG);
    let n = 360 / step as usize;
    assert_eq!((slice.len(), slice[0].len()), (n, n));
    for (i, row) in slice.iter().enumerate() {
        for (k, v) in row.iter().enumerate() {
            let s = scan
                .iter()
                .find(|s| s.phi_deg == [(i * 15) as f64, 45.0, (k * 15) as f64])
                .unwrap();
            assert_eq!(
                *v,
                s.jp_condition.log10().min(16.0),
                "φ1 {}, φ3 {}",
                i * 15,
                k * 15
            );
        }
    }
    let at_10 = singularity_slice(&params, 10, SLICE_PHI2_DEG);
    let scan_10 = singularity_scan(&params, 10);
    let at_40: Vec<f64> = scan_10
        .iter()
        .filter(|s| s.phi_deg[1] == 40.0)
        .map(|s| s.jp_condition.log10().min(16.0))
        .collect();
    let flat: Vec<f64> = at_10.iter().flatten().copied().collect();
    assert_eq!(flat.len(), at_40.len());
    assert_ne!(flat, at_40, "the 10° figure must not be the φ2 = 40° slice");
    let direct =
        caster_model::noc::jp_condition(&params, &caster_model::deg_to_rad(&[30.0, 45.0, 70.0]));
    assert_eq!(at_10[3][7], direct.log10().min(16.0));
}
