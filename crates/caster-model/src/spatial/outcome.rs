//! What a spatial impact gives: each wheel's impulse and fate, the whole
//! impact, and why an impact may have no single answer.

use nalgebra::Vector3;
use serde::Serialize;

use super::rates::Mode;
use super::residuals::{Law, ResidualInputs, Residuals, residuals};
use super::{
    FrictionLaw, NV, Root, SpatialModel, SpatialWallContact, Velocity, planar_twist,
    roll_pitch_heave,
};
use crate::error::ModelError;
use crate::kinematics::CHAINS;

/// One wheel's part in the impact.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct WheelImpulse {
    /// Normal ground impulse on the wheel, upwards (N·s, ≥ 0).
    pub normal_n_s: f64,
    /// Tangential ground impulse on the wheel, body frame `(x, y)` (N·s).
    pub tangential_n_s: [f64; 2],
    /// Whether the wheel leaves the ground (separation velocity > 0 after).
    pub lifted: bool,
    /// Whether the wheel slid on the ground at some instant of the impact.
    pub slipped: bool,
    /// Contact velocity after the impact, body frame `(x, y, z)` (m/s).
    pub contact_velocity_after_m_per_s: [f64; 3],
}

impl WheelImpulse {
    /// The wheel's fate in words: `lifts`, `slips` or `rolls`.
    #[must_use]
    pub fn fate(&self) -> &'static str {
        match (self.lifted, self.slipped) {
            (true, _) => "lifts",
            (false, true) => "slips",
            (false, false) => "rolls",
        }
    }
}

/// What a spatial impact does.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SpatialImpact {
    /// The friction law solved.
    pub law: FrictionLaw,
    /// The root.
    pub root: Root,
    /// Wall impulse along its normal (N·s).
    pub wall_impulse_n_s: f64,
    /// Wall impulse at the end of compression (N·s); the restitution phase
    /// adds `e` times it.
    pub compression_impulse_n_s: f64,
    /// Normal velocity of the bumper's contact point before the impact (m/s, < 0).
    pub normal_velocity_before_m_per_s: f64,
    /// Each wheel's ground impulse and fate.
    pub wheels: [WheelImpulse; CHAINS],
    /// The 12-velocity before, `(v_C, ω, φ̇, ψ̇)` in the body frame.
    pub velocity_before: [f64; NV],
    /// The 12-velocity after.
    pub velocity_after: [f64; NV],
    /// Planar twist after `(v_x, v_y, ω_z)`, body frame.
    pub twist_after: [f64; 3],
    /// Roll, pitch rates after (rad/s) and heave (vertical velocity of `C`, m/s).
    pub roll_pitch_heave_after: [f64; 3],
    /// Kinetic energy lost, `T⁻ − T⁺` (J).
    pub energy_lost_j: f64,
    /// Contact modes met during the impact, in order, e.g. `"RRR"`, `"LSS"`:
    /// per wheel `R` rolling (sticking), `S` slipping, `L` lifted.
    pub modes: Vec<String>,
    /// The laws the impact keeps, each measured on its own numbers
    /// ([`Residuals`]); an impact is only returned with every one within
    /// [`super::RESIDUAL_TOLERANCE`].
    pub residuals: Residuals,
}

impl SpatialImpact {
    /// Assemble from the velocity jump and the impulses, and check its
    /// residuals.
    ///
    /// # Errors
    /// [`SpatialError::Residual`] naming the first law the impact breaks.
    pub(super) fn new(parts: ImpactParts<'_>) -> Result<Self, SpatialError> {
        let ImpactParts {
            model,
            contact,
            law,
            root,
            nu_before,
            wall_impulse,
            compression,
            wheel_impulses,
            hold_impulses,
            slipped,
            modes,
            single_phase,
        } = parts;
        let wall_row = model.wall_row(contact);
        let mut generalized = wall_row.transpose() * wall_impulse;
        for (i, p) in wheel_impulses.iter().enumerate() {
            generalized += model.wheel_contact_jacobian(i).transpose() * p;
        }
        for (row, p) in SpatialModel::held_level_rows().iter().zip(hold_impulses) {
            generalized += row.transpose() * p;
        }
        let nu_after = nu_before + model.solve(&generalized);
        let after = model.wheel_contact_velocities(&nu_after);
        let residuals = residuals(&ResidualInputs {
            model,
            contact,
            mu: match law {
                FrictionLaw::RollingHeld => None,
                FrictionLaw::Coulomb { mu } => Some(mu),
            },
            nu_before,
            nu_after,
            wall_impulse,
            wheel_impulses,
            hold_impulses,
            single_phase,
        });
        if let Some((law, value)) = residuals.broken() {
            return Err(SpatialError::Residual {
                law,
                value,
                modes: modes.join(" → "),
            });
        }
        let wheels = std::array::from_fn(|i| WheelImpulse {
            normal_n_s: wheel_impulses[i].z,
            tangential_n_s: [wheel_impulses[i].x, wheel_impulses[i].y],
            lifted: after[i].z > LIFT_VELOCITY_TOLERANCE * (wall_row * nu_before)[0].abs(),
            slipped: slipped[i],
            contact_velocity_after_m_per_s: after[i].into(),
        });
        Ok(Self {
            law,
            root,
            wall_impulse_n_s: wall_impulse,
            compression_impulse_n_s: compression,
            normal_velocity_before_m_per_s: (wall_row * nu_before)[0],
            wheels,
            velocity_before: nu_before.into(),
            velocity_after: nu_after.into(),
            twist_after: planar_twist(&nu_after),
            roll_pitch_heave_after: roll_pitch_heave(&nu_after),
            energy_lost_j: model.kinetic_energy_j(&nu_before) - model.kinetic_energy_j(&nu_after),
            modes,
            residuals,
        })
    }
}

/// A wheel counts as lifted when it leaves the ground faster than this
/// fraction of the approach speed; below it the separation is rounding.
pub const LIFT_VELOCITY_TOLERANCE: f64 = 1e-9;

pub(super) struct ImpactParts<'a> {
    pub(super) model: &'a SpatialModel,
    pub(super) contact: &'a SpatialWallContact,
    pub(super) law: FrictionLaw,
    pub(super) root: Root,
    pub(super) nu_before: Velocity,
    pub(super) wall_impulse: f64,
    pub(super) compression: f64,
    pub(super) wheel_impulses: [Vector3<f64>; CHAINS],
    /// The hold's roll, pitch and heave impulses (zero for a free root).
    pub(super) hold_impulses: [f64; 3],
    pub(super) slipped: [bool; CHAINS],
    pub(super) modes: Vec<String>,
    /// The one mode of an impact whose rates were constant throughout.
    pub(super) single_phase: Option<[Mode; CHAINS]>,
}

/// Why a spatial impact has no single answer, or no impact at all.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SpatialError {
    /// The inputs are wrong (a model error: bad contact, not approaching…).
    #[error(transparent)]
    Model(#[from] ModelError),
    /// The robot is not rolling on the ground before the impact (rolling
    /// held and the relaxed law need it; Coulomb's law takes sliding wheels).
    #[error(
        "the velocity before the impact does not roll on the ground: wheel {wheel} moves at {speed_m_per_s:.3e} m/s at its contact"
    )]
    NotRolling {
        /// The first wheel off (1-based).
        wheel: usize,
        /// Its contact speed.
        speed_m_per_s: f64,
    },
    /// A wheel moves into the ground before the impact: that is a ground
    /// impact of its own, which this model does not solve.
    #[error(
        "wheel {wheel} moves into the ground before the impact ({normal_velocity_m_per_s:.3e} m/s)"
    )]
    IntoGround {
        /// The first such wheel (1-based).
        wheel: usize,
        /// Its contact's normal velocity (< 0).
        normal_velocity_m_per_s: f64,
    },
    /// More than one contact mode is consistent and they disagree: the rigid
    /// impact problem has several solutions (non-uniqueness).
    #[error(
        "the rigid impact has several solutions: contact modes {modes:?} are all consistent (compression impulses {compression_impulses_n_s:?} N·s)"
    )]
    NotUnique {
        /// The consistent modes, with where in the impact they were found.
        modes: Vec<String>,
        /// The wall's compression impulse each gives if its rates hold to
        /// the end of compression (exact for an impact from rolling).
        compression_impulses_n_s: Vec<f64>,
    },
    /// The solve's answer breaks a law it must keep: a wrong answer, so
    /// none is given.
    #[error(
        "the reference breaks its own {} law: residual {value:.3e} exceeds {tolerance:.0e} (modes {modes})",
        law.name(),
        tolerance = super::residuals::RESIDUAL_TOLERANCE
    )]
    Residual {
        /// The law broken first.
        law: Law,
        /// Its relative residual.
        value: f64,
        /// The contact modes of the impact.
        modes: String,
    },
    /// A cylinder wheel's end moves before the impact: the wheel scrubs or
    /// slides, and a scrubbing segment's friction moment depends on how the
    /// load spreads along it, which rigid bodies leave undetermined
    /// (`spatial::cylinder`).
    #[error(
        "the velocity before the impact does not rest on every cylinder end: wheel {wheel}'s {end} end moves at {speed_m_per_s:.3e} m/s"
    )]
    EndNotAtRest {
        /// The first wheel off (1-based).
        wheel: usize,
        /// Which end, `minus` or `plus` along the axle.
        end: &'static str,
        /// Its contact speed.
        speed_m_per_s: f64,
    },
    /// The cylinder ends stick only with more friction than the ground
    /// has: an end slips, which the cylinder model does not solve.
    #[error(
        "the cylinder wheels' ends stick (mode {mode}) only at μ ≥ {friction_needed:.6}, and the ground has μ = {mu}: an end slips, which the cylinder model does not solve"
    )]
    Slips {
        /// The least μ at which the rolling-held mode sticks.
        friction_needed: f64,
        /// The ground's μ.
        mu: f64,
        /// The rolling-held mode.
        mode: String,
    },
    /// No contact mode is consistent (a Painlevé-type inconsistency).
    #[error("the rigid impact has no solution: no contact mode is consistent{at}")]
    NoSolution {
        /// Where in the impact, if not at its start.
        at: String,
    },
    /// An iterative solve stopped at its iteration limit short of its
    /// tolerance (the relaxed law's cone problem).
    #[error("{what} did not reach its residual tolerance {tolerance:e} in {iterations} iterations")]
    NotConverged {
        /// The solve.
        what: &'static str,
        /// Its residual tolerance (relative).
        tolerance: f64,
        /// The iterations it took.
        iterations: usize,
    },
}

#[cfg(test)]
mod tests {
    use super::super::rates::Mode;
    use super::super::{SpatialGeometry, coulomb};
    use super::*;
    use crate::impulse::WallContact;
    use crate::params::RobotParams;

    /// A correct impact re-assembled with one of its numbers changed is
    /// refused, and the error names the law the change breaks: the check
    /// that makes a wrong answer an error runs on every impact.
    #[test]
    fn an_impact_that_breaks_a_law_is_refused() {
        let params = RobotParams::default();
        let phi = [45f64, 45.0, 45.0].map(f64::to_radians);
        let model = SpatialModel::new(&params, &SpatialGeometry::of(&params), &phi).unwrap();
        let nu = model
            .rolling_velocity(&Vector3::new(0.0, 1.0, 0.0))
            .unwrap();
        let contact = SpatialWallContact::at_bumper_height(
            &params,
            &WallContact {
                contact_in_body: nalgebra::Vector2::new(0.05, 0.3),
                normal_in_body: nalgebra::Vector2::new(0.0, -1.0),
                restitution: 0.8,
            },
        );
        let mu = 0.6;
        let good = coulomb::impact(&model, &nu, &contact, Root::Free, mu).unwrap();
        let single = good.modes[0].chars().map(|c| match c {
            'R' => Mode::Stick,
            'S' => Mode::Slip,
            _ => Mode::Lift,
        });
        let single: Vec<Mode> = single.collect();
        let parts = |wall_scale: f64, mu_claimed: f64| ImpactParts {
            model: &model,
            contact: &contact,
            law: FrictionLaw::Coulomb { mu: mu_claimed },
            root: Root::Free,
            nu_before: nu,
            wall_impulse: good.wall_impulse_n_s * wall_scale,
            compression: good.compression_impulse_n_s,
            wheel_impulses: good
                .wheels
                .map(|w| Vector3::new(w.tangential_n_s[0], w.tangential_n_s[1], w.normal_n_s)),
            hold_impulses: [0.0; 3],
            slipped: good.wheels.map(|w| w.slipped),
            modes: good.modes.clone(),
            single_phase: Some([single[0], single[1], single[2]]),
        };
        assert!(good.wheels.iter().any(|w| w.slipped), "{:?}", good.modes);
        let again = SpatialImpact::new(parts(1.0, mu)).unwrap();
        assert_eq!(again.residuals, good.residuals, "re-assembled as it was");
        for (wall, claimed, law) in [
            // 1 % more wall impulse with the same ground impulses: the
            // extra pitch that no ground impulse answers drives a wheel
            // into the ground.
            (1.01, mu, Law::NoSinking),
            // The same impulses claimed for a 10 % smaller μ: the slipping
            // wheel's friction is outside that cone.
            (1.0, 0.9 * mu, Law::Cone),
        ] {
            match SpatialImpact::new(parts(wall, claimed)) {
                Err(SpatialError::Residual {
                    law: found, value, ..
                }) => {
                    assert_eq!(found, law, "{value:e}");
                    assert!(value > super::super::RESIDUAL_TOLERANCE);
                }
                other => panic!("wall ×{wall}, μ {claimed}: {other:?}"),
            }
        }
    }
}
