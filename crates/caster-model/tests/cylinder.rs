//! The cylinder model (`caster_model::spatial::cylinder`): each wheel on
//! the ground at both ends of its width. Its sticking solution against an
//! independent solver, its energy against the single-mode identity, the
//! friction it needs against its own refusal, and the inputs it refuses.
#![expect(clippy::unwrap_used)] // tests unwrap: a panic is the failure report

use caster_model::spatial::cylinder::{self, CylinderImpact, CylinderWheels};
use caster_model::spatial::{
    Row, SpatialError, SpatialGeometry, SpatialModel, SpatialWallContact, Velocity,
};
use caster_model::{RobotParams, WallContact};
use nalgebra::{DMatrix, DVector, Matrix2, Vector2, Vector3};

/// Fig. 8's configuration (every caster at 0°), travelling at 0° in the
/// body frame: every wheel heads the way the robot travels, so every end
/// rests on the ground. The wall's normal at `incidence_deg`, its contact
/// 0.2 m ahead of `C` against the normal, at the bumper's height.
fn setup(
    phi_deg: f64,
    incidence_deg: f64,
    e: f64,
) -> (SpatialModel, CylinderWheels, Velocity, SpatialWallContact) {
    let params = RobotParams::default();
    let phi = [phi_deg.to_radians(); 3];
    let model = SpatialModel::new(&params, &SpatialGeometry::of(&params), &phi).unwrap();
    let nu = model
        .rolling_velocity(&Vector3::new(1.0, 0.0, 0.0))
        .unwrap();
    let a = (180.0 + incidence_deg).to_radians();
    let normal = Vector2::new(a.cos(), a.sin());
    let contact = SpatialWallContact::at_bumper_height(
        &params,
        &WallContact {
            contact_in_body: -normal * 0.2,
            normal_in_body: normal,
            restitution: e,
        },
    );
    let wheels = CylinderWheels {
        width_m: params.r_m,
    };
    (model, wheels, nu, contact)
}

/// Projected Gauss–Seidel on the plastic impact's one-shot problem over the
/// wall and all six ends: the wall and each end unilateral, each end's
/// friction projected on its disc `|P_t| ≤ μ P_n`. No modes, no
/// enumeration, every end's three rows (the dependent ones too). Returns
/// the wall impulse and the velocity after, once its answer is checked to
/// keep every law of the impact.
fn pgs(
    model: &SpatialModel,
    wheels: &CylinderWheels,
    nu: &Velocity,
    contact: &SpatialWallContact,
    mu: f64,
) -> (f64, Velocity, DVector<f64>, DVector<f64>) {
    let mut rows: Vec<Row> = vec![model.wall_row(contact)];
    for i in 0..3 {
        for j in wheels.end_jacobians(model, i) {
            rows.extend((0..3).map(|k| j.fixed_rows::<1>(k).into_owned()));
        }
    }
    let n = rows.len();
    let minv: Vec<Velocity> = rows.iter().map(|r| model.solve(&r.transpose())).collect();
    let w = DMatrix::from_fn(n, n, |a, b| (rows[a] * minv[b])[0]);
    let v0 = DVector::from_fn(n, |a, _| (rows[a] * nu)[0]);
    let mut lambda = DVector::<f64>::zeros(n);
    for _ in 0..2_000_000 {
        let before = lambda.clone();
        let v = |l: &DVector<f64>, a: usize| v0[a] + w.row(a).dot(&l.transpose());
        lambda[0] = (lambda[0] - v(&lambda, 0) / w[(0, 0)]).max(0.0);
        for e in 0..6 {
            let (x, y, z) = (1 + 3 * e, 2 + 3 * e, 3 + 3 * e);
            lambda[z] = (lambda[z] - v(&lambda, z) / w[(z, z)]).max(0.0);
            // A scalar step, so that a fixed point on the disc's edge has
            // its friction against the slip (a matrix step would tilt it).
            let block = Matrix2::new(w[(x, x)], w[(x, y)], w[(y, x)], w[(y, y)]);
            let step = 1.0 / block.symmetric_eigenvalues().max();
            let vt = Vector2::new(v(&lambda, x), v(&lambda, y));
            let pt = Vector2::new(lambda[x], lambda[y]) - vt * step;
            let limit = mu * lambda[z];
            let pt = if pt.norm() > limit {
                pt * (limit / pt.norm())
            } else {
                pt
            };
            lambda[x] = pt.x;
            lambda[y] = pt.y;
        }
        if (&lambda - before).amax() < 1e-15 {
            break;
        }
    }
    let v = &v0 + &w * &lambda;
    assert_keeps_the_laws(&lambda, &v, mu);
    let after = minv
        .iter()
        .zip(lambda.iter())
        .fold(*nu, |acc, (m, l)| acc + m * *l);
    (lambda[0], after, lambda, v)
}

/// The one-shot plastic impact's laws at the wall and every end: no pull,
/// no approach after, no impulse where a contact separates, friction in
/// the cone, a sticking end at rest and a sliding one's friction on its
/// cone against its slip.
fn assert_keeps_the_laws(lambda: &DVector<f64>, v: &DVector<f64>, mu: f64) {
    let tol = 1e-9;
    assert!(lambda[0] >= 0.0 && v[0] >= -tol && (lambda[0] * v[0]).abs() < tol);
    for e in 0..6 {
        let (x, y, z) = (1 + 3 * e, 2 + 3 * e, 3 + 3 * e);
        let (p, vt) = (Vector2::new(lambda[x], lambda[y]), Vector2::new(v[x], v[y]));
        assert!(lambda[z] >= 0.0 && v[z] >= -tol, "end {e}: unilateral");
        assert!((lambda[z] * v[z]).abs() < tol, "end {e}: complementarity");
        assert!(
            p.norm() <= mu * lambda[z] * (1.0 + tol) + tol,
            "end {e}: cone"
        );
        if lambda[z] > tol && vt.norm() > tol {
            let against = p + vt.normalize() * (mu * lambda[z]);
            assert!(against.norm() < 1e-6, "end {e}: maximum dissipation");
        }
    }
}

fn solve(
    phi: f64,
    incidence: f64,
    e: f64,
    mu: Option<f64>,
) -> Result<CylinderImpact, SpatialError> {
    let (model, wheels, nu, contact) = setup(phi, incidence, e);
    cylinder::impact(&model, &wheels, &nu, &contact, mu, 0.0)
}

/// Head-on, a plastic impact solved by projected Gauss–Seidel, which
/// knows no modes, is the model's sticking solution (wheel 1 on its plus
/// end, the others lifted): an independent check of the mode enumeration,
/// the dependent rows' family and the ellipsoid search.
#[test]
fn projected_gauss_seidel_reaches_the_sticking_solution_head_on() {
    let (model, wheels, nu, contact) = setup(0.0, 0.0, 0.0);
    let mu = 1.0;
    let c = cylinder::impact(&model, &wheels, &nu, &contact, Some(mu), 0.0).unwrap();
    let (wall, after, _, _) = pgs(&model, &wheels, &nu, &contact, mu);
    let rel = (wall - c.wall_impulse_n_s).abs() / c.wall_impulse_n_s;
    assert!(
        rel < 1e-9,
        "PGS {wall}, model {} ({})",
        c.wall_impulse_n_s,
        c.mode
    );
    let dv = (after - Velocity::from(c.velocity_after)).amax();
    assert!(dv < 1e-9, "velocities after differ by {dv:e}");
}

/// At 30° the same solver reaches a second solution that keeps every law:
/// wheel 1 stays on both ends and both slide on their cones (the wheel
/// turns on the ground), wheels 2 and 3 lift; the wall impulse is 5.6307
/// N·s against the sticking solution's 5.6276 (wheel 1 on its plus end).
/// The rigid impact of cylinder wheels is then not unique, which is why
/// the sticking solution is shown beside a cylinder scene's residuals, not
/// judged by.
#[test]
fn at_an_oblique_wall_a_solution_with_sliding_ends_also_keeps_every_law() {
    let (model, wheels, nu, contact) = setup(0.0, 30.0, 0.0);
    let mu = 1.0;
    let c = cylinder::impact(&model, &wheels, &nu, &contact, Some(mu), 0.0).unwrap();
    assert_eq!(c.mode, "PLL");
    let (wall, _, lambda, v) = pgs(&model, &wheels, &nu, &contact, mu);
    let rel = (wall - c.wall_impulse_n_s) / c.wall_impulse_n_s;
    assert!(
        rel.abs() > 1e-4,
        "PGS {wall}, sticking {}: {rel:e}",
        c.wall_impulse_n_s
    );
    for end in 0..2 {
        let (x, y, z) = (1 + 3 * end, 2 + 3 * end, 3 + 3 * end);
        assert!(lambda[z] > 0.01 * wall, "wheel 1's end {end} carries load");
        assert!(
            Vector2::new(v[x], v[y]).norm() > 0.05,
            "wheel 1's end {end} slides"
        );
    }
}

/// One mode from rest: the velocities are linear in the wall impulse, so
/// Poisson's restitution is Newton's and the energy lost is
/// `½(1 − e²) Λ_c |v_n|` (with `Λ_c = m_eff |v_n|`): an identity of the
/// impact that the solve does not use.
#[test]
fn energy_lost_is_the_single_mode_identity() {
    for (incidence, e) in [(0.0, 0.8), (30.0, 0.8), (0.0, 0.3), (30.0, 1.0)] {
        let c = solve(0.0, incidence, e, Some(1.0)).unwrap();
        let v_n = c.normal_velocity_before_m_per_s.abs();
        let expected = 0.5 * (1.0 - e * e) * c.compression_impulse_n_s * v_n;
        assert!(
            (c.energy_lost_j - expected).abs() < 1e-12 * c.energy_lost_j.max(1.0),
            "incidence {incidence}, e {e}: lost {} J, identity {expected} J",
            c.energy_lost_j
        );
        assert!(
            (c.wall_impulse_n_s - (1.0 + e) * c.compression_impulse_n_s).abs() < 1e-12,
            "Poisson's restitution"
        );
    }
}

/// The least friction the sticking solution needs is where the model's
/// own answer changes: just above it the impact is solved in that mode,
/// just below it refused as slipping, naming the same figure.
#[test]
fn the_friction_needed_is_where_sticking_ends() {
    let rolling = solve(0.0, -30.0, 0.8, None).unwrap();
    let needed = rolling.friction_needed;
    assert!(needed > 0.0 && needed.is_finite(), "{needed}");
    let above = solve(0.0, -30.0, 0.8, Some(needed * 1.001)).unwrap();
    assert_eq!(above.mode, rolling.mode);
    assert!((above.wall_impulse_n_s - rolling.wall_impulse_n_s).abs() < 1e-12);
    match solve(0.0, -30.0, 0.8, Some(needed * 0.999)) {
        Err(SpatialError::Slips {
            friction_needed,
            mode,
            ..
        }) => {
            assert_eq!(mode, rolling.mode);
            assert!((friction_needed - needed).abs() <= 1e-6 * needed);
        }
        other => panic!("below the friction needed: {other:?}"),
    }
}

/// Casters trailing (180°) and an oblique wall with μ = 100: two modes,
/// wheel 1 on its minus end with wheel 3 on its minus end or lifted, both
/// stick and disagree. The model says so rather than pick one.
#[test]
fn two_consistent_modes_are_reported_not_chosen() {
    match solve(180.0, 30.0, 0.8, Some(100.0)) {
        Err(SpatialError::NotUnique { modes, .. }) => {
            assert_eq!(modes.len(), 2, "{modes:?}");
        }
        other => panic!("{other:?}"),
    }
}

/// A caster that does not head the way the robot travels turns about the
/// vertical: its ends scrub, and the model refuses the state, naming the
/// end and its speed.
#[test]
fn a_scrubbing_wheel_is_refused() {
    let (model, wheels, nu, contact) = setup(45.0, 30.0, 0.8);
    match cylinder::impact(&model, &wheels, &nu, &contact, Some(1.0), 0.0) {
        Err(SpatialError::EndNotAtRest { speed_m_per_s, .. }) => {
            assert!(speed_m_per_s > 0.1, "{speed_m_per_s}");
        }
        other => panic!("{other:?}"),
    }
    let bad = CylinderWheels { width_m: 0.0 };
    let (model, _, nu, contact) = setup(0.0, 0.0, 0.8);
    assert!(matches!(
        cylinder::impact(&model, &bad, &nu, &contact, Some(1.0), 0.0),
        Err(SpatialError::Model(_))
    ));
}
