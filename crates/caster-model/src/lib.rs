//! # caster-model
//!
//! The analytic dynamics of the omnidirectional mobile robot with three active
//! caster wheels, after Chung, Yi, Kim and Lee, "The Dynamic Modeling and
//! Analysis for an Omnidirectional Mobile Robot with Three Caster Wheels"
//! (the specification), and an independent constrained
//! Lagrangian model to check it against.
//!
//! Conventions: SI units; angles in radians; the platform twist
//! `u = (v_x, v_y, ω)` is the velocity of the platform centre `C` and the yaw
//! rate, in the body frame. See `docs/model.md` for the notation table and
//! `docs/errata.md` for where the printed paper is wrong.
//!
//! | module | paper |
//! |---|---|
//! | [`params`] | Table 1 |
//! | [`kinematics`] | Sec. 2, Eqs. 1–21 |
//! | [`noc`] | Sec. 3.1, Eqs. 22–27 |
//! | [`bodies`], [`operational`] | Secs. 3.2–3.3, Eqs. 28–49 |
//! | [`joint_space`] | Sec. 3.4, Eqs. 50–54 |
//! | [`impulse`] | Sec. 4, Eqs. 55–62 |
//! | [`lagrangian`] | none: the independent check |
//! | [`crosscheck`] | the paper's formulation against the independent check, over a grid |
//! | [`planar`] | planar rotations shared by every crate |
//! | [`spatial`] | none: the spatial impact (free root, unilateral wheels, Coulomb friction) |
//!
//! ```
//! use caster_model::{RobotParams, WheelDynamics, operational::operational_inertia};
//!
//! let params = RobotParams::default();
//! let exact = operational_inertia(&params, &[0.0; 3], WheelDynamics::Included);
//! let incomplete = operational_inertia(&params, &[0.0; 3], WheelDynamics::Ignored);
//! // The platform alone is Section 5's diag(5, 5, 0.025).
//! assert_eq!(incomplete[(0, 0)], 5.0);
//! assert!((incomplete[(2, 2)] - 0.025).abs() < 1e-15);
//! // The wheels add inertia in every direction.
//! assert!(exact[(0, 0)] > incomplete[(0, 0)] && exact[(1, 1)] > incomplete[(1, 1)]);
//! ```
#![warn(missing_docs)]

pub mod bodies;
pub mod corner;
pub mod crosscheck;
pub mod error;
pub mod formulation;
pub mod impulse;
pub mod joint_space;
pub mod kinematics;
pub mod lagrangian;
pub mod noc;
pub mod operational;
pub mod params;
pub mod planar;
pub mod spatial;

pub use error::ModelError;
pub use formulation::Formulation;
pub use impulse::{ImpulseResult, WallContact};
/// The linear algebra this crate speaks (its vectors and matrices in every
/// signature), for callers whose own `nalgebra` may be another release.
pub use nalgebra;
pub use operational::{ChainPower, WheelDynamics};
pub use params::{ParamsError, RobotParams};

/// The configurations of Figs. 8–11, degrees `(φ1, φ2, φ3)`.
pub const PAPER_CONFIGURATIONS_DEG: [[f64; 3]; 4] = [
    [0.0, 0.0, 0.0],
    [45.0, 45.0, 45.0],
    [240.0, 120.0, 0.0],
    [60.0, 135.0, 315.0],
];

/// Degrees to radians for a configuration.
#[must_use]
pub fn deg_to_rad(phi_deg: &[f64; 3]) -> [f64; 3] {
    phi_deg.map(f64::to_radians)
}
