//! The onset of slip from rest: the directions in which wheels at rest
//! start to slip, solved, not guessed (see [`super::coulomb`]).
//!
//! ## Theory
//! At an instant where some wheels on the ground are at rest (every wheel,
//! at the start of an impact from rolling), the impact is homogeneous in the
//! wall impulse near that instant: a wheel that starts to slip along `ŝ`
//! and keeps its direction has contact velocity `c_t = (Λ − Λ₀) α ŝ`, so a
//! consistent onset is a **ray**: its friction rate `−μ dP_n ŝ` must give a
//! tangential velocity rate `dc_t = α ŝ` with `α ≥ 0` (the slip grows along
//! the direction its friction opposes). Such a slip keeps its direction and
//! its friction stays on the cone.
//!
//! In one contact mode (which wheels stick, slip or lift), eliminate the
//! sticking wheels and the other constraint rows: the `f` wheels starting
//! to slip see the reduced contact matrix `G` (3f × 3f, Schur complement)
//! and the reduced wall response `a`, `dc = a + G p` with each wheel's
//! impulse rate `p_k = x_k (−μ ŝ_k, 1)`. Their normal rows, `dc_n = 0`,
//! are `S(ŝ) x = −a_n` with column `k` of `S` affine in `ŝ_k`. Cramer's
//! rule makes `det S · x = adj S (−a_n)` and `N_k = det S · dc_t,k`
//! polynomials in the direction components, with no division, and the ray
//! condition of wheel `k` is
//!
//! `h_k(ŝ) = ŝ_k × N_k(ŝ) = 0`,
//!
//! quadratic in `ŝ_k` and affine in every other wheel's direction. So:
//! * one wheel: `h_1(θ)` is a trigonometric polynomial of degree 2 (at most
//!   four roots), found by a scan of [`SCAN_SAMPLES`] angles and bisection;
//! * two wheels: `h_2 = 0` is affine in `ŝ_1`, so for each angle of wheel 2
//!   it gives wheel 1's direction in closed form (two branches, one closed
//!   loop over each interval where they exist, narrow intervals included);
//!   `h_1` along the loops is scanned and bisected;
//! * three wheels: the three conditions on the 3-torus of the angles, no
//!   elimination (the region where an eliminated direction exists can be
//!   thinner than any grid): a grid of [`GRID_SAMPLES`]³ cells, Newton's
//!   method in every cell where all three change sign.
//!
//! The one- and two-wheel scans are guided by the conditions' roots
//! isolated with certificates (`trig.rs`): only the cells that can hold a
//! root are scanned, giving the full scans' roots bit for bit, and roots
//! two to a scan cell, which no scan sees, are added (`roots.rs`,
//! `branches.rs`). The three-wheel grid is evaluated one condition at a
//! time (`staged.rs`), the same cells as the full grid.
//!
//! The conditions are fitted once per mode as the polynomials they are
//! (`polynomial.rs`), so every sample is a short sum. On the 3-torus
//! (`torus.rs`) the sign grid sums all of wheel 0's angles at once, and
//! Newton's finite-difference Jacobian evaluates the conditions once per
//! column, reusing the sums that the column's unmoved angles determine:
//! the same numbers as before, bit for bit, at a fraction of the cost (the scenes' symmetric configurations start about
//! 140 walks a grid, most of which run all their iterations toward a
//! singular root; `docs/performance.md`).
//!
//! Every root returned here is checked again by the caller with the full
//! contact-space solve (the wheel's normal impulse, `α ≥ 0`, the other
//! wheels' modes), so a spurious root costs nothing but a solve; a root the
//! scan misses (two roots closer than a scan step, a fold of the solution
//! set) would hide a second solution. The tests compare the roots with a
//! scan 8× finer (one and two wheels; 2–3× for three) over pseudo-random
//! configurations.

mod branches;
mod polynomial;
mod roots;
mod staged;
mod torus;
mod trig;

use nalgebra::{DMatrix, Matrix3, SMatrix, SVector, Vector2, Vector3};

use super::rates::{Mode, Problem, WALL, nz, tx, ty};
use crate::kinematics::CHAINS;
use branches::{Isolated, Line, branch_roots};
use polynomial::ConditionPolynomials;
use roots::{NARROWED_RAD, scan_roots_guided, unit};
use trig::Trig;

/// Angles scanned for one free direction (0.5° apart). The ray conditions
/// are smooth; two roots closer than this are a near-fold of the solution set.
pub const SCAN_SAMPLES: usize = 720;

/// Grid cells per angle for three wheels starting to slip at once (7.5°
/// apart, 48³ cells): the conditions are low-degree trigonometric
/// polynomials in each angle.
pub const GRID_SAMPLES: usize = 48;

/// The reduced problem of the wheels starting to slip in one mode.
pub(super) struct OnsetSystem {
    /// How many wheels start to slip (1 to 3).
    f: usize,
    /// Their chains, in order.
    wheels: [usize; CHAINS],
    /// Angles scanned per free direction ([`SCAN_SAMPLES`] unless refined).
    samples: usize,
    /// Grid cells per angle for three wheels ([`GRID_SAMPLES`] unless refined).
    grid: usize,
    /// The ray conditions of `g` and `a`, fitted as polynomials.
    conditions: ConditionPolynomials,
    /// Whether the scans are guided by the isolated roots (always, but in
    /// the tests that compare the two).
    guided: bool,
}

/// Index of wheel `k`'s row `r` (0 `x`, 1 `y`, 2 `z`) in the reduced problem.
const fn red(k: usize, r: usize) -> usize {
    3 * k + r
}

impl OnsetSystem {
    /// The reduced problem of `modes` at `problem`: wheels marked `onset`
    /// start to slip; other slipping wheels slide along `dirs`.
    pub(super) fn new(
        problem: &Problem,
        modes: &[Mode; CHAINS],
        dirs: &[Vector2<f64>; CHAINS],
        onset: &[bool; CHAINS],
    ) -> Option<Self> {
        let mut wheels = [0; CHAINS];
        let mut f = 0;
        for i in (0..CHAINS).filter(|i| onset[*i]) {
            wheels[f] = i;
            f += 1;
        }
        if f == 0 {
            return None;
        }
        let (g, a) = reduce(problem, modes, dirs, onset, &wheels[..f])?;
        let mu = problem.mu;
        let conditions = ConditionPolynomials::fit(f, &|s| exact_conditions(f, mu, &g, &a, s));
        Some(Self {
            f,
            wheels,
            samples: SCAN_SAMPLES,
            grid: GRID_SAMPLES,
            conditions,
            guided: true,
        })
    }

    /// The same problem scanned `factor` times finer (1: as built; the
    /// tests' check that the scan misses no root uses more).
    pub(super) fn refined(mut self, factor: usize) -> Self {
        self.samples *= factor;
        self.grid *= factor;
        self
    }

    /// Ray condition `h_j(ŝ)` for the onset wheels' direction vectors `s`
    /// (any vectors), from its fitted polynomial.
    fn condition(&self, j: usize, s: &[Vector2<f64>; CHAINS]) -> f64 {
        self.conditions.value(j, s)
    }

    /// Every set of onset directions (unit vectors, by chain) that meets the
    /// ray conditions. The caller checks each against the mode's other laws.
    pub(super) fn rays(&self) -> Vec<[Vector2<f64>; CHAINS]> {
        let local = match self.f {
            1 => self.rays_of_one(),
            2 => self.rays_of_two(),
            _ => self.rays_of_three(),
        };
        local
            .into_iter()
            .map(|s| {
                let mut by_chain = [Vector2::zeros(); CHAINS];
                for k in 0..self.f {
                    by_chain[self.wheels[k]] = s[k];
                }
                by_chain
            })
            .collect()
    }

    fn rays_of_one(&self) -> Vec<[Vector2<f64>; CHAINS]> {
        let h = |theta: f64| {
            let mut s = [Vector2::zeros(); CHAINS];
            s[0] = unit(theta);
            self.condition(0, &s)
        };
        let guide = self
            .guided
            .then(|| self.one_wheel_condition().guide(NARROWED_RAD))
            .flatten();
        scan_roots_guided(&h, self.samples, guide)
            .into_iter()
            .map(|theta| {
                let mut s = [Vector2::zeros(); CHAINS];
                s[0] = unit(theta);
                s
            })
            .collect()
    }

    /// One wheel's condition as the trigonometric polynomial of degree 2
    /// it is on the circle: `x² = (1 + cos 2θ)/2`, `xy = sin 2θ/2`,
    /// `y² = (1 − cos 2θ)/2`.
    fn one_wheel_condition(&self) -> Trig {
        let p = self.conditions.partials(0, &[Vector2::zeros(); CHAINS]);
        Trig::new(vec![
            p[0] + 0.5 * (p[3] + p[5]),
            p[1],
            p[2],
            0.5 * (p[3] - p[5]),
            0.5 * p[4],
        ])
    }

    /// Condition `eq` as a condition on wheel 0's direction, given the
    /// others in `s`: `h_eq` is affine in `ŝ_0`, `u + v x + w y = 0`.
    fn eliminate(&self, eq: usize, s: &[Vector2<f64>; CHAINS]) -> Line {
        let (u, v, w) = self.conditions.in_first(eq, s);
        Line::new(u, v, w)
    }

    fn rays_of_two(&self) -> Vec<[Vector2<f64>; CHAINS]> {
        let with = |theta: f64, s0: Vector2<f64>| {
            let mut s = [Vector2::zeros(); CHAINS];
            s[0] = s0;
            s[1] = unit(theta);
            s
        };
        let line = |theta: f64| self.eliminate(1, &with(theta, Vector2::zeros()));
        let residual = |theta: f64, s0: Vector2<f64>| self.condition(0, &with(theta, s0));
        let isolated = if self.guided {
            self.isolated_two()
        } else {
            Isolated::default()
        };
        branch_roots(&line, &residual, self.samples, &isolated)
            .into_iter()
            .map(|(theta, s0)| with(theta, s0))
            .collect()
    }
}

/// The reduced contact matrix and wall response of the onset `wheels`:
/// every other unknown of `modes` (sticking wheels, wheels sliding along
/// `dirs`, the hold) eliminated by a Schur complement. `None` if that
/// elimination is singular.
fn reduce(
    problem: &Problem,
    modes: &[Mode; CHAINS],
    dirs: &[Vector2<f64>; CHAINS],
    onset: &[bool; CHAINS],
    wheels: &[usize],
) -> Option<(SMatrix<f64, 9, 9>, SVector<f64, 9>)> {
    let (columns, rows) = problem.fixed_columns(modes, dirs, onset);
    // The onset wheels' rows and basis columns in contact space.
    let basis: Vec<usize> = wheels.iter().flat_map(|&w| [tx(w), ty(w), nz(w)]).collect();
    let k = &problem.k;
    let mut g = SMatrix::<f64, 9, 9>::zeros();
    let mut a = SVector::<f64, 9>::zeros();
    for (p, &rho) in basis.iter().enumerate() {
        a[p] = k[(rho, WALL)];
        for (q, &b) in basis.iter().enumerate() {
            g[(p, q)] = k[(rho, b)];
        }
    }
    if !columns.is_empty() {
        // Eliminate the fixed unknowns: red(z) = K z − C_f M_ff⁻¹ (K z)[rows_f].
        let b = DMatrix::from_columns(&columns);
        let c_f = k * &b;
        let m_ff = DMatrix::from_fn(rows.len(), columns.len(), |r, j| c_f[(rows[r], j)]);
        let lu = m_ff.lu();
        let mut targets: Vec<usize> = vec![WALL];
        targets.extend(&basis);
        let rhs = DMatrix::from_fn(rows.len(), targets.len(), |r, j| k[(rows[r], targets[j])]);
        let x = lu.solve(&rhs)?;
        for (p, &rho) in basis.iter().enumerate() {
            let row = c_f.row(rho);
            a[p] -= (row * x.column(0))[0];
            for q in 0..basis.len() {
                g[(p, q)] -= (row * x.column(q + 1))[0];
            }
        }
    }
    Some((g, a))
}

/// The ray conditions `h_k(ŝ)` of the reduced problem `(g, a)` for the `f`
/// onset wheels' direction vectors `s` (any vectors: the conditions are
/// polynomials in their components), by Cramer's rule.
fn exact_conditions(
    f: usize,
    mu: f64,
    g: &SMatrix<f64, 9, 9>,
    a: &SVector<f64, 9>,
    s: &[Vector2<f64>; CHAINS],
) -> Vector3<f64> {
    let col = |row: usize, k: usize| {
        g[(row, red(k, 2))] - mu * (s[k].x * g[(row, red(k, 0))] + s[k].y * g[(row, red(k, 1))])
    };
    let mut sm = Matrix3::identity();
    let mut rhs = Vector3::zeros();
    for r in 0..f {
        rhs[r] = -a[red(r, 2)];
        for k in 0..f {
            sm[(r, k)] = col(red(r, 2), k);
        }
    }
    let det = sm.determinant();
    let y = adjugate(&sm) * rhs;
    let mut h = Vector3::zeros();
    for j in 0..f {
        let n = Vector2::from_fn(|t, _| {
            let row = red(j, t);
            det * a[row] + (0..f).map(|k| col(row, k) * y[k]).sum::<f64>()
        });
        h[j] = s[j].x * n.y - s[j].y * n.x;
    }
    h
}

/// `adj(m)`: `m · adj(m) = det(m) I`, by cofactors (no division).
fn adjugate(m: &Matrix3<f64>) -> Matrix3<f64> {
    let c = |r0: usize, r1: usize, c0: usize, c1: usize| {
        m[(r0, c0)] * m[(r1, c1)] - m[(r0, c1)] * m[(r1, c0)]
    };
    Matrix3::new(
        c(1, 2, 1, 2),
        -c(0, 2, 1, 2),
        c(0, 1, 1, 2),
        -c(1, 2, 0, 2),
        c(0, 2, 0, 2),
        -c(0, 1, 0, 2),
        c(1, 2, 0, 1),
        -c(0, 2, 0, 1),
        c(0, 1, 0, 1),
    )
}

/// A pseudo-random stream in `[-1, 1)` (a 64-bit LCG) for the tests.
#[cfg(test)]
pub(super) fn stream(seed: u64) -> impl FnMut() -> f64 {
    let mut state = seed;
    move || {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1);
        (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }
}

#[cfg(test)]
impl OnsetSystem {
    /// The system of `f` wheels starting to slip with the reduced problem
    /// `(g, a)` at friction `mu`, its scans guided or not.
    pub(super) fn of_reduced(
        f: usize,
        mu: f64,
        g: &SMatrix<f64, 9, 9>,
        a: &SVector<f64, 9>,
        guided: bool,
    ) -> Self {
        Self {
            f,
            wheels: [0, 1, 2],
            samples: SCAN_SAMPLES,
            grid: GRID_SAMPLES,
            conditions: ConditionPolynomials::fit(f, &|s| exact_conditions(f, mu, g, a, s)),
            guided,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The fitted polynomials are the exact conditions at random points
    /// (not unit vectors), for one, two and three wheels: the conditions
    /// are quadratic in their own wheel's direction and affine in the
    /// others', as the theory says.
    #[test]
    fn the_fitted_polynomials_are_the_conditions() {
        let mut next = stream(7);
        let g = SMatrix::<f64, 9, 9>::from_fn(|_, _| next());
        let a = SVector::<f64, 9>::from_fn(|_, _| next());
        for f in 1..=3 {
            let fitted = ConditionPolynomials::fit(f, &|s| exact_conditions(f, 0.7, &g, &a, s));
            for _ in 0..20 {
                let s: [Vector2<f64>; CHAINS] =
                    std::array::from_fn(|_| Vector2::new(2.0 * next(), 2.0 * next()));
                let (exact, poly) = (exact_conditions(f, 0.7, &g, &a, &s), fitted.values(&s));
                assert!(
                    (exact - poly).amax() <= 1e-12 * exact.amax().max(1.0),
                    "f {f}: {exact} vs {poly}"
                );
            }
        }
    }

    /// The scans guided by the isolated roots return every root the full
    /// scans return, bit for bit, over random one- and two-wheel problems;
    /// any other root they return is a root the full scans missed (two in
    /// one scan cell), which the conditions confirm.
    #[test]
    fn guided_scans_are_the_full_scans_and_what_they_miss() {
        let mut next = stream(11);
        let (mut rays, mut missed) = (0, 0);
        for _ in 0..150 {
            let g = SMatrix::<f64, 9, 9>::from_fn(|_, _| next());
            let a = SVector::<f64, 9>::from_fn(|_, _| next());
            let mu = 0.3 + next().abs();
            for f in 1..=2 {
                let system = |guided: bool| OnsetSystem::of_reduced(f, mu, &g, &a, guided);
                let (guided, full) = (system(true), system(false));
                let (with, without) = (guided.rays(), full.rays());
                let bits = |d: &[Vector2<f64>; CHAINS]| d.map(|v| [v.x.to_bits(), v.y.to_bits()]);
                for r in &without {
                    assert!(with.iter().any(|w| bits(w) == bits(r)), "f {f}: {r:?} lost");
                }
                let scale: Vec<f64> = (0..f)
                    .map(|j| {
                        (0..64)
                            .map(|k| {
                                let t = std::f64::consts::TAU * k as f64 / 64.0;
                                guided
                                    .condition(j, &[unit(t), unit(2.0 * t), Vector2::zeros()])
                                    .abs()
                            })
                            .fold(0.0, f64::max)
                    })
                    .collect();
                for w in with
                    .iter()
                    .filter(|w| !without.iter().any(|r| bits(r) == bits(w)))
                {
                    for (j, scale) in scale.iter().enumerate() {
                        let h = guided.condition(j, w).abs();
                        assert!(
                            h <= MISSED_ROOT_RESIDUAL * scale,
                            "f {f}: {w:?} h{j} = {h:e} of {scale:e}"
                        );
                    }
                    missed += 1;
                }
                rays += without.len();
            }
        }
        assert!(rays > 100, "too few roots to test: {rays}");
        eprintln!("{rays} roots of the full scans kept bit for bit, {missed} more found");
    }

    /// Two onset directions 0.1° apart, inside one cell of the 0.5° scan:
    /// the scan sees no sign change and misses both, the isolation finds
    /// both.
    #[test]
    fn two_roots_in_one_scan_cell_are_found() {
        let (centre, half) = (1.0f64, 0.05f64.to_radians());
        // h(ŝ) = ŝ · (cos 1, sin 1) − cos(half): zero at 1 ± half.
        let exact = |s: &[Vector2<f64>; CHAINS]| {
            Vector3::new(
                s[0].x * centre.cos() + s[0].y * centre.sin() - half.cos(),
                0.0,
                0.0,
            )
        };
        let system = |guided: bool| OnsetSystem {
            f: 1,
            wheels: [0, 1, 2],
            samples: SCAN_SAMPLES,
            grid: GRID_SAMPLES,
            conditions: ConditionPolynomials::fit(1, &exact),
            guided,
        };
        assert!(system(false).rays().is_empty(), "the scan should miss them");
        let mut found: Vec<f64> = system(true)
            .rays()
            .iter()
            .map(|d| d[0].y.atan2(d[0].x))
            .collect();
        found.sort_by(f64::total_cmp);
        assert_eq!(found.len(), 2, "{found:?}");
        assert!(
            (found[0] - (centre - half)).abs() < 1e-9 && (found[1] - (centre + half)).abs() < 1e-9
        );
    }

    /// A root the scans missed meets the conditions to this fraction of
    /// their size around the circle (the isolation narrows to 1e-12 rad).
    const MISSED_ROOT_RESIDUAL: f64 = 1e-8;

    #[test]
    fn the_adjugate_times_the_matrix_is_the_determinant() {
        let m = Matrix3::new(2.0, -1.0, 0.5, 0.3, 4.0, -2.0, 1.5, 0.7, 3.0);
        let p = m * adjugate(&m);
        assert!((p - Matrix3::identity() * m.determinant()).amax() < 1e-12);
    }
}
