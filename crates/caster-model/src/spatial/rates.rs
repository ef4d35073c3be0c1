//! The rate problem of Coulomb's law at one instant of the impact (see
//! [`super::coulomb`]): in contact space, which wheels stick, slip or lift,
//! and the impulse rates `dP/dΛ` each mode gives by a linear solve.

use nalgebra::{DMatrix, DVector, Vector2};

use super::{Root, Row, SpatialModel, Velocity};
use crate::kinematics::CHAINS;

/// Rates (impulse per unit wall impulse) within this of a bound count as on
/// it: a wheel's normal rate `≥ −tol`, stick's `|dP_t| ≤ μ dP_n + tol`.
pub const RATE_TOLERANCE: f64 = 1e-10;

/// Two modes' rates within this (max-norm, per unit wall impulse) are the
/// same solution (a mode on the boundary of two).
pub const SAME_RATE_TOLERANCE: f64 = 1e-8;

/// Iterations of the onset-direction fixed point ([`OnsetRule::FixedPoint`]).
pub const ONSET_ITERATIONS: usize = 1000;

/// Onset directions (unit vectors) that move less than this in an
/// iteration have settled: far below the rates' own tolerance.
pub const ONSET_DIRECTION_TOLERANCE: f64 = 1e-12;

/// How the direction of a wheel starting to slip is found.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum OnsetRule {
    /// Against the friction the wheel would need to stick, and only if its
    /// cone cannot hold that ([`Problem::onset_directions`]).
    Approximate,
    /// Along the velocity its slip then grows with, `ŝ ∥ dc_t(ŝ)`
    /// ([`Problem::onset_fixed_point`]); used only where no mode is
    /// consistent with the approximate directions.
    FixedPoint,
}

pub(super) const WALL: usize = 0;

pub(super) fn tx(i: usize) -> usize {
    1 + 3 * i
}
pub(super) fn ty(i: usize) -> usize {
    2 + 3 * i
}
pub(super) fn nz(i: usize) -> usize {
    3 + 3 * i
}

/// A wheel's mode at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Mode {
    Lift,
    Stick,
    Slip,
}

impl Mode {
    pub(super) fn letter(self) -> char {
        match self {
            Self::Lift => 'L',
            Self::Stick => 'R',
            Self::Slip => 'S',
        }
    }
}

/// The contact-space problem.
pub(super) struct Problem {
    pub(super) k: DMatrix<f64>,
    pub(super) rows: usize,
    pub(super) mu: f64,
    pub(super) held: bool,
    pub(super) v_zero: f64,
}

/// Rates in one mode.
#[derive(Debug, Clone)]
pub(super) struct Rates {
    pub(super) modes: [Mode; CHAINS],
    pub(super) dp: DVector<f64>,
    pub(super) dc: DVector<f64>,
}

impl Problem {
    pub(super) fn new(model: &SpatialModel, wall: &Row, root: Root, mu: f64, v_zero: f64) -> Self {
        let mut rows: Vec<Row> = vec![*wall];
        for i in 0..CHAINS {
            let j = model.wheel_contact_jacobian(i);
            rows.extend((0..3).map(|r| j.fixed_rows::<1>(r).into_owned()));
        }
        let held = root == Root::HeldLevel;
        if held {
            rows.extend(SpatialModel::held_level_rows());
        }
        let minv: Vec<Velocity> = rows.iter().map(|r| model.solve(&r.transpose())).collect();
        let n = rows.len();
        let k = DMatrix::from_fn(n, n, |a, b| (rows[a] * minv[b])[0]);
        Self {
            k,
            rows: n,
            mu,
            held,
            v_zero,
        }
    }

    /// Whether wheel `i` touches the ground and can take an impulse. Held
    /// level, no wheel can: the hold and the heave row take the vertical.
    pub(super) fn on_ground(&self, c: &DVector<f64>, i: usize) -> bool {
        !self.held && c[nz(i)] <= self.v_zero
    }

    pub(super) fn sliding_direction(&self, c: &DVector<f64>, i: usize) -> Option<Vector2<f64>> {
        let t = Vector2::new(c[tx(i)], c[ty(i)]);
        (t.norm() > self.v_zero).then(|| t.normalize())
    }

    /// Solve the rates for `modes`, with slip directions `dirs` (one per
    /// slipping wheel, in chain order). `None` if singular.
    fn solve(
        &self,
        modes: &[Mode; CHAINS],
        dirs: &[Vector2<f64>; CHAINS],
        mu: f64,
    ) -> Option<Rates> {
        let mut columns: Vec<DVector<f64>> = Vec::new();
        let mut held_rows: Vec<usize> = Vec::new();
        let unit = |r: usize| {
            let mut e = DVector::zeros(self.rows);
            e[r] = 1.0;
            e
        };
        for i in 0..CHAINS {
            match modes[i] {
                Mode::Lift => {}
                Mode::Stick => {
                    for r in [tx(i), ty(i), nz(i)] {
                        columns.push(unit(r));
                        held_rows.push(r);
                    }
                }
                Mode::Slip => {
                    let mut col = unit(nz(i));
                    col[tx(i)] = -mu * dirs[i].x;
                    col[ty(i)] = -mu * dirs[i].y;
                    columns.push(col);
                    held_rows.push(nz(i));
                }
            }
        }
        if self.held {
            for r in [self.rows - 3, self.rows - 2, self.rows - 1] {
                columns.push(unit(r));
                held_rows.push(r);
            }
        }
        let mut dp = unit(WALL);
        if !columns.is_empty() {
            let b = DMatrix::from_columns(&columns);
            let kb = &self.k * &b;
            let m = DMatrix::from_fn(held_rows.len(), columns.len(), |a, j| kb[(held_rows[a], j)]);
            let rhs = DVector::from_fn(held_rows.len(), |a, _| -self.k[(held_rows[a], WALL)]);
            let x = m.lu().solve(&rhs)?;
            dp += b * x;
        }
        let dc = &self.k * &dp;
        Some(Rates {
            modes: *modes,
            dp,
            dc,
        })
    }

    /// Whether `rates` satisfy every wheel's mode conditions (a wheel
    /// starting to slip, `onset`, must also slip faster along `ŝ`; one
    /// already sliding may slow down, until it stops: an event).
    fn consistent(
        &self,
        rates: &Rates,
        dirs: &[Vector2<f64>; CHAINS],
        onset: &[bool; CHAINS],
        grounded: &[bool; CHAINS],
    ) -> bool {
        (0..CHAINS).all(|i| {
            let (dp, dc) = (&rates.dp, &rates.dc);
            match rates.modes[i] {
                // A wheel in the air may fall back: it lands (an event).
                Mode::Lift => !grounded[i] || dc[nz(i)] >= -RATE_TOLERANCE,
                Mode::Stick => {
                    let t = dp[tx(i)].hypot(dp[ty(i)]);
                    dp[nz(i)] >= -RATE_TOLERANCE && t <= self.mu * dp[nz(i)] + RATE_TOLERANCE
                }
                Mode::Slip => {
                    let along = dc[tx(i)] * dirs[i].x + dc[ty(i)] * dirs[i].y;
                    dp[nz(i)] >= -RATE_TOLERANCE && (!onset[i] || along >= -RATE_TOLERANCE)
                }
            }
        })
    }

    /// Solve `modes` at `c`: sliding wheels slip along their velocity; a wheel
    /// starting to slip along the direction its slip then grows in
    /// ([`OnsetRule::Approximate`]).
    pub(super) fn rates_in(&self, c: &DVector<f64>, modes: &[Mode; CHAINS]) -> Option<Rates> {
        self.rates_with(c, modes, OnsetRule::Approximate)
    }

    /// [`Problem::rates_in`] with the onset directions of `rule`.
    fn rates_with(
        &self,
        c: &DVector<f64>,
        modes: &[Mode; CHAINS],
        rule: OnsetRule,
    ) -> Option<Rates> {
        let mut dirs = [Vector2::zeros(); CHAINS];
        let mut onset = [false; CHAINS];
        for i in 0..CHAINS {
            if modes[i] == Mode::Slip {
                match self.sliding_direction(c, i) {
                    Some(d) => dirs[i] = d,
                    None => onset[i] = true,
                }
            }
        }
        if onset.iter().any(|o| *o) {
            match rule {
                OnsetRule::Approximate => self.onset_directions(modes, &mut dirs, &onset)?,
                OnsetRule::FixedPoint => self.onset_fixed_point(modes, &mut dirs, &onset)?,
            }
        }
        let rates = self.solve(modes, &dirs, self.mu)?;
        let grounded = std::array::from_fn(|i| self.on_ground(c, i));
        self.consistent(&rates, &dirs, &onset, &grounded)
            .then_some(rates)
    }

    /// The directions of the wheels starting to slip, from the same mode
    /// with those wheels sticking: a wheel starts to slip only if sticking
    /// would need more friction than its cone holds, and then slips the way
    /// the friction it would need points against, `ŝ = −dP_t/|dP_t|`, the
    /// friction saturating on the cone in the direction it would act. (The
    /// exact onset direction, `ŝ ∥ dc_t`, may not exist as a fixed direction;
    /// this one governs only the first step, after which the slip's own
    /// velocity sets `ŝ`: an error of the order of one step.)
    fn onset_directions(
        &self,
        modes: &[Mode; CHAINS],
        dirs: &mut [Vector2<f64>; CHAINS],
        onset: &[bool; CHAINS],
    ) -> Option<()> {
        let stick = self.solve_sticking(modes, dirs, onset)?;
        for i in (0..CHAINS).filter(|i| onset[*i]) {
            let t = Vector2::new(stick.dp[tx(i)], stick.dp[ty(i)]);
            if t.norm() <= self.mu * stick.dp[nz(i)] + RATE_TOLERANCE {
                return None;
            }
        }
        against_sticking_friction(&stick, dirs, onset)
    }

    /// `modes` with the wheels starting to slip sticking instead.
    fn solve_sticking(
        &self,
        modes: &[Mode; CHAINS],
        dirs: &[Vector2<f64>; CHAINS],
        onset: &[bool; CHAINS],
    ) -> Option<Rates> {
        let mut sticking = *modes;
        for i in (0..CHAINS).filter(|i| onset[*i]) {
            sticking[i] = Mode::Stick;
        }
        self.solve(&sticking, dirs, self.mu)
    }

    /// The exact onset directions ([`OnsetRule::FixedPoint`]): each wheel
    /// starting to slip slips along the velocity its slip then grows with,
    /// `ŝ ∥ dc_t(ŝ)`, the friction `−μ dP_n ŝ` against it. Iterated as
    /// `ŝ ← ŝ + α (dc_t / |dc_t| − ŝ)`, normalized, from the directions the
    /// friction would point against if those wheels stuck, `α` halved when
    /// the change grows; `None` if that does not settle within
    /// [`ONSET_ITERATIONS`] (the direction may not exist as a fixed one).
    fn onset_fixed_point(
        &self,
        modes: &[Mode; CHAINS],
        dirs: &mut [Vector2<f64>; CHAINS],
        onset: &[bool; CHAINS],
    ) -> Option<()> {
        against_sticking_friction(&self.solve_sticking(modes, dirs, onset)?, dirs, onset)?;
        // Damped: a step towards the growth direction, halved each time the
        // change grows (the plain iteration can oscillate about the fixed
        // point, measured on a spinning corner hit at μ = 1).
        let (mut damping, mut last_change) = (1.0, f64::INFINITY);
        for _ in 0..ONSET_ITERATIONS {
            let rates = self.solve(modes, dirs, self.mu)?;
            let mut change: f64 = 0.0;
            let mut grows = *dirs;
            for i in (0..CHAINS).filter(|i| onset[*i]) {
                grows[i] = Vector2::new(rates.dc[tx(i)], rates.dc[ty(i)]).try_normalize(0.0)?;
                change = change.max((grows[i] - dirs[i]).amax());
            }
            if change < ONSET_DIRECTION_TOLERANCE {
                return Some(());
            }
            if change > last_change {
                damping *= 0.5;
            }
            last_change = change;
            for i in (0..CHAINS).filter(|i| onset[*i]) {
                dirs[i] = (dirs[i] * (1.0 - damping) + grows[i] * damping).try_normalize(0.0)?;
            }
        }
        None
    }

    /// Every consistent mode at `c`, deduplicated by their rates: with the
    /// approximate onset directions first, and only if none is consistent,
    /// with the exact ones (so that no impact that had a solution changes;
    /// `docs/spatial.md`, "Wheels starting to slip").
    pub(super) fn consistent_modes(&self, c: &DVector<f64>) -> Vec<Rates> {
        let found = self.modes_with(c, OnsetRule::Approximate);
        if found.is_empty() {
            self.modes_with(c, OnsetRule::FixedPoint)
        } else {
            found
        }
    }

    /// Every mode consistent under `rule`, deduplicated by their rates.
    fn modes_with(&self, c: &DVector<f64>, rule: OnsetRule) -> Vec<Rates> {
        // A wheel in the air can only fly; one sliding can only go on
        // sliding or lift; one at rest can also stick.
        let choices: [Vec<Mode>; CHAINS] =
            std::array::from_fn(
                |i| match (self.on_ground(c, i), self.sliding_direction(c, i)) {
                    (false, _) => vec![Mode::Lift],
                    (true, Some(_)) => vec![Mode::Slip, Mode::Lift],
                    (true, None) => vec![Mode::Stick, Mode::Slip, Mode::Lift],
                },
            );
        let mut found: Vec<Rates> = Vec::new();
        for &a in &choices[0] {
            for &b in &choices[1] {
                for &d in &choices[2] {
                    let modes = [a, b, d];
                    if let Some(r) = self.rates_with(c, &modes, rule)
                        && !found
                            .iter()
                            .any(|f| (&f.dp - &r.dp).amax() < SAME_RATE_TOLERANCE)
                    {
                        found.push(r);
                    }
                }
            }
        }
        found
    }
}

/// Each starting wheel's direction against the friction it would need to
/// stick (`stick`, the mode with those wheels sticking): `ŝ = −dP_t/|dP_t|`.
fn against_sticking_friction(
    stick: &Rates,
    dirs: &mut [Vector2<f64>; CHAINS],
    onset: &[bool; CHAINS],
) -> Option<()> {
    for i in (0..CHAINS).filter(|i| onset[*i]) {
        dirs[i] = -Vector2::new(stick.dp[tx(i)], stick.dp[ty(i)]).try_normalize(0.0)?;
    }
    Some(())
}
