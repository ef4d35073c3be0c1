//! dimforge/rapier issue 656 on a non-root link: the example
//! `offcentre_link` (a root and a link on a revolute joint, the link hit
//! off-centre by a plastic wall) checked against its exact impact and
//! against the angular momentum about the contact point, which the impact
//! cannot change (`docs/upstream/rapier-issue-656.md`).

#[path = "../examples/offcentre_link.rs"]
mod example;

use example::{
    Formulation, MASS_KG, SPEED_M_PER_S, angular_momentum_about, before, contact_point_m, exact,
    run,
};

/// The exact model's own checks are round-off: a dense 8×8 solve.
const EXACT_SELF_TOL: f64 = 1e-12;
/// A multibody's impulse against the exact one, relative. What the window
/// adds after the impact (the chain's swing pressing the ball on for ten
/// 0.1 ms steps) is 3e-5, measured; issue 656's missing angular-momentum
/// change would be tens of percent.
const MULTIBODY_IMPULSE_REL_TOL: f64 = 2e-4;
/// The impulse joint's, relative: its joint is soft (Rapier's default
/// joint softness; −0.19 %, measured), so it gets the scenes' worst-case
/// impulse tolerance.
const IMPULSE_JOINT_IMPULSE_REL_TOL: f64 = 5e-3;
/// The change of angular momentum about the contact point, relative to the
/// angular momentum before: the contact point slides along the wall while
/// the window lasts (1.4e-4, measured).
const ANGULAR_MOMENTUM_REL_TOL: f64 = 1e-3;
/// The link's spin after the impact against the exact one, relative
/// (multibody 2e-5, impulse joint 1.8e-3, measured).
const SPIN_REL_TOL: f64 = 1e-2;

/// The exact impact stops the contact point, keeps the joint together and
/// leaves the angular momentum about the contact point as it was.
#[test]
fn the_exact_impact_conserves_angular_momentum_about_the_contact() {
    let e = exact();
    let p = contact_point_m();
    let [a, b] = e.after;
    // The ball's point on the wall: v_B + ω_B × (p − c_B), along x.
    let arm_y = p[1] - e.centres_m[1][1];
    assert!(
        (b[0] - b[2] * arm_y).abs() < EXACT_SELF_TOL,
        "contact still moving: {e:?}"
    );
    let l0 = angular_momentum_about(p, &e.centres_m, &before());
    let l1 = angular_momentum_about(p, &e.centres_m, &e.after);
    assert!((l1 - l0).abs() < EXACT_SELF_TOL * l0.abs(), "{l0} → {l1}");
    // Linear momentum changes by the impulse alone, along −x.
    let px = |t: &[[f64; 3]; 2]| MASS_KG[0] * t[0][0] + MASS_KG[1] * t[1][0];
    assert!((px(&before()) - px(&e.after) - e.impulse_n_s).abs() < EXACT_SELF_TOL);
    // A plastic hit takes at most the whole chain's momentum.
    let total_kg: f64 = MASS_KG.iter().sum();
    assert!(e.impulse_n_s > 0.0 && e.impulse_n_s < total_kg * SPEED_M_PER_S);
    // The hit is off-centre: both bodies turn.
    assert!(a[2].abs() > 0.1 && b[2].abs() > 0.1, "{e:?}");
}

/// Every formulation, the multibody hit on a non-root link included, takes
/// the exact impulse and leaves the angular momentum about the contact
/// point unchanged: issue 656 does not reproduce on Rapier 0.36.1.
#[test]
fn rapier_takes_the_angular_momentum_change_of_an_off_centre_hit_on_any_link() {
    let e = exact();
    let p = contact_point_m();
    let l0 = angular_momentum_about(p, &e.centres_m, &before());
    for f in Formulation::ALL {
        let got = run(f);
        let impulse_rel = got.impulse_n_s / e.impulse_n_s - 1.0;
        let tol = if f == Formulation::ImpulseJoint {
            IMPULSE_JOINT_IMPULSE_REL_TOL
        } else {
            MULTIBODY_IMPULSE_REL_TOL
        };
        assert!(
            impulse_rel.abs() < tol,
            "{}: impulse {} vs exact {} ({:+.3} %)",
            f.name(),
            got.impulse_n_s,
            e.impulse_n_s,
            100.0 * impulse_rel
        );
        let dl = angular_momentum_about(p, &got.centres_m, &got.after) - l0;
        assert!(
            dl.abs() < ANGULAR_MOMENTUM_REL_TOL * l0.abs(),
            "{}: angular momentum about the contact changed by {dl:+.3e} of {l0:.4}",
            f.name()
        );
        let spin_rel = got.after[1][2] / e.after[1][2] - 1.0;
        assert!(
            spin_rel.abs() < SPIN_REL_TOL,
            "{}: link spin {} vs exact {}",
            f.name(),
            got.after[1][2],
            e.after[1][2]
        );
    }
}
