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
//!   `dP_n ≥ 0` and the slip grows along `ŝ`; `ŝ = c_t/|c_t|` while sliding;
//!   a wheel at rest starts to slip only where sticking would leave its
//!   cone, along the direction the friction it would need opposes;
//! * **lift**: `dP = 0`, consistent when `dc_n ≥ 0`.
//!
//! A wheel off the ground (`c_n > 0`) has no contact. All `3^k` modes of the
//! `k` wheels on the ground are tried at the start, after every event and
//! wherever the current mode stops being consistent; if more than one gives
//! different rates, or none is consistent, the impact has no single rigid
//! solution and the error says where. Compression ends where the wall's
//! normal velocity reaches zero (at `Λ_c`), restitution at `(1+e)Λ_c`
//! (Poisson). Steps are Heun's (second order) inside one mode and are cut at
//! the events (end of compression, a sliding wheel coming to rest, a lifted
//! wheel landing). While a wheel slips the step adapts to how fast the slip
//! directions turn, from a nominal step set by [`STEPS_PER_PHASE`]; with no
//! wheel slipping the rates are constant until the next event, and one step
//! reaches it exactly.

use nalgebra::{DVector, Vector3};

use super::{
    FrictionLaw, ImpactParts, Root, SpatialError, SpatialImpact, SpatialModel, SpatialWallContact,
    Velocity, mode_name, prepare,
};
use crate::error::{ModelError, SINGULAR_CONDITION_LIMIT};
use crate::kinematics::CHAINS;

use super::rates::{Mode, Problem, Rates, WALL, nz, tx, ty};
pub use super::rates::{RATE_TOLERANCE, SAME_RATE_TOLERANCE};

/// The nominal step is the unconstrained robot's compression impulse over
/// this count; it is the first slipping step, and its square over the
/// compression impulse is a slipping step's error budget. Halving the
/// nominal step changes the wall impulse by less than 1e-6 relative
/// (`tests/spatial.rs`); against a 16× finer one the paper's configurations
/// agree to 4e-8.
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
    current: Option<[Mode; CHAINS]>,
    modes: Vec<String>,
    slipped: [bool; CHAINS],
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

    /// The rates at the current state: the current mode while it stays
    /// consistent, otherwise the one consistent mode of all (or an error).
    fn rates(&mut self) -> Result<Rates, SpatialError> {
        if let Some(modes) = self.current
            && let Some(r) = self.problem.rates_in(&self.c, &modes)
        {
            return Ok(r);
        }
        let at = || format!(" at wall impulse {:.6e} N·s", self.p[WALL]);
        let mut found = self.problem.consistent_modes(&self.c);
        match found.len() {
            0 => Err(SpatialError::NoSolution { at: at() }),
            1 => {
                let r = found.remove(0);
                self.current = Some(r.modes);
                let name = mode_name(r.modes.map(Mode::letter));
                if self.modes.last() != Some(&name) {
                    self.modes.push(name);
                }
                Ok(r)
            }
            _ => Err(SpatialError::NotUnique {
                modes: found
                    .iter()
                    .map(|r| format!("{}{}", mode_name(r.modes.map(Mode::letter)), at()))
                    .collect(),
            }),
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
        let constant = !first.modes.contains(&Mode::Slip);
        let bound = if constant {
            remaining
        } else {
            self.slip_step.min(remaining)
        };
        let (h, event) = self.cut(&first, bound, compressing);
        let predicted = &self.c + &first.dc * h;
        let dp = match self.problem.rates_in(&predicted, &first.modes) {
            Some(second) if event == Event::None => {
                if !constant {
                    self.adapt(h, (&second.dp - &first.dp).amax());
                }
                (&first.dp + &second.dp) * 0.5
            }
            _ => first.dp.clone(),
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
    let mut c = DVector::zeros(problem.rows);
    c[WALL] = v_n;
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
        return Err(SpatialError::NoSolution {
            at: format!(": the integration did not end in {limit} steps"),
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
    Ok(SpatialImpact::new(ImpactParts {
        model,
        law: FrictionLaw::Coulomb { mu },
        root,
        nu_before: *nu_before,
        wall_row: wall,
        wall_impulse: p[WALL],
        compression,
        wheel_impulses,
        hold_impulses,
        slipped: run.slipped,
        modes: run.modes,
    }))
}
