//! The contact laws step by step (Signorini, Coulomb), energy and the two
//! restitution laws, and what they are relative to.

use caster_model::kinematics::CHAINS;
use caster_model::planar::rotate;
use caster_model::spatial::SpatialModel;
use caster_subject::{Precision, SimState};
use nalgebra::Vector3;
use serde::Serialize;

use super::{ImpactLog, ImpactSetting, vectors};
use crate::error::{ResidualsError, RunError};

/// A law an impact is checked for, with its tolerance and why.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum ImpactLaw {
    /// The generalized momentum balance in the 12 velocities.
    Momentum,
    /// No pulling normal impulse.
    NoPull,
    /// No contact that took impulse still approaching after the impact.
    ApproachAfter,
    /// No impulse at a contact that separates (beyond its restitution).
    Complementarity,
    /// Friction inside the cone.
    Cone,
    /// A sliding contact's friction on its cone, against its slip.
    MaximumDissipation,
    /// No energy gained.
    Energy,
    /// The wall's normal velocity after, against `−e v_n`.
    NewtonRestitution,
    /// The restitution impulse against `e` times the compression impulse.
    PoissonRestitution,
}

/// Every law, in the order reports show them.
pub const IMPACT_LAWS: [ImpactLaw; 9] = [
    ImpactLaw::Momentum,
    ImpactLaw::NoPull,
    ImpactLaw::ApproachAfter,
    ImpactLaw::Complementarity,
    ImpactLaw::Cone,
    ImpactLaw::MaximumDissipation,
    ImpactLaw::Energy,
    ImpactLaw::NewtonRestitution,
    ImpactLaw::PoissonRestitution,
];

impl ImpactLaw {
    /// The law's name in reports.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Momentum => "momentum",
            Self::NoPull => "no-pull",
            Self::ApproachAfter => "approach-after",
            Self::Complementarity => "complementarity",
            Self::Cone => "friction-cone",
            Self::MaximumDissipation => "maximum-dissipation",
            Self::Energy => "energy",
            Self::NewtonRestitution => "newton-restitution",
            Self::PoissonRestitution => "poisson-restitution",
        }
    }

    /// The law's field in a report's `residuals` (`report.json`), the
    /// serialized name of its [`ImpactResiduals`](super::ImpactResiduals)
    /// field: what a reader of the file (the report site) looks it up by.
    #[must_use]
    pub fn report_key(self) -> &'static str {
        match self {
            Self::Momentum => "momentum",
            Self::NoPull => "no_pull",
            Self::ApproachAfter => "approach_after",
            Self::Complementarity => "complementarity",
            Self::Cone => "cone",
            Self::MaximumDissipation => "maximum_dissipation",
            Self::Energy => "energy_gain",
            Self::NewtonRestitution => "newton_restitution",
            Self::PoissonRestitution => "poisson_restitution",
        }
    }

    /// Whether `residual` keeps the law: `|residual| ≤` its tolerance (a
    /// NaN does not).
    #[must_use]
    pub fn keeps(self, residual: f64) -> bool {
        self.keeps_at(residual, Precision::Float64)
    }

    /// Whether `residual` keeps the law for an engine of `precision`.
    #[must_use]
    pub fn keeps_at(self, residual: f64, precision: Precision) -> bool {
        residual.abs() <= self.tolerance_at(precision)
    }

    /// The law's tolerance for an engine of `precision`: a float32
    /// engine's rounding laws (no pull, the cone) get
    /// `ROUNDING_TOLERANCE_F32` (1e-6); every other law's is the same.
    #[must_use]
    pub fn tolerance_at(self, precision: Precision) -> f64 {
        match (self, precision) {
            (Self::NoPull | Self::Cone, Precision::Float32) => ROUNDING_TOLERANCE_F32,
            _ => self.tolerance(),
        }
    }

    /// How far the residual may be from zero for the engine to keep the
    /// law, and why (each a named constant of `docs/validation.md`).
    #[must_use]
    pub fn tolerance(self) -> f64 {
        match self {
            Self::Momentum => MOMENTUM_TOLERANCE,
            Self::NoPull | Self::Cone => ROUNDING_TOLERANCE,
            Self::ApproachAfter => APPROACH_AFTER_TOLERANCE,
            Self::Complementarity => COMPLEMENTARITY_TOLERANCE,
            Self::MaximumDissipation => DISSIPATION_TOLERANCE,
            Self::Energy => ENERGY_TOLERANCE,
            Self::NewtonRestitution | Self::PoissonRestitution => RESTITUTION_TOLERANCE,
        }
    }
}

/// The momentum balance is taken with each step's Jacobians and the
/// platform's rotation and travel removed; what it leaves out is the
/// velocity-product terms (`∂T/∂φ`, the angular momentum about a moving
/// `C`) and the platform's tilt, each of order `|ν|·T` over an impact of
/// duration `T`: at most 3.9e-3 of the wall's velocity change on the
/// judged subject's 111 scenes (measured: `docs/validation.md`).
pub const MOMENTUM_TOLERANCE: f64 = 1e-2;
/// A pulling impulse and friction beyond the cone are what no engine
/// computes on purpose (each projects onto its cone): only rounding.
pub const ROUNDING_TOLERANCE: f64 = 1e-9;
/// The same for an engine that computes in float32 (Newton on Warp): its
/// unit roundoff is 6e-8, and a contact's friction projected onto its cone
/// and summed over a step's contacts rounds to a few of it (Newton Steel:
/// at most 1.5e-8 over the 129 scenes, measured); 1e-6 is sixteen units.
pub const ROUNDING_TOLERANCE_F32: f64 = 1e-6;
/// The episode ends once the wall's normal velocity is within
/// [`crate::episode::COMPRESSION_END_FRACTION`] (1e-3) of zero; a soft
/// contact still recovers a little penetration then.
pub const APPROACH_AFTER_TOLERANCE: f64 = 1e-2;
/// A soft contact (Rapier's, MuJoCo's) pushes out its penetration over
/// steps, so a contact may carry impulse while it separates slowly.
pub const COMPLEMENTARITY_TOLERANCE: f64 = 1e-2;
/// A sliding contact's friction may lag its slip's direction by a step.
pub const DISSIPATION_TOLERANCE: f64 = 1e-2;
/// Kinetic energy read from the engine's bodies and potential from `C`'s
/// height alone (the tilt's share left out).
pub const ENERGY_TOLERANCE: f64 = 1e-3;
/// As the harness's own restitution check (`restitution_abs`, 0.005).
pub const RESTITUTION_TOLERANCE: f64 = 5e-3;

/// A contact slides if its slip speed after a step is above this fraction
/// of the approach speed: below it every engine's sticking creep (its
/// solver's tolerance) chooses the direction, not the law.
pub const SLIDING_SPEED_FRACTION: f64 = 1e-3;

/// What every residual is relative to, and the spatial model at every
/// state of the impact (index 0 the state before, `k` after step `k`).
pub(super) struct Scale {
    /// The wall impulse, the engine's plus the harness's push (N·s).
    pub impulse_n_s: f64,
    /// `|v_n⁻|` at the wall (m/s).
    pub speed_m_per_s: f64,
    /// The wall's normal velocity after the impact (m/s).
    pub normal_velocity_after_m_per_s: f64,
    /// The model at each state.
    pub models: Vec<SpatialModel>,
}

impl Scale {
    pub(super) fn of(setting: &ImpactSetting<'_>, log: &ImpactLog<'_>) -> Result<Self, RunError> {
        let impulse_n_s: f64 = log
            .steps
            .iter()
            .map(|s| s.observation.wall.normal_n_s + s.push_n_s)
            .sum();
        let v_pre = log.pre_normal_velocity_m_per_s;
        let after = log
            .steps
            .last()
            .map_or(v_pre, |s| s.observation.contact_normal_velocity_m_per_s);
        // A wall impulse means at least one step.
        if !(impulse_n_s > 0.0 && v_pre < 0.0) {
            return Err(RunError::Residuals(ResidualsError::NoImpact {
                impulse_n_s,
                normal_velocity_m_per_s: v_pre,
            }));
        }
        let states = std::iter::once(&log.pre.state)
            .chain(log.steps.iter().map(|s| &s.observation.now.state));
        let models = states
            .map(|s| setting.model(&s.chains.map(|c| c.phi_rad)))
            .collect::<Result<_, _>>()?;
        Ok(Self {
            impulse_n_s,
            speed_m_per_s: -v_pre,
            normal_velocity_after_m_per_s: after,
            models,
        })
    }

    /// `(v_n⁺ + e v_n⁻)/|v_n⁻|`.
    pub(super) fn newton(&self, setting: &ImpactSetting<'_>) -> f64 {
        let e = setting.claimed_restitution();
        (self.normal_velocity_after_m_per_s - e * self.speed_m_per_s) / self.speed_m_per_s
    }
}

/// A body-frame vector of `state` in the world (yaw only: the level frame).
fn to_world(state: &SimState, v: &Vector3<f64>) -> Vector3<f64> {
    let [x, y] = rotate(state.heading_rad, [v.x, v.y]);
    Vector3::new(x, y, v.z)
}

/// The worst value of each contact law over the impact.
#[derive(Debug, Default)]
pub(super) struct ContactLaws {
    pub no_pull: f64,
    pub approach_after: f64,
    pub complementarity: f64,
    pub cone: f64,
    pub maximum_dissipation: Option<f64>,
}

impl ContactLaws {
    fn sliding(&mut self, residual: f64) {
        self.maximum_dissipation = Some(self.maximum_dissipation.unwrap_or(0.0).max(residual));
    }
}

/// One contact in one step: its impulses (world), its friction, its normal
/// velocity before and after (m/s), its slip velocity after (world) and
/// its restitution.
struct ContactInStep {
    normal_n_s: f64,
    tangential_sum_n_s: f64,
    tangential: Vector3<f64>,
    mu: f64,
    normal_before: f64,
    normal_after: f64,
    slip_after: Vector3<f64>,
    restitution: f64,
}

/// Signorini and Coulomb, step by step, and the approach after.
pub(super) fn contact_laws(
    setting: &ImpactSetting<'_>,
    log: &ImpactLog<'_>,
    scale: &Scale,
) -> ContactLaws {
    let (j, v) = (scale.impulse_n_s, scale.speed_m_per_s);
    let mut out = ContactLaws::default();
    let mut took = [false; 1 + CHAINS];
    let mut before = (&log.pre.state, log.pre_normal_velocity_m_per_s);
    for (k, step) in log.steps.iter().enumerate() {
        let contacts = contacts_in_step(setting, before, step, &scale.models[k..=k + 1]);
        for (c, x) in contacts.iter().enumerate() {
            took[c] |= x.normal_n_s > 0.0;
            out.no_pull = out.no_pull.max((-x.normal_n_s).max(0.0) / j);
            out.cone = out
                .cone
                .max((x.tangential_sum_n_s - x.mu * x.normal_n_s).max(0.0) / j);
            let separation = x.normal_after + x.restitution * x.normal_before.min(0.0);
            let both = (x.normal_n_s / j).min(separation.max(0.0) / v);
            out.complementarity = out.complementarity.max(both.max(0.0));
            let slip = x.slip_after.norm();
            if x.normal_n_s > 0.0 && slip > SLIDING_SPEED_FRACTION * v {
                // The dissipation short of the most the cone allows,
                // `μ P_n |s| + P_t·s ≥ 0`, over `J |v_n⁻|`.
                let gap = x.mu * x.normal_n_s * slip + x.tangential.dot(&x.slip_after);
                out.sliding(gap.max(0.0) / (j * v));
            }
        }
        before = (
            &step.observation.now.state,
            step.observation.contact_normal_velocity_m_per_s,
        );
    }
    let last = scale.models.len() - 1;
    let after = normal_velocities(before, &scale.models[last]);
    for (c, v_after) in after.iter().enumerate() {
        if took[c] {
            out.approach_after = out.approach_after.max((-v_after).max(0.0) / v);
        }
    }
    out
}

/// Each contact's normal velocity in a state (wall, then the wheels; m/s,
/// positive separating), given the state and its wall contact's normal
/// velocity as the run measured it (`Observation`).
fn normal_velocities((state, wall): (&SimState, f64), model: &SpatialModel) -> [f64; 1 + CHAINS] {
    let nu = caster_model::spatial::Velocity::from(state.spatial_velocity);
    let wheels = model.wheel_contact_velocities(&nu);
    let mut out = [wall; 1 + CHAINS];
    for i in 0..CHAINS {
        out[1 + i] = wheels[i].z;
    }
    out
}

/// The wall and each wheel in one step, from the state before it (with its
/// wall contact's normal velocity); `models` at the states before and after it.
fn contacts_in_step(
    setting: &ImpactSetting<'_>,
    before: (&SimState, f64),
    step: &super::ContactStep,
    models: &[SpatialModel],
) -> [ContactInStep; 1 + CHAINS] {
    let o = &step.observation;
    let after = &o.now.state;
    let v0 = normal_velocities(before, &models[0]);
    let v1 = normal_velocities((after, o.contact_normal_velocity_m_per_s), &models[1]);
    let mu_ground = setting.settings.ground_friction();
    let wall_slip = wall_slip(setting, after, &models[1]);
    std::array::from_fn(|c| {
        let (pair, mu, slip, e) = if c == 0 {
            let e = setting.contact_restitution();
            (o.wall, setting.wall_friction, wall_slip, e)
        } else {
            let [x, y] = o.wheel_slip_m_per_s[c - 1];
            (o.wheels[c - 1], mu_ground, Vector3::new(x, y, 0.0), 0.0)
        };
        let (_, tangential) = vectors(&pair);
        // The harness's push is not a contact impulse (it is the
        // restitution Poisson's law adds): the contact laws read the engine's.
        ContactInStep {
            normal_n_s: pair.normal_n_s,
            tangential_sum_n_s: pair.tangential_n_s,
            tangential,
            mu,
            normal_before: v0[c],
            normal_after: v1[c],
            slip_after: slip,
            restitution: e,
        }
    })
}

/// The bumper's contact point's velocity along the wall (world; m/s).
fn wall_slip(setting: &ImpactSetting<'_>, state: &SimState, model: &SpatialModel) -> Vector3<f64> {
    let nu = caster_model::spatial::Velocity::from(state.spatial_velocity);
    let contact = setting.contact(state);
    let v = model.platform_point_jacobian(&contact.point_in_body) * nu;
    let n = Vector3::new(contact.normal_in_body.x, contact.normal_in_body.y, 0.0);
    to_world(state, &(v - n * n.dot(&v)))
}

/// `(E⁺ − E⁻)/T⁻` where positive, `E = T + m g z_C`.
pub(super) fn energy_gain(setting: &ImpactSetting<'_>, log: &ImpactLog<'_>) -> f64 {
    let mass_kg = total_mass_kg(setting);
    let g = setting.settings.gravity_m_per_s2;
    let energy =
        |s: &crate::episode::Snapshot| s.kinetic_energy_j + mass_kg * g * s.state.position_m[2];
    let post = log.steps.last().map_or(log.pre, |s| &s.observation.now);
    let t0 = log.pre.kinetic_energy_j;
    ((energy(post) - energy(log.pre)) / t0).max(0.0)
}

/// The seven bodies' mass (kg).
pub(super) fn total_mass_kg(setting: &ImpactSetting<'_>) -> f64 {
    let p = setting.params;
    p.platform_mass_kg + 3.0 * (p.link_mass_kg + p.wheel_mass_kg)
}

/// `Λ_r/Λ_c − e`: the compression impulse `Λ_c` up to the step in which
/// the wall's normal velocity crosses zero, that step split in proportion
/// to its velocity change (exact if the step's effective mass is
/// constant); an impact that never crosses is all compression.
pub(super) fn poisson(setting: &ImpactSetting<'_>, log: &ImpactLog<'_>, scale: &Scale) -> f64 {
    let mut v_prev = -scale.speed_m_per_s;
    let mut so_far = 0.0;
    let mut compression = None;
    for s in log.steps {
        let p = s.observation.wall.normal_n_s + s.push_n_s;
        let v = s.observation.contact_normal_velocity_m_per_s;
        if compression.is_none() && v_prev < 0.0 && v >= 0.0 {
            compression = Some(so_far + p * (-v_prev / (v - v_prev)));
        }
        so_far += p;
        v_prev = v;
    }
    let lambda_c = compression.unwrap_or(so_far);
    (scale.impulse_n_s - lambda_c) / lambda_c - setting.claimed_restitution()
}
