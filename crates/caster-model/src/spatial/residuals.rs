//! The laws a spatial impact claims to keep, each measured on the impact's
//! own numbers (the velocities before and after through the bodies'
//! Jacobians, and the impulses), so that a solve that breaks one is an
//! error, never an answer.
//!
//! Every impact is checked for
//! * **momentum**: the seven bodies' linear momentum and angular momentum
//!   about `C` change by the contact impulses and their moments (summed
//!   body by body, not through the mass matrix the solve used);
//! * **energy**: no kinetic energy gained (Poisson's restitution with
//!   friction never gains);
//! * **no pull**: no wheel's normal impulse is negative;
//! * **no sinking**: no wheel moves into the ground after;
//! * **cone**: each wheel's impulse inside its friction cone `|P_t| ≤ μ P_n`.
//!
//! An impact from rolling has constant rates throughout (one contact mode:
//! [`super::coulomb`]); its end values then obey the laws at every instant,
//! and it is also checked for
//! * **maximum dissipation**: a slipping wheel's friction on its cone and
//!   against its slip, `P_t = −μ P_n ĉ_t` with `ĉ_t` its slip direction after;
//! * **complementarity**: a sticking wheel at rest after, a lifted one
//!   without impulse, a slipping one without normal velocity;
//! * **wall compression**: the wall's normal velocity is zero where
//!   compression ends, at `Λ_c = J / (1 + e)` (Poisson).
//!
//! An impact with several phases (a wheel sliding before, or one that
//! stops or lands) obeys the last three only phase by phase; they are then
//! reported as not applicable (`None`).

use nalgebra::Vector3;
use serde::Serialize;

use super::rates::Mode;
use super::{SpatialModel, SpatialWallContact, Velocity};
use crate::kinematics::CHAINS;

/// Every residual is relative (impulses to the wall impulse, velocities to
/// the approach speed, energy to the energy before, moments to the wall
/// impulse times the largest lever arm) and must be at most this. Each law
/// holds by construction up to rounding in linear solves of condition
/// below 1e8 ([`crate::error::SINGULAR_CONDITION_LIMIT`]), i.e. to about
/// 1e-12 in practice; a solve that is wrong (a guessed slip direction, a
/// wheel pushed into the ground) is off by 1e-7 or more.
pub const RESIDUAL_TOLERANCE: f64 = 1e-9;

/// A slip speed after below this, relative to the approach speed, has no
/// direction that rounding did not choose (the rates are solved to about
/// 1e-13 of the approach speed).
const SLIP_SPEED_FLOOR: f64 = 1e-10;

/// A law of the impact, for the error that names the one broken.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Law {
    /// Linear and angular momentum balance.
    Momentum,
    /// No kinetic energy gained.
    Energy,
    /// No negative normal impulse.
    NoPull,
    /// No wheel moving into the ground after.
    NoSinking,
    /// `|P_t| ≤ μ P_n`.
    Cone,
    /// A slipping wheel's friction on its cone and against its slip.
    MaximumDissipation,
    /// Stick at rest, lift without impulse, slip without normal velocity.
    Complementarity,
    /// The wall's normal velocity zero at the end of compression.
    WallCompression,
}

impl Law {
    /// The law's name in words.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Momentum => "momentum",
            Self::Energy => "energy",
            Self::NoPull => "no-pull",
            Self::NoSinking => "no-sinking",
            Self::Cone => "friction-cone",
            Self::MaximumDissipation => "maximum-dissipation",
            Self::Complementarity => "complementarity",
            Self::WallCompression => "wall-compression",
        }
    }
}

/// The largest relative residual of each law over the wheels (0 where it
/// holds exactly; `None` where the law is not checkable from end values).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Residuals {
    /// Momentum balance.
    pub momentum: f64,
    /// Energy gained.
    pub energy: f64,
    /// Pulling normal impulse.
    pub no_pull: f64,
    /// Velocity into the ground after.
    pub no_sinking: f64,
    /// Friction beyond the cone.
    pub cone: f64,
    /// Friction off the cone or not against the slip (one phase only).
    pub maximum_dissipation: Option<f64>,
    /// Stick, lift and slip conditions (one phase only).
    pub complementarity: Option<f64>,
    /// The wall's normal velocity at the end of compression (one phase only).
    pub wall_compression: Option<f64>,
}

impl Residuals {
    /// Each law with its residual (laws not checkable left out).
    #[must_use]
    pub fn by_law(&self) -> Vec<(Law, f64)> {
        let mut out = vec![
            (Law::Momentum, self.momentum),
            (Law::Energy, self.energy),
            (Law::NoPull, self.no_pull),
            (Law::NoSinking, self.no_sinking),
            (Law::Cone, self.cone),
        ];
        for (law, value) in [
            (Law::MaximumDissipation, self.maximum_dissipation),
            (Law::Complementarity, self.complementarity),
            (Law::WallCompression, self.wall_compression),
        ] {
            if let Some(v) = value {
                out.push((law, v));
            }
        }
        out
    }

    /// The first law beyond [`RESIDUAL_TOLERANCE`], if any (a NaN residual
    /// counts as beyond).
    #[must_use]
    pub fn broken(&self) -> Option<(Law, f64)> {
        self.by_law()
            .into_iter()
            .find(|(_, v)| v.is_nan() || *v > RESIDUAL_TOLERANCE)
    }
}

/// Everything the residuals are computed from.
pub(super) struct ResidualInputs<'a> {
    pub(super) model: &'a SpatialModel,
    pub(super) contact: &'a SpatialWallContact,
    /// `μ`, or `None` for rolling held (μ → ∞).
    pub(super) mu: Option<f64>,
    pub(super) nu_before: Velocity,
    pub(super) nu_after: Velocity,
    pub(super) wall_impulse: f64,
    pub(super) wheel_impulses: [Vector3<f64>; CHAINS],
    /// The hold's roll, pitch and heave impulses.
    pub(super) hold_impulses: [f64; 3],
    /// The one mode of an impact with constant rates, if it had one.
    pub(super) single_phase: Option<[Mode; CHAINS]>,
}

/// The residuals of an impact.
pub(super) fn residuals(r: &ResidualInputs<'_>) -> Residuals {
    let m = r.model;
    let wall_row = m.wall_row(r.contact);
    let v_n = (wall_row * r.nu_before)[0].abs();
    let j = r.wall_impulse.abs().max(f64::MIN_POSITIVE);
    let before = m.wheel_contact_velocities(&r.nu_before);
    let after = m.wheel_contact_velocities(&r.nu_after);
    let p = &r.wheel_impulses;
    let per_wheel = |f: &dyn Fn(usize) -> f64| (0..CHAINS).map(f).fold(0.0, f64::max);
    let t0 = m.kinetic_energy_j(&r.nu_before);
    let t1 = m.kinetic_energy_j(&r.nu_after);
    let cone = r.mu.map_or(0.0, |mu| {
        per_wheel(&|i| (p[i].xy().norm() - mu * p[i].z).max(0.0) / j)
    });
    let single = r.single_phase.map(|modes| {
        let dc: [Vector3<f64>; CHAINS] = std::array::from_fn(|i| after[i] - before[i]);
        let dissipation = per_wheel(&|i| match (modes[i], r.mu) {
            (Mode::Slip, Some(mu)) => match dc[i].xy().try_normalize(SLIP_SPEED_FLOOR * v_n) {
                Some(slip) => (p[i].xy() + slip * (mu * p[i].z)).norm() / j,
                // A slip that never grew (α = 0, the mode's boundary with
                // stick): its direction is not measurable, its friction
                // must still be on the cone.
                None => (p[i].xy().norm() - mu * p[i].z).abs() / j,
            },
            _ => 0.0,
        });
        let complementarity = per_wheel(&|i| match modes[i] {
            Mode::Stick => dc[i].norm() / v_n,
            Mode::Lift => p[i].norm() / j,
            Mode::Slip => dc[i].z.abs() / v_n,
        });
        // On one ray the wall's normal velocity is linear in Λ.
        let e = r.contact.restitution;
        let v_after = (wall_row * r.nu_after)[0];
        let compression = ((v_after + v_n) / (1.0 + e) - v_n).abs() / v_n;
        (dissipation, complementarity, compression)
    });
    Residuals {
        momentum: momentum_residual(r, j),
        energy: ((t1 - t0) / t0).max(0.0),
        no_pull: per_wheel(&|i| (-p[i].z).max(0.0) / j),
        no_sinking: per_wheel(&|i| (-after[i].z).max(0.0) / v_n),
        cone,
        maximum_dissipation: single.map(|s| s.0),
        complementarity: single.map(|s| s.1),
        wall_compression: single.map(|s| s.2),
    }
}

/// Linear momentum and angular momentum about `C`, summed over the bodies,
/// against the impulses and their moments (relative to `j`, moments to
/// `j` times the largest lever arm).
fn momentum_residual(r: &ResidualInputs<'_>, j: f64) -> f64 {
    let m = r.model;
    let (l0, a0) = m.momentum(&r.nu_before);
    let (l1, a1) = m.momentum(&r.nu_after);
    let n = r.contact.normal_in_body;
    let wall = Vector3::new(n.x, n.y, 0.0) * r.wall_impulse;
    let q_wall = r.contact.point_in_body;
    let [roll, pitch, heave] = r.hold_impulses;
    let mut force = wall + Vector3::z() * heave;
    let mut moment = q_wall.cross(&wall) + Vector3::new(roll, pitch, 0.0);
    let mut arm = q_wall.norm();
    for (i, p) in r.wheel_impulses.iter().enumerate() {
        let q = m.wheel_contact_point(i);
        force += p;
        moment += q.cross(p);
        arm = arm.max(q.norm());
    }
    let linear = ((l1 - l0) - force).amax() / j;
    let angular = ((a1 - a0) - moment).amax() / (j * arm);
    linear.max(angular)
}
