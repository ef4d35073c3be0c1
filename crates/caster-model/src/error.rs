//! Errors of the analytic model.

/// Condition number above which a matrix is treated as singular.
///
/// A linear solve loses about `log10(cond)` of f64's ~16 significant digits;
/// at 1e8 half of them are gone, which is no longer a number a validation tool
/// should hand out as exact. Scans that want the raw condition number use the
/// `*_condition` functions, which never fail.
pub const SINGULAR_CONDITION_LIMIT: f64 = 1e8;

/// What the analytic model refuses to compute, and why.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ModelError {
    /// A matrix that must be inverted is (numerically) singular here.
    #[error(
        "{what} is singular at this configuration (condition number {condition:.3e} exceeds {limit:.1e})"
    )]
    Singular {
        /// Which matrix (e.g. "the actuator Jacobian [G_u^a] of Eq. (18)").
        what: &'static str,
        /// Its 2-norm condition number (infinite if exactly singular).
        condition: f64,
        /// The limit it exceeded ([`SINGULAR_CONDITION_LIMIT`]).
        limit: f64,
    },
    /// An input is outside what the model accepts.
    #[error("invalid input `{name}`: expected {expected}")]
    InvalidInput {
        /// The argument.
        name: &'static str,
        /// What was expected, with the value received.
        expected: String,
    },
    /// The contact point is not moving into the wall, so there is no impact.
    #[error(
        "no impact: the contact point is not approaching the wall (normal velocity {normal_velocity_m_per_s} m/s, must be < 0)"
    )]
    NotApproaching {
        /// `nᵀ v_contact` before impact; the normal points from the wall into the robot.
        normal_velocity_m_per_s: f64,
    },
}
