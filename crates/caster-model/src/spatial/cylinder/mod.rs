//! Upright cylinder wheels on a free root (`docs/spatial.md`, "Cylinder
//! wheels"): each wheel stands on the segment of its width under its
//! centre, along its axle, modelled as a point contact at each end with
//! the unilateral and Coulomb laws of a ball wheel's contact.
//!
//! ## What is exact here
//! A wheel whose two ends rest on the ground resists turning about the
//! vertical (a ball wheel does not). The robot must then be at rest at
//! every end before the impact: a wheel that turns about the vertical
//! scrubs, and a scrubbing segment's friction moment depends on how the
//! load spreads along it, which rigid bodies leave undetermined. From rest
//! every velocity and impulse is proportional to the wall impulse `Λ`
//! while the ends stick or lift, so the impact has one contact mode (per
//! wheel `R` both ends on the ground, `P` only the end at `+w/2` along the
//! axle, `M` only the one at `−w/2`, `L` lifted), found by trying all 4³,
//! and Poisson's restitution is Newton's (as [`super::rolling`]).
//!
//! Two ends of one wheel give six contact rows where its rigid body has
//! five to give (their impulses along the axle add; only the sum acts),
//! and three wheels can hold the robot with more rows than it has
//! velocities. The velocities are then still unique, the wall impulse with
//! them, but the ground impulses are an affine family `λ₀ + Nξ`: a mode is
//! consistent when some member keeps every touching end inside its cone
//! (`|P_t| ≤ μ P_n`; `P_n ≥ 0` when rolling is held), a convex question
//! answered by the ellipsoid method (`spatial/ellipsoid.rs`), and the member
//! reported is the one deepest inside the cones.
//!
//! Under Coulomb's law a mode whose ends stick inside the cones is a
//! solution of the impact, but not always the only one: modes in which
//! ends slip are not enumerated, and at an oblique wall projected
//! Gauss–Seidel finds a second solution keeping every law, a wheel on
//! both ends with both sliding (`tests/cylinder.rs`). The sticking
//! solution is therefore a solution to compare with, not a reference to
//! judge by. An impact whose sticking needs more friction than the ground
//! has is refused ([`SpatialError::Slips`]), never solved by a guess.

mod family;
mod residuals;

use nalgebra::Vector3;
use serde::Serialize;

use super::rolling::{MODE_SIGN_TOLERANCE, SAME_SOLUTION_TOLERANCE};
use super::{
    FrictionLaw, Jacobian3, NV, ROLLING_INPUT_TOLERANCE, Residuals, Row, SpatialError,
    SpatialModel, SpatialWallContact, Velocity, prepare,
};
use crate::kinematics::CHAINS;
use family::{Family, deepest};

/// A wheel's two ends, in the order `[minus, plus]`.
pub const ENDS: usize = 2;

/// The cylinder wheels' shape: each touches the ground along its axle over
/// `width_m`, centred under the wheel centre.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CylinderWheels {
    /// The wheel's width (m, > 0).
    pub width_m: f64,
}

impl CylinderWheels {
    /// Wheel `chain`'s end points, body frame from `C`: the contact point
    /// `∓ (w/2) a_i`, `[minus, plus]`.
    #[must_use]
    pub fn end_points(&self, model: &SpatialModel, chain: usize) -> [Vector3<f64>; ENDS] {
        let mid = model.wheel_contact_point(chain);
        let half = model.wheel_axle(chain) * (0.5 * self.width_m);
        [mid - half, mid + half]
    }

    /// The velocity Jacobians of wheel `chain`'s material points at its
    /// ends, rows (`x`, `y`, `z`), `[minus, plus]`.
    #[must_use]
    pub fn end_jacobians(&self, model: &SpatialModel, chain: usize) -> [Jacobian3; ENDS] {
        self.end_points(model, chain)
            .map(|q| model.wheel_point_jacobian(chain, &q))
    }

    /// The fastest end's speed at its contact (m/s).
    #[must_use]
    pub fn fastest_end_m_per_s(&self, model: &SpatialModel, nu: &Velocity) -> f64 {
        (0..CHAINS)
            .flat_map(|i| self.end_jacobians(model, i).map(|j| (j * nu).norm()))
            .fold(0.0, f64::max)
    }

    fn rows(&self, model: &SpatialModel, contacts: [WheelContact; CHAINS]) -> Vec<Row> {
        let mut rows = Vec::new();
        for (i, c) in contacts.iter().enumerate() {
            for (end, j) in self.end_jacobians(model, i).iter().enumerate() {
                if c.touches(end) {
                    rows.extend((0..3).map(|k| j.fixed_rows::<1>(k).into_owned()));
                }
            }
        }
        rows
    }
}

/// A wheel's contact in one mode.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum WheelContact {
    /// Both ends on the ground (`R`).
    Both,
    /// Only the end at `+w/2` along the axle (`P`).
    Plus,
    /// Only the end at `−w/2` (`M`).
    Minus,
    /// Off the ground (`L`).
    Lifted,
}

impl WheelContact {
    /// Every contact, most ends first.
    pub const ALL: [Self; 4] = [Self::Both, Self::Plus, Self::Minus, Self::Lifted];

    /// Its letter in a mode name.
    #[must_use]
    pub fn letter(self) -> char {
        match self {
            Self::Both => 'R',
            Self::Plus => 'P',
            Self::Minus => 'M',
            Self::Lifted => 'L',
        }
    }

    /// Whether end `end` (0 minus, 1 plus) is on the ground.
    #[must_use]
    pub fn touches(self, end: usize) -> bool {
        matches!(
            (self, end),
            (Self::Both, _) | (Self::Minus, 0) | (Self::Plus, 1)
        )
    }
}

/// One end's part in the impact.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EndImpulse {
    /// The end's point, body frame from `C` (m).
    pub point_in_body_m: [f64; 3],
    /// Its ground impulse, body frame `(x, y, z)` (N·s; one admissible
    /// member of the family where the ends' impulses are not determined).
    pub impulse_n_s: [f64; 3],
    /// Its contact velocity after, body frame (m/s).
    pub velocity_after_m_per_s: [f64; 3],
}

/// What an impact with cylinder wheels does.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CylinderImpact {
    /// The friction law: Coulomb's at the ground's μ, or rolling held.
    pub law: FrictionLaw,
    /// The wheels' width (m).
    pub width_m: f64,
    /// The least μ at which this mode's ends stick inside their cones
    /// (to [`FRICTION_NEEDED_TOLERANCE`]).
    pub friction_needed: f64,
    /// Wall impulse along its normal (N·s).
    pub wall_impulse_n_s: f64,
    /// Wall impulse at the end of compression (N·s).
    pub compression_impulse_n_s: f64,
    /// Normal velocity of the bumper's contact point before (m/s, < 0).
    pub normal_velocity_before_m_per_s: f64,
    /// The contact mode, one letter per wheel (`R`, `P`, `M`, `L`).
    pub mode: String,
    /// Each wheel's ends, `[minus, plus]`.
    pub ends: [[EndImpulse; ENDS]; CHAINS],
    /// The 12-velocity before, `(v_C, ω, φ̇, ψ̇)` in the body frame.
    pub velocity_before: [f64; NV],
    /// The 12-velocity after.
    pub velocity_after: [f64; NV],
    /// Planar twist after `(v_x, v_y, ω_z)`, body frame.
    pub twist_after: [f64; 3],
    /// Roll and pitch rates (rad/s) and heave (m/s) after.
    pub roll_pitch_heave_after: [f64; 3],
    /// Kinetic energy lost (J).
    pub energy_lost_j: f64,
    /// The laws the impact keeps, each measured on its own numbers; it is
    /// only returned with every one within [`super::RESIDUAL_TOLERANCE`].
    pub residuals: Residuals,
}

/// How well the least friction that keeps a mode sticking is found
/// (relative): a bisection's last interval.
pub const FRICTION_NEEDED_TOLERANCE: f64 = 1e-6;

/// A mode whose wall rate per unit wall impulse is below this fraction of
/// the free robot's cannot end its compression with a finite impulse: the
/// ends lock the robot against the wall (rigid ground, infinite friction).
const LOCKED_FRACTION: f64 = 1e-9;

/// One consistent mode.
struct Trial {
    contacts: [WheelContact; CHAINS],
    /// The velocity change and the ground impulses per unit wall impulse.
    fam: Family,
    /// The wall's normal velocity change per unit wall impulse (> 0).
    wall_rate: f64,
}

impl Trial {
    fn name(&self) -> String {
        self.contacts.iter().map(|c| c.letter()).collect()
    }
}

/// The impact of a free robot on cylinder wheels at rest on every end,
/// under Coulomb's law with `mu` (or rolling held, `None`).
///
/// An end may move before at up to `rest_fraction` of the wall contact's
/// approach speed and count as at rest (at least
/// [`ROLLING_INPUT_TOLERANCE`]): the answer is then the limit of rest, the
/// ends keeping the motion they had (the velocity change is the one from
/// rest), off from the true one by the order of that fraction. A settled
/// engine's casters creep by thousandths of a degree, which no exactly
/// resting motion matches: with every caster heading the same way the
/// resting motions are a line, and a creep of any size leaves none.
///
/// # Errors
/// [`SpatialError`]: bad input, no approach, an end moving before,
/// sticking that needs more friction than `mu` ([`SpatialError::Slips`]),
/// no or several consistent modes, or an answer breaking its own laws.
pub fn impact(
    model: &SpatialModel,
    wheels: &CylinderWheels,
    nu_before: &Velocity,
    contact: &SpatialWallContact,
    mu: Option<f64>,
    rest_fraction: f64,
) -> Result<CylinderImpact, SpatialError> {
    let (wall, v_n) = check_inputs(model, wheels, nu_before, contact, mu, rest_fraction)?;
    let at = |mu: Option<f64>| consistent(model, wheels, &wall, mu);
    let sticking = at(mu)?;
    let Some(trial) = unique(sticking, v_n, nu_before)? else {
        return match unique(at(None)?, v_n, nu_before)? {
            Some(rolling) => Err(SpatialError::Slips {
                friction_needed: friction_needed(&rolling)?,
                mu: mu.unwrap_or(f64::INFINITY),
                mode: rolling.name(),
            }),
            None => Err(SpatialError::NoSolution { at: String::new() }),
        };
    };
    let needed = friction_needed(&trial)?;
    residuals::assemble(&residuals::Parts {
        model,
        wheels,
        contact,
        mu,
        nu_before,
        trial: &trial,
        friction_needed: needed,
    })
}

/// The inputs checked, and the wall row and its normal velocity.
fn check_inputs(
    model: &SpatialModel,
    wheels: &CylinderWheels,
    nu_before: &Velocity,
    contact: &SpatialWallContact,
    mu: Option<f64>,
    rest_fraction: f64,
) -> Result<(Row, f64), SpatialError> {
    let bad = |name, expected: String| {
        Err(SpatialError::Model(crate::ModelError::InvalidInput {
            name,
            expected,
        }))
    };
    if !(wheels.width_m.is_finite() && wheels.width_m > 0.0) {
        return bad(
            "width_m",
            format!("a finite width > 0, got {}", wheels.width_m),
        );
    }
    if let Some(mu) = mu
        && !(mu.is_finite() && mu >= 0.0)
    {
        return bad("mu", format!("a finite friction coefficient ≥ 0, got {mu}"));
    }
    let (wall, v_n) = prepare(model, nu_before, contact)?;
    for i in 0..CHAINS {
        for (end, j) in wheels.end_jacobians(model, i).iter().enumerate() {
            let speed = (j * nu_before).norm();
            if speed > rest_fraction.max(ROLLING_INPUT_TOLERANCE) * v_n.abs() {
                return Err(SpatialError::EndNotAtRest {
                    wheel: i + 1,
                    end: ["minus", "plus"][end],
                    speed_m_per_s: speed,
                });
            }
        }
    }
    Ok((wall, v_n))
}

/// Every mode consistent at `mu`, most ends first.
fn consistent(
    model: &SpatialModel,
    wheels: &CylinderWheels,
    wall: &Row,
    mu: Option<f64>,
) -> Result<Vec<Trial>, SpatialError> {
    let free = model.solve(&wall.transpose());
    let free_rate = (wall * free)[0];
    let mut out = Vec::new();
    for a in WheelContact::ALL {
        for b in WheelContact::ALL {
            for c in WheelContact::ALL {
                let contacts = [a, b, c];
                let fam = Family::solve(model, &free, &wheels.rows(model, contacts))?;
                let wall_rate = (wall * fam.dv)[0];
                if wall_rate <= LOCKED_FRACTION * free_rate
                    || !lifted_ends_separate(model, wheels, contacts, &fam.dv, wall_rate)
                {
                    continue;
                }
                if deepest(&fam, mu)?.value <= MODE_SIGN_TOLERANCE {
                    out.push(Trial {
                        contacts,
                        fam,
                        wall_rate,
                    });
                }
            }
        }
    }
    Ok(out)
}

fn lifted_ends_separate(
    model: &SpatialModel,
    wheels: &CylinderWheels,
    contacts: [WheelContact; CHAINS],
    dv: &Velocity,
    wall_rate: f64,
) -> bool {
    (0..CHAINS).all(|i| {
        wheels
            .end_jacobians(model, i)
            .iter()
            .enumerate()
            .all(|(end, j)| {
                contacts[i].touches(end)
                    || (j.fixed_rows::<1>(2) * dv)[0] >= -MODE_SIGN_TOLERANCE * wall_rate
            })
    })
}

/// The one solution among `trials`: `None` if there is none, an error if
/// two disagree on the velocities.
fn unique(
    mut trials: Vec<Trial>,
    v_n: f64,
    nu_before: &Velocity,
) -> Result<Option<Trial>, SpatialError> {
    let jump = |t: &Trial| t.fam.dv * (-v_n / t.wall_rate);
    let Some(first) = trials.first() else {
        return Ok(None);
    };
    let scale = nu_before.amax().max(jump(first).amax());
    if trials
        .iter()
        .any(|t| (jump(t) - jump(first)).amax() > SAME_SOLUTION_TOLERANCE * scale)
    {
        return Err(SpatialError::NotUnique {
            compression_impulses_n_s: trials.iter().map(|t| -v_n / t.wall_rate).collect(),
            modes: trials.iter().map(Trial::name).collect(),
        });
    }
    Ok(Some(trials.remove(0)))
}

/// The least μ at which `trial`'s ends stick inside their cones, by
/// bisection on the convex question of [`deepest`].
fn friction_needed(trial: &Trial) -> Result<f64, SpatialError> {
    let fits = |mu: f64| -> Result<bool, SpatialError> {
        Ok(deepest(&trial.fam, Some(mu))?.value <= MODE_SIGN_TOLERANCE)
    };
    if fits(0.0)? {
        return Ok(0.0);
    }
    let mut hi = 1.0;
    while !fits(hi)? {
        hi *= 2.0;
        if hi > 1e12 {
            return Ok(f64::INFINITY);
        }
    }
    let mut lo = 0.0;
    while hi - lo > FRICTION_NEEDED_TOLERANCE * hi {
        let mid = 0.5 * (lo + hi);
        if fits(mid)? {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Ok(hi)
}
