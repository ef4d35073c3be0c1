//! Coulomb's law where a wheel starts to slip from rest. From rolling the
//! impact is homogeneous in the wall impulse `Λ`, so a consistent start is
//! a ray: a slipping wheel's contact velocity grows as `Λ α ŝ` (`α ≥ 0`)
//! under friction `−μ P_n ŝ`, on its cone and against its slip from the
//! first instant to the last. These tests hold the reference to that: the
//! configuration where the old solver put a wheel at 0.84 of its cone, a
//! wall impulse smooth in μ, the hit it crossed in 300 000 mode switches,
//! and random impacts that must all prove their own residuals.

use caster_model::spatial::{
    self, FrictionLaw, RESIDUAL_TOLERANCE, Root, SpatialGeometry, SpatialImpact, SpatialModel,
    SpatialWallContact,
};
use caster_model::{RobotParams, WallContact, deg_to_rad};
use nalgebra::{Vector2, Vector3};
use proptest::prelude::*;

/// A slipping wheel's friction on its cone, relative to the wall impulse:
/// the rays are solved to rounding (the residual check's own bound).
const ON_CONE_REL: f64 = RESIDUAL_TOLERANCE;
/// Second difference of the wall impulse over μ steps of [`MU_STEP`],
/// relative to the impulse, where the mode stays: the curvature of a
/// smooth `J(μ)` times the step squared (measured worst 1.4e-7).
/// The old solver's wrong friction made jumps of 1.2e-4 of `J` (at
/// μ = 0.275).
const SMOOTH_REL: f64 = 1e-6;
const MU_STEP: f64 = 0.0025;
/// The issue's bar: `J` at each reproduced μ within this (relative) of the
/// midpoint of its neighbours at `μ ± MU_STEP` (half the second
/// difference: measured 7e-8).
const TREND_REL: f64 = 1e-6;
/// The wall contact's distance from `C` along the normal, as in the
/// spatial tests' cases (a bumper reaching 0.3 m).
const BUMPER_REACH_M: f64 = 0.3;

/// The slow-onset configuration of the issue: Fig. 11's steering,
/// travelling at 45°, the wall head-on to the travel, the contact 2 cm and
/// 3 cm off the bumper's centre line.
fn issue_case(mu: f64) -> Result<SpatialImpact, spatial::SpatialError> {
    let s = std::f64::consts::FRAC_1_SQRT_2;
    impact_of(
        &RobotParams::default(),
        [60.0, 135.0, 315.0],
        Vector3::new(s, s, 0.0),
        Vector2::new(0.133_137_084_989_847_6, 0.143_137_084_989_847_6),
        Vector2::new(-s, -s),
        0.8,
        mu,
    )
}

fn impact_of(
    params: &RobotParams,
    phi_deg: [f64; 3],
    twist: Vector3<f64>,
    point: Vector2<f64>,
    normal: Vector2<f64>,
    e: f64,
    mu: f64,
) -> Result<SpatialImpact, spatial::SpatialError> {
    let m = SpatialModel::new(params, &SpatialGeometry::of(params), &deg_to_rad(&phi_deg))?;
    let nu = m.rolling_velocity(&twist)?;
    let contact = SpatialWallContact::at_bumper_height(
        params,
        &WallContact {
            contact_in_body: point,
            normal_in_body: normal,
            restitution: e,
        },
    );
    spatial::impact(&m, &nu, &contact, Root::Free, FrictionLaw::Coulomb { mu })
}

/// Every wheel that slips in a one-mode impact carries `μ P_n`.
fn slipping_wheels_are_on_the_cone(s: &SpatialImpact, mu: f64) -> Result<(), String> {
    for (i, w) in s.wheels.iter().enumerate() {
        if w.slipped && !w.lifted {
            let t = w.tangential_n_s[0].hypot(w.tangential_n_s[1]);
            let off = (t - mu * w.normal_n_s).abs() / s.wall_impulse_n_s;
            if off > ON_CONE_REL {
                return Err(format!(
                    "wheel {}: |P_t| {t} vs μ P_n {} ({off:e} of J)",
                    i + 1,
                    mu * w.normal_n_s
                ));
            }
        }
    }
    Ok(())
}

#[test]
fn a_wheel_that_starts_to_slip_carries_its_whole_cone() {
    for mu in [0.270, 0.275, 0.300] {
        let s = issue_case(mu).unwrap();
        assert_eq!(s.modes.len(), 1, "μ {mu}: one ray, one mode: {:?}", s.modes);
        assert!(s.wheels.iter().any(|w| w.slipped), "μ {mu}: a wheel slips");
        slipping_wheels_are_on_the_cone(&s, mu).unwrap();
        assert!(s.residuals.maximum_dissipation.is_some(), "μ {mu}");
        // On its neighbours' trend: the midpoint of J at μ ± MU_STEP.
        let side = |d: f64| issue_case(mu + d).unwrap().wall_impulse_n_s;
        let trend = 0.5 * (side(-MU_STEP) + side(MU_STEP));
        assert!(
            (s.wall_impulse_n_s - trend).abs() <= TREND_REL * s.wall_impulse_n_s,
            "μ {mu}: J {} vs its neighbours' trend {trend}",
            s.wall_impulse_n_s
        );
    }
}

/// `J(μ)` on the issue's configuration, μ from 0.22 in steps of
/// [`MU_STEP`]: smooth where the mode stays (`SLL` up to μ ≈ 0.320), and
/// continuous where it changes (wheel 1 then sticks, `RLL`, and `J` stays):
/// the step across the change is no larger than its neighbours'.
#[test]
fn the_wall_impulse_is_smooth_in_mu() {
    let mus: Vec<f64> = (0..=48).map(|k| 0.22 + MU_STEP * f64::from(k)).collect();
    let runs: Vec<(f64, Vec<String>)> = mus
        .iter()
        .map(|mu| {
            let s = issue_case(*mu).unwrap();
            (s.wall_impulse_n_s, s.modes)
        })
        .collect();
    let j = |k: usize| runs[k].0;
    let mut changes = 0;
    for k in 1..runs.len() - 1 {
        if runs[k - 1].1 == runs[k].1 && runs[k].1 == runs[k + 1].1 {
            let second = (j(k - 1) - 2.0 * j(k) + j(k + 1)).abs() / j(k);
            assert!(
                second < SMOOTH_REL,
                "μ {}: J {} between {} and {} ({second:e})",
                mus[k],
                j(k),
                j(k - 1),
                j(k + 1)
            );
        } else if runs[k].1 != runs[k + 1].1 && k + 2 < runs.len() {
            changes += 1;
            let across = (j(k + 1) - j(k)).abs();
            let beside = (j(k) - j(k - 1)).abs().max((j(k + 2) - j(k + 1)).abs());
            assert!(
                across <= beside + SMOOTH_REL * j(k),
                "μ {} → {}: J jumps by {across:e} ({:?} → {:?}), its neighbours' steps {beside:e}",
                mus[k],
                mus[k + 1],
                runs[k].1,
                runs[k + 1].1
            );
        }
    }
    assert_eq!(changes, 1, "one mode change in the range (SLL → RLL)");
}

/// Fig. 9's steering, a bumper at 6 cm, the wall head-on along +y at
/// μ = 1.5: the old solver's approximate onset switched between two modes
/// 311 001 times (5.5 s); the exact onset is one ray, wheel 1 lifting,
/// wheel 2 rolling and wheel 3 slipping.
#[test]
fn the_head_on_hit_that_chattered_is_one_mode() {
    let params = RobotParams {
        bumper_height_m: Some(0.06),
        ..RobotParams::default()
    };
    let s = impact_of(
        &params,
        [45.0, 45.0, 45.0],
        Vector3::new(0.0, 1.0, 0.0),
        Vector2::new(0.0, 0.3),
        Vector2::new(0.0, -1.0),
        0.8,
        1.5,
    )
    .unwrap();
    assert_eq!(s.modes, vec!["LRS".to_owned()]);
    slipping_wheels_are_on_the_cone(&s, 1.5).unwrap();
}

/// A random hit from rolling: steering, travel direction and yaw rate, the
/// wall's normal and the contact's offset along the bumper, the bumper's
/// height, μ and e.
#[derive(Debug, Clone)]
struct Hit {
    phi_deg: [f64; 3],
    travel_rad: f64,
    yaw_rate: f64,
    incidence_rad: f64,
    offset_m: f64,
    bumper_m: f64,
    mu: f64,
    e: f64,
}

fn hits() -> impl Strategy<Value = Hit> {
    (
        prop::array::uniform3(0.0..360.0f64),
        0.0..std::f64::consts::TAU,
        -1.0..1.0f64,
        -1.2..1.2f64,
        -0.1..0.1f64,
        0.02..0.12f64,
        0.05..2.0f64,
        0.0..=1.0f64,
    )
        .prop_map(
            |(phi_deg, travel_rad, yaw_rate, incidence_rad, offset_m, bumper_m, mu, e)| Hit {
                phi_deg,
                travel_rad,
                yaw_rate,
                incidence_rad,
                offset_m,
                bumper_m,
                mu,
                e,
            },
        )
}

impl Hit {
    fn impact(&self) -> Result<SpatialImpact, spatial::SpatialError> {
        let params = RobotParams {
            bumper_height_m: Some(self.bumper_m),
            ..RobotParams::default()
        };
        let (s, c) = self.travel_rad.sin_cos();
        // The wall faces the travel, turned by the incidence angle.
        let (si, ci) = (self.travel_rad + self.incidence_rad).sin_cos();
        let normal = Vector2::new(-ci, -si);
        let tangent = Vector2::new(-normal.y, normal.x);
        let point = -normal * BUMPER_REACH_M + tangent * self.offset_m;
        impact_of(
            &params,
            self.phi_deg,
            Vector3::new(c, s, self.yaw_rate),
            point,
            normal,
            self.e,
            self.mu,
        )
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// Every Coulomb impact from rolling is one ray (one mode), unique, and
    /// keeps every law to [`RESIDUAL_TOLERANCE`], maximum dissipation
    /// included: the reference proves itself or says why it cannot.
    #[test]
    fn every_impact_from_rolling_proves_itself(hit in hits()) {
        match hit.impact() {
            Ok(s) => {
                prop_assert_eq!(s.modes.len(), 1, "{:?}", s.modes);
                prop_assert!(s.residuals.broken().is_none(), "{:?}", s.residuals);
                prop_assert!(s.residuals.maximum_dissipation.is_some());
                slipping_wheels_are_on_the_cone(&s, hit.mu).map_err(TestCaseError::fail)?;
            }
            // A hit that misses the approach is not a case.
            Err(spatial::SpatialError::Model(caster_model::ModelError::NotApproaching { .. })) => {}
            Err(other) => prop_assert!(false, "{other}"),
        }
    }
}

/// Fig. 9's steering travelling along +x into a wall at 30° incidence
/// (either side), μ = 0.6: the old solver left its lightly loaded wheel
/// moving into the ground at −1.3e-7 m/s after the impact. Exact, every
/// wheel that takes load ends on the ground or above it.
#[test]
fn a_lightly_loaded_wheel_does_not_sink() {
    for incidence_deg in [30.0f64, -30.0] {
        let (s, c) = incidence_deg.to_radians().sin_cos();
        let normal = Vector2::new(-c, -s);
        let impact = impact_of(
            &RobotParams::default(),
            [45.0, 45.0, 45.0],
            Vector3::new(1.0, 0.0, 0.0),
            -normal * BUMPER_REACH_M,
            normal,
            0.8,
            0.6,
        )
        .unwrap();
        let v_n = impact.normal_velocity_before_m_per_s.abs();
        for (i, w) in impact.wheels.iter().enumerate() {
            let into_ground = -w.contact_velocity_after_m_per_s[2];
            assert!(
                into_ground <= RESIDUAL_TOLERANCE * v_n,
                "{incidence_deg}°: wheel {} ends at {:e} m/s into the ground",
                i + 1,
                -into_ground
            );
        }
        assert!(impact.residuals.no_sinking <= RESIDUAL_TOLERANCE);
    }
}

/// Fig. 8's steering (every caster at φ = 0), travelling along +x into a head-on wall
/// 5 cm off the centre line, the bumper at 7.2 cm, e = 0: wheel 3 is barely
/// loaded (1 % of wheel 1's normal impulse at μ = 0), so its direction
/// barely moves wheel 1's ray condition, and the angles of wheel 3 at which
/// some direction of wheel 1 meets it span less than 0.06° at μ = 0.05
/// (less than 0.001° at μ = 0.001), between two samples of the onset scan
/// (0.5° apart). The scan found none and the
/// reference said "no solution" for μ up to 0.09 (found by the property
/// test). Exact, every μ from 0 has its impact, `SLS` while wheel 3 keeps
/// its load, and `J` grows with μ from the frictionless one.
#[test]
fn a_barely_loaded_wheel_still_finds_its_ray() {
    let params = RobotParams {
        bumper_height_m: Some(0.072_030_334_417_503_12),
        ..RobotParams::default()
    };
    let at = |mu: f64| {
        impact_of(
            &params,
            [0.0, 0.0, 0.0],
            Vector3::new(1.0, 0.0, 0.0),
            Vector2::new(BUMPER_REACH_M, 0.050_829_556_506_676_95),
            Vector2::new(-1.0, 0.0),
            0.0,
            mu,
        )
        .unwrap()
    };
    let mut last = at(0.0).wall_impulse_n_s;
    for mu in [0.001, 0.01, 0.05] {
        let s = at(mu);
        assert_eq!(s.modes, vec!["SLS".to_owned()], "μ {mu}");
        slipping_wheels_are_on_the_cone(&s, mu).unwrap();
        assert!(
            s.wall_impulse_n_s > last,
            "μ {mu}: J {} after {last}",
            s.wall_impulse_n_s
        );
        last = s.wall_impulse_n_s;
    }
}
