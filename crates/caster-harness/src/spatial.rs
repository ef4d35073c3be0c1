//! The spatial reference for a free root (`caster_model::spatial`): the
//! prediction a free-root scene is judged by, with every number needed to
//! recompute it.

use caster_model::spatial::{
    self, FrictionLaw, Root, SpatialGeometry, SpatialImpact, SpatialModel, SpatialWallContact,
    relaxed,
};
use caster_model::{RobotParams, WallContact};
use caster_subject::{EngineSettings, SimState};
use nalgebra::Vector3;
use serde::Serialize;

use crate::error::RunError;

/// The spatial model's prediction and its inputs.
#[derive(Debug, Clone, Serialize)]
pub struct SpatialPrediction {
    /// The ground friction coefficient the engine combines for a wheel on
    /// the ground (its `wheel_friction` under its combine rule), and the law.
    pub law: FrictionLaw,
    /// Platform roll and pitch inertia used (kg·m²).
    pub platform_roll_pitch_inertia_kg_m2: f64,
    /// Bumper contact point, body frame from `C` (m), `z` up.
    pub contact_point_in_body_m: [f64; 3],
    /// Each wheel's ground contact point, body frame from `C` (m).
    pub wheel_contact_points_in_body_m: [[f64; 3]; 3],
    /// The engine's own 12-velocity just before contact (the model's
    /// `velocity_before` is the rolling velocity of its planar twist; the
    /// difference is the engine's residual heave, tilt and slip); `None`
    /// where no engine ran (an analytic sweep point).
    pub engine_velocity_before: Option<[f64; 12]>,
    /// The two-mass explanation of the engine's own restitution for a free
    /// root: the spatial compression, then the bounce with the robot's
    /// free-flying mass.
    pub two_mass: SpatialTwoMass,
    /// The wall's compression under the convex relaxation of Coulomb's law
    /// (MuJoCo's contact law in its hard limit): the explanation of
    /// MuJoCo's free-root gap, not a reference a scene is judged by.
    pub relaxed: SpatialRelaxed,
    /// What the model gives: impulses, modes, the 12-velocity before and after.
    #[serde(flatten)]
    pub impact: SpatialImpact,
}

/// `J = Λ_c + e |v_n| m_ff`: the spatial model's compression impulse `Λ_c`,
/// then a bounce that sees no ground contact (`m_ff`, the robot's
/// free-flying effective mass at the wall). Measured on
/// `freeroot-fig11-headon-engine`: Rapier's restitution bounce implies
/// 6.1356 kg, `m_ff` is 6.1366 kg.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct SpatialTwoMass {
    /// The spatial compression impulse `Λ_c` (N·s).
    pub compression_n_s: f64,
    /// The free-flying effective mass at the wall `m_ff` (kg).
    pub free_flying_mass_kg: f64,
    /// `Λ_c + e |v_n| m_ff` (N·s).
    pub impulse_n_s: f64,
}

impl SpatialTwoMass {
    /// `Λ_c + e |v_n| m_ff` from the compression `compression_n_s`, the
    /// approach velocity, `e` and the free-flying mass.
    #[must_use]
    pub fn new(
        compression_n_s: f64,
        normal_velocity_before_m_per_s: f64,
        restitution: f64,
        free_flying_mass_kg: f64,
    ) -> Self {
        Self {
            compression_n_s,
            free_flying_mass_kg,
            impulse_n_s: compression_n_s
                + restitution * normal_velocity_before_m_per_s.abs() * free_flying_mass_kg,
        }
    }
}

/// The compression under the relaxed law (`caster_model::spatial::relaxed`,
/// `docs/upstream/mujoco-separating-contact-friction.md`), at the state and
/// friction of the Coulomb prediction beside it.
#[derive(Debug, Clone, Serialize)]
pub struct SpatialRelaxed {
    /// The wall's compression impulse (N·s).
    pub compression_n_s: f64,
    /// Each wheel's fate under the relaxed law, `F` free, `R` rolling,
    /// `G` gliding off (held while it lifts), `S` sliding.
    pub wheels: String,
}

/// The spatial prediction at the engine's state just before contact `pre`
/// (its steering angles, and the rolling velocity of its planar twist),
/// with the engine's friction and roll/pitch inertia.
///
/// # Errors
/// As [`predict_at`].
pub fn predict_spatial(
    params: &RobotParams,
    settings: &EngineSettings,
    pre: &SimState,
    contact: &WallContact,
) -> Result<SpatialPrediction, RunError> {
    let phi_rad = pre.chains.map(|c| c.phi_rad);
    let mut p = predict_at(
        params,
        settings,
        &phi_rad,
        &Vector3::from(pre.twist_in_body),
        contact,
    )?;
    p.engine_velocity_before = Some(pre.spatial_velocity);
    Ok(p)
}

/// The spatial model's 3D mass properties for `params` under `settings`:
/// the engine's platform roll/pitch inertia where it sets one (the same
/// value on both sides), else the parameters' default.
#[must_use]
pub fn geometry(params: &RobotParams, settings: &EngineSettings) -> SpatialGeometry {
    SpatialGeometry {
        platform_roll_pitch_inertia_kg_m2: settings
            .platform_roll_pitch_inertia_kg_m2
            .unwrap_or_else(|| params.platform_inertia_roll_pitch_kg_m2()),
    }
}

/// The spatial prediction at steering angles `phi_rad` for the robot
/// rolling with planar twist `u_pre` (body frame), with the engine
/// settings' ground friction and roll/pitch inertia: what a scene and a
/// sweep point are judged by.
///
/// # Errors
/// [`RunError::Spatial`] if the spatial model refuses or the rigid impact
/// has no single solution.
pub fn predict_at(
    params: &RobotParams,
    settings: &EngineSettings,
    phi_rad: &[f64; 3],
    u_pre: &Vector3<f64>,
    contact: &WallContact,
) -> Result<SpatialPrediction, RunError> {
    let geometry = geometry(params, settings);
    let model =
        SpatialModel::new(params, &geometry, phi_rad).map_err(|e| RunError::Spatial(e.into()))?;
    let nu = model
        .rolling_velocity(u_pre)
        .map_err(|e| RunError::Spatial(e.into()))?;
    let contact3 = SpatialWallContact::at_bumper_height(params, contact);
    let mu = settings.ground_friction();
    let law = FrictionLaw::Coulomb { mu };
    let impact =
        spatial::impact(&model, &nu, &contact3, Root::Free, law).map_err(RunError::Spatial)?;
    let relaxed = relaxed::compression(&model, &nu, &contact3, mu).map_err(RunError::Spatial)?;
    let two_mass = SpatialTwoMass::new(
        impact.compression_impulse_n_s,
        impact.normal_velocity_before_m_per_s,
        contact.restitution,
        model.free_flying_mass_kg(&contact3),
    );
    Ok(SpatialPrediction {
        law,
        platform_roll_pitch_inertia_kg_m2: geometry.platform_roll_pitch_inertia_kg_m2,
        contact_point_in_body_m: contact3.point_in_body.into(),
        wheel_contact_points_in_body_m: std::array::from_fn(|i| {
            model.wheel_contact_point(i).into()
        }),
        engine_velocity_before: None,
        two_mass,
        relaxed: SpatialRelaxed {
            compression_n_s: relaxed.compression_impulse_n_s,
            wheels: relaxed.fates(),
        },
        impact,
    })
}
