//! Law 2, Coulomb friction, by Darboux–Keller integration over the wall's
//! normal impulse `Λ`.
//!
//! In contact space the rows are the wall's normal, each wheel's
//! (`x`, `y`, `z`) and, for a held-level root, the hold's roll, pitch and
//! heave (a held-level root's wheels take no impulse: see [`Root::HeldLevel`]).
//! Their velocities `c = Rν` change with the impulses `P` as `dc = K dP`,
//! `K = R M⁻¹ Rᵀ`. `Λ` grows monotonically, so it is the time-like variable:
//! at each `Λ` every wheel on the ground is in one of three modes, and the
//! rates `dP/dΛ` follow from that mode by a linear solve:
//! * **stick**: `dc_t = 0`, `dc_n = 0`, consistent when `dP_n ≥ 0` and
//!   `|dP_t| ≤ μ dP_n`;
//! * **slip** along `ŝ`: `dP_t = −μ dP_n ŝ`, `dc_n = 0`, consistent when
//!   `dP_n ≥ 0` and, for a wheel at rest starting to slip, the slip grows
//!   exactly along `ŝ` (`dc_t = α ŝ`, `α ≥ 0`: a ray, solved in
//!   `spatial/onset.rs`); `ŝ = c_t/|c_t|` while sliding;
//! * **lift**: `dP = 0`, consistent when `dc_n ≥ 0`.
//!
//! A wheel off the ground (`c_n > 0`) has no contact. All `3^k` modes of the
//! `k` wheels on the ground are tried at the start, after every event and
//! wherever the current mode stops being consistent; if more than one gives
//! different rates, or none is consistent, the impact has no single rigid
//! solution and the error says where. Compression ends where the wall's
//! normal velocity reaches zero (at `Λ_c`), restitution at `(1+e)Λ_c`
//! (Poisson).
//!
//! While no wheel slides along a velocity of its own (every slipping wheel
//! started from rest along its ray) the rates are constant until the next
//! event, and one step reaches it exactly. From rolling, as every scene
//! starts, that is the whole impact: one mode, one ray per slipping wheel,
//! no event but the end of compression, so the answer is exact. A wheel
//! already sliding before the impact, or one that stops or lands, needs
//! integration: Heun's steps (second order) inside one mode, cut at the
//! events (end of compression, a sliding wheel coming to rest, a lifted
//! wheel landing), their length adapting to how fast the slip directions
//! turn, from a nominal step set by [`STEPS_PER_PHASE`].

use nalgebra::{DVector, Vector3};

use super::{
    FrictionLaw, ImpactParts, ROLLING_INPUT_TOLERANCE, Root, SpatialError, SpatialImpact,
    SpatialModel, SpatialWallContact, Velocity, prepare,
};
use crate::error::{ModelError, SINGULAR_CONDITION_LIMIT};
use crate::kinematics::CHAINS;

use super::rates::{Mode, Problem, Rates, WALL, nz, tx, ty};
pub use super::rates::{RATE_TOLERANCE, RAY_TOLERANCE, SAME_RATE_TOLERANCE};

/// The nominal step is the unconstrained robot's compression impulse over
/// this count; it is the first step of a wheel sliding along its own
/// velocity, and its square over the compression impulse is such a step's
/// error budget. Halving it changes the wall impulse of an impact with a
/// wheel sliding before by less than 1e-6 relative (`tests/spatial.rs`).
/// An impact from rolling takes no such step.
pub const STEPS_PER_PHASE: usize = 4000;

/// A contact velocity counts as zero below this fraction of the approach
/// speed: on the ground (`c_n`), at rest (`|c_t|`).
pub const VELOCITY_ZERO_TOLERANCE: f64 = 1e-9;

/// Where the integration is: the contact velocities, the impulses so far,
/// the mode and what it has met.
struct Integration<'a> {
    problem: &'a Problem,
    /// The nominal step `h₀`: the first slipping step, and a constant-rate
    /// step's length when no event is ahead.
    fallback_step: f64,
    /// The current slipping step.
    slip_step: f64,
    /// The error in the wall impulse a slipping step may make (N·s).
    local_tolerance: f64,
    c: DVector<f64>,
    p: DVector<f64>,
    /// The rates of the mode chosen last, while it holds.
    current: Option<Rates>,
    modes: Vec<String>,
    slipped: [bool; CHAINS],
    /// Every mode chosen, in order, with whether its rates were constant.
    choices: Vec<([Mode; CHAINS], bool)>,
}

/// What cut a step short.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Event {
    None,
    CompressionEnds,
    StopsSliding(usize),
    Lands(usize),
}

impl Integration<'_> {
    fn wall_impulse(&self) -> f64 {
        self.p[WALL]
    }

    /// The rates at the current state: the current mode's while it holds
    /// (unchanged while they are constant), otherwise the one consistent
    /// mode of all (or an error).
    fn rates(&mut self) -> Result<Rates, SpatialError> {
        if let Some(current) = &self.current {
            if current.constant() {
                return Ok(current.clone());
            }
            if let Some(r) = self.problem.rates_in(&self.c, current) {
                return Ok(r);
            }
        }
        let at = format!(" at wall impulse {:.6e} N·s", self.p[WALL]);
        let mut found = self.problem.consistent_modes(&self.c);
        match found.len() {
            0 => Err(SpatialError::NoSolution { at }),
            1 => {
                let r = found.remove(0);
                self.choices.push((r.modes, r.constant()));
                let name = r.name();
                if self.modes.last() != Some(&name) {
                    self.modes.push(name);
                }
                self.current = Some(r.clone());
                Ok(r)
            }
            _ => Err(SpatialError::NotUnique {
                modes: found.iter().map(|r| format!("{}{at}", r.name())).collect(),
                compression_impulses_n_s: found
                    .iter()
                    .map(|r| self.p[WALL] + (-self.c[WALL] / r.dc[WALL]).max(0.0))
                    .collect(),
            }),
        }
    }

    /// The one mode of an impact whose rates were constant throughout.
    fn single_phase(&self) -> Option<[Mode; CHAINS]> {
        match self.choices.as_slice() {
            [(modes, true)] => Some(*modes),
            _ => None,
        }
    }

    /// The longest step up to `h` before an event, and the event.
    fn cut(&self, rates: &Rates, h: f64, compressing: bool) -> (f64, Event) {
        let (c, dc) = (&self.c, &rates.dc);
        let mut best = (h, Event::None);
        let mut consider = |at: f64, event: Event| {
            if at < best.0 {
                best = (at.max(0.0), event);
            }
        };
        if compressing && dc[WALL] > 0.0 {
            consider(-c[WALL] / dc[WALL], Event::CompressionEnds);
        }
        for i in 0..CHAINS {
            if let Some(s) = self.problem.sliding_direction(c, i)
                && rates.modes[i] == Mode::Slip
            {
                let s0 = c[tx(i)] * s.x + c[ty(i)] * s.y;
                let ds = dc[tx(i)] * s.x + dc[ty(i)] * s.y;
                if ds < 0.0 {
                    consider(-s0 / ds, Event::StopsSliding(i));
                }
            }
            if c[nz(i)] > self.problem.v_zero && !self.problem.held && dc[nz(i)] < 0.0 {
                consider(-c[nz(i)] / dc[nz(i)], Event::Lands(i));
            }
        }
        // A compression that never ends with constant rates is impossible
        // (the wall's effective mass is positive); keep the step finite.
        if !best.0.is_finite() {
            best.0 = self.fallback_step;
        }
        best
    }

    /// The next slipping step from this one's error estimate `½ h |Δ rate|`:
    /// at most twice or half as long, within `[h₀/64, 64 h₀]`.
    fn adapt(&mut self, h: f64, rate_change: f64) {
        let error = 0.5 * h * rate_change;
        let factor = if error > 0.0 {
            (0.9 * (self.local_tolerance / error).sqrt()).clamp(0.5, 2.0)
        } else {
            2.0
        };
        self.slip_step = (h * factor).clamp(self.fallback_step / 64.0, self.fallback_step * 64.0);
    }

    /// One step of at most `remaining` wall impulse; returns the event that
    /// ended it. With no wheel slipping the rates stay constant until an
    /// event, so one step to it is exact. While a wheel slips, a Heun step
    /// whose length follows the slip directions' change: the difference of
    /// its two rate evaluations estimates the step's error, kept near
    /// [`Integration::local_tolerance`].
    fn step(&mut self, remaining: f64, compressing: bool) -> Result<Event, SpatialError> {
        let first = self.rates()?;
        let constant = first.constant();
        let bound = if constant {
            remaining
        } else {
            self.slip_step.min(remaining)
        };
        let (h, event) = self.cut(&first, bound, compressing);
        let predicted = &self.c + &first.dc * h;
        let second = if constant || event != Event::None {
            None
        } else {
            self.problem.rates_in(&predicted, &first)
        };
        let (dp, h, event) = match second {
            Some(second) => {
                self.adapt(h, (&second.dp - &first.dp).amax());
                // The mean rates may reach an event the first ones did not
                // (a lifted wheel landing within the step): cut there, so
                // that no wheel passes into the ground.
                let mut mean = first.clone();
                mean.dp = (&first.dp + &second.dp) * 0.5;
                mean.dc = &self.problem.k * &mean.dp;
                let (h, event) = self.cut(&mean, h, compressing);
                (mean.dp, h, event)
            }
            None => (first.dp.clone(), h, event),
        };
        for i in 0..CHAINS {
            self.slipped[i] |= first.modes[i] == Mode::Slip;
        }
        self.c += &self.problem.k * &dp * h;
        self.p += dp * h;
        match event {
            Event::None => {}
            Event::CompressionEnds => self.c[WALL] = 0.0,
            Event::StopsSliding(i) => {
                self.c[tx(i)] = 0.0;
                self.c[ty(i)] = 0.0;
                self.current = None;
            }
            Event::Lands(i) => {
                self.c[nz(i)] = 0.0;
                self.current = None;
            }
        }
        Ok(event)
    }
}

/// The impact under Coulomb friction with coefficient `mu`.
///
/// # Errors
/// As [`super::impact`], and [`ModelError::InvalidInput`] for a μ that is
/// negative or not finite.
pub fn impact(
    model: &SpatialModel,
    nu_before: &Velocity,
    contact: &SpatialWallContact,
    root: Root,
    mu: f64,
) -> Result<SpatialImpact, SpatialError> {
    impact_with_steps(model, nu_before, contact, root, mu, STEPS_PER_PHASE)
}

/// [`impact`] with `steps` integration steps over the compression phase
/// instead of [`STEPS_PER_PHASE`] (the convergence test's knob).
///
/// # Errors
/// As [`impact`]; [`ModelError::InvalidInput`] for `steps = 0`.
pub fn impact_with_steps(
    model: &SpatialModel,
    nu_before: &Velocity,
    contact: &SpatialWallContact,
    root: Root,
    mu: f64,
    steps_per_phase: usize,
) -> Result<SpatialImpact, SpatialError> {
    if steps_per_phase == 0 {
        return Err(ModelError::InvalidInput {
            name: "steps_per_phase",
            expected: "at least one step".to_owned(),
        }
        .into());
    }
    if !(mu.is_finite() && mu >= 0.0) {
        return Err(ModelError::InvalidInput {
            name: "mu",
            expected: format!("a finite friction coefficient >= 0, got {mu}"),
        }
        .into());
    }
    let (wall, v_n) = prepare(model, nu_before, contact)?;
    let problem = Problem::new(model, &wall, root, mu, VELOCITY_ZERO_TOLERANCE * v_n.abs());
    // The smallest effective mass at the wall is the unconstrained robot's,
    // 1/K_ww: compression lasts at least this impulse.
    let free_mass = 1.0 / problem.k[(WALL, WALL)];
    if !free_mass.is_finite() {
        return Err(ModelError::Singular {
            what: "the wall's effective mass",
            condition: f64::INFINITY,
            limit: SINGULAR_CONDITION_LIMIT,
        }
        .into());
    }
    let h = v_n.abs() * free_mass / steps_per_phase as f64;
    let c = initial_velocities(model, nu_before, &problem, v_n)?;
    let mut run = Integration {
        problem: &problem,
        fallback_step: h,
        slip_step: h,
        local_tolerance: h / steps_per_phase as f64,
        c,
        p: DVector::zeros(problem.rows),
        current: None,
        modes: Vec::new(),
        slipped: [false; CHAINS],
        choices: Vec::new(),
    };
    let limit = 1000 * steps_per_phase;
    let mut steps = 0;
    while run.c[WALL] < 0.0 {
        steps += 1;
        if steps > limit || run.step(f64::INFINITY, true)? == Event::CompressionEnds {
            break;
        }
    }
    let compression = run.wall_impulse();
    let target = (1.0 + contact.restitution) * compression;
    while run.wall_impulse() < target && steps <= limit {
        steps += 1;
        run.step(target - run.wall_impulse(), false)?;
    }
    if steps > limit {
        return Err(SpatialError::NotConverged {
            what: "the Darboux–Keller integration",
            tolerance: run.local_tolerance,
            iterations: limit,
        });
    }
    let p = &run.p;
    let wheel_impulses = std::array::from_fn(|i| Vector3::new(p[tx(i)], p[ty(i)], p[nz(i)]));
    let hold_impulses = if problem.held {
        [
            p[problem.rows - 3],
            p[problem.rows - 2],
            p[problem.rows - 1],
        ]
    } else {
        [0.0; 3]
    };
    let single_phase = run.single_phase();
    SpatialImpact::new(ImpactParts {
        model,
        contact,
        law: FrictionLaw::Coulomb { mu },
        root,
        nu_before: *nu_before,
        wall_impulse: p[WALL],
        compression,
        wheel_impulses,
        hold_impulses,
        slipped: run.slipped,
        modes: run.modes,
        single_phase,
    })
}

/// The contact-space velocities before the impact: the wall's `v_n` and
/// each wheel's contact velocity, zero where it rolls (below
/// [`ROLLING_INPUT_TOLERANCE`] of the approach speed, the rounding of a
/// rolling velocity), so that an impact from rolling is exactly homogeneous.
///
/// # Errors
/// [`SpatialError::IntoGround`] for a wheel moving into the ground.
fn initial_velocities(
    model: &SpatialModel,
    nu_before: &Velocity,
    problem: &Problem,
    v_n: f64,
) -> Result<DVector<f64>, SpatialError> {
    let mut c = DVector::zeros(problem.rows);
    c[WALL] = v_n;
    if problem.held {
        return Ok(c);
    }
    let zero = ROLLING_INPUT_TOLERANCE * v_n.abs();
    for (i, v) in model.wheel_contact_velocities(nu_before).iter().enumerate() {
        if v.z < -zero {
            return Err(SpatialError::IntoGround {
                wheel: i + 1,
                normal_velocity_m_per_s: v.z,
            });
        }
        if v.norm() > zero {
            c[tx(i)] = v.x;
            c[ty(i)] = v.y;
            c[nz(i)] = v.z.max(0.0);
        }
    }
    Ok(c)
}
