//! The three-wheel sign grid, one condition at a time: a cell where all
//! three conditions change sign is one where the first does, so the second
//! is evaluated only at the corners of the cells where the first changes
//! sign, and the third only where the first two do. Each point's value is
//! the full grid's (the same sums in the same order), so the cells are the
//! full grid's, bit for bit, in its order; most of the grid is never
//! evaluated for the second and third conditions.

use nalgebra::Vector2;

use super::OnsetSystem;
use super::polynomial::{OWN_TERMS, basis};
use super::roots::unit;
use super::torus::cell_signs;
use crate::kinematics::CHAINS;

/// The conditions in the order they sieve the cells: the two affine in
/// wheel 0's direction (three terms each) before the quadratic one.
const ORDER: [usize; CHAINS] = [1, 2, 0];

/// The grid's points and what their values are computed from.
struct Grid<'a> {
    system: &'a OnsetSystem,
    n: usize,
    units: Vec<Vector2<f64>>,
    /// Wheel 0's basis values at its grid angles.
    terms: Vec<[f64; OWN_TERMS]>,
    /// Per grid point, bit `j` where `h_j ≤ 0` and `3 + j` where `h_j ≥ 0`
    /// (for the conditions evaluated there so far).
    signs: Vec<u8>,
}

impl<'a> Grid<'a> {
    fn new(system: &'a OnsetSystem, n: usize) -> Self {
        let step = std::f64::consts::TAU / n as f64;
        let units: Vec<Vector2<f64>> = (0..n).map(|k| unit(k as f64 * step)).collect();
        let terms = units.iter().map(basis).collect();
        Self {
            system,
            n,
            units,
            terms,
            signs: vec![0; n * n * n],
        }
    }

    /// Condition `j`'s coefficients in wheel 0's basis at wheels 1 and 2's
    /// grid angles `(i1, i2)`.
    fn column(&self, j: usize, i1: usize, i2: usize) -> [f64; OWN_TERMS] {
        let s = [Vector2::zeros(), self.units[i1], self.units[i2]];
        self.system.conditions.partials(j, &s)
    }

    /// Record condition `j`'s sign at the points `(i0, i1, i2)` for every
    /// `i0` in `at` (its column's coefficients `p`): the sum the full grid
    /// takes, term by term from zero.
    fn record(&mut self, j: usize, p: &[f64; OWN_TERMS], i1: usize, i2: usize, at: &[usize]) {
        let own = self.system.conditions.own_terms(j);
        for &i0 in at {
            let mut v = 0.0;
            for (c, b) in p.iter().zip(&self.terms[i0]).take(own) {
                v += c * b;
            }
            let bits = if v <= 0.0 { 1u8 << j } else { 0 } | if v >= 0.0 { 8u8 << j } else { 0 };
            self.signs[index(self.n, i0, i1, i2)] |= bits;
        }
    }

    /// Condition `j` at every grid point: per column, each term added for
    /// all of wheel 0's angles at once (the same sum per point).
    fn record_all(&mut self, j: usize) {
        let (n, own) = (self.n, self.system.conditions.own_terms(j));
        let by_term: Vec<Vec<f64>> = (0..own)
            .map(|t| self.terms.iter().map(|b| b[t]).collect())
            .collect();
        let mut values = vec![0.0; n];
        let (le, ge) = (1u8 << j, 8u8 << j);
        for i1 in 0..n {
            for i2 in 0..n {
                let p = self.column(j, i1, i2);
                values.fill(0.0);
                for (c, term) in p.iter().zip(&by_term) {
                    for (v, b) in values.iter_mut().zip(term) {
                        *v += c * b;
                    }
                }
                let signs = &mut self.signs[index(n, 0, i1, i2)..][..n];
                for (sign, v) in signs.iter_mut().zip(&values) {
                    *sign |= if *v <= 0.0 { le } else { 0 } | if *v >= 0.0 { ge } else { 0 };
                }
            }
        }
    }

    /// Condition `j` at the corners of `cells` (not yet evaluated there):
    /// the wanted points marked, then each column with any evaluated once.
    fn record_corners(&mut self, j: usize, cells: &[[usize; CHAINS]]) {
        let n = self.n;
        let mut wanted = vec![false; n * n * n];
        let mut columns = vec![false; n * n];
        for cell in cells {
            for [i0, i1, i2] in corners(n, cell) {
                wanted[index(n, i0, i1, i2)] = true;
                columns[i1 * n + i2] = true;
            }
        }
        let mut at = Vec::with_capacity(n);
        for (column, _) in columns.iter().enumerate().filter(|(_, c)| **c) {
            let (i1, i2) = (column / n, column % n);
            at.clear();
            at.extend((0..n).filter(|&i0| wanted[index(n, i0, i1, i2)]));
            let p = self.column(j, i1, i2);
            self.record(j, &p, i1, i2, &at);
        }
    }

    /// Condition `j` changes sign over the cell's eight corners.
    fn changes_sign(&self, j: usize, cell: &[usize; CHAINS]) -> bool {
        let union = corners(self.n, cell)
            .iter()
            .fold(0u8, |u, c| u | self.signs[index(self.n, c[0], c[1], c[2])]);
        union & (1 << j) != 0 && union & (8 << j) != 0
    }
}

impl OnsetSystem {
    /// The cells of the `n³` sign grid where all three conditions change
    /// sign over their corners, in the grid's order (wheel 0's index
    /// slowest): the full grid's cells, condition by condition.
    pub(super) fn staged_sign_change_cells(&self, n: usize) -> Vec<[usize; CHAINS]> {
        let mut grid = Grid::new(self, n);
        let first = ORDER[0];
        grid.record_all(first);
        let unions = cell_signs(&grid.signs, n);
        let mut cells: Vec<[usize; CHAINS]> = Vec::new();
        for i0 in 0..n {
            for i1 in 0..n {
                for i2 in 0..n {
                    let union = unions[index(n, i0, i1, i2)];
                    if union & (1 << first) != 0 && union & (8 << first) != 0 {
                        cells.push([i0, i1, i2]);
                    }
                }
            }
        }
        for &j in &ORDER[1..] {
            grid.record_corners(j, &cells);
            cells.retain(|cell| grid.changes_sign(j, cell));
        }
        cells
    }
}

/// Where grid point `(i0, i1, i2)` is kept: wheel 0's index fastest.
fn index(n: usize, i0: usize, i1: usize, i2: usize) -> usize {
    (i1 * n + i2) * n + i0
}

/// The eight corners of a cell, wrapping around the torus.
fn corners(n: usize, cell: &[usize; CHAINS]) -> [[usize; CHAINS]; 8] {
    std::array::from_fn(|k| std::array::from_fn(|a| (cell[a] + (k >> a & 1)) % n))
}
