//! Open-chain (Lagrange–d'Alembert) and operational-space dynamics
//! (Sections 3.2–3.3, Eqs. 28–49).
//!
//! ## Theory
//! Each chain's kinetic energy in its joint rates is `½ φ̇ᵀ [I_φφ] φ̇` with the
//! constant diagonal `[I_φφ]` of Eq. (40). By virtual work (Eq. 42) the
//! operational force at `C` (body frame) is
//! `T_u = Σ_i [G_u^φ]ᵀ T_φ,i + T_pl` (Eq. 43) and
//! `T_u = [I_uu] u̇ + uᵀ [P_uuu] u` (Eq. 44, no external force), with
//! `[I_uu] = Σ_i [G_u^φ]ᵀ[I_φφ][G_u^φ] + [I_pl]` (Eqs. 45, 47).
//!
//! The paper states that the chain's inertia power array `[P_φφφ]` is zero
//! because `[I_φφ]` is constant (text after Eq. 41). That holds for holonomic
//! joints, not for the rolling "joints" `η`, `θ`: when the link's centre of
//! mass is off the wheel axis (`p ≠ 0`) the chain's equations carry
//! `−m₂ p r η̇ θ̇` (in `T_η`) and `+m₂ p r η̇²` (in `T_θ`) — errata E3.
//! [`ChainPower`] selects the printed or the corrected array. The platform's
//! power array, named but not printed by the paper, is the body-frame
//! Newton–Euler term `m_pl ω × v` (a documented choice, confirmed by the
//! independent Lagrangian model).

use nalgebra::{Matrix3, Vector3};

use crate::kinematics::{CHAINS, Tensor3, chain_inverse_hessian, chain_jacobian_inverse};
use crate::params::RobotParams;

/// Whether the wheels and links carry inertia (the exact model) or are
/// massless (the "incomplete" model of Section 5: platform only).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WheelDynamics {
    /// The exact model: all seven bodies.
    Included,
    /// The model without wheel dynamics: the platform alone (Eq. 47).
    Ignored,
}

/// Which inertia power array of the chains to use in Eq. (46).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ChainPower {
    /// As printed: `[P_φφφ] = 0`.
    AsPrinted,
    /// With the rolling constraint's terms restored (errata E3).
    Corrected,
}

/// Chain inertia matrix `[_iI_φφ]` of Eq. (40), joint order `(η, θ, φ)`:
/// `diag(m₂p² + I_z1 + I_z2, m₁r² + I_spin + m₂r², 0)`.
///
/// The paper prints `3/2 m₁ r²` for the wheel term, which assumes a uniform
/// disc (`I_spin = ½ m₁ r²`); Table 1's second wheel entry is exactly that, so
/// the two agree at the defaults. The code uses the parameter.
#[must_use]
pub fn chain_inertia(params: &RobotParams) -> Matrix3<f64> {
    let (m1, m2, r, p) = (
        params.wheel_mass_kg,
        params.link_mass_kg,
        params.r_m,
        params.p_m,
    );
    Matrix3::from_diagonal(&Vector3::new(
        m2 * p * p + params.wheel_inertia_vertical_kg_m2() + params.link_inertia_vertical_kg_m2(),
        m1 * r * r + params.wheel_inertia_spin_kg_m2() + m2 * r * r,
        0.0,
    ))
}

/// Chain inertia power array `[P_φφφ]` (planes `η, θ, φ`), so that
/// `T_φ = [I_φφ] φ̈ + φ̇ᵀ[P_φφφ]φ̇`. Zero as printed; corrected, it holds the
/// rolling terms `−m₂ p r η̇ θ̇` and `+m₂ p r η̇²` (errata E3).
#[must_use]
pub fn chain_power_array(params: &RobotParams, which: ChainPower) -> Tensor3 {
    let mut p = Tensor3::zeros();
    if which == ChainPower::Corrected {
        let k = params.link_mass_kg * params.p_m * params.r_m;
        p.planes[0][(0, 1)] = -0.5 * k;
        p.planes[0][(1, 0)] = -0.5 * k;
        p.planes[1][(0, 0)] = k;
    }
    p
}

/// Platform inertia `[_pl I_uu] = diag(m_pl, m_pl, ½ m_pl R²)` (Eq. 47).
#[must_use]
pub fn platform_inertia(params: &RobotParams) -> Matrix3<f64> {
    let m = params.platform_mass_kg;
    Matrix3::from_diagonal(&Vector3::new(
        m,
        m,
        params.platform_inertia_vertical_kg_m2(),
    ))
}

/// Platform inertia power array `[_pl P_uuu]`: the body-frame Newton–Euler
/// term, `F_x = −m ω v_y`, `F_y = +m ω v_x` (not printed by the paper).
#[must_use]
pub fn platform_power_array(params: &RobotParams) -> Tensor3 {
    let half_m = 0.5 * params.platform_mass_kg;
    let mut p = Tensor3::zeros();
    p.planes[0][(1, 2)] = -half_m;
    p.planes[0][(2, 1)] = -half_m;
    p.planes[1][(0, 2)] = half_m;
    p.planes[1][(2, 0)] = half_m;
    p
}

/// Operational-space inertia `[I_uu]` at `C`, body frame (Eq. 45 with 47).
/// With [`WheelDynamics::Ignored`], Eq. (47) alone.
#[must_use]
pub fn operational_inertia(
    params: &RobotParams,
    phi_rad: &[f64; CHAINS],
    wheels: WheelDynamics,
) -> Matrix3<f64> {
    let mut i_uu = platform_inertia(params);
    if wheels == WheelDynamics::Included {
        let i_phi = chain_inertia(params);
        for (i, &phi) in phi_rad.iter().enumerate() {
            let g = chain_jacobian_inverse(params, i, phi);
            i_uu += g.transpose() * i_phi * g;
        }
    }
    i_uu
}

/// Operational-space inertia power array `[P_uuu]` (Eq. 46):
/// `Σ_i { [G]ᵀ([G]ᵀ ∘ [P_φφφ])[G] + ([G]ᵀ[I_φφ]) ∘ [H_uu^φ] } + [_pl P_uuu]`.
/// (The printed Eq. 46 is garbled; this is the Freeman–Tesar form it cites.)
#[must_use]
pub fn operational_power_array(
    params: &RobotParams,
    phi_rad: &[f64; CHAINS],
    wheels: WheelDynamics,
    chain_power: ChainPower,
) -> Tensor3 {
    let mut p_uuu = platform_power_array(params);
    if wheels == WheelDynamics::Included {
        let i_phi = chain_inertia(params);
        let p_phi = chain_power_array(params, chain_power);
        for (i, &phi) in phi_rad.iter().enumerate() {
            let g = chain_jacobian_inverse(params, i, phi);
            let h = chain_inverse_hessian(params, i, phi);
            let gt_i = g.transpose() * i_phi;
            for m in 0..3 {
                let mut plane = Matrix3::zeros();
                for k in 0..3 {
                    plane += gt_i[(m, k)] * h.planes[k];
                    plane += g[(k, m)] * (g.transpose() * p_phi.planes[k] * g);
                }
                p_uuu.planes[m] += plane;
            }
        }
    }
    p_uuu
}

/// Operational force `T_u = (F_x, F_y, M_z)` at `C`, body frame, needed for a
/// twist `u` and its rate `u̇` with no external force (Eq. 44).
#[must_use]
pub fn operational_force(
    params: &RobotParams,
    phi_rad: &[f64; CHAINS],
    twist_in_body: &Vector3<f64>,
    twist_rate_in_body: &Vector3<f64>,
    wheels: WheelDynamics,
    chain_power: ChainPower,
) -> Vector3<f64> {
    operational_inertia(params, phi_rad, wheels) * twist_rate_in_body
        + operational_power_array(params, phi_rad, wheels, chain_power).quadratic(twist_in_body)
}
