//! The cylinder model beside a free robot on cylinder wheels
//! (`caster_model::spatial::cylinder`): each wheel touching the ground at
//! both ends of its width, the impact solved with every end sticking inside
//! its cone, from the robot resting on every end. It is a solution of the
//! rigid impact, not known to be the only one (a solution in which an end
//! slips is not ruled out), so it is shown, and the scene is judged by its
//! residuals; where the model has no solution, the report says why.

use caster_model::spatial::cylinder::{self, CylinderImpact, CylinderWheels};
use caster_model::spatial::{SpatialError, SpatialModel, SpatialWallContact};
use caster_model::{RobotParams, WallContact};
use caster_subject::{EngineSettings, RootMode, SimState, WheelShape, bumper::wheel_width_m};
use nalgebra::Vector3;
use serde::Serialize;

use crate::error::RunError;
use crate::spatial::{SpatialTwoMass, geometry};

/// The fastest end of a cylinder wheel may move this fraction of the wall
/// contact's approach speed in the rolling motion of the engine's planar
/// twist and still count as resting on the ground: the reference is then
/// the impact from rest (`caster_model::spatial::cylinder::impact`). A settled robot's casters creep by thousandths of a degree,
/// which scrubs its ends at a few 1e-5 of the approach speed (measured on
/// the `freeroot-cylinder-mu100-fig08-*` scenes at 1 m/s: 2.7e-5 m/s on
/// the multibody, 3.3e-5 on MuJoCo, 2.2e-4 on the impulse-joint robot,
/// 6.3e-4 on DART; `end_speed_before_m_per_s` in their reports); a
/// caster not heading the way the robot travels turns and scrubs at tenths
/// of it (0.35 of `|v_n|` on Fig. 9's configuration travelling at 0°).
pub const END_REST_FRACTION: f64 = 2e-3;

/// The cylinder model's prediction, with what it starts from.
#[derive(Debug, Clone, Serialize)]
pub struct CylinderPrediction {
    /// The fastest end's speed in the rolling motion of the engine's
    /// planar twist (m/s), before it was brought to rest.
    pub end_speed_before_m_per_s: f64,
    /// The compression, then a bounce that sees no ground contact: the
    /// explanation of an engine's own restitution, as for ball wheels.
    pub two_mass: SpatialTwoMass,
    /// What the model gives.
    #[serde(flatten)]
    pub impact: CylinderImpact,
}

/// Whether a scene's first impact can have the cylinder reference: cylinder
/// wheels on a free root. Held level, the hold takes the ground's vertical
/// impulse, so the ground's share, and with it the friction at the ends,
/// is not determined by rigid bodies.
#[must_use]
pub fn applies(settings: &EngineSettings) -> bool {
    settings.wheel_shape == WheelShape::Cylinder && settings.root == RootMode::Free
}

/// Why a cylinder scene on a free root has no exact reference: the model's
/// solution keeps every end sticking, and a solution in which an end slips
/// is not ruled out (`caster_model::spatial::cylinder`).
pub const FREE_REASON: &str = "cylinder wheels, whose rigid impact can have several solutions (the cylinder model, shown, is the one with every end sticking; at an oblique wall one with a wheel's ends sliding also keeps every law)";

/// Why a cylinder scene on a root held level has no exact reference.
pub const HELD_LEVEL_REASON: &str = "cylinder wheels on a root held level: the hold takes the ground's vertical impulse, so rigid bodies leave the ends' loads, and their friction, undetermined";

/// The cylinder prediction at the engine's state just before contact
/// `pre` (`Ok(Ok)`), or why the impact has none (`Ok(Err)`, a sentence for
/// the report: an end scrubbing before, sticking that needs more friction
/// than the ground has, no or several solutions).
///
/// # Errors
/// [`RunError::Spatial`] where the model fails rather than finding no
/// answer (bad input, an answer breaking its own laws, a search that did
/// not converge): a wrong reference is an error, never a verdict.
pub fn predict_cylinder(
    params: &RobotParams,
    settings: &EngineSettings,
    pre: &SimState,
    contact: &WallContact,
) -> Result<Result<CylinderPrediction, String>, RunError> {
    let failed = |e: SpatialError| RunError::Spatial(e);
    let phi_rad = pre.chains.map(|c| c.phi_rad);
    let model = SpatialModel::new(params, &geometry(params, settings), &phi_rad)
        .map_err(|e| failed(e.into()))?;
    let wheels = CylinderWheels {
        width_m: wheel_width_m(params),
    };
    let rolling = model
        .rolling_velocity(&Vector3::from(pre.twist_in_body))
        .map_err(|e| failed(e.into()))?;
    let contact3 = SpatialWallContact::at_bumper_height(params, contact);
    let v_n = (model.wall_row(&contact3) * rolling)[0];
    let end_speed = wheels.fastest_end_m_per_s(&model, &rolling);
    if end_speed > END_REST_FRACTION * v_n.abs() {
        return Ok(Err(format!(
            "a cylinder wheel scrubs before the impact (an end moves at {end_speed:.3e} m/s, {:.2e} of the approach speed, over {END_REST_FRACTION:e}), and a scrubbing segment's friction moment depends on how its load spreads, which rigid bodies leave undetermined",
            end_speed / v_n.abs()
        )));
    }
    let mu = settings.ground_friction();
    let impact = match cylinder::impact(
        &model,
        &wheels,
        &rolling,
        &contact3,
        Some(mu),
        END_REST_FRACTION,
    ) {
        Ok(impact) => impact,
        Err(
            e @ (SpatialError::Slips { .. }
            | SpatialError::NotUnique { .. }
            | SpatialError::NoSolution { .. }),
        ) => return Ok(Err(e.to_string())),
        Err(e) => return Err(failed(e)),
    };
    let two_mass = SpatialTwoMass::new(
        impact.compression_impulse_n_s,
        impact.normal_velocity_before_m_per_s,
        contact.restitution,
        model.free_flying_mass_kg(&contact3),
    );
    Ok(Ok(CylinderPrediction {
        end_speed_before_m_per_s: end_speed,
        two_mass,
        impact,
    }))
}
