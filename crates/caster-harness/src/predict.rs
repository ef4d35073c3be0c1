//! Pure functions of the measured impact: the model's predictions from the
//! state just before contact (Eqs. 59, 62), what the engine's states say it
//! did, and the relative errors between them. No engine is touched here.

use caster_model::impulse::impulse_for_inertia;
use caster_model::kinematics::chain_rates;
use caster_model::lagrangian::LagrangianModel;
use caster_model::operational::operational_inertia;
use caster_model::{ImpulseResult, RobotParams, WallContact, WheelDynamics};
use nalgebra::Vector3;

use crate::cylinder::CylinderPrediction;
use crate::episode::Impact;
use crate::error::RunError;
use crate::report::{Measured, TwoMass, chain_rates_of};
use crate::scene::RestitutionMode;
use crate::spatial::SpatialPrediction;

/// The model's answers for one impact.
#[derive(Debug, Clone)]
pub struct Predictions {
    /// The exact model (Eq. 45 inertia).
    pub exact: ImpulseResult,
    /// The model without wheel dynamics (Eq. 47 inertia).
    pub incomplete: ImpulseResult,
    /// The two-mass explanation of the engine's own restitution.
    pub two_mass: TwoMass,
    /// The joint rates after impact the exact model implies (Eqs. 13–15).
    pub chain_rates_after: [[f64; 3]; 3],
    /// The spatial model, for a free root: then the reference for the
    /// impulse (harness and plastic bounces) and the twist.
    pub spatial: Option<SpatialPrediction>,
    /// The cylinder model's sticking solution, for a free root on cylinder
    /// wheels where it has one (shown, not judged: `crate::cylinder`).
    pub cylinder: Option<CylinderPrediction>,
}

/// The model at the configuration `phi_rad` and twist `twist_in_body`
/// measured just before contact.
///
/// # Errors
/// [`RunError::Model`] if the model refuses the state (a contact that does
/// not approach), [`RunError::FreeMass`] if the wheels-sliding mass cannot
/// be computed.
pub fn predict(
    params: &RobotParams,
    phi_rad: &[f64; 3],
    twist_in_body: &Vector3<f64>,
    contact: &WallContact,
) -> Result<Predictions, RunError> {
    let with = |wheels| {
        impulse_for_inertia(
            &operational_inertia(params, phi_rad, wheels),
            twist_in_body,
            contact,
        )
    };
    let (exact, incomplete) = match (with(WheelDynamics::Included), with(WheelDynamics::Ignored)) {
        (Ok(a), Ok(b)) => (a, b),
        (Err(err), _) | (_, Err(err)) => return Err(RunError::Model(err)),
    };
    let lagrangian = LagrangianModel::new(params, WheelDynamics::Included);
    let q = LagrangianModel::coordinates(phi_rad, [0.0; 3]);
    let free_mass = lagrangian
        .free_effective_mass(&q, contact)
        .map_err(RunError::FreeMass)?;
    let e = contact.restitution;
    let vn_abs = exact.normal_velocity_before_m_per_s.abs();
    let two_mass = TwoMass {
        rolling_mass_kg: exact.effective_mass_kg,
        free_mass_kg: free_mass,
        impulse_n_s: exact.effective_mass_kg * vn_abs + e * free_mass * vn_abs,
    };
    let exact_after = Vector3::from(exact.twist_after);
    let chain_rates_after = chain_rates(params, phi_rad, &exact_after).map(|r| [r[0], r[1], r[2]]);
    Ok(Predictions {
        exact,
        incomplete,
        two_mass,
        chain_rates_after,
        spatial: None,
        cylinder: None,
    })
}

/// The normal velocity of the platform's material point at the wall
/// contact, at the bumper's height above `C`: `n·(v_C + ω × P)` from the
/// state's 12-velocity (body frame). With the root held level (no roll or
/// pitch) it is the planar `wᵀu`.
#[must_use]
pub fn contact_normal_velocity(
    state: &caster_subject::SimState,
    contact: &WallContact,
    bumper_above_c_m: f64,
) -> f64 {
    let n = Vector3::new(contact.normal_in_body.x, contact.normal_in_body.y, 0.0);
    let p = Vector3::new(
        contact.contact_in_body.x,
        contact.contact_in_body.y,
        bumper_above_c_m,
    );
    let nu = &state.spatial_velocity;
    let (v, w) = (
        Vector3::new(nu[0], nu[1], nu[2]),
        Vector3::new(nu[3], nu[4], nu[5]),
    );
    n.dot(&(v + w.cross(&p)))
}

/// What the engine did, from the states around the impact and its sums.
#[must_use]
pub fn measure(params: &RobotParams, impact: &Impact, contact: &WallContact) -> Measured {
    let (pre, post) = (&impact.pre, &impact.post);
    let phi_pre = pre.state.chains.map(|c| c.phi_rad);
    let u_pre = Vector3::from(pre.state.twist_in_body);
    let u_post = Vector3::from(post.state.twist_in_body);
    let w = contact.wrench_direction();
    let i_exact = operational_inertia(params, &phi_pre, WheelDynamics::Included);
    let sums = &impact.sums;
    Measured {
        impulse_n_s: sums.engine_impulse_n_s + impact.harness_impulse_n_s,
        engine_impulse_n_s: sums.engine_impulse_n_s,
        harness_impulse_n_s: impact.harness_impulse_n_s,
        tangential_impulse_n_s: sums.tangential_impulse_n_s,
        impact_steps: sums.steps_with_impulse,
        twist_before: pre.state.twist_in_body,
        twist_after: post.state.twist_in_body,
        phi_before_deg: phi_pre.map(f64::to_degrees),
        chain_rates_before: chain_rates_of(&pre.state),
        chain_rates_after: chain_rates_of(&post.state),
        effective_restitution: {
            let above = params.bumper_contact_height_m() - params.platform_height_m();
            -contact_normal_velocity(&post.state, contact, above)
                / contact_normal_velocity(&pre.state, contact, above)
        },
        energy_lost_j: pre.kinetic_energy_j - post.kinetic_energy_j,
        max_slip_during_impact_m_per_s: sums.max_slip_m_per_s,
        momentum_impulse_n_s: w.dot(&(i_exact * (u_post - u_pre))) / w.norm_squared(),
    }
}

/// The relative errors a scene reports and is judged by.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Errors {
    /// `(J_sim − J_exact)/J_exact`.
    pub impulse_rel: f64,
    /// `(J_incomplete − J_exact)/J_exact`.
    pub incomplete_rel: f64,
    /// `(J_sim − J_two_mass)/J_two_mass`.
    pub two_mass_rel: f64,
    /// `|(Δv_x, Δv_y, Δω·R_b)| / |v_C⁻|` against the exact model (the
    /// spatial model for a free root).
    pub twist_rel: f64,
    /// `(J_momentum − J_sim)/J_sim`.
    pub momentum_rel: f64,
    /// `(J_sim − J_spatial)/J_spatial`, for a free root.
    pub spatial_rel: Option<f64>,
    /// `(J_sim − J_cylinder)/J_cylinder`, where the cylinder model answers.
    pub cylinder_rel: Option<f64>,
    /// The twist after against the cylinder model's, where it answers.
    pub cylinder_twist_rel: Option<f64>,
}

/// The engine's compression impulse against the relaxed law's
/// (`SpatialPrediction::relaxed`), where the engine's wall impulse is its
/// compression: a free root with a plastic wall or the harness's bounce.
#[must_use]
pub fn compression_vs_relaxed(
    mode: RestitutionMode,
    measured: &Measured,
    spatial: Option<&SpatialPrediction>,
) -> Option<f64> {
    let s = spatial?;
    (mode != RestitutionMode::Engine)
        .then(|| rel(measured.engine_impulse_n_s, s.relaxed.compression_n_s))
}

/// `(a − b)/b`.
pub(crate) fn rel(a: f64, b: f64) -> f64 {
    (a - b) / b
}

/// A twist after against its reference, as a velocity:
/// `|(Δv_x, Δv_y, Δω·R_b)| / |v_C⁻|` with `R_b` the bumper radius (each
/// component the error of a point's velocity on the bumper's rim).
#[must_use]
pub fn twist_error(
    after: [f64; 3],
    reference_after: [f64; 3],
    before: [f64; 3],
    bumper_radius_m: f64,
) -> f64 {
    let d = Vector3::from(after) - Vector3::from(reference_after);
    Vector3::new(d.x, d.y, d.z * bumper_radius_m).norm() / Vector3::from(before).xy().norm()
}

/// The errors of `measured` against `predicted`; `bumper_radius_m` scales
/// the spin error to a rim velocity.
#[must_use]
pub fn compare(measured: &Measured, predicted: &Predictions, bumper_radius_m: f64) -> Errors {
    let total = measured.impulse_n_s;
    let exact = &predicted.exact;
    // The twist's reference: the spatial model's for a free root.
    let twist_after = predicted
        .spatial
        .as_ref()
        .map_or(exact.twist_after, |s| s.impact.twist_after);
    Errors {
        impulse_rel: rel(total, exact.impulse_n_s),
        incomplete_rel: rel(predicted.incomplete.impulse_n_s, exact.impulse_n_s),
        two_mass_rel: rel(total, predicted.two_mass.impulse_n_s),
        twist_rel: twist_error(
            measured.twist_after,
            twist_after,
            measured.twist_before,
            bumper_radius_m,
        ),
        momentum_rel: rel(measured.momentum_impulse_n_s, total),
        spatial_rel: predicted
            .spatial
            .as_ref()
            .map(|s| rel(total, s.impact.wall_impulse_n_s)),
        cylinder_rel: predicted
            .cylinder
            .as_ref()
            .map(|c| rel(total, c.impact.wall_impulse_n_s)),
        cylinder_twist_rel: predicted.cylinder.as_ref().map(|c| {
            twist_error(
                measured.twist_after,
                c.impact.twist_after,
                measured.twist_before,
                bumper_radius_m,
            )
        }),
    }
}
