//! The ray conditions as the polynomials they are. Condition `h_j` is
//! quadratic in its own wheel's direction components and affine in every
//! other wheel's (`super`'s theory), so in the basis `(1, x, y, x², xy, y²)`
//! for its own wheel and `(1, x, y)` for each other it has `6 · 3^(f−1)`
//! coefficients. They are fitted once per mode from the exact conditions at
//! a few nodes, after which every evaluation of the scans is a short sum
//! instead of a determinant and an adjugate. The unit test compares the two
//! at random points, which also checks the degree claim.

use nalgebra::{Vector2, Vector3};

use crate::kinematics::CHAINS;

/// Basis terms of a wheel's own direction, and of another wheel's.
pub(super) const OWN_TERMS: usize = 6;
const OTHER_TERMS: usize = 3;

/// The fitting nodes: `(0,0), (1,0), (0,1)` determine an affine function;
/// with `(−1,0), (0,−1), (1,1)` a quadratic one.
const NODES: [(f64, f64); OWN_TERMS] = [
    (0.0, 0.0),
    (1.0, 0.0),
    (0.0, 1.0),
    (-1.0, 0.0),
    (0.0, -1.0),
    (1.0, 1.0),
];

/// The `f` conditions, each as coefficients over its tensor basis (axis
/// `k` has [`OWN_TERMS`] terms for condition `k`, [`OTHER_TERMS`] else),
/// flattened with axis 0 slowest.
pub(super) struct ConditionPolynomials {
    /// Each condition's terms per axis ([`sizes`]).
    sizes: [[usize; CHAINS]; CHAINS],
    coefficients: [[f64; MAX_TERMS]; CHAINS],
}

/// A condition's sums over axis 2 ([`ConditionPolynomials::rows`]).
pub(super) type Rows = [f64; ROW_TERMS];

/// The most terms a condition has in wheels 0 and 1 together, `6 · 3`.
const ROW_TERMS: usize = OWN_TERMS * OTHER_TERMS;

/// The most coefficients a condition has: three wheels, `6 · 3 · 3`.
const MAX_TERMS: usize = OWN_TERMS * OTHER_TERMS * OTHER_TERMS;

/// Condition `j`'s terms per axis, `1` for the axes beyond `f`.
fn sizes(f: usize, j: usize) -> [usize; CHAINS] {
    std::array::from_fn(|k| match k {
        _ if k >= f => 1,
        _ if k == j => OWN_TERMS,
        _ => OTHER_TERMS,
    })
}

/// The basis values of direction `s` (an axis uses its first terms; one
/// beyond `f` only the constant).
pub(super) fn basis(s: &Vector2<f64>) -> [f64; OWN_TERMS] {
    [1.0, s.x, s.y, s.x * s.x, s.x * s.y, s.y * s.y]
}

/// Node values to coefficients along one axis: `values[k]` at `NODES[k]`.
fn to_coefficients(values: &[f64]) -> [f64; OWN_TERMS] {
    let h0 = values[0];
    if values.len() == 1 {
        return [h0, 0.0, 0.0, 0.0, 0.0, 0.0];
    }
    if values.len() == OTHER_TERMS {
        return [h0, values[1] - h0, values[2] - h0, 0.0, 0.0, 0.0];
    }
    let (cx, cy) = (0.5 * (values[1] - values[3]), 0.5 * (values[2] - values[4]));
    let cxx = 0.5 * (values[1] + values[3]) - h0;
    let cyy = 0.5 * (values[2] + values[4]) - h0;
    let cxy = values[5] - h0 - cx - cy - cxx - cyy;
    [h0, cx, cy, cxx, cxy, cyy]
}

impl ConditionPolynomials {
    /// Fit the `f` conditions of `exact` (directions by onset wheel).
    pub(super) fn fit(f: usize, exact: &dyn Fn(&[Vector2<f64>; CHAINS]) -> Vector3<f64>) -> Self {
        let sizes: [[usize; CHAINS]; CHAINS] = std::array::from_fn(|j| sizes(f, j));
        let coefficients = std::array::from_fn(|j| {
            let mut tensor = [0.0; MAX_TERMS];
            if j >= f {
                return tensor;
            }
            let n = sizes[j];
            let len: usize = n.iter().product();
            for (flat, value) in tensor.iter_mut().enumerate().take(len) {
                let mut s = [Vector2::zeros(); CHAINS];
                for (k, i) in multi_index(flat, &n).into_iter().enumerate() {
                    s[k] = Vector2::new(NODES[i].0, NODES[i].1);
                }
                *value = exact(&s)[j];
            }
            for axis in 0..f {
                transform_axis(&mut tensor[..len], &n, axis);
            }
            tensor
        });
        Self {
            sizes,
            coefficients,
        }
    }

    /// How many of wheel 0's basis terms condition `j` has.
    pub(super) fn own_terms(&self, j: usize) -> usize {
        self.sizes[j][0]
    }

    /// Condition `j` at directions `s` (any vectors).
    pub(super) fn value(&self, j: usize, s: &[Vector2<f64>; CHAINS]) -> f64 {
        self.value_from_partials(j, &self.partials(j, s), &basis(&s[0]))
    }

    /// Condition `j` (not wheel 0's own) as the line `u + v x + w y = 0` in
    /// wheel 0's direction, the others at `s`: `(u, v, w)`.
    pub(super) fn in_first(&self, j: usize, s: &[Vector2<f64>; CHAINS]) -> (f64, f64, f64) {
        debug_assert!(j != 0, "condition 0 is quadratic in wheel 0's direction");
        let p = self.partials(j, s);
        (p[0], p[1], p[2])
    }

    /// Condition `j`'s coefficients of wheel 0's basis terms ([`basis`]),
    /// every other axis summed at `s` (zero beyond the condition's terms).
    pub(super) fn partials(&self, j: usize, s: &[Vector2<f64>; CHAINS]) -> [f64; OWN_TERMS] {
        self.contract_rows(j, &self.rows(j, &basis(&s[2])), &basis(&s[1]))
    }

    /// Condition `j` with axis 2 summed at its basis values `b2`:
    /// `rows[o n1 + i1]` for wheel 0's term `o` and wheel 1's term `i1`
    /// (`n1` the condition's terms of wheel 1). What a move of wheel 1's
    /// direction alone leaves unchanged.
    pub(super) fn rows(&self, j: usize, b2: &[f64; OWN_TERMS]) -> Rows {
        let [n0, n1, n2] = self.sizes[j];
        let c = &self.coefficients[j];
        let mut rows = [0.0; ROW_TERMS];
        for (out, terms) in rows.iter_mut().zip(c.chunks_exact(n2)).take(n0 * n1) {
            let mut row = 0.0;
            for (c, b) in terms.iter().zip(b2) {
                row += c * b;
            }
            *out = row;
        }
        rows
    }

    /// [`Self::partials`] from condition `j`'s [`Self::rows`] and wheel 1's
    /// basis values `b1`.
    pub(super) fn contract_rows(
        &self,
        j: usize,
        rows: &Rows,
        b1: &[f64; OWN_TERMS],
    ) -> [f64; OWN_TERMS] {
        let [n0, n1, _] = self.sizes[j];
        let mut out = [0.0; OWN_TERMS];
        for (o, r) in out.iter_mut().zip(rows.chunks_exact(n1)).take(n0) {
            for (row, b) in r.iter().zip(b1) {
                *o += row * b;
            }
        }
        out
    }

    /// Condition `j` from its [`Self::partials`] `p` and wheel 0's basis
    /// values `b0`.
    pub(super) fn value_from_partials(
        &self,
        j: usize,
        p: &[f64; OWN_TERMS],
        b0: &[f64; OWN_TERMS],
    ) -> f64 {
        (0..self.sizes[j][0]).map(|i| p[i] * b0[i]).sum()
    }

    /// Every condition at `s` (zero beyond `f`).
    #[cfg(test)]
    pub(super) fn values(&self, s: &[Vector2<f64>; CHAINS]) -> Vector3<f64> {
        Vector3::from_fn(|j, _| self.value(j, s))
    }
}

/// The multi-index of flattened position `flat` (axis 0 slowest).
fn multi_index(mut flat: usize, sizes: &[usize]) -> [usize; CHAINS] {
    let mut index = [0; CHAINS];
    for k in (0..sizes.len()).rev() {
        index[k] = flat % sizes[k];
        flat /= sizes[k];
    }
    index
}

/// Replace node values by coefficients along `axis`.
fn transform_axis(tensor: &mut [f64], sizes: &[usize], axis: usize) {
    let n = sizes[axis];
    let stride: usize = sizes[axis + 1..].iter().product();
    let outer: usize = sizes[..axis].iter().product();
    for o in 0..outer {
        for inner in 0..stride {
            let at = |i: usize| o * n * stride + i * stride + inner;
            let values: Vec<f64> = (0..n).map(|i| tensor[at(i)]).collect();
            let c = to_coefficients(&values);
            for i in 0..n {
                tensor[at(i)] = c[i];
            }
        }
    }
}
