//! One entry point per quantity, for either derivation: the paper's
//! operational-space model or the independent constrained Lagrangian model.

use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::ModelError;
use crate::impulse::{ImpulseResult, WallContact};
use crate::kinematics::{CHAINS, chain_jacobian_inverse, chain_jacobian_inverse_as_printed};
use crate::lagrangian::LagrangianModel;
use crate::operational::{ChainPower, WheelDynamics};
use crate::params::RobotParams;

/// Which derivation computes a quantity.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Formulation {
    /// The paper's equations with the errata of `docs/errata.md` applied.
    Paper,
    /// The paper's equations exactly as printed (Eq. 14's sign error, the
    /// chain power array set to zero). For checking the paper, not for use.
    PaperAsPrinted,
    /// The independent constrained Lagrangian model ([`crate::lagrangian`]).
    Lagrangian,
}

impl Formulation {
    /// All formulations, for tables.
    pub const ALL: [Self; 3] = [Self::Paper, Self::PaperAsPrinted, Self::Lagrangian];

    /// The command-line / file name.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Paper => "paper",
            Self::PaperAsPrinted => "paper-as-printed",
            Self::Lagrangian => "lagrangian",
        }
    }

    fn chain_power(self) -> ChainPower {
        match self {
            Self::PaperAsPrinted => ChainPower::AsPrinted,
            Self::Paper | Self::Lagrangian => ChainPower::Corrected,
        }
    }
}

impl std::fmt::Display for Formulation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// A name that is not a [`Formulation`].
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown formulation `{0}`: expected paper, paper-as-printed or lagrangian")]
pub struct UnknownFormulation(pub String);

impl std::str::FromStr for Formulation {
    type Err = UnknownFormulation;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        Self::ALL
            .into_iter()
            .find(|f| f.name() == s)
            .ok_or_else(|| UnknownFormulation(s.to_owned()))
    }
}

fn lagrangian(
    params: &RobotParams,
    phi_rad: &[f64; CHAINS],
    wheels: WheelDynamics,
) -> (LagrangianModel, crate::lagrangian::Coords) {
    (
        LagrangianModel::new(params, wheels),
        LagrangianModel::coordinates(phi_rad, [0.0; 3]),
    )
}

/// Operational-space inertia at `C`, body frame (kg, kg·m).
///
/// # Errors
/// Only the Lagrangian formulation can fail (never for valid parameters).
pub fn inertia(
    formulation: Formulation,
    params: &RobotParams,
    phi_rad: &[f64; CHAINS],
    wheels: WheelDynamics,
) -> Result<Matrix3<f64>, ModelError> {
    match formulation {
        Formulation::Paper | Formulation::PaperAsPrinted => Ok(
            crate::operational::operational_inertia(params, phi_rad, wheels),
        ),
        Formulation::Lagrangian => {
            let (model, q) = lagrangian(params, phi_rad, wheels);
            model.operational_inertia(&q)
        }
    }
}

/// Each chain's `(η̇, θ̇, φ̇)` (rad/s) for a platform twist.
///
/// # Errors
/// Only the Lagrangian formulation can fail (never for valid parameters).
pub fn chain_rates(
    formulation: Formulation,
    params: &RobotParams,
    phi_rad: &[f64; CHAINS],
    twist_in_body: &Vector3<f64>,
) -> Result<[Vector3<f64>; CHAINS], ModelError> {
    match formulation {
        Formulation::Paper => Ok(std::array::from_fn(|i| {
            chain_jacobian_inverse(params, i, phi_rad[i]) * twist_in_body
        })),
        Formulation::PaperAsPrinted => Ok(std::array::from_fn(|i| {
            chain_jacobian_inverse_as_printed(params, i, phi_rad[i]) * twist_in_body
        })),
        Formulation::Lagrangian => {
            let (model, q) = lagrangian(params, phi_rad, WheelDynamics::Included);
            model.chain_rates(&q, twist_in_body)
        }
    }
}

/// A wall impact (Eqs. 59–62 for the paper).
///
/// # Errors
/// Bad contact, no approach, or a singular system: see [`ModelError`].
pub fn impulse(
    formulation: Formulation,
    params: &RobotParams,
    phi_rad: &[f64; CHAINS],
    twist_in_body: &Vector3<f64>,
    contact: &WallContact,
    wheels: WheelDynamics,
) -> Result<ImpulseResult, ModelError> {
    match formulation {
        Formulation::Paper | Formulation::PaperAsPrinted => {
            crate::impulse::impulse(params, phi_rad, twist_in_body, contact, wheels)
        }
        Formulation::Lagrangian => {
            let (model, q) = lagrangian(params, phi_rad, wheels);
            model.impulse(&q, twist_in_body, contact)
        }
    }
}

/// Operational force `(F_x, F_y, M_z)` at `C`, body frame (N, N·m), for a
/// motion `(u, u̇)` (Eq. 44 for the paper).
///
/// # Errors
/// Only the Lagrangian formulation can fail (never for valid parameters).
pub fn operational_force(
    formulation: Formulation,
    params: &RobotParams,
    phi_rad: &[f64; CHAINS],
    twist_in_body: &Vector3<f64>,
    twist_rate_in_body: &Vector3<f64>,
    wheels: WheelDynamics,
) -> Result<Vector3<f64>, ModelError> {
    match formulation {
        Formulation::Paper | Formulation::PaperAsPrinted => {
            Ok(crate::operational::operational_force(
                params,
                phi_rad,
                twist_in_body,
                twist_rate_in_body,
                wheels,
                formulation.chain_power(),
            ))
        }
        Formulation::Lagrangian => {
            let (model, q) = lagrangian(params, phi_rad, wheels);
            model.operational_force(&q, twist_in_body, twist_rate_in_body)
        }
    }
}

/// Actuator torques `(τ_θ1, τ_θ2, τ_φ3)` (N·m) for a joint-space motion
/// `(φ̇_a, φ̈_a)` (Eq. 52 for the paper).
///
/// # Errors
/// [`ModelError::Singular`] on the actuator singularity.
pub fn actuator_torque(
    formulation: Formulation,
    params: &RobotParams,
    phi_rad: &[f64; CHAINS],
    actuator_rates: &Vector3<f64>,
    actuator_accelerations: &Vector3<f64>,
    wheels: WheelDynamics,
) -> Result<Vector3<f64>, ModelError> {
    match formulation {
        Formulation::Paper | Formulation::PaperAsPrinted => crate::joint_space::joint_space_torque(
            params,
            phi_rad,
            actuator_rates,
            actuator_accelerations,
            wheels,
            formulation.chain_power(),
        ),
        Formulation::Lagrangian => {
            let (model, q) = lagrangian(params, phi_rad, wheels);
            model.actuator_torque_for_joint_motion(&q, actuator_rates, actuator_accelerations)
        }
    }
}
