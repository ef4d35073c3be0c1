//! Three wheels starting to slip at once: the three ray conditions on the
//! 3-torus of their angles, a sign grid and Newton's method in every cell
//! where all three change sign (`super`'s theory). The grid sums all of
//! wheel 0's angles at once; Newton's finite-difference Jacobian evaluates
//! the conditions once per column and reuses what the column's unmoved
//! angles determine ([`TorusConditions`]), the same numbers bit for bit.

use nalgebra::{Vector2, Vector3};

use super::OnsetSystem;
use super::polynomial::{OWN_TERMS, Rows, basis};
use super::roots::{TorusConditions, newton_3d, unit};
use crate::kinematics::CHAINS;

impl OnsetSystem {
    /// Three wheels: the three conditions on the 3-torus of their angles,
    /// with no elimination (an eliminated direction exists only where a
    /// line meets the circle, and for a barely loaded wheel that region is
    /// thinner than any grid), sampled on a grid of [`super::GRID_SAMPLES`]³ cells
    /// and solved by Newton's method in every cell where all three change
    /// sign ([`Self::sign_grid`]).
    pub(super) fn rays_of_three(&self) -> Vec<[Vector2<f64>; CHAINS]> {
        self.walk_from(&self.staged_sign_change_cells(self.grid))
    }

    /// Newton's walks from the centres of `cells` (in order), each root once.
    fn walk_from(&self, cells: &[[usize; CHAINS]]) -> Vec<[Vector2<f64>; CHAINS]> {
        let step = std::f64::consts::TAU / self.grid as f64;
        let mut found: Vec<[Vector2<f64>; CHAINS]> = Vec::new();
        for &[i0, i1, i2] in cells {
            let start = Vector3::new(i0 as f64, i1 as f64, i2 as f64).add_scalar(0.5) * step;
            if let Some(t) = newton_3d(self, start, step) {
                let s = [unit(t.x), unit(t.y), unit(t.z)];
                if !found.iter().any(|g| same_directions(g, &s)) {
                    found.push(s);
                }
            }
        }
        found
    }

    /// The cells of the full sign grid where all three conditions change
    /// sign, in the grid's order (wheel 0's index slowest): the oracle of
    /// [`Self::staged_sign_change_cells`].
    #[cfg(test)]
    fn grid_sign_change_cells(&self, n: usize) -> Vec<[usize; CHAINS]> {
        let cells = cell_signs(&self.sign_grid(n), n);
        let mut out = Vec::new();
        for i0 in 0..n {
            for i1 in 0..n {
                for i2 in 0..n {
                    if all_change_sign(cells[grid_index(n, i0, i1, i2)]) {
                        out.push([i0, i1, i2]);
                    }
                }
            }
        }
        out
    }

    /// The three conditions' signs at the `n³` grid points of the 3-torus,
    /// indexed by [`grid_index`]: per point, bit `j` set where `h_j ≤ 0`
    /// and bit `3 + j` where `h_j ≥ 0`. For each pair of angles of wheels 1
    /// and 2 the conditions are reduced once to their coefficients in wheel
    /// 0's direction, so a point costs a short sum, taken for all of wheel
    /// 0's angles at once.
    #[cfg(test)]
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
#[cfg(test)]
fn grid_index(n: usize, i0: usize, i1: usize, i2: usize) -> usize {
    (i1 * n + i2) * n + i0
}

/// Every condition changes sign over a cell whose corners' signs
/// ([`OnsetSystem::sign_grid`]) are `signs`: some corner has it ≤ 0 and
/// some ≥ 0.
#[cfg(test)]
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
pub(super) fn cell_signs(grid: &[u8], n: usize) -> Vec<u8> {
    // Wheel 0's index is the fastest (stride 1), wheel 2's next (n), wheel
    // 1's slowest (n²): each axis is a union with the block one stride on,
    // wrapping within the block that axis spans.
    let along = |from: &[u8], stride: usize| {
        let span = stride * n;
        let mut to = vec![0u8; from.len()];
        for (to, from) in to.chunks_exact_mut(span).zip(from.chunks_exact(span)) {
            let (body, last) = to.split_at_mut(span - stride);
            or_into(body, &from[..span - stride], &from[stride..]);
            or_into(last, &from[span - stride..], &from[..stride]);
        }
        to
    };
    along(&along(&along(grid, 1), n), n * n)
}

/// `to[i] = a[i] | b[i]`.
fn or_into(to: &mut [u8], a: &[u8], b: &[u8]) {
    for ((t, x), y) in to.iter_mut().zip(a).zip(b) {
        *t = x | y;
    }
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

#[cfg(test)]
mod tests {
    use nalgebra::{SMatrix, SVector};

    use super::super::stream;
    use super::*;

    /// Newton's Jacobian columns reuse what an unmoved angle determines:
    /// the conditions there are the ones computed afresh, bit for bit, for
    /// a move of each angle alone and of all three.
    #[test]
    fn a_moved_point_is_the_point_computed_afresh() {
        let mut next = stream(11);
        let g = SMatrix::<f64, 9, 9>::from_fn(|_, _| next());
        let a = SVector::<f64, 9>::from_fn(|_, _| next());
        let system = OnsetSystem::of_reduced(3, 0.7, &g, &a, true);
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

    /// The staged sign grid (one condition at a time, each only where the
    /// ones before change sign) finds the full grid's cells, in its order,
    /// over random three-wheel problems and two grid sizes.
    #[test]
    fn the_staged_grid_finds_the_full_grids_cells() {
        let mut next = stream(19);
        let mut cells = 0;
        for trial in 0..12 {
            let g = SMatrix::<f64, 9, 9>::from_fn(|_, _| next());
            let a = SVector::<f64, 9>::from_fn(|_, _| next());
            let system = OnsetSystem::of_reduced(3, 0.7, &g, &a, true);
            let n = if trial % 2 == 0 {
                super::super::GRID_SAMPLES
            } else {
                20
            };
            let (staged, full) = (
                system.staged_sign_change_cells(n),
                system.grid_sign_change_cells(n),
            );
            assert_eq!(staged, full, "trial {trial}, n {n}");
            cells += full.len();
        }
        assert!(
            cells > 0,
            "no cell where all three change sign: the test tests nothing"
        );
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
}
