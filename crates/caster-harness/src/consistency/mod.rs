//! An impact's physical-consistency residuals, from the engine's own
//! numbers: the states before and after and every step's contact impulses
//! (wall and each wheel, normal and tangential) the subject reports. No
//! reference model is needed, so every scene on every subject carries
//! them, beside its exact reference where one exists (the scoring of
//! contact solutions by model-agnostic residuals, as in ContactBench, Le
//! Lidec et al., T-RO 2024).
//!
//! The laws (`docs/validation.md`, "Residuals"):
//! * **momentum**: the generalized momentum balance in the 12 velocities
//!   (the spatial model's mass matrix and Jacobians at each step's
//!   configuration, gravity and joint damping included), `momentum.rs`;
//! * **Signorini**: no pulling normal impulse (`no_pull`), no contact that
//!   took impulse still approaching after the impact (`approach_after`),
//!   no impulse at a contact that separates beyond its restitution
//!   (`complementarity`), step by step;
//! * **Coulomb**: every contact's friction inside its cone (`cone`), and a
//!   sliding contact's friction on the cone against its slip
//!   (`maximum_dissipation`), step by step;
//! * **energy**: no energy gained (Poisson's restitution with `e ≤ 1`
//!   never gains), gravity's potential counted;
//! * **restitution**: the wall's normal velocity after against `−e v_n`
//!   (Newton) and the restitution impulse against `e` times the
//!   compression impulse (Poisson), each signed.

mod laws;
mod momentum;

use caster_model::planar::rotate;
use caster_model::spatial::{SpatialModel, SpatialWallContact};
use caster_model::{RobotParams, WallContact};
use caster_subject::{EngineSettings, PairImpulse, Precision, SimState};
use nalgebra::Vector2;
use serde::Serialize;

use crate::episode::{Observation, Snapshot};
use crate::error::RunError;
use crate::scene::RestitutionMode;

pub use laws::{IMPACT_LAWS, ImpactLaw};

/// One engine step of the impact, as the harness read it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactStep {
    /// What the step showed (the state after it, the wall's impulse).
    pub observation: Observation,
    /// The harness's restitution push applied in this step (N·s, along the
    /// wall normal at the contact; 0 if none).
    pub push_n_s: f64,
}

/// The steps of one impact: the state just before it and every step to
/// its end (the last step's state is the state after).
#[derive(Debug, Clone, Copy)]
pub struct ImpactLog<'a> {
    /// The last state without wall impulse.
    pub pre: &'a Snapshot,
    /// Every step after it, to the end of the episode.
    pub steps: &'a [ContactStep],
    /// The wall contact's normal velocity in the state before, as each
    /// step's [`Observation`] carries it after the step (m/s, negative
    /// approaching).
    pub pre_normal_velocity_m_per_s: f64,
}

/// What the residuals are measured against: the robot, the engine's
/// settings in force, the wall and the restitution law claimed.
#[derive(Debug, Clone, Copy)]
pub struct ImpactSetting<'a> {
    /// The robot.
    pub params: &'a RobotParams,
    /// The engine settings of the impact (gravity, ground friction, joint
    /// damping, root, roll/pitch inertia).
    pub settings: &'a EngineSettings,
    /// The bumper's contact point, body frame, from `C` (m).
    pub contact_in_body_m: [f64; 2],
    /// The wall's normal, world, from the wall into the robot.
    pub normal_in_world: [f64; 2],
    /// The wall's friction coefficient (the bumper has none; the rule is max).
    pub wall_friction: f64,
    /// Who bounces.
    pub mode: RestitutionMode,
    /// The scene's coefficient of restitution.
    pub restitution: f64,
}

impl ImpactSetting<'_> {
    /// The restitution the impact claims: 0 for a plastic wall.
    #[must_use]
    pub fn claimed_restitution(&self) -> f64 {
        match self.mode {
            RestitutionMode::Plastic => 0.0,
            _ => self.restitution,
        }
    }

    /// The engine's own restitution at the wall contact (engine mode only).
    fn contact_restitution(&self) -> f64 {
        match self.mode {
            RestitutionMode::Engine => self.restitution,
            _ => 0.0,
        }
    }

    /// The spatial model at steering angles `phi_rad`, with the engine's
    /// roll/pitch inertia.
    fn model(&self, phi_rad: &[f64; 3]) -> Result<SpatialModel, RunError> {
        let geometry = crate::spatial::geometry(self.params, self.settings);
        SpatialModel::new(self.params, &geometry, phi_rad).map_err(|e| RunError::Spatial(e.into()))
    }

    /// The wall contact in `state`'s body frame, at the bumper's height.
    fn contact(&self, state: &SimState) -> SpatialWallContact {
        let [nx, ny] = rotate(-state.heading_rad, self.normal_in_world);
        let contact = WallContact {
            contact_in_body: Vector2::from(self.contact_in_body_m),
            normal_in_body: Vector2::new(nx, ny),
            restitution: self.restitution,
        };
        SpatialWallContact::at_bumper_height(self.params, &contact)
    }
}

/// An impact's residuals, each relative and dimensionless: impulses to the
/// wall impulse `J`, velocities to the approach speed `|v_n⁻|`, energy to
/// the energy before, the momentum balance in the kinetic metric.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ImpactResiduals {
    /// `‖M Δν − Σ Jᵀ P − Q_g T‖_{M⁻¹} / ‖wᵀ J‖_{M⁻¹}`: the velocity change
    /// the unbalanced generalized impulse would make, relative to the one the
    /// wall impulse makes (the hold's rows left out for a held-level root).
    pub momentum: f64,
    /// The most negative normal impulse of any contact in any step, `/J`.
    pub no_pull: f64,
    /// The fastest approach, after the impact, of a contact that took
    /// impulse (the wall, a wheel into the ground), `/|v_n⁻|`.
    pub approach_after: f64,
    /// The worst step of any contact: `min(P_n/J, separation/|v_n⁻|)`, where
    /// separation is its normal velocity after the step beyond its
    /// restitution's `−e v_n` before it (impulse at a separating contact).
    pub complementarity: f64,
    /// The worst `(|P_t| − μ P_n)/J` of any contact in any step (0 inside).
    pub cone: f64,
    /// The worst dissipation short of the most the cone allows, `(μ P_n |s| +
    /// P_t·s)/(J |v_n⁻|)`, of a contact sliding after a step (slip velocity
    /// `s`): zero when the friction is on the cone against the slip, as
    /// the maximum-dissipation principle says; `None` when nothing slid.
    pub maximum_dissipation: Option<f64>,
    /// `(E⁺ − E⁻)/T⁻` where positive, `E = T + m g z_C` (0 when nothing gained).
    pub energy_gain: f64,
    /// `(v_n⁺ + e v_n⁻)/|v_n⁻|` at the wall, signed (`e` the claimed restitution).
    pub newton_restitution: f64,
    /// `Λ_r/Λ_c − e`, signed: the impulse after the wall's normal velocity
    /// crossed zero over the impulse before it (the crossing step split
    /// linearly in its velocity change).
    pub poisson_restitution: f64,
    /// The restitution claimed, `e` (0 for a plastic wall).
    pub restitution: f64,
    /// The impulses are relative to this: the engine's wall impulse plus the
    /// harness's push (N·s).
    pub wall_impulse_n_s: f64,
    /// The velocities are relative to this: `|v_n⁻|` at the wall (m/s).
    pub approach_speed_m_per_s: f64,
    /// The engine's precision, which sets the rounding laws' tolerances
    /// ([`ImpactLaw::tolerance_at`]); left out of a double-precision
    /// subject's report.
    #[serde(skip_serializing_if = "Precision::is_float64")]
    pub precision: Precision,
}

/// The residuals of the impact `log` in `setting`.
///
/// # Errors
/// [`RunError::Spatial`] if the spatial model refuses a configuration the
/// engine reached (it never does for valid parameters), or the impact has
/// no wall impulse or no approach to be relative to.
pub fn residuals(
    setting: &ImpactSetting<'_>,
    log: &ImpactLog<'_>,
) -> Result<ImpactResiduals, RunError> {
    let scale = laws::Scale::of(setting, log)?;
    let contacts = laws::contact_laws(setting, log, &scale);
    Ok(ImpactResiduals {
        momentum: momentum::balance(setting, log, &scale)?,
        no_pull: contacts.no_pull,
        approach_after: contacts.approach_after,
        complementarity: contacts.complementarity,
        cone: contacts.cone,
        maximum_dissipation: contacts.maximum_dissipation,
        energy_gain: laws::energy_gain(setting, log),
        newton_restitution: scale.newton(setting),
        poisson_restitution: laws::poisson(setting, log, &scale),
        restitution: setting.claimed_restitution(),
        wall_impulse_n_s: scale.impulse_n_s,
        approach_speed_m_per_s: scale.speed_m_per_s,
        precision: Precision::Float64,
    })
}

impl ImpactResiduals {
    /// Each law with its residual (the sign kept; laws not measured left out).
    #[must_use]
    pub fn by_law(&self) -> Vec<(ImpactLaw, f64)> {
        let mut out = vec![
            (ImpactLaw::Momentum, self.momentum),
            (ImpactLaw::NoPull, self.no_pull),
            (ImpactLaw::ApproachAfter, self.approach_after),
            (ImpactLaw::Complementarity, self.complementarity),
            (ImpactLaw::Cone, self.cone),
        ];
        if let Some(d) = self.maximum_dissipation {
            out.push((ImpactLaw::MaximumDissipation, d));
        }
        out.extend([
            (ImpactLaw::Energy, self.energy_gain),
            (ImpactLaw::NewtonRestitution, self.newton_restitution),
            (ImpactLaw::PoissonRestitution, self.poisson_restitution),
        ]);
        out
    }

    /// Every law beyond its tolerance, with its value (a NaN is beyond).
    #[must_use]
    pub fn broken(&self) -> Vec<(ImpactLaw, f64)> {
        self.rows()
            .into_iter()
            .filter(|r| !r.kept)
            .map(|r| (r.law, r.value))
            .collect()
    }

    /// Each law measured, its value, tolerance and whether it is kept.
    #[must_use]
    pub fn rows(&self) -> Vec<ResidualRow> {
        self.by_law()
            .into_iter()
            .map(|(law, value)| ResidualRow {
                law,
                value,
                tolerance: law.tolerance_at(self.precision),
                kept: law.keeps_at(value, self.precision),
            })
            .collect()
    }

    /// The laws broken, one phrase each (`friction-cone 1.0e-5 > 1e-9`),
    /// or `None` when every law is kept.
    #[must_use]
    pub fn broken_text(&self) -> Option<String> {
        let broken: Vec<String> = self
            .rows()
            .iter()
            .filter(|r| !r.kept)
            .map(ResidualRow::phrase)
            .collect();
        (!broken.is_empty()).then(|| broken.join(", "))
    }
}

/// One residual as every view shows it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ResidualRow {
    /// The law.
    pub law: ImpactLaw,
    /// Its residual (signed for the restitution laws).
    pub value: f64,
    /// Its tolerance ([`ImpactLaw::tolerance`]).
    pub tolerance: f64,
    /// Whether `|value| ≤ tolerance`.
    pub kept: bool,
}

impl ResidualRow {
    /// `momentum 7.9e-4 ≤ 1e-2` or `friction-cone 1.0e-5 > 1e-9`.
    #[must_use]
    pub fn phrase(&self) -> String {
        format!(
            "{} {:.1e} {} {:e}",
            self.law.name(),
            self.value,
            if self.kept { "≤" } else { ">" },
            self.tolerance
        )
    }
}

/// The normal and the tangential impulse vector of a pair, world.
fn vectors(p: &PairImpulse) -> (nalgebra::Vector3<f64>, nalgebra::Vector3<f64>) {
    (
        nalgebra::Vector3::from(p.normal_on_first_in_world),
        nalgebra::Vector3::from(p.tangential_on_first_in_world),
    )
}

#[cfg(test)]
mod tests {
    use super::{IMPACT_LAWS, ImpactLaw, ImpactResiduals, Precision};

    /// Every law's `report_key` is the field its residual is serialized
    /// under, read back from the JSON of residuals whose every value is
    /// distinct: a renamed field or a wrong key fails here, not silently
    /// in the report site.
    #[test]
    fn each_law_is_found_in_the_serialized_residuals_by_its_report_key() {
        let r = ImpactResiduals {
            momentum: 1.0,
            no_pull: 2.0,
            approach_after: 3.0,
            complementarity: 4.0,
            cone: 5.0,
            maximum_dissipation: Some(6.0),
            energy_gain: 7.0,
            newton_restitution: 8.0,
            poisson_restitution: 9.0,
            restitution: 10.0,
            wall_impulse_n_s: 11.0,
            approach_speed_m_per_s: 12.0,
            precision: Precision::Float32,
        };
        let json = serde_json::to_value(r).expect("residuals serialize");
        for (law, value) in r.by_law() {
            assert_eq!(
                json.get(law.report_key())
                    .and_then(serde_json::Value::as_f64),
                Some(value),
                "{}",
                law.name()
            );
        }
        assert_eq!(r.by_law().len(), IMPACT_LAWS.len());
        assert_eq!(json.get("precision"), Some(&serde_json::json!("float32")));
        let double = ImpactResiduals {
            precision: Precision::Float64,
            ..r
        };
        let json = serde_json::to_value(double).expect("residuals serialize");
        assert_eq!(
            json.get("precision"),
            None,
            "a double's report is as before"
        );
    }

    /// Friction 1e-8 of the wall impulse outside the cone is a float32
    /// engine's rounding (its unit roundoff is 6e-8) but a double engine's
    /// error (its is 1.1e-16); the laws that are not about rounding keep
    /// one tolerance whatever the precision.
    #[test]
    fn a_float32_engine_is_allowed_float32_rounding_on_the_rounding_laws_only() {
        for law in [ImpactLaw::Cone, ImpactLaw::NoPull] {
            assert!(law.keeps_at(1e-8, Precision::Float32), "{}", law.name());
            assert!(!law.keeps_at(1e-8, Precision::Float64), "{}", law.name());
            assert!(!law.keeps_at(1e-5, Precision::Float32), "{}", law.name());
        }
        for law in IMPACT_LAWS {
            if !matches!(law, ImpactLaw::Cone | ImpactLaw::NoPull) {
                assert_eq!(
                    law.tolerance_at(Precision::Float32),
                    law.tolerance_at(Precision::Float64),
                    "{}",
                    law.name()
                );
            }
        }
    }
}
