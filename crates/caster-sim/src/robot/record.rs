//! The engine settings in force, recorded with every result.

use super::*;

/// The rapier version this crate is compiled against: the workspace pins
/// `=0.36.1`; a build of `adapters/rapier` sets `CASTER_RAPIER_VERSION` to
/// the release it resolved (`scripts/install-rapier.sh`).
pub const RAPIER_VERSION: &str = match option_env!("CASTER_RAPIER_VERSION") {
    Some(v) => v,
    None => "0.36.1",
};

/// Every engine parameter that can change the simulated physics, as the
/// engine holds them: recorded next to every result.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct EngineRecord {
    /// The Rapier version (`rapier3d-f64`, or `rapier3d` for the f32 subject).
    pub rapier: &'static str,
    /// The build: "f64, enhanced-determinism" here; the f32 subject names
    /// its build, its loader and where its inertia came from.
    pub float: &'static str,
    /// Time step (s).
    pub dt_s: f64,
    /// `num_solver_iterations` (substeps).
    pub num_solver_iterations: usize,
    /// `num_internal_stabilization_iterations`.
    pub num_internal_stabilization_iterations: usize,
    /// `num_internal_pgs_iterations`.
    pub num_internal_pgs_iterations: usize,
    /// `contact_softness` (natural frequency Hz, damping ratio).
    pub contact_softness: [f64; 2],
    /// `static_contact_softness` (natural frequency Hz, damping ratio);
    /// left out for a release without it (before 0.35: `contact_softness`
    /// is every contact's).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub static_contact_softness: Option<[f64; 2]>,
    /// `warmstart_coefficient`.
    pub warmstart_coefficient: f64,
    /// `normalized_allowed_linear_error` (m).
    pub normalized_allowed_linear_error: f64,
    /// `normalized_prediction_distance` (m).
    pub normalized_prediction_distance: f64,
    /// `normalized_max_corrective_velocity` (m/s).
    pub normalized_max_corrective_velocity: f64,
    /// `contact_recycling` (each of these three left out for a release
    /// without it: before 0.35).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub contact_recycling: Option<bool>,
    /// `contact_clustering`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub contact_clustering: Option<bool>,
    /// `friction_in_bias_pass`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub friction_in_bias_pass: Option<bool>,
    /// `max_ccd_substeps`.
    pub max_ccd_substeps: usize,
    /// `friction_model` (its Debug form).
    pub friction_model: String,
    /// Gravity (m/s²), world frame.
    pub gravity_m_per_s2: [f64; 3],
    /// DoF damping actually in force (max over DoFs; on impulse joints
    /// the damping of the zero-velocity motor on each free axis).
    pub max_joint_damping: f64,
    /// On impulse joints only: the joints' softness (natural frequency Hz,
    /// damping ratio), Rapier's default for every joint.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub joint_softness: Option<[f64; 2]>,
    /// The project's own settings.
    pub settings: EngineSettings,
}

impl SimRobot {
    /// What the engine is running with.
    #[must_use]
    pub fn engine_record(&self) -> EngineRecord {
        let ip = &self.world.integration_parameters;
        let [contact_recycling, contact_clustering, friction_in_bias_pass] =
            compat::contact_switches(ip);
        let max_joint_damping = match self.joints {
            Joints::Multibody => {
                let (mb, _) = self.multibody();
                mb.damping().iter().fold(0.0, |m: f64, x| m.max(x.abs()))
            }
            Joints::Impulse => self.settings.joint_damping,
        };
        EngineRecord {
            rapier: RAPIER_VERSION,
            float: "f64, enhanced-determinism",
            dt_s: ip.dt,
            num_solver_iterations: ip.num_solver_iterations,
            num_internal_stabilization_iterations: ip.num_internal_stabilization_iterations,
            num_internal_pgs_iterations: ip.num_internal_pgs_iterations,
            contact_softness: [
                ip.contact_softness.natural_frequency,
                ip.contact_softness.damping_ratio,
            ],
            static_contact_softness: compat::static_softness_record(ip),
            warmstart_coefficient: ip.warmstart_coefficient,
            normalized_allowed_linear_error: ip.normalized_allowed_linear_error,
            normalized_prediction_distance: ip.normalized_prediction_distance,
            normalized_max_corrective_velocity: ip.normalized_max_corrective_velocity,
            contact_recycling,
            contact_clustering,
            friction_in_bias_pass,
            max_ccd_substeps: ip.max_ccd_substeps,
            friction_model: format!("{:?}", ip.friction_model),
            gravity_m_per_s2: self.world.gravity.into(),
            max_joint_damping,
            joint_softness: (self.joints == Joints::Impulse).then(|| {
                let soft = build::joint_softness(&self.settings)
                    .unwrap_or_else(SpringCoefficients::<f64>::joint_defaults);
                [soft.natural_frequency, soft.damping_ratio]
            }),
            settings: self.settings,
        }
    }
}

/// `settings` with every Rapier solver setting at Rapier's own default
/// (`IntegrationParameters::default()`: substeps, stabilization and PGS
/// iterations, contact recycling; the optional ones unset): the engine as
/// it comes, what a measured Rapier subject's `defaults` profile runs. The
/// scene's physics (time step, friction, root, shapes) is kept.
#[must_use]
pub fn with_rapier_defaults(settings: &EngineSettings) -> EngineSettings {
    let ip = IntegrationParameters::default();
    EngineSettings {
        substeps: ip.num_solver_iterations,
        stabilization_iterations: ip.num_internal_stabilization_iterations,
        pgs_iterations: ip.num_internal_pgs_iterations,
        contact_recycling: compat::default_contact_recycling(settings.contact_recycling),
        ..*settings
    }
    .with_rapier_options_unset()
}
