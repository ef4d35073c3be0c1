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
//! The conditions are fitted once per mode as the polynomials they are
//! (`polynomial.rs`), so every sample is a short sum. On the 3-torus the
//! sign grid sums all of wheel 0's angles at once, and Newton's
//! finite-difference Jacobian evaluates the conditions once per column,
//! reusing the sums that the column's unmoved angles determine
//! ([`TorusConditions`]): the same numbers as before, bit for bit, at a
//! fraction of the cost (the scenes' symmetric configurations start about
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

mod polynomial;
mod roots;

use nalgebra::{DMatrix, Matrix3, SMatrix, SVector, Vector2, Vector3};

use super::rates::{Mode, Problem, WALL, nz, tx, ty};
use crate::kinematics::CHAINS;
use polynomial::{ConditionPolynomials, OWN_TERMS, Rows, basis};
use roots::{Line, TorusConditions, branch_roots, newton_3d, scan_roots, unit};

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
        scan_roots(&h, self.samples)
            .into_iter()
            .map(|theta| {
                let mut s = [Vector2::zeros(); CHAINS];
                s[0] = unit(theta);
                s
            })
            .collect()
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
        branch_roots(&line, &residual, self.samples)
            .into_iter()
            .map(|(theta, s0)| with(theta, s0))
            .collect()
    }

    /// Three wheels: the three conditions on the 3-torus of their angles,
    /// with no elimination (an eliminated direction exists only where a
    /// line meets the circle, and for a barely loaded wheel that region is
    /// thinner than any grid), sampled on a grid of [`GRID_SAMPLES`]³ cells
    /// and solved by Newton's method in every cell where all three change
    /// sign ([`Self::sign_grid`]).
    fn rays_of_three(&self) -> Vec<[Vector2<f64>; CHAINS]> {
        let n = self.grid;
        let step = std::f64::consts::TAU / n as f64;
        let cells = cell_signs(&self.sign_grid(n), n);
        let mut found: Vec<[Vector2<f64>; CHAINS]> = Vec::new();
        for i0 in 0..n {
            for i1 in 0..n {
                for i2 in 0..n {
                    if !all_change_sign(cells[grid_index(n, i0, i1, i2)]) {
                        continue;
                    }
                    let start =
                        Vector3::new(i0 as f64, i1 as f64, i2 as f64).add_scalar(0.5) * step;
                    if let Some(t) = newton_3d(self, start, step) {
                        let s = [unit(t.x), unit(t.y), unit(t.z)];
                        if !found.iter().any(|g| same_directions(g, &s)) {
                            found.push(s);
                        }
                    }
                }
            }
        }
        found
    }

    /// The three conditions' signs at the `n³` grid points of the 3-torus,
    /// indexed by [`grid_index`]: per point, bit `j` set where `h_j ≤ 0`
    /// and bit `3 + j` where `h_j ≥ 0`. For each pair of angles of wheels 1
    /// and 2 the conditions are reduced once to their coefficients in wheel
    /// 0's direction, so a point costs a short sum, taken for all of wheel
    /// 0's angles at once.
    fn sign_grid(&self, n: usize) -> Vec<u8> {
        let step = std::f64::consts::TAU / n as f64;
        let units: Vec<Vector2<f64>> = (0..n).map(|k| unit(k as f64 * step)).collect();
        // Wheel 0's basis values, term by term over its angles.
        let terms: [Vec<f64>; OWN_TERMS] =
            std::array::from_fn(|t| units.iter().map(|u| basis(u)[t]).collect());
        let mut grid = vec![0u8; n * n * n];
        let mut values = vec![0.0; n];
        for i1 in 0..n {
            for i2 in 0..n {
                let s = [Vector2::zeros(), units[i1], units[i2]];
                let signs = &mut grid[grid_index(n, 0, i1, i2)..][..n];
                for j in 0..CHAINS {
                    let p = self.conditions.partials(j, &s);
                    values.fill(0.0);
                    // Wheel 0's terms beyond the condition's own are zero.
                    let own = self.conditions.own_terms(j);
                    for (c, term) in p.iter().zip(&terms).take(own) {
                        for (v, b) in values.iter_mut().zip(term) {
                            *v += c * b;
                        }
                    }
                    let (le, ge) = (1u8 << j, 8u8 << j);
                    for (sign, v) in signs.iter_mut().zip(&values) {
                        *sign |= if *v <= 0.0 { le } else { 0 } | if *v >= 0.0 { ge } else { 0 };
                    }
                }
            }
        }
        grid
    }
}

/// Where grid point `(i0, i1, i2)` of an `n³` grid is kept: wheel 0's
/// angle fastest.
fn grid_index(n: usize, i0: usize, i1: usize, i2: usize) -> usize {
    (i1 * n + i2) * n + i0
}

/// Every condition changes sign over a cell whose corners' signs
/// ([`OnsetSystem::sign_grid`]) are `signs`: some corner has it ≤ 0 and
/// some ≥ 0.
fn all_change_sign(signs: u8) -> bool {
    signs & (signs >> 3) & 0b111 == 0b111
}

/// The three conditions at a point of the 3-torus and what they were
/// computed from.
pub(super) struct TorusPoint {
    /// The three angles (rad).
    t: Vector3<f64>,
    /// The wheels' directions at them.
    units: [Vector2<f64>; CHAINS],
    /// Each condition summed over wheel 2's terms.
    rows: [Rows; CHAINS],
    /// Each condition summed over wheels 1's and 2's terms.
    partials: [[f64; OWN_TERMS]; CHAINS],
    /// The conditions.
    value: Vector3<f64>,
}

impl TorusConditions for OnsetSystem {
    type Point = TorusPoint;

    fn point(&self, t: Vector3<f64>) -> TorusPoint {
        let units = [unit(t.x), unit(t.y), unit(t.z)];
        let (b0, b1, b2) = (basis(&units[0]), basis(&units[1]), basis(&units[2]));
        let c = &self.conditions;
        // Written out: `array::from_fn` of arrays copies them through memmove.
        let rows: [Rows; CHAINS] = [c.rows(0, &b2), c.rows(1, &b2), c.rows(2, &b2)];
        let partials = [0, 1, 2].map(|j| c.contract_rows(j, &rows[j], &b1));
        let value = Vector3::from_fn(|j, _| c.value_from_partials(j, &partials[j], &b0));
        TorusPoint {
            t,
            units,
            rows,
            partials,
            value,
        }
    }

    fn value(point: &TorusPoint) -> Vector3<f64> {
        point.value
    }

    fn moved(&self, from: &TorusPoint, t: Vector3<f64>) -> Vector3<f64> {
        let kept = |k: usize| from.t[k].to_bits() == t[k].to_bits();
        let unit_of = |k: usize| if kept(k) { from.units[k] } else { unit(t[k]) };
        let (b0, b1, b2) = (basis(&unit_of(0)), basis(&unit_of(1)), basis(&unit_of(2)));
        let c = &self.conditions;
        Vector3::from_fn(|j, _| {
            let p = match (kept(1), kept(2)) {
                (true, true) => from.partials[j],
                (false, true) => c.contract_rows(j, &from.rows[j], &b1),
                _ => c.contract_rows(j, &c.rows(j, &b2), &b1),
            };
            c.value_from_partials(j, &p, &b0)
        })
    }
}

/// Per cell of the `n³` grid (indexed as its lowest corner is, by
/// [`grid_index`], wrapping around), the union of
/// [`OnsetSystem::sign_grid`]'s signs over its eight corners: taken along
/// one axis at a time, which is the same union.
fn cell_signs(grid: &[u8], n: usize) -> Vec<u8> {
    let next = |i: usize| if i + 1 == n { 0 } else { i + 1 };
    let along = |from: &[u8], neighbour: &dyn Fn(usize, usize, usize) -> usize| {
        let mut to = vec![0u8; n * n * n];
        for i1 in 0..n {
            for i2 in 0..n {
                for i0 in 0..n {
                    let at = grid_index(n, i0, i1, i2);
                    to[at] = from[at] | from[neighbour(i0, i1, i2)];
                }
            }
        }
        to
    };
    let a = along(grid, &|i0, i1, i2| grid_index(n, next(i0), i1, i2));
    let b = along(&a, &|i0, i1, i2| grid_index(n, i0, next(i1), i2));
    along(&b, &|i0, i1, i2| grid_index(n, i0, i1, next(i2)))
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

/// Two three-wheel roots whose directions differ by less than this (unit
/// vectors, per wheel) are one root reached from two cells: Newton's
/// method settles to steps of 1e-13 rad, while distinct roots of these
/// low-degree conditions lie degrees apart.
const SAME_ROOT_TOLERANCE: f64 = 1e-9;

/// Two direction sets are the same root.
fn same_directions(a: &[Vector2<f64>; CHAINS], b: &[Vector2<f64>; CHAINS]) -> bool {
    (0..CHAINS).all(|i| (a[i] - b[i]).norm() < SAME_ROOT_TOLERANCE)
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The fitted polynomials are the exact conditions at random points
    /// (not unit vectors), for one, two and three wheels: the conditions
    /// are quadratic in their own wheel's direction and affine in the
    /// others', as the theory says.
    #[test]
    fn the_fitted_polynomials_are_the_conditions() {
        let mut state = 7u64;
        let mut next = || {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1);
            (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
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

    /// A pseudo-random stream in `[-1, 1)`.
    fn stream(seed: u64) -> impl FnMut() -> f64 {
        let mut state = seed;
        move || {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1);
            (state >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        }
    }

    /// Newton's Jacobian columns reuse what an unmoved angle determines:
    /// the conditions there are the ones computed afresh, bit for bit, for
    /// a move of each angle alone and of all three.
    #[test]
    fn a_moved_point_is_the_point_computed_afresh() {
        let mut next = stream(11);
        let g = SMatrix::<f64, 9, 9>::from_fn(|_, _| next());
        let a = SVector::<f64, 9>::from_fn(|_, _| next());
        let system = OnsetSystem {
            f: 3,
            wheels: [0, 1, 2],
            samples: SCAN_SAMPLES,
            grid: GRID_SAMPLES,
            conditions: ConditionPolynomials::fit(3, &|s| exact_conditions(3, 0.7, &g, &a, s)),
        };
        for _ in 0..50 {
            let t = Vector3::from_fn(|_, _| 3.0 * next());
            let here = system.point(t);
            let moves = [
                Vector3::x(),
                Vector3::y(),
                Vector3::z(),
                Vector3::repeat(1.0),
            ];
            for d in moves.map(|d| d * 1e-7) {
                let (reused, fresh) = (system.moved(&here, t + d), system.point(t + d).value);
                assert_eq!(
                    reused.map(f64::to_bits),
                    fresh.map(f64::to_bits),
                    "{t} + {d}"
                );
            }
        }
    }

    /// The cells' signs taken along one axis at a time are the union over
    /// each cell's eight corners, wrapping around.
    #[test]
    fn cell_signs_are_the_union_over_the_corners() {
        let n = 5;
        let mut next = stream(3);
        let grid: Vec<u8> = (0..n * n * n)
            .map(|_| (next().to_bits() >> 20) as u8 & 0b11_1111)
            .collect();
        let cells = cell_signs(&grid, n);
        let wrap = |i: usize| i % n;
        for i0 in 0..n {
            for i1 in 0..n {
                for i2 in 0..n {
                    let mut union = 0;
                    for (a, b, c) in (0..8).map(|k| (k & 1, (k >> 1) & 1, k >> 2)) {
                        union |= grid[grid_index(n, wrap(i0 + a), wrap(i1 + b), wrap(i2 + c))];
                    }
                    assert_eq!(
                        cells[grid_index(n, i0, i1, i2)],
                        union,
                        "({i0}, {i1}, {i2})"
                    );
                }
            }
        }
    }

    #[test]
    fn the_adjugate_times_the_matrix_is_the_determinant() {
        let m = Matrix3::new(2.0, -1.0, 0.5, 0.3, 4.0, -2.0, 1.5, 0.7, 3.0);
        let p = m * adjugate(&m);
        assert!((p - Matrix3::identity() * m.determinant()).amax() < 1e-12);
    }
}
