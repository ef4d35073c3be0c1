//! The verdict: a pure function of the mode, the tolerances, what was
//! measured and what was predicted. One failure line per check not met;
//! a non-finite error always fails its check.

use crate::consistency::{ImpactLaw, ImpactResiduals};
use crate::predict::{Errors, Predictions, rel};
use crate::report::{Measured, Reference, ReferenceModel};
use crate::scene::{RestitutionMode, Tolerances};
use caster_subject::EngineBounce;

/// `|x| <= tol`, and false for NaN: a non-finite result must fail its check.
fn within(x: f64, tol: f64) -> bool {
    x.abs() <= tol
}

/// The restitution mode a scene is judged in: a subject whose own bounce
/// claims `e` ([`EngineBounce::Exact`]) is judged in engine mode as the
/// harness's bounce is.
fn judged_mode(mode: RestitutionMode, bounce: EngineBounce) -> RestitutionMode {
    match (mode, bounce) {
        (RestitutionMode::Engine, EngineBounce::Exact) => RestitutionMode::Harness,
        _ => mode,
    }
}

/// What a scene is judged against: the impulse's reference, for a
/// held-level root the two-mass explanation when the engine bounces and the
/// exact (planar) model otherwise, for a free root the spatial model's
/// two-mass explanation and the spatial model; the twist's, the exact model
/// held level and the spatial model free, judged unless the engine bounces.
/// A subject whose own bounce claims `e` ([`EngineBounce::Exact`]) is
/// judged in engine mode as the harness's bounce is.
#[must_use]
pub fn reference(
    mode: RestitutionMode,
    bounce: EngineBounce,
    predicted: &Predictions,
) -> Reference {
    let mode = judged_mode(mode, bounce);
    let (impulse_n_s, impulse_model) = match (mode, &predicted.spatial) {
        (RestitutionMode::Engine, Some(spatial)) => {
            (spatial.two_mass.impulse_n_s, ReferenceModel::SpatialTwoMass)
        }
        (RestitutionMode::Engine, None) => {
            (predicted.two_mass.impulse_n_s, ReferenceModel::TwoMass)
        }
        (_, Some(spatial)) => (spatial.impact.wall_impulse_n_s, ReferenceModel::Spatial),
        (_, None) => (predicted.exact.impulse_n_s, ReferenceModel::Exact),
    };
    let (twist_after, twist_model) = match &predicted.spatial {
        Some(spatial) => (spatial.impact.twist_after, ReferenceModel::Spatial),
        None => (predicted.exact.twist_after, ReferenceModel::Exact),
    };
    Reference {
        impulse_model,
        impulse_n_s,
        twist_model,
        twist_after,
        twist_judged: mode != RestitutionMode::Engine,
    }
}

/// A wheel sliding faster than this fraction of the wall contact's
/// approach speed in the state before an impact means the robot does not
/// arrive rolling, which both exact references assume (the planar model's
/// twist; the spatial model's `rolling_velocity` of it). The first impact
/// always arrives rolling (the robot is set rolling); a later one of a
/// repeated-impact scene may not, and is then judged by its residuals.
/// Measured on the repeated-impact scenes: slips up to 1.2e-2 of `|v_n|`
/// (Rapier's contact creep after the casters turn, μ = 1000) left the
/// reference within 9.4e-4 of the impulse; a wheel sliding at its approach
/// speed (0.77 m/s at 0.73 m/s, a free root with μ = 1.5) put it 4.7 %
/// off. (The spatial model would take sliding wheels, but not the
/// engine's measured 12-velocity as it stands: its heave and creep read
/// as wheels moving into the ground or not rolling.)
pub const ROLLING_SLIP_FRACTION: f64 = 2e-2;

/// Whether a robot whose fastest wheel slips at `slip_m_per_s` arrives
/// rolling at a contact approaching at `normal_velocity_m_per_s`.
#[must_use]
pub fn arrives_rolling(slip_m_per_s: f64, normal_velocity_m_per_s: f64) -> bool {
    slip_m_per_s <= ROLLING_SLIP_FRACTION * normal_velocity_m_per_s.abs()
}

/// The laws a scene judged by its residuals must keep: those its pair
/// impulses measure exactly whatever the contact's shape (the balance of
/// the contacts' whole wrenches, their sums against pull and the cone,
/// energy). The per-point laws (approach after, complementarity,
/// maximum dissipation) read a wheel's velocity at its lowest point, which
/// a rocking line contact does not have: measured, not judged, there.
pub const JUDGED_LAWS: [ImpactLaw; 4] = [
    ImpactLaw::Momentum,
    ImpactLaw::NoPull,
    ImpactLaw::Cone,
    ImpactLaw::Energy,
];

/// Every law of [`JUDGED_LAWS`] a scene judged by its residuals breaks, one
/// line each. The two restitution laws are measured, not judged: the
/// harness's bounce is Poisson's law by construction, and with friction at
/// several contacts Newton's and Poisson's laws differ (neither is then an
/// engine's error).
#[must_use]
pub fn by_residuals(residuals: &ImpactResiduals) -> Vec<String> {
    residuals
        .rows()
        .into_iter()
        .filter(|row| JUDGED_LAWS.contains(&row.law) && !row.kept)
        .map(|row| format!("residual {}: the law is broken", row.phrase()))
        .collect()
}

/// Every check the scene fails, one line each (empty: it passes). A
/// subject whose own bounce claims `e` ([`EngineBounce::Exact`]) is judged
/// in engine mode as the harness's bounce is.
#[must_use]
// The scene's law (mode, bounce, e), its tolerances and the four results
// it is judged on, each its own pure input.
#[allow(clippy::too_many_arguments)]
pub fn judge(
    mode: RestitutionMode,
    bounce: EngineBounce,
    restitution: f64,
    tol: &Tolerances,
    measured: &Measured,
    predicted: &Predictions,
    errors: &Errors,
    residuals: &ImpactResiduals,
) -> Vec<String> {
    let judged = self::reference(mode, bounce, predicted);
    let mode = judged_mode(mode, bounce);
    let mut failures = Vec::new();
    let total = measured.impulse_n_s;
    let (reference, name) = (judged.impulse_n_s, judged.impulse_model);
    let impulse_err = rel(total, reference);
    if !within(impulse_err, tol.impulse_rel) {
        failures.push(format!(
            "impulse {total:.6} N·s is {:+.4} % from {name} ({reference:.6} N·s); tolerance {} %",
            impulse_err * 100.0,
            tol.impulse_rel * 100.0
        ));
    }
    if judged.twist_judged {
        if !within(errors.twist_rel, tol.twist_rel) {
            failures.push(format!(
                "post-impact twist is {:.4} % of |v_C⁻| from {}'s (ω scaled by the bumper radius); tolerance {} %",
                errors.twist_rel * 100.0,
                judged.twist_model,
                tol.twist_rel * 100.0
            ));
        }
        // The planar momentum check reads [I_uu] with the wheels rolling:
        // for a free root the ground also takes horizontal impulses and
        // wheels lift, so it does not apply (docs/spatial.md); the balance
        // in the 12 velocities does, with every contact's impulse.
        if predicted.spatial.is_some() && !within(residuals.momentum, tol.momentum_rel) {
            failures.push(format!(
                "the momentum balance in the 12 velocities leaves {:.4} % of the wall's velocity change unexplained by the contact impulses; tolerance {} %",
                residuals.momentum * 100.0,
                tol.momentum_rel * 100.0
            ));
        }
        if predicted.spatial.is_none() && !within(errors.momentum_rel, tol.momentum_rel) {
            failures.push(format!(
                "the measured momentum change implies {:.6} N·s, {:+.4} % from the summed contact impulse; tolerance {} %",
                measured.momentum_impulse_n_s,
                errors.momentum_rel * 100.0,
                tol.momentum_rel * 100.0
            ));
        }
    }
    if mode == RestitutionMode::Harness
        && !within(
            measured.effective_restitution - restitution,
            tol.restitution_abs,
        )
    {
        failures.push(format!(
            "effective restitution {:.5} vs e = {restitution}; tolerance {}",
            measured.effective_restitution, tol.restitution_abs
        ));
    }
    failures
}
