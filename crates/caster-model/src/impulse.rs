//! Impulse model of a wall collision (Section 4, Eqs. 55–62).
//!
//! ## Theory
//! Integrating Eq. (56) over a vanishing contact time leaves
//! `[I_uu] Δu = F̂_ext` (Eq. 58). The paper applies the impulse at `C`; here it
//! acts at a contact point `ρ` on the platform (body frame, from `C`) along the
//! wall normal `n`, so its generalized direction is the wrench
//! `w = (n_x, n_y, ρ × n)` and the contact's normal velocity is `wᵀu`. Newton's
//! restitution (Eq. 55) against a fixed wall then gives the magnitude
//! `F̂ = −(1+e) wᵀu / (wᵀ[I_uu]⁻¹w)` (Eq. 62, which is the case `ρ ∥ n`, i.e.
//! the normal line through `C`) and the jump `Δu = [I_uu]⁻¹ w F̂` (Eq. 59).
//! The wall is frictionless (Eq. 61). The energy lost is
//! `½(1−e²) m_n v_n²` with `m_n = 1/(wᵀ[I_uu]⁻¹w)`, the effective mass.

use nalgebra::{Matrix3, Vector2, Vector3};
use serde::Serialize;

use crate::error::ModelError;
use crate::kinematics::CHAINS;
use crate::operational::{WheelDynamics, operational_inertia};
use crate::params::RobotParams;

/// How far `|n|` may be from 1. Normals come from user input in degrees or
/// decimals; 1e-6 accepts any normal typed to six or more digits and still
/// rejects a non-normalized direction such as (1, 1).
pub const UNIT_NORMAL_TOLERANCE: f64 = 1e-6;

/// A point contact with a fixed, frictionless wall.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WallContact {
    /// Contact point on the platform, body frame, from `C` (m).
    pub contact_in_body: Vector2<f64>,
    /// Unit wall normal, body frame, pointing from the wall into the robot.
    pub normal_in_body: Vector2<f64>,
    /// Coefficient of restitution `e` in `[0, 1]`.
    pub restitution: f64,
}

impl WallContact {
    /// Check the normal is unit and `e` in `[0, 1]`.
    ///
    /// # Errors
    /// [`ModelError::InvalidInput`] naming what is off.
    pub fn validate(&self) -> Result<(), ModelError> {
        let norm = self.normal_in_body.norm();
        if !norm.is_finite() || (norm - 1.0).abs() > UNIT_NORMAL_TOLERANCE {
            return Err(ModelError::InvalidInput {
                name: "normal",
                expected: format!(
                    "a unit vector (|n| = 1 ± {UNIT_NORMAL_TOLERANCE:e}), got |n| = {norm}"
                ),
            });
        }
        if !self.contact_in_body.iter().all(|x| x.is_finite()) {
            return Err(ModelError::InvalidInput {
                name: "contact",
                expected: "finite coordinates".to_owned(),
            });
        }
        if !(0.0..=1.0).contains(&self.restitution) {
            return Err(ModelError::InvalidInput {
                name: "restitution",
                expected: format!("a number in [0, 1], got {}", self.restitution),
            });
        }
        Ok(())
    }

    /// The generalized direction of a unit impulse at the contact:
    /// `w = (n_x, n_y, ρ_x n_y − ρ_y n_x)`.
    #[must_use]
    pub fn wrench_direction(&self) -> Vector3<f64> {
        let (rho, n) = (self.contact_in_body, self.normal_in_body);
        Vector3::new(n.x, n.y, rho.x * n.y - rho.y * n.x)
    }
}

/// What an impact does.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ImpulseResult {
    /// Impulse magnitude `F̂_ext` along the normal (N·s), Eq. (62).
    pub impulse_n_s: f64,
    /// Effective mass at the contact along the normal, `1/(wᵀ[I_uu]⁻¹w)` (kg).
    pub effective_mass_kg: f64,
    /// Normal velocity of the contact point before impact, `wᵀu` (m/s, < 0).
    pub normal_velocity_before_m_per_s: f64,
    /// Platform twist before impact `(v_x, v_y, ω)`, body frame.
    pub twist_before: [f64; 3],
    /// Platform twist after impact, body frame, `u + Δu` (Eq. 59).
    pub twist_after: [f64; 3],
    /// Kinetic energy lost, `½(1−e²) m_n v_n²` (J).
    pub energy_lost_j: f64,
}

/// The impulse of Eqs. (59)–(62) for a given operational inertia.
///
/// # Errors
/// [`ModelError::InvalidInput`] for a bad contact, [`ModelError::NotApproaching`]
/// if the contact point is not moving into the wall, [`ModelError::Singular`]
/// if `[I_uu]` cannot be inverted.
pub fn impulse_for_inertia(
    inertia: &Matrix3<f64>,
    twist_in_body: &Vector3<f64>,
    contact: &WallContact,
) -> Result<ImpulseResult, ModelError> {
    contact.validate()?;
    let w = contact.wrench_direction();
    let v_n = w.dot(twist_in_body);
    if v_n.is_nan() || v_n >= 0.0 {
        return Err(ModelError::NotApproaching {
            normal_velocity_m_per_s: v_n,
        });
    }
    let cholesky = inertia.cholesky().ok_or(ModelError::Singular {
        what: "the operational inertia [I_uu] of Eq. (59)",
        condition: f64::INFINITY,
        limit: crate::error::SINGULAR_CONDITION_LIMIT,
    })?;
    let i_inv_w = cholesky.solve(&w);
    let effective_mass_kg = 1.0 / w.dot(&i_inv_w);
    let e = contact.restitution;
    let impulse_n_s = -(1.0 + e) * v_n * effective_mass_kg;
    let after = twist_in_body + i_inv_w * impulse_n_s;
    Ok(ImpulseResult {
        impulse_n_s,
        effective_mass_kg,
        normal_velocity_before_m_per_s: v_n,
        twist_before: (*twist_in_body).into(),
        twist_after: after.into(),
        energy_lost_j: 0.5 * (1.0 - e * e) * effective_mass_kg * v_n * v_n,
    })
}

/// The impulse of a wall contact for the paper's operational-space model
/// (Eq. 45 inertia, or Eq. 47 alone without wheel dynamics).
///
/// # Errors
/// As [`impulse_for_inertia`].
pub fn impulse(
    params: &RobotParams,
    phi_rad: &[f64; CHAINS],
    twist_in_body: &Vector3<f64>,
    contact: &WallContact,
    wheels: WheelDynamics,
) -> Result<ImpulseResult, ModelError> {
    impulse_for_inertia(
        &operational_inertia(params, phi_rad, wheels),
        twist_in_body,
        contact,
    )
}
