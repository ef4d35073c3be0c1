//! The rate problem of Coulomb's law at one instant of the impact (see
//! [`super::coulomb`]): in contact space, which wheels stick, slip or lift,
//! and the impulse rates `dP/dΛ` each mode gives by a linear solve. A wheel
//! sliding slips along its velocity; a wheel at rest that starts to slip
//! does so along a direction solved from its ray condition
//! ([`super::onset`]), never guessed.

use nalgebra::{DMatrix, DVector, Vector2};

use super::farkas::onset_excluded;
use super::onset::OnsetSystem;
use super::unique::{modes_cheapest_first, unique_at_rest};
use super::{Root, Row, SpatialModel, Velocity, mode_name};
use crate::kinematics::CHAINS;

/// Rates (impulse per unit wall impulse) within this of a bound count as on
/// it: a wheel's normal rate `≥ −tol`, stick's `|dP_t| ≤ μ dP_n + tol`.
pub const RATE_TOLERANCE: f64 = 1e-10;

/// Two modes' rates within this (max-norm, per unit wall impulse) are the
/// same solution (a mode on the boundary of two).
pub const SAME_RATE_TOLERANCE: f64 = 1e-8;

/// A wheel starting to slip meets its ray condition `ŝ × dc_t = 0` to
/// this, relative to the largest contact-velocity rate: the onset roots are
/// bisected to machine precision on the reduced problem and the full solve
/// repeats them to rounding, while a spurious root (where the reduced
/// problem is singular) is off by order one.
pub const RAY_TOLERANCE: f64 = 1e-9;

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
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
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
    /// Each slipping wheel's slip direction (zero for the others).
    pub(super) dirs: [Vector2<f64>; CHAINS],
    /// The slipping wheels that start to slip from rest, along a solved ray.
    pub(super) onset: [bool; CHAINS],
    pub(super) dp: DVector<f64>,
    pub(super) dc: DVector<f64>,
}

impl Rates {
    /// Whether these rates stay the same until the next event: every
    /// slipping wheel starts from rest along its ray and keeps it (none
    /// slides along a velocity that turns).
    pub(super) fn constant(&self) -> bool {
        (0..CHAINS).all(|i| self.modes[i] != Mode::Slip || self.onset[i])
    }

    /// The mode's name, one letter per wheel.
    pub(super) fn name(&self) -> String {
        mode_name(self.modes.map(Mode::letter))
    }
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

    fn unit(&self, r: usize) -> DVector<f64> {
        let mut e = DVector::zeros(self.rows);
        e[r] = 1.0;
        e
    }

    /// The impulse columns and the rows they hold at zero velocity change
    /// for every wheel not marked `skip` (sticking: three; slipping along
    /// `dirs`: its normal, with friction `−μ ŝ` per unit normal impulse)
    /// and a held root's hold.
    pub(super) fn fixed_columns(
        &self,
        modes: &[Mode; CHAINS],
        dirs: &[Vector2<f64>; CHAINS],
        skip: &[bool; CHAINS],
    ) -> (Vec<DVector<f64>>, Vec<usize>) {
        let mut columns = Vec::new();
        let mut rows = Vec::new();
        for i in (0..CHAINS).filter(|i| !skip[*i]) {
            match modes[i] {
                Mode::Lift => {}
                Mode::Stick => {
                    for r in [tx(i), ty(i), nz(i)] {
                        columns.push(self.unit(r));
                        rows.push(r);
                    }
                }
                Mode::Slip => {
                    let mut col = self.unit(nz(i));
                    col[tx(i)] = -self.mu * dirs[i].x;
                    col[ty(i)] = -self.mu * dirs[i].y;
                    columns.push(col);
                    rows.push(nz(i));
                }
            }
        }
        if self.held {
            for r in [self.rows - 3, self.rows - 2, self.rows - 1] {
                columns.push(self.unit(r));
                rows.push(r);
            }
        }
        (columns, rows)
    }

    /// Solve the rates for `modes`, with slip directions `dirs` (one per
    /// slipping wheel, in chain order). `None` if singular.
    fn solve(
        &self,
        modes: &[Mode; CHAINS],
        dirs: &[Vector2<f64>; CHAINS],
        onset: &[bool; CHAINS],
    ) -> Option<Rates> {
        let (columns, held_rows) = self.fixed_columns(modes, dirs, &[false; CHAINS]);
        let mut dp = self.unit(WALL);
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
            dirs: *dirs,
            onset: *onset,
            dp,
            dc,
        })
    }

    /// Whether `rates` satisfy every wheel's mode conditions: a wheel
    /// starting to slip must slip faster along `ŝ` and exactly along it
    /// (its ray, [`RAY_TOLERANCE`]); one already sliding may slow down,
    /// until it stops (an event).
    fn consistent(&self, rates: &Rates, grounded: &[bool; CHAINS]) -> bool {
        let (dp, dc) = (&rates.dp, &rates.dc);
        let scale = dc.amax();
        (0..CHAINS).all(|i| match rates.modes[i] {
            // A wheel in the air may fall back: it lands (an event).
            Mode::Lift => !grounded[i] || dc[nz(i)] >= -RATE_TOLERANCE,
            Mode::Stick => {
                let t = dp[tx(i)].hypot(dp[ty(i)]);
                dp[nz(i)] >= -RATE_TOLERANCE && t <= self.mu * dp[nz(i)] + RATE_TOLERANCE
            }
            Mode::Slip => {
                let s = rates.dirs[i];
                let grow = Vector2::new(dc[tx(i)], dc[ty(i)]);
                let on_ray = !rates.onset[i]
                    || (grow.dot(&s) >= -RATE_TOLERANCE
                        && (s.x * grow.y - s.y * grow.x).abs() <= RAY_TOLERANCE * scale);
                dp[nz(i)] >= -RATE_TOLERANCE && on_ray
            }
        })
    }

    /// The rates at `c` of the mode `current` was chosen in, if it is still
    /// consistent: sliding wheels slip along their velocity, a wheel still
    /// at rest along `current`'s ray.
    pub(super) fn rates_in(&self, c: &DVector<f64>, current: &Rates) -> Option<Rates> {
        let mut dirs = current.dirs;
        let mut onset = [false; CHAINS];
        for i in (0..CHAINS).filter(|i| current.modes[*i] == Mode::Slip) {
            match self.sliding_direction(c, i) {
                Some(d) => dirs[i] = d,
                None => onset[i] = current.onset[i],
            }
        }
        let rates = self.solve(&current.modes, &dirs, &onset)?;
        let grounded = std::array::from_fn(|i| self.on_ground(c, i));
        self.consistent(&rates, &grounded).then_some(rates)
    }

    /// Every consistent rate of `modes` at `c`: sliding wheels slip along
    /// their velocity; wheels at rest that slip start along each solved ray.
    /// Modes a Farkas certificate excludes ([`super::farkas`]) are not solved.
    pub(super) fn mode_rates(&self, c: &DVector<f64>, modes: &[Mode; CHAINS]) -> Vec<Rates> {
        if onset_excluded(self, c, modes) {
            return Vec::new();
        }
        self.mode_rates_scanned(c, modes, 1)
    }

    /// [`Self::mode_rates`] with the onset scan `refine` times finer.
    pub(super) fn mode_rates_scanned(
        &self,
        c: &DVector<f64>,
        modes: &[Mode; CHAINS],
        refine: usize,
    ) -> Vec<Rates> {
        let mut dirs = [Vector2::zeros(); CHAINS];
        let mut onset = [false; CHAINS];
        for i in (0..CHAINS).filter(|i| modes[*i] == Mode::Slip) {
            match self.sliding_direction(c, i) {
                Some(d) => dirs[i] = d,
                None => onset[i] = true,
            }
        }
        let grounded = std::array::from_fn(|i| self.on_ground(c, i));
        let candidates: Vec<[Vector2<f64>; CHAINS]> = if !onset.contains(&true) {
            vec![dirs]
        } else if self.mu == 0.0 {
            // Without friction the direction changes no rate: the slip
            // grows along whatever the tangential rate is.
            self.frictionless_onset(modes, dirs, &onset)
                .into_iter()
                .collect()
        } else {
            OnsetSystem::new(self, modes, &dirs, &onset).map_or_else(Vec::new, |system| {
                system
                    .refined(refine)
                    .rays()
                    .into_iter()
                    .map(|ray| std::array::from_fn(|i| if onset[i] { ray[i] } else { dirs[i] }))
                    .collect()
            })
        };
        candidates
            .iter()
            .filter_map(|d| self.solve(modes, d, &onset))
            .filter(|r| self.consistent(r, &grounded))
            .collect()
    }

    /// At μ = 0, each starting wheel's direction is its tangential rate's.
    fn frictionless_onset(
        &self,
        modes: &[Mode; CHAINS],
        mut dirs: [Vector2<f64>; CHAINS],
        onset: &[bool; CHAINS],
    ) -> Option<[Vector2<f64>; CHAINS]> {
        let rates = self.solve(modes, &dirs, onset)?;
        for i in (0..CHAINS).filter(|i| onset[*i]) {
            dirs[i] = Vector2::new(rates.dc[tx(i)], rates.dc[ty(i)])
                .try_normalize(0.0)
                .unwrap_or_else(Vector2::x);
        }
        Some(dirs)
    }

    /// Every consistent mode at `c`, deduplicated by their rates. Where
    /// the solution is certified unique ([`super::unique`]) the modes are
    /// tried cheapest first and the first consistent one is all there is.
    pub(super) fn consistent_modes(&self, c: &DVector<f64>) -> Vec<Rates> {
        if unique_at_rest(self, c) {
            return modes_cheapest_first()
                .iter()
                .find_map(|modes| self.mode_rates(c, modes).into_iter().next())
                .into_iter()
                .collect();
        }
        self.every_consistent_mode(c)
    }

    /// Every consistent mode at `c`, by trying them all.
    pub(super) fn every_consistent_mode(&self, c: &DVector<f64>) -> Vec<Rates> {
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
                    for r in self.mode_rates(c, &[a, b, d]) {
                        if !found
                            .iter()
                            .any(|f| (&f.dp - &r.dp).amax() < SAME_RATE_TOLERANCE)
                        {
                            found.push(r);
                        }
                    }
                }
            }
        }
        found
    }
}

#[cfg(test)]
mod tests {
    use super::super::testing::{Stream, random_problem};
    use super::*;

    /// Scanned 8× finer (3× where three wheels start at once), the onset
    /// finds the same consistent rates in every mode of every wheel at
    /// rest: the scan's resolution hides no root.
    #[test]
    fn a_finer_onset_scan_finds_no_other_ray() {
        let mut rng = Stream(26);
        let mut rays = 0;
        for _ in 0..6 {
            let (problem, phi, mu) = random_problem(&mut rng, 0.05, 0.1);
            let at_rest = DVector::zeros(problem.rows);
            for code in 0..27usize {
                let modes: [Mode; CHAINS] = std::array::from_fn(|i| {
                    [Mode::Stick, Mode::Slip, Mode::Lift][code / 3usize.pow(i as u32) % 3]
                });
                let slipping = modes.iter().filter(|m| **m == Mode::Slip).count();
                if slipping == 0 {
                    continue;
                }
                let refine = if slipping == 3 { 3 } else { 8 };
                let coarse = problem.mode_rates(&at_rest, &modes);
                let fine = problem.mode_rates_scanned(&at_rest, &modes, refine);
                rays += coarse.len();
                assert_eq!(coarse.len(), fine.len(), "{modes:?} at φ {phi:?}, μ {mu}");
                for r in &fine {
                    assert!(
                        coarse
                            .iter()
                            .any(|q| (&q.dp - &r.dp).amax() < SAME_RATE_TOLERANCE),
                        "{modes:?}: a ray only the finer scan found"
                    );
                }
            }
        }
        assert!(
            rays > 0,
            "no consistent onset at all: the test tests nothing"
        );
    }

    /// Raw onset rays, before any sign condition: every direction set the
    /// scans return that meets the ray conditions of the full solve,
    /// counted for a mode.
    fn true_rays(problem: &Problem, modes: &[Mode; CHAINS], refine: usize) -> usize {
        let dirs = [Vector2::zeros(); CHAINS];
        let onset: [bool; CHAINS] = std::array::from_fn(|i| modes[i] == Mode::Slip);
        let Some(system) = OnsetSystem::new(problem, modes, &dirs, &onset) else {
            return 0;
        };
        let on_rays = |d: &[Vector2<f64>; CHAINS]| {
            problem.solve(modes, d, &onset).is_some_and(|r| {
                let scale = r.dc.amax();
                (0..CHAINS).filter(|i| onset[*i]).all(|i| {
                    let g = Vector2::new(r.dc[tx(i)], r.dc[ty(i)]);
                    (d[i].x * g.y - d[i].y * g.x).abs() <= RAY_TOLERANCE * scale
                })
            })
        };
        system
            .refined(refine)
            .rays()
            .iter()
            .filter(|d| on_rays(d))
            .count()
    }

    /// Every ray the onset scans can miss is one a finer scan finds: over
    /// pseudo-random configurations and every choice of wheels starting to
    /// slip (the others sticking or lifted), the rays of the full solve
    /// that the scans find, consistent or not, are as many as with scans
    /// 8× finer (one and two wheels) or 2× finer (three). The same check
    /// over 400 configurations found the three-wheel grid, when it still
    /// eliminated one direction, missing rays in about one in five.
    #[test]
    fn a_finer_scan_finds_no_ray_the_scan_misses() {
        let mut rng = Stream(2027);
        let mut rays = 0;
        for _ in 0..12 {
            let (problem, phi, mu) = random_problem(&mut rng, 0.0, 0.05);
            for code in 1..8usize {
                let modes: [Mode; CHAINS] =
                    std::array::from_fn(|i| match (code >> i & 1, rng.next() < 0.5) {
                        (1, _) => Mode::Slip,
                        (_, true) => Mode::Stick,
                        _ => Mode::Lift,
                    });
                let refine = if code == 7 { 2 } else { 8 };
                let coarse = true_rays(&problem, &modes, 1);
                assert_eq!(
                    coarse,
                    true_rays(&problem, &modes, refine),
                    "{modes:?} at φ {phi:?}, μ {mu}"
                );
                rays += coarse;
            }
        }
        assert!(rays > 0, "no ray at all: the test tests nothing");
    }
}
