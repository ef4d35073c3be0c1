//! The spatial impact model against what it must reduce to and the laws it
//! must keep: the held-level planar impulse (Eq. 62 and the Lagrangian),
//! the wheels-sliding mass at μ = 0, rolling held at μ → ∞, momentum
//! balance, no energy gained, the friction cone, and convergence of the
//! Darboux–Keller integration.
#![expect(clippy::unwrap_used)] // tests unwrap: a panic is the failure report

use caster_model::lagrangian::LagrangianModel;
use caster_model::spatial::{
    self, FrictionLaw, Root, SpatialError, SpatialGeometry, SpatialImpact, SpatialModel,
    SpatialWallContact, Velocity, coulomb, relaxed,
};
use caster_model::{
    PAPER_CONFIGURATIONS_DEG, RobotParams, WallContact, WheelDynamics, deg_to_rad, impulse,
};
use nalgebra::{Vector2, Vector3};

/// Held level, rolling held is the planar problem solved another way (a
/// 12×12 KKT system instead of `[I_uu]`): only rounding separates them.
const REDUCTION_REL: f64 = 1e-12;
/// μ = 0 held level: constant rates, so the integration is exact up to
/// rounding accumulated over a few thousand steps.
const FREE_MASS_REL: f64 = 1e-10;
/// μ = 1e6 against rolling held where rolling held has a solution: every
/// wheel sticks or lifts in both, one mode from rolling, so the two are the
/// same linear solve and only rounding separates them (measured 5e-16).
const LARGE_MU_REL: f64 = 1e-12;
/// Where rolling held has no solution, `J(μ)` approaches its limit as
/// `1/μ`: the ratio of the gaps `J(1e6) − J(1e4)` and `J(1e6) − J(100)`
/// is 1/μ's within this (the `1/μ²` term; measured 1.6 %).
const PAINLEVE_ORDER_REL: f64 = 0.1;
/// Momentum balance holds to rounding for any law.
const MOMENTUM_REL: f64 = 1e-10;
/// Halving the step changes the Coulomb impulse by less than this.
const CONVERGENCE_REL: f64 = 1e-6;

/// The approach cases: `(twist, contact point (x, y), normal)`: head-on
/// through `C`, oblique, and off-centre (spinning the robot).
fn cases() -> Vec<(Vector3<f64>, Vector2<f64>, Vector2<f64>)> {
    let s = std::f64::consts::FRAC_1_SQRT_2;
    vec![
        (
            Vector3::new(1.0, 0.0, 0.0),
            Vector2::new(0.3, 0.0),
            Vector2::new(-1.0, 0.0),
        ),
        (
            Vector3::new(0.0, 1.0, 0.0),
            Vector2::new(0.0, 0.3),
            Vector2::new(0.0, -1.0),
        ),
        (
            Vector3::new(s, s, 0.0),
            Vector2::new(0.15, 0.26),
            Vector2::new(-0.5, -0.866_025_403_784_438_6),
        ),
        (
            Vector3::new(0.8, -0.2, 0.5),
            Vector2::new(0.28, 0.1),
            Vector2::new(-1.0, 0.0),
        ),
    ]
}

fn model(phi_deg: &[f64; 3]) -> SpatialModel {
    model_of(&RobotParams::default(), phi_deg)
}

fn model_of(params: &RobotParams, phi_deg: &[f64; 3]) -> SpatialModel {
    SpatialModel::new(params, &SpatialGeometry::of(params), &deg_to_rad(phi_deg)).unwrap()
}

/// Table 1, and with the bumper and the platform's centre of mass moved
/// up and down: none of them may change a held-level impact.
fn robots() -> Vec<RobotParams> {
    let t = RobotParams::default();
    vec![
        t,
        RobotParams {
            bumper_height_m: Some(0.02),
            platform_com_height_m: Some(0.15),
            ..t
        },
        RobotParams {
            bumper_height_m: Some(0.12),
            platform_com_height_m: Some(0.03),
            ..t
        },
    ]
}

fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

fn run(
    m: &SpatialModel,
    twist: &Vector3<f64>,
    point: &Vector2<f64>,
    normal: &Vector2<f64>,
    e: f64,
    root: Root,
    law: FrictionLaw,
) -> SpatialImpact {
    let nu = m.rolling_velocity(twist).unwrap();
    spatial::impact(m, &nu, &contact_at(m, point, normal, e), root, law).unwrap()
}

/// The wall contact at the robot's bumper height (`C`'s for Table 1).
fn contact_at(
    m: &SpatialModel,
    point: &Vector2<f64>,
    normal: &Vector2<f64>,
    e: f64,
) -> SpatialWallContact {
    SpatialWallContact::at_bumper_height(
        m.params(),
        &WallContact {
            contact_in_body: *point,
            normal_in_body: *normal,
            restitution: e,
        },
    )
}

#[test]
fn rolling_energy_is_the_planar_one() {
    let params = RobotParams::default();
    for phi in PAPER_CONFIGURATIONS_DEG {
        let m = model(&phi);
        let u = Vector3::new(0.7, -0.4, 1.3);
        let nu = m.rolling_velocity(&u).unwrap();
        let i_uu = caster_model::operational::operational_inertia(
            &params,
            &deg_to_rad(&phi),
            WheelDynamics::Included,
        );
        let planar = 0.5 * u.dot(&(i_uu * u));
        assert!(
            rel(m.kinetic_energy_j(&nu), planar) < REDUCTION_REL,
            "{phi:?}: ½νᵀMν = {} vs ½uᵀ[I_uu]u = {planar}",
            m.kinetic_energy_j(&nu)
        );
        let wheels = m.wheel_contact_velocities(&nu);
        assert!(wheels.iter().all(|v| v.norm() < 1e-14), "{wheels:?}");
    }
}

#[test]
fn held_level_rolling_reduces_to_eq_62_and_the_lagrangian() {
    for (params, phi) in robots()
        .into_iter()
        .flat_map(|p| PAPER_CONFIGURATIONS_DEG.map(|phi| (p, phi)))
    {
        let m = model_of(&params, &phi);
        let phi_rad = deg_to_rad(&phi);
        let lagrangian = LagrangianModel::new(&params, WheelDynamics::Included);
        let q = LagrangianModel::coordinates(&phi_rad, [0.0; 3]);
        for (u, point, normal) in cases() {
            for e in [0.0, 0.8, 1.0] {
                let s = run(
                    &m,
                    &u,
                    &point,
                    &normal,
                    e,
                    Root::HeldLevel,
                    FrictionLaw::RollingHeld,
                );
                let contact = WallContact {
                    contact_in_body: point,
                    normal_in_body: normal,
                    restitution: e,
                };
                let paper =
                    impulse::impulse(&params, &phi_rad, &u, &contact, WheelDynamics::Included)
                        .unwrap();
                let lag = lagrangian.impulse(&q, &u, &contact).unwrap();
                for (name, j) in [
                    ("Eq. 62", paper.impulse_n_s),
                    ("Lagrangian", lag.impulse_n_s),
                ] {
                    assert!(
                        rel(s.wall_impulse_n_s, j) < REDUCTION_REL,
                        "{phi:?} {u:?} e {e}: spatial {} vs {name} {j}",
                        s.wall_impulse_n_s
                    );
                }
                let dt = (Vector3::from(s.twist_after) - Vector3::from(paper.twist_after)).amax();
                assert!(
                    dt < REDUCTION_REL * u.amax().max(1.0),
                    "{phi:?}: twist off by {dt}"
                );
                assert!(s.roll_pitch_heave_after.iter().all(|x| x.abs() < 1e-12));
                assert_eq!(s.modes, vec!["RRR".to_owned()]);
            }
        }
    }
}

#[test]
fn held_level_coulomb_slides_with_the_two_mass_free_mass() {
    // Held level nothing moves vertically, the ground takes no impulse and
    // so no friction: the wheels slide, whatever μ.
    let params = RobotParams::default();
    let lagrangian = LagrangianModel::new(&params, WheelDynamics::Included);
    for phi in PAPER_CONFIGURATIONS_DEG {
        let m = model(&phi);
        let q = LagrangianModel::coordinates(&deg_to_rad(&phi), [0.0; 3]);
        for (u, point, normal) in cases() {
            let contact = WallContact {
                contact_in_body: point,
                normal_in_body: normal,
                restitution: 0.8,
            };
            let free = lagrangian.free_effective_mass(&q, &contact).unwrap();
            let v_n = contact.wrench_direction().dot(&u);
            for mu in [0.0, 1.0] {
                let s = run(
                    &m,
                    &u,
                    &point,
                    &normal,
                    0.8,
                    Root::HeldLevel,
                    FrictionLaw::Coulomb { mu },
                );
                let expected = -1.8 * v_n * free;
                assert!(
                    rel(s.wall_impulse_n_s, expected) < FREE_MASS_REL,
                    "{phi:?} μ {mu}: {} vs (1+e)|v_n| m_free = {expected}",
                    s.wall_impulse_n_s
                );
            }
        }
    }
}

#[test]
fn large_mu_is_rolling_held_and_every_impact_balances_momentum() {
    let mut no_solution = 0;
    for phi in PAPER_CONFIGURATIONS_DEG {
        let m = model(&phi);
        for (u, point, normal) in cases() {
            let nu = m.rolling_velocity(&u).unwrap();
            let contact = contact_at(&m, &point, &normal, 0.8);
            let large = run(
                &m,
                &u,
                &point,
                &normal,
                0.8,
                Root::Free,
                FrictionLaw::Coulomb { mu: 1e6 },
            );
            momentum_balances(&m, &large, &point, &normal);
            match spatial::impact(&m, &nu, &contact, Root::Free, FrictionLaw::RollingHeld) {
                Ok(rolling) => {
                    assert!(
                        rel(large.wall_impulse_n_s, rolling.wall_impulse_n_s) < LARGE_MU_REL,
                        "{phi:?} {u:?}: μ = 1e6 {} vs rolling held {}",
                        large.wall_impulse_n_s,
                        rolling.wall_impulse_n_s
                    );
                    momentum_balances(&m, &rolling, &point, &normal);
                }
                // Rolling held has no consistent mode here (a wheel that
                // stays would pull, one that lifts would sink): the μ → ∞
                // limit keeps that wheel on the ground without load, sliding.
                Err(SpatialError::NoSolution { .. }) => {
                    no_solution += 1;
                    let grazing = large.wheels.iter().any(|w| {
                        w.slipped && !w.lifted && w.normal_n_s < 1e-3 * large.wall_impulse_n_s
                    });
                    assert!(grazing, "{phi:?} {u:?}: {:?}", large.wheels);
                    painleve_limit_converges(&m, &u, &point, &normal, large.wall_impulse_n_s);
                }
                Err(other) => panic!("{phi:?} {u:?}: {other}"),
            }
        }
    }
    // Measured: one of the 16 cases (Fig. 11, off-centre with yaw).
    assert!(
        no_solution <= 1,
        "{no_solution} cases without a rolling-held solution"
    );
}

/// Where rolling held has no solution, Coulomb's law at large μ still has
/// one, and it settles as μ grows: `J(μ)` at μ = 100, 1e4 against 1e6.
fn painleve_limit_converges(
    m: &SpatialModel,
    u: &Vector3<f64>,
    point: &Vector2<f64>,
    normal: &Vector2<f64>,
    j_1e6: f64,
) {
    let at = |mu: f64| {
        run(
            m,
            u,
            point,
            normal,
            0.8,
            Root::Free,
            FrictionLaw::Coulomb { mu },
        )
        .wall_impulse_n_s
    };
    let (j_100, j_1e4) = (at(100.0), at(1e4));
    assert!(
        j_100 < j_1e4 && j_1e4 < j_1e6,
        "J grows with μ: {j_100}, {j_1e4}, {j_1e6}"
    );
    // J(μ) = J∞ − c/μ + O(1/μ²): the gaps to μ = 1e6 shrink as 1/μ.
    let predicted = (1e-4 - 1e-6) / (1e-2 - 1e-6);
    let measured = (j_1e6 - j_1e4) / (j_1e6 - j_100);
    assert!(
        (measured / predicted - 1.0).abs() < PAINLEVE_ORDER_REL,
        "gap ratio {measured} vs 1/μ's {predicted}: J {j_100}, {j_1e4}, {j_1e6}"
    );
}

/// `Δ(Σ m v) = Σ J` and `Δ(Σ r × m v + I ω) = Σ q × J` about `C`.
fn momentum_balances(
    m: &SpatialModel,
    s: &SpatialImpact,
    point: &Vector2<f64>,
    normal: &Vector2<f64>,
) {
    let wheels = s
        .wheels
        .map(|w| Vector3::new(w.tangential_n_s[0], w.tangential_n_s[1], w.normal_n_s));
    let jump = (
        Velocity::from(s.velocity_before),
        Velocity::from(s.velocity_after),
    );
    impulses_balance_momentum(m, jump, s.wall_impulse_n_s, &wheels, point, normal);
}

/// The balance of [`momentum_balances`] for any impulses: the velocity
/// jump `(before, after)`, the wall's impulse and each wheel's `(x, y, z)`.
fn impulses_balance_momentum(
    m: &SpatialModel,
    (before, after): (Velocity, Velocity),
    wall_impulse_n_s: f64,
    wheels: &[Vector3<f64>; 3],
    point: &Vector2<f64>,
    normal: &Vector2<f64>,
) {
    let (l0, a0) = m.momentum(&before);
    let (l1, a1) = m.momentum(&after);
    let wall = Vector3::new(normal.x, normal.y, 0.0) * wall_impulse_n_s;
    let q_wall = Vector3::new(point.x, point.y, 0.0);
    let (mut force, mut moment) = (wall, q_wall.cross(&wall));
    for (i, p) in wheels.iter().enumerate() {
        force += p;
        moment += m.wheel_contact_point(i).cross(p);
    }
    let scale = wall_impulse_n_s;
    assert!(
        ((l1 - l0) - force).amax() < MOMENTUM_REL * scale,
        "linear: {:?} vs {force:?}",
        l1 - l0
    );
    assert!(
        ((a1 - a0) - moment).amax() < MOMENTUM_REL * scale,
        "angular: {:?} vs {moment:?}",
        a1 - a0
    );
}

#[test]
fn coulomb_keeps_the_cone_gains_no_energy_and_balances_momentum() {
    for phi in PAPER_CONFIGURATIONS_DEG {
        let m = model(&phi);
        for (u, point, normal) in cases() {
            for mu in [0.0, 0.3, 0.6, 1.0, 1.5] {
                for e in [0.0, 0.5, 1.0] {
                    let s = run(
                        &m,
                        &u,
                        &point,
                        &normal,
                        e,
                        Root::Free,
                        FrictionLaw::Coulomb { mu },
                    );
                    let before = m.kinetic_energy_j(&Velocity::from(s.velocity_before));
                    assert!(
                        s.energy_lost_j >= -1e-9 * before,
                        "{phi:?} μ {mu} e {e}: energy gained {}",
                        -s.energy_lost_j
                    );
                    for w in &s.wheels {
                        let t = w.tangential_n_s[0].hypot(w.tangential_n_s[1]);
                        assert!(w.normal_n_s >= -1e-12, "pulling wheel {w:?}");
                        assert!(
                            t <= mu * w.normal_n_s * (1.0 + 1e-9) + 1e-12,
                            "outside the cone {w:?}"
                        );
                        assert!(
                            w.contact_velocity_after_m_per_s[2] >= -1e-9,
                            "into the ground {w:?}"
                        );
                    }
                    momentum_balances(&m, &s, &point, &normal);
                }
            }
        }
    }
}

/// From rolling the rates are constant (one ray, no integration: the
/// steps cannot matter). A wheel already sliding turns its slip direction
/// as the impact goes on: that is where the Darboux–Keller steps count, and
/// halving them must not change the impulse.
#[test]
fn darboux_keller_integration_has_converged() {
    let mut turning = 0;
    for phi in PAPER_CONFIGURATIONS_DEG {
        let m = model(&phi);
        for (u, point, normal) in cases() {
            let mut nu = m.rolling_velocity(&u).unwrap();
            // Wheel 1 spins 0.5 rad/s faster than it rolls: it slides
            // along its heading, 0.05 m/s at the ground.
            nu[spatial::spin(0)] += 0.5;
            let contact = contact_at(&m, &point, &normal, 0.8);
            for mu in [0.3, 1.0] {
                let at = |steps| {
                    coulomb::impact_with_steps(&m, &nu, &contact, Root::Free, mu, steps)
                        .unwrap_or_else(|e| panic!("{phi:?} {u:?} μ {mu}, {steps} steps: {e}"))
                };
                let (coarse, fine) = (
                    at(coulomb::STEPS_PER_PHASE),
                    at(2 * coulomb::STEPS_PER_PHASE),
                );
                assert!(
                    rel(coarse.wall_impulse_n_s, fine.wall_impulse_n_s) < CONVERGENCE_REL,
                    "{phi:?} μ {mu}: {} vs {}",
                    coarse.wall_impulse_n_s,
                    fine.wall_impulse_n_s
                );
                assert!(fine.wheels[0].slipped, "{phi:?} μ {mu}: wheel 1 slides");
                turning += usize::from(fine.residuals.maximum_dissipation.is_none());
            }
        }
    }
    // The sliding start makes the impact more than one phase in most cases
    // (the steps are exercised, not skipped).
    assert!(turning >= 16, "only {turning} of 32 impacts integrated");
}

#[test]
fn the_bumper_and_the_centre_of_mass_heights_decide_which_wheels_lift() {
    // Fig. 8 head-on along +y at μ = 1: a low bumper tips the robot onto its
    // front wheel (the rear ones, chains 1 and 2, lift); a high one lifts
    // the front wheel (chain 3). A high centre of mass acts as a low bumper.
    let (u, point, normal) = cases()[1];
    let lifted = |bumper: f64, com: Option<f64>| {
        let params = RobotParams {
            bumper_height_m: Some(bumper),
            platform_com_height_m: com,
            ..RobotParams::default()
        };
        let m = model_of(&params, &PAPER_CONFIGURATIONS_DEG[0]);
        let s = run(
            &m,
            &u,
            &point,
            &normal,
            0.8,
            Root::Free,
            FrictionLaw::Coulomb { mu: 1.0 },
        );
        s.wheels.map(|w| w.lifted)
    };
    assert_eq!(lifted(0.02, None), [true, true, false]);
    assert_eq!(lifted(0.12, None), [false, false, true]);
    assert_eq!(lifted(0.07, Some(0.2)), [true, true, false]);
}

#[test]
fn a_free_root_lifts_the_wall_side_wheel_at_bumper_height() {
    // Fig. 8 head-on along +y: the wall impulse at C's height above the
    // wheels pitches the nose up and chain 3 (at +y) leaves the ground.
    let m = model(&PAPER_CONFIGURATIONS_DEG[0]);
    let (u, point, normal) = cases()[1];
    let s = run(
        &m,
        &u,
        &point,
        &normal,
        0.8,
        Root::Free,
        FrictionLaw::RollingHeld,
    );
    assert_eq!(s.modes, vec!["RRL".to_owned()]);
    assert!(s.wheels[2].lifted && !s.wheels[0].lifted && !s.wheels[1].lifted);
    assert!(
        s.roll_pitch_heave_after[0] > 0.0,
        "nose up: roll rate about x > 0"
    );
}

#[test]
fn bad_inputs_are_refused() {
    let m = model(&PAPER_CONFIGURATIONS_DEG[0]);
    let (u, point, normal) = cases()[0];
    let contact = contact_at(&m, &point, &normal, 0.8);
    let nu = m.rolling_velocity(&u).unwrap();
    for mu in [-0.1, f64::NAN, f64::INFINITY] {
        let err = spatial::impact(&m, &nu, &contact, Root::Free, FrictionLaw::Coulomb { mu })
            .unwrap_err();
        assert!(err.to_string().contains("mu"), "{err}");
    }
    let mut sliding = nu;
    sliding[spatial::spin(0)] += 1.0;
    let err =
        spatial::impact(&m, &sliding, &contact, Root::Free, FrictionLaw::RollingHeld).unwrap_err();
    assert!(
        matches!(err, SpatialError::NotRolling { wheel: 1, .. }),
        "{err}"
    );
    // Coulomb's law takes sliding wheels, but not a robot sinking into
    // the ground.
    let mut sinking = nu;
    sinking[spatial::LINEAR + 2] = -0.01;
    let err = spatial::impact(
        &m,
        &sinking,
        &contact,
        Root::Free,
        FrictionLaw::Coulomb { mu: 0.5 },
    )
    .unwrap_err();
    assert!(
        matches!(err, SpatialError::IntoGround { wheel: 1, .. }),
        "{err}"
    );
    let away = m.rolling_velocity(&(-u)).unwrap();
    let err =
        spatial::impact(&m, &away, &contact, Root::Free, FrictionLaw::RollingHeld).unwrap_err();
    assert!(err.to_string().contains("not approaching"), "{err}");
}

/// A spinning corner hit (the rounded-triangle bumper's first corner, met
/// travelling at 60°: `scenes/freeroot-mu100-corner-fig09-offaxis-harness.toml`)
/// starts two wheels slipping from rest while the third lifts. With the
/// approximate onset directions no mode was consistent for μ in 0.9…1.5;
/// with the solved rays (`ŝ ∥ dc_t`, `spatial/onset.rs`) every μ has one impact,
/// inside the cone, gaining no energy, balancing momentum, and its impulse
/// grows with μ between its neighbours' (the Rapier multibody agrees at
/// μ = 1 and 1.5 to 0.16 %: `docs/spatial.md`).
#[test]
fn a_spinning_corner_hit_has_an_impact_at_every_friction() {
    let m = model(&[45.0, 45.0, 45.0]);
    let (s60, c60) = 60f64.to_radians().sin_cos();
    let u = Vector3::new(c60, s60, 0.0);
    let normal = Vector2::new(-c60, -s60);
    // The corner at 2 (R_b − ρ) from C along +y, ρ = 3 cm along the travel.
    let point = Vector2::new(0.03 * c60, 0.26 + 0.03 * s60);
    let mut last = 0.0;
    for mu in [0.6, 0.8, 0.9, 1.0, 1.2, 1.5, 2.0] {
        let s = run(
            &m,
            &u,
            &point,
            &normal,
            0.8,
            Root::Free,
            FrictionLaw::Coulomb { mu },
        );
        assert!(
            s.wall_impulse_n_s > last,
            "μ {mu}: {} N·s after {last}",
            s.wall_impulse_n_s
        );
        last = s.wall_impulse_n_s;
        let before = m.kinetic_energy_j(&Velocity::from(s.velocity_before));
        assert!(s.energy_lost_j >= -1e-9 * before, "μ {mu}");
        for w in &s.wheels {
            let t = w.tangential_n_s[0].hypot(w.tangential_n_s[1]);
            assert!(
                t <= mu * w.normal_n_s * (1.0 + 1e-9) + 1e-12,
                "μ {mu}: {w:?}"
            );
        }
        momentum_balances(&m, &s, &point, &normal);
    }
}

/// The relaxed law's solve stops at a fixed-point residual of 1e-12 of the
/// impulse scale (`RELAXED_RESIDUAL_TOLERANCE`); its cone, dual-cone and
/// complementarity conditions then hold to this, relative to the wall's
/// impulse (impulses) or the approach speed (velocities).
const RELAXED_KKT_REL: f64 = 1e-8;
/// At μ = 0 both laws are the frictionless rigid impact; Coulomb's is
/// integrated in steps (rates constant at μ = 0), the relaxed one solved
/// as a cone problem: they agree to the solve's residual.
const RELAXED_FRICTIONLESS_REL: f64 = 1e-9;

fn relaxed_at(
    m: &SpatialModel,
    twist: &Vector3<f64>,
    point: &Vector2<f64>,
    normal: &Vector2<f64>,
    mu: f64,
) -> (Velocity, relaxed::RelaxedCompression) {
    let nu = m.rolling_velocity(twist).unwrap();
    let r = relaxed::compression(m, &nu, &contact_at(m, point, normal, 0.0), mu).unwrap();
    (nu, r)
}

/// The plastic compression of a free root under Coulomb's law and under
/// the relaxed law, at friction `mu`.
fn both_laws(
    m: &SpatialModel,
    twist: &Vector3<f64>,
    point: &Vector2<f64>,
    normal: &Vector2<f64>,
    mu: f64,
) -> (SpatialImpact, relaxed::RelaxedCompression) {
    let law = FrictionLaw::Coulomb { mu };
    let coulomb = run(m, twist, point, normal, 0.0, Root::Free, law);
    (coulomb, relaxed_at(m, twist, point, normal, mu).1)
}

#[test]
fn the_relaxed_law_keeps_its_cones_gains_no_energy_and_balances_momentum() {
    for phi in PAPER_CONFIGURATIONS_DEG {
        let m = model(&phi);
        for (u, point, normal) in cases() {
            for mu in [0.3, 1.0, 1000.0] {
                let (nu, r) = relaxed_at(&m, &u, &point, &normal, mu);
                let scale = r.compression_impulse_n_s;
                let v_scale = u.norm();
                let tag = format!("{phi:?} {u:?} μ {mu}");
                let wall = m.wall_row(&contact_at(&m, &point, &normal, 0.0));
                let v_wall = (wall * r.velocity_after)[0];
                assert!(
                    scale > 0.0 && v_wall > -RELAXED_KKT_REL * v_scale,
                    "{tag}: wall"
                );
                assert!(
                    v_wall.abs() < RELAXED_KKT_REL * v_scale,
                    "{tag}: compression ends at v_n = 0"
                );
                for w in &r.wheels {
                    let (p, v) = (w.impulse_n_s, w.contact_velocity_after_m_per_s);
                    assert!(
                        p.xy().norm() <= mu * p.z + RELAXED_KKT_REL * scale,
                        "{tag}: {w:?} outside K"
                    );
                    assert!(
                        v.z >= mu * v.xy().norm() - RELAXED_KKT_REL * v_scale,
                        "{tag}: {w:?} outside K*"
                    );
                    assert!(
                        p.dot(&v).abs() <= RELAXED_KKT_REL * scale * v_scale,
                        "{tag}: {w:?} pᵀv ≠ 0"
                    );
                }
                let lost = m.kinetic_energy_j(&nu) - m.kinetic_energy_j(&r.velocity_after);
                assert!(
                    lost >= -1e-9 * m.kinetic_energy_j(&nu),
                    "{tag}: energy gained {}",
                    -lost
                );
                let wheels = r.wheels.map(|w| w.impulse_n_s);
                let jump = (nu, r.velocity_after);
                impulses_balance_momentum(&m, jump, scale, &wheels, &point, &normal);
            }
        }
    }
}

#[test]
fn without_friction_the_relaxed_law_is_the_rigid_impact() {
    for phi in PAPER_CONFIGURATIONS_DEG {
        let m = model(&phi);
        for (u, point, normal) in cases() {
            let (coulomb, r) = both_laws(&m, &u, &point, &normal, 0.0);
            assert!(
                rel(r.compression_impulse_n_s, coulomb.compression_impulse_n_s)
                    < RELAXED_FRICTIONLESS_REL,
                "{phi:?} {u:?}: relaxed {} vs Coulomb {}",
                r.compression_impulse_n_s,
                coulomb.compression_impulse_n_s
            );
        }
    }
}

/// Fig. 8 head-on at μ = 1: under Coulomb's law two wheels lift with no
/// impulse (`RLL`); the relaxed law holds them while they lift, each
/// leaving the ground at exactly μ times its sliding speed, and the wall
/// takes more (MuJoCo's free-root gap,
/// `docs/upstream/mujoco-separating-contact-friction.md`).
#[test]
fn the_relaxed_law_holds_the_wheels_that_coulomb_lifts_off() {
    let m = model(&PAPER_CONFIGURATIONS_DEG[0]);
    let (u, point, normal) = cases()[0];
    let mu = 1.0;
    let (coulomb, r) = both_laws(&m, &u, &point, &normal, mu);
    let mut held = 0;
    for (c, w) in coulomb.wheels.iter().zip(&r.wheels) {
        if !c.lifted {
            continue;
        }
        assert_eq!(
            c.normal_n_s, 0.0,
            "a lifted wheel carries nothing under Coulomb: {c:?}"
        );
        let (p, v) = (w.impulse_n_s, w.contact_velocity_after_m_per_s);
        assert!(
            p.z > RELAXED_KKT_REL * r.compression_impulse_n_s,
            "relaxed: {w:?}"
        );
        assert!(
            v.z > 0.0 && (v.z - mu * v.xy().norm()).abs() < RELAXED_KKT_REL * u.norm(),
            "{w:?}"
        );
        assert_eq!(
            w.fate(r.normal_velocity_before_m_per_s),
            relaxed::RelaxedFate::GlidingOff
        );
        held += 1;
    }
    assert!(held >= 1, "Coulomb lifted no wheel: {:?}", coulomb.modes);
    assert!(
        r.compression_impulse_n_s > coulomb.compression_impulse_n_s * 1.01,
        "relaxed {} vs Coulomb {}",
        r.compression_impulse_n_s,
        coulomb.compression_impulse_n_s
    );
}
