//! The analytic model checked against itself: the paper's formulation
//! (errata applied) against the independent constrained Lagrangian model,
//! and the natural orthogonal complement against Eq. 53, over the paper's
//! configurations and a grid of steering angles. `caster validate` runs
//! these before any scene; they need no engine.

use nalgebra::{Vector2, Vector3};
use serde::Serialize;

use crate::kinematics::actuator_condition;
use crate::noc::NocModel;
use crate::{
    Formulation, ModelError, RobotParams, WallContact, WheelDynamics, formulation, joint_space,
};

/// Two closed-form derivations of one quantity agree to this, relative to
/// its magnitude: each is at most a few hundred flops and one solve with a
/// condition number below 1e4, so rounding stays below ~1e-12; a missing
/// physical term (the smallest, errata E3, is ~1e-4 relative) fails it.
pub const AGREEMENT_REL_TOL: f64 = 1e-10;

/// Configurations with an actuator condition number above this are left out
/// of the joint-space checks (they are near the actuator singularity, where
/// the joint-space model does not exist); the tolerance is scaled by it.
pub const JOINT_SPACE_CONDITION_LIMIT: f64 = 1e4;

/// Grid step of the steering angles, degrees (12³ = 1728 configurations).
pub const GRID_STEP_DEG: usize = 30;

/// One cross-check: two derivations of a quantity over every configuration.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Check {
    /// The quantity.
    pub name: &'static str,
    /// The two derivations compared.
    pub compared: &'static str,
    /// Configurations (and twists or contacts) compared.
    pub cases: usize,
    /// The worst relative difference (NaN if any was NaN).
    pub worst_rel_diff: f64,
    /// The bound it must stay within.
    pub tolerance: f64,
    /// Whether it did.
    pub passed: bool,
}

fn rel(a: &[f64], b: &[f64]) -> f64 {
    let scale = a.iter().chain(b).fold(1e-9_f64, |m, x| m.max(x.abs()));
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
        / scale
}

#[derive(Debug)]
struct Worst {
    value: f64,
    cases: usize,
}

impl Worst {
    fn new() -> Self {
        Self {
            value: 0.0,
            cases: 0,
        }
    }
    fn add(&mut self, d: f64) {
        self.cases += 1;
        self.value = worse(self.value, d);
    }
    /// Both parts' cases, the worse of their worsts: exact, and the same
    /// in any order, so splitting the configurations changes nothing.
    fn merge(&mut self, other: &Self) {
        self.cases += other.cases;
        self.value = worse(self.value, other.value);
    }
}

/// The larger difference; NaN must fail the check, not vanish in a max.
fn worse(a: f64, b: f64) -> f64 {
    if a.is_nan() || b.is_nan() {
        f64::NAN
    } else {
        a.max(b)
    }
}

/// The configurations checked: the paper's (Figs. 8–11), then every
/// combination of steering angles on a [`GRID_STEP_DEG`] grid (degrees).
#[must_use]
pub fn configurations() -> Vec<[f64; 3]> {
    let steps: Vec<f64> = (0..360)
        .step_by(GRID_STEP_DEG)
        .map(|d| f64::from(u16::try_from(d).unwrap_or(0)))
        .collect();
    let mut out: Vec<[f64; 3]> = crate::PAPER_CONFIGURATIONS_DEG.to_vec();
    for &a in &steps {
        for &b in &steps {
            for &c in &steps {
                out.push([a, b, c]);
            }
        }
    }
    out
}

/// The worst difference of each check so far.
#[derive(Debug)]
struct Worsts {
    inertia: Worst,
    inertia_no_wheels: Worst,
    rates: Worst,
    impulse: Worst,
    force: Worst,
    torque: Worst,
    noc: Worst,
}

impl Worsts {
    fn new() -> Self {
        Self {
            inertia: Worst::new(),
            inertia_no_wheels: Worst::new(),
            rates: Worst::new(),
            impulse: Worst::new(),
            force: Worst::new(),
            torque: Worst::new(),
            noc: Worst::new(),
        }
    }

    fn merge(&mut self, o: &Self) {
        self.inertia.merge(&o.inertia);
        self.inertia_no_wheels.merge(&o.inertia_no_wheels);
        self.rates.merge(&o.rates);
        self.impulse.merge(&o.impulse);
        self.force.merge(&o.force);
        self.torque.merge(&o.torque);
        self.noc.merge(&o.noc);
    }

    /// Every check over `configs` (degrees), in order.
    fn over(params: &RobotParams, configs: &[[f64; 3]]) -> Result<Self, ModelError> {
        let mut w = Self::new();
        for cfg in configs {
            let phi = crate::deg_to_rad(cfg);
            check_inertia_rates_force(params, &phi, &mut w)?;
            check_impulses(params, &phi, &mut w)?;
            check_joint_space(params, &phi, &mut w)?;
        }
        Ok(w)
    }
}

/// The twists at which rates and forces are compared (m/s, rad/s).
fn twists() -> [Vector3<f64>; 3] {
    [
        Vector3::new(1.0, 0.0, 0.0),
        Vector3::new(0.0, 1.0, 0.0),
        Vector3::new(0.3, -0.4, 2.0),
    ]
}

/// Inertia with and without wheels, joint rates and operational force.
fn check_inertia_rates_force(
    params: &RobotParams,
    phi: &[f64; 3],
    w: &mut Worsts,
) -> Result<(), ModelError> {
    let twist_rate = Vector3::new(0.5, -0.2, 1.0);
    for (wheels, acc) in [
        (WheelDynamics::Included, &mut w.inertia),
        (WheelDynamics::Ignored, &mut w.inertia_no_wheels),
    ] {
        let a = formulation::inertia(Formulation::Paper, params, phi, wheels)?;
        let b = formulation::inertia(Formulation::Lagrangian, params, phi, wheels)?;
        acc.add(rel(a.as_slice(), b.as_slice()));
    }
    for u in &twists() {
        let a = formulation::chain_rates(Formulation::Paper, params, phi, u)?;
        let b = formulation::chain_rates(Formulation::Lagrangian, params, phi, u)?;
        w.rates.add(
            (0..3)
                .map(|i| rel(a[i].as_slice(), b[i].as_slice()))
                .fold(0.0, f64::max),
        );
        let force = |f| {
            formulation::operational_force(f, params, phi, u, &twist_rate, WheelDynamics::Included)
        };
        let (fa, fb) = (force(Formulation::Paper)?, force(Formulation::Lagrangian)?);
        w.force.add(rel(fa.as_slice(), fb.as_slice()));
    }
    Ok(())
}

/// 1 m/s into a wall in 8 directions, contact on the normal line through C.
fn check_impulses(params: &RobotParams, phi: &[f64; 3], w: &mut Worsts) -> Result<(), ModelError> {
    for k in 0..8 {
        let angle = f64::from(k) * std::f64::consts::FRAC_PI_4;
        let n = Vector2::new(angle.cos(), angle.sin());
        let contact = WallContact {
            contact_in_body: -n * 0.15,
            normal_in_body: n,
            restitution: 0.8,
        };
        let u = Vector3::new(-n.x, -n.y, 0.0);
        let impulse =
            |f| formulation::impulse(f, params, phi, &u, &contact, WheelDynamics::Included);
        let (a, b) = (
            impulse(Formulation::Paper)?,
            impulse(Formulation::Lagrangian)?,
        );
        w.impulse
            .add(rel(&[a.impulse_n_s], &[b.impulse_n_s]).max(rel(&a.twist_after, &b.twist_after)));
    }
    Ok(())
}

/// Actuator torques (Eq. 52) and the orthogonal complement (Eqs. 26–27,
/// Eq. 53), each divided by its condition number; skipped near the
/// actuator singularity.
fn check_joint_space(
    params: &RobotParams,
    phi: &[f64; 3],
    w: &mut Worsts,
) -> Result<(), ModelError> {
    let cond = actuator_condition(params, phi);
    if cond.is_nan() || cond >= JOINT_SPACE_CONDITION_LIMIT {
        return Ok(());
    }
    let (r, acc) = (Vector3::new(10.0, -20.0, 1.0), Vector3::new(1.0, 2.0, -0.5));
    let torque =
        |f| formulation::actuator_torque(f, params, phi, &r, &acc, WheelDynamics::Included);
    let (a, b) = (
        torque(Formulation::Paper)?,
        torque(Formulation::Lagrangian)?,
    );
    w.torque.add(rel(a.as_slice(), b.as_slice()) / cond);
    let m = NocModel::new(params, phi)?;
    let i53 = joint_space::joint_space_inertia(params, phi, WheelDynamics::Included)?;
    let t = m.torque(&r, &acc);
    w.noc.add(
        (rel(m.inertia().as_slice(), i53.as_slice()).max(rel(t.as_slice(), b.as_slice())))
            / m.jp_condition,
    );
    Ok(())
}

/// Every cross-check at `params`, on as many threads as there are cores.
///
/// # Errors
/// A [`ModelError`] if a derivation refuses a configuration it should
/// accept (the grid avoids the singular sets it knows of).
pub fn model_checks(params: &RobotParams) -> Result<Vec<Check>, ModelError> {
    let threads = std::thread::available_parallelism().map_or(1, usize::from);
    model_checks_on(params, threads)
}

/// [`model_checks`] on `threads` threads, each taking a contiguous part of
/// the configurations. The result is the same whatever the count (cases
/// add, worsts are maxima); of several errors, the first configuration's.
///
/// # Errors
/// As [`model_checks`].
pub fn model_checks_on(params: &RobotParams, threads: usize) -> Result<Vec<Check>, ModelError> {
    let configs = configurations();
    let part = configs.len().div_ceil(threads.max(1));
    let parts: Vec<Result<Worsts, ModelError>> = std::thread::scope(|s| {
        let handles: Vec<_> = configs
            .chunks(part)
            .map(|chunk| s.spawn(move || Worsts::over(params, chunk)))
            .collect();
        handles
            .into_iter()
            .map(|h| {
                h.join()
                    .unwrap_or_else(|panic| std::panic::resume_unwind(panic))
            })
            .collect()
    });
    let mut w = Worsts::new();
    for p in parts {
        w.merge(&p?);
    }
    let check = |name, compared, w: Worst| Check {
        name,
        compared,
        cases: w.cases,
        worst_rel_diff: w.value,
        tolerance: AGREEMENT_REL_TOL,
        passed: w.value <= AGREEMENT_REL_TOL,
    };
    Ok(vec![
        check("inertia", "Eq. 45 vs Lagrangian SᵀMS", w.inertia),
        check(
            "inertia, no wheels",
            "Eq. 47 vs Lagrangian (massless chains)",
            w.inertia_no_wheels,
        ),
        check("joint rates", "Eqs. 13–15 vs rolling constraints", w.rates),
        check(
            "operational force",
            "Eq. 44 (E3 restored) vs Lagrangian",
            w.force,
        ),
        check(
            "wall impulse",
            "Eq. 62 vs constrained-impulse KKT",
            w.impulse,
        ),
        check("actuator torque ÷ cond", "Eq. 52 vs Lagrangian", w.torque),
        check(
            "orthogonal complement ÷ cond",
            "Eqs. 26–27 vs Eq. 53 / Lagrangian",
            w.noc,
        ),
    ])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_grid_is_the_paper_configurations_then_twelve_cubed() {
        let c = configurations();
        assert_eq!(
            c.len(),
            crate::PAPER_CONFIGURATIONS_DEG.len() + 12 * 12 * 12
        );
        assert_eq!(c[crate::PAPER_CONFIGURATIONS_DEG.len()], [0.0, 0.0, 0.0]);
        assert_eq!(c.last(), Some(&[330.0, 330.0, 330.0]));
    }

    #[test]
    fn the_checks_are_the_same_on_any_number_of_threads() {
        let p = RobotParams::default();
        let one = model_checks_on(&p, 1).unwrap();
        for threads in [2, 3, 7] {
            assert_eq!(
                model_checks_on(&p, threads).unwrap(),
                one,
                "{threads} threads"
            );
        }
    }

    #[test]
    fn a_nan_difference_fails_the_check_whatever_came_before() {
        let mut w = Worst::new();
        w.add(1e-14);
        w.add(f64::NAN);
        w.add(1e-15);
        assert!(w.value.is_nan() && w.cases == 3);
    }

    #[test]
    fn differences_are_relative_to_the_largest_magnitude() {
        assert!((rel(&[100.0, 1.0], &[101.0, 1.0]) - 1.0 / 101.0).abs() < 1e-15);
        // tiny quantities are compared against a floor of 1e-9, not blown up
        assert!(rel(&[1e-20], &[2e-20]) < 1e-10);
    }
}
