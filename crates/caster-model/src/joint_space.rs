//! Independent joint-space dynamics (Section 3.4, Eqs. 50–54) for the
//! paper's actuators `φ_a = (θ1, θ2, φ3)`.
//!
//! ## Theory
//! Virtual work `T_a·δφ_a = T_u·δu` (Eq. 50) with `u = [G_a^*] φ̇_a` gives
//! `T_a = [G_a^*]ᵀ T_u` (Eq. 51), and substituting Eq. (44),
//! `T_a = [I_aa] φ̈_a + φ̇_aᵀ[P_aaa]φ̇_a` (Eq. 52) with
//! `[I_aa] = [G_a^*]ᵀ[I_uu][G_a^*]` (Eq. 53) and
//! `[P_aaa] = [G_a^*]ᵀ([G_a^*]ᵀ ∘ [P_uuu] − [I_aa] ∘ [H_uu^a])[G_a^*]` (Eq. 54),
//! where `[G_a^*] = [G_u^a]⁻¹`. Eq. (52) prints `φ̇_a` where `φ̈_a` is meant
//! (errata E4). Everything here fails on the actuator singularity.

use nalgebra::{Matrix3, Vector3};

use crate::error::ModelError;
use crate::kinematics::{CHAINS, Tensor3, actuator_kinematics};
use crate::operational::{ChainPower, WheelDynamics, operational_inertia, operational_power_array};
use crate::params::RobotParams;

/// Joint-space inertia `[I_aa]` (Eq. 53).
///
/// # Errors
/// [`ModelError::Singular`] on the actuator singularity.
pub fn joint_space_inertia(
    params: &RobotParams,
    phi_rad: &[f64; CHAINS],
    wheels: WheelDynamics,
) -> Result<Matrix3<f64>, ModelError> {
    let ak = actuator_kinematics(params, phi_rad)?;
    let ga = ak.jacobian_inverse;
    Ok(ga.transpose() * operational_inertia(params, phi_rad, wheels) * ga)
}

/// Joint-space inertia power array `[P_aaa]` (Eq. 54).
///
/// # Errors
/// [`ModelError::Singular`] on the actuator singularity.
pub fn joint_space_power_array(
    params: &RobotParams,
    phi_rad: &[f64; CHAINS],
    wheels: WheelDynamics,
    chain_power: ChainPower,
) -> Result<Tensor3, ModelError> {
    let ak = actuator_kinematics(params, phi_rad)?;
    let ga = ak.jacobian_inverse;
    let i_aa = ga.transpose() * operational_inertia(params, phi_rad, wheels) * ga;
    let p_uuu = operational_power_array(params, phi_rad, wheels, chain_power);
    let h = ak.hessian;
    Ok(Tensor3 {
        planes: std::array::from_fn(|k| {
            let mut inner = Matrix3::zeros();
            for m in 0..3 {
                // ([G_a^*]ᵀ ∘ [P_uuu])_k = Σ_m (G_a^*)_{m k} P_m
                inner += ga[(m, k)] * p_uuu.planes[m];
                // ([I_aa] ∘ [H_uu^a])_k = Σ_j (I_aa)_{k j} H_j
                inner -= i_aa[(k, m)] * h.planes[m];
            }
            ga.transpose() * inner * ga
        }),
    })
}

/// Actuator torques `T_a = (τ_θ1, τ_θ2, τ_φ3)` for a joint-space motion
/// (Eq. 52), in N·m.
///
/// # Errors
/// [`ModelError::Singular`] on the actuator singularity.
pub fn joint_space_torque(
    params: &RobotParams,
    phi_rad: &[f64; CHAINS],
    actuator_rates: &Vector3<f64>,
    actuator_accelerations: &Vector3<f64>,
    wheels: WheelDynamics,
    chain_power: ChainPower,
) -> Result<Vector3<f64>, ModelError> {
    let i_aa = joint_space_inertia(params, phi_rad, wheels)?;
    let p_aaa = joint_space_power_array(params, phi_rad, wheels, chain_power)?;
    Ok(i_aa * actuator_accelerations + p_aaa.quadratic(actuator_rates))
}

/// Actuator torques that realize a platform motion `(u, u̇)`: `T_a = [G_a^*]ᵀ T_u`
/// (Eq. 51), the route the feed-forward controller takes.
///
/// # Errors
/// [`ModelError::Singular`] on the actuator singularity.
pub fn actuator_torque_for_twist(
    params: &RobotParams,
    phi_rad: &[f64; CHAINS],
    twist_in_body: &Vector3<f64>,
    twist_rate_in_body: &Vector3<f64>,
    wheels: WheelDynamics,
    chain_power: ChainPower,
) -> Result<Vector3<f64>, ModelError> {
    let ak = actuator_kinematics(params, phi_rad)?;
    let t_u = crate::operational::operational_force(
        params,
        phi_rad,
        twist_in_body,
        twist_rate_in_body,
        wheels,
        chain_power,
    );
    Ok(ak.jacobian_inverse.transpose() * t_u)
}
