//! Shared strategies and tolerances for the model's property tests.
#![allow(dead_code)] // shared by several test files; each uses part of it

use caster_model::RobotParams;
use nalgebra::Vector3;
use proptest::prelude::*;

/// Agreement of two closed-form evaluations of one quantity (relative to the
/// larger magnitude). Each side is tens to hundreds of flops and at most one
/// well-conditioned solve (condition numbers here stay below ~1e4), so they
/// can differ by ~1e-13; the smallest physical term that one side could miss
/// (the rolling term m2·p·r·η̇θ̇ of errata E3, mapped through [G]) is ~1e-4 of
/// the force, far above this bound.
pub const CLOSED_FORM_REL_TOL: f64 = 1e-11;

/// Central finite differences with step `FD_STEP`: truncation error
/// ~FD_STEP² = 1e-10 times the third derivative, rounding ~eps/FD_STEP = 2e-11,
/// both relative to entries of size 1/d or 1/r; 1e-7 leaves two orders of
/// margin while any wrong sign or factor shows up at order 1.
pub const FD_REL_TOL: f64 = 1e-7;
/// Step for central finite differences (rad or s).
pub const FD_STEP: f64 = 1e-5;

/// Largest relative difference between two equally shaped slices, relative
/// to the largest magnitude in either (with `floor` as the smallest scale).
pub fn rel_diff(a: &[f64], b: &[f64], floor: f64) -> f64 {
    assert_eq!(a.len(), b.len());
    let scale = a.iter().chain(b).fold(floor, |m, x| m.max(x.abs()));
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
        / scale
}

/// Any steering configuration.
pub fn angles() -> impl Strategy<Value = [f64; 3]> {
    let a = -std::f64::consts::PI..std::f64::consts::PI;
    (a.clone(), a.clone(), a).prop_map(|(x, y, z)| [x, y, z])
}

/// Platform twists up to 2 m/s and 5 rad/s.
pub fn twists() -> impl Strategy<Value = Vector3<f64>> {
    (-2.0..2.0, -2.0..2.0, -5.0..5.0).prop_map(|(x, y, w)| Vector3::new(x, y, w))
}

/// Robot parameters from half to twice Table 1's, every field independent,
/// with p anywhere in [0, d].
pub fn params() -> impl Strategy<Value = RobotParams> {
    let f = || 0.5..2.0f64;
    (
        (f(), f(), f(), f(), f(), f()),
        (0.0..=1.0f64, f(), f(), f(), f()),
        ((f(), f(), f()), (f(), f(), f())),
    )
        .prop_map(|((l, a, b, h, d, r), (p, rr, mw, ml, mp), (iw, il))| {
            let t = RobotParams::default();
            let d_m = t.d_m * d;
            RobotParams {
                l_m: t.l_m * l,
                a_m: t.a_m * a,
                b_m: t.b_m * b,
                h_m: t.h_m * h,
                d_m,
                r_m: t.r_m * r,
                p_m: d_m * p,
                platform_radius_m: t.platform_radius_m * rr,
                wheel_mass_kg: t.wheel_mass_kg * mw,
                link_mass_kg: t.link_mass_kg * ml,
                platform_mass_kg: t.platform_mass_kg * mp,
                wheel_inertia_kg_m2: [
                    t.wheel_inertia_kg_m2[0] * iw.0,
                    t.wheel_inertia_kg_m2[1] * iw.1,
                    t.wheel_inertia_kg_m2[2] * iw.2,
                ],
                link_inertia_kg_m2: [
                    t.link_inertia_kg_m2[0] * il.0,
                    t.link_inertia_kg_m2[1] * il.1,
                    t.link_inertia_kg_m2[2] * il.2,
                ],
                bumper_height_m: None,
                platform_com_height_m: None,
            }
        })
}

/// Proptest settings: 256 cases, failures saved under `proptest-regressions/`
/// (committed, so a found counterexample is replayed forever).
pub fn config(file: &'static str) -> ProptestConfig {
    let path: &'static str = Box::leak(format!("proptest-regressions/{file}.txt").into_boxed_str());
    ProptestConfig {
        failure_persistence: Some(Box::new(
            proptest::test_runner::FileFailurePersistence::Direct(path),
        )),
        ..ProptestConfig::default()
    }
}
