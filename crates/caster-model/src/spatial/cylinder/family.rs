//! The ground impulses of one contact mode as an affine family, and the
//! member deepest inside the friction cones.

use nalgebra::{DMatrix, DVector};

use super::super::ellipsoid::{self, Minimum};
use super::super::{Row, SpatialError, SpatialModel, Velocity};
use crate::error::ModelError;

/// A singular value of the contact rows' matrix `AM⁻¹Aᵀ` below this
/// fraction of the largest is zero: the rows are dependent there (an end
/// pair's axial rows, or more rows than velocities). The matrix is built
/// from Jacobians exact to rounding (~1e-16 relative); the smallest
/// non-zero singular value over the paper's configurations is far above
/// this.
pub const RANK_TOLERANCE: f64 = 1e-10;

/// The ellipsoid method's bounds: the ball searched (the impulses are per
/// unit wall impulse, of order one), the gap at which it stops, and the
/// steps it may take (it needs about `75 q²` for `q` free directions to
/// close the gap from that ball; the largest `q` here is under 20).
const SEARCH_RADIUS: f64 = 1e3;
const SEARCH_GAP: f64 = 1e-13;
const SEARCH_STEPS: usize = 100_000;

/// `A(base + M⁻¹Aᵀλ) = 0`: the velocity `dv = base + M⁻¹Aᵀλ` is unique, the
/// impulses `λ = λ₀ + Nξ` with `N` a basis of the rows' dependencies.
#[derive(Debug, Clone)]
pub(super) struct Family {
    /// The velocity with the rows held.
    pub dv: Velocity,
    /// The least-norm impulses, three per touching end (`x`, `y`, `z`).
    pub lambda0: DVector<f64>,
    /// The free directions of the impulses (columns).
    pub null: DMatrix<f64>,
}

impl Family {
    /// Hold `rows` at zero velocity from `base`.
    ///
    /// # Errors
    /// [`SpatialError::Model`] if the decomposition fails.
    pub fn solve(
        model: &SpatialModel,
        base: &Velocity,
        rows: &[Row],
    ) -> Result<Self, SpatialError> {
        let k = rows.len();
        if k == 0 {
            return Ok(Self {
                dv: *base,
                lambda0: DVector::zeros(0),
                null: DMatrix::zeros(0, 0),
            });
        }
        let minv_a: Vec<Velocity> = rows.iter().map(|r| model.solve(&r.transpose())).collect();
        let delassus = DMatrix::from_fn(k, k, |a, b| (rows[a] * minv_a[b])[0]);
        let rhs = DVector::from_fn(k, |a, _| -(rows[a] * base)[0]);
        let svd = delassus.svd(true, true);
        let (Some(u), Some(v_t)) = (svd.u.as_ref(), svd.v_t.as_ref()) else {
            return Err(ModelError::Singular {
                what: "the contact rows' matrix A M⁻¹ Aᵀ (no singular vectors)",
                condition: f64::INFINITY,
                limit: crate::error::SINGULAR_CONDITION_LIMIT,
            }
            .into());
        };
        let largest = svd.singular_values.max();
        let mut lambda0 = DVector::zeros(k);
        let mut null = Vec::new();
        for (i, &s) in svd.singular_values.iter().enumerate() {
            let v = v_t.row(i).transpose();
            if s > RANK_TOLERANCE * largest {
                lambda0 += &v * (u.column(i).dot(&rhs) / s);
            } else {
                null.push(v);
            }
        }
        let dv = minv_a
            .iter()
            .zip(lambda0.iter())
            .fold(*base, |acc, (m, l)| acc + m * *l);
        let null = if null.is_empty() {
            DMatrix::zeros(k, 0)
        } else {
            DMatrix::from_columns(&null)
        };
        Ok(Self { dv, lambda0, null })
    }

    /// The member at `ξ`.
    pub fn member(&self, xi: &DVector<f64>) -> DVector<f64> {
        &self.lambda0 + &self.null * xi
    }

    /// The number of touching ends.
    pub fn ends(&self) -> usize {
        self.lambda0.len() / 3
    }
}

/// The member of `fam` deepest inside the cones: the minimum over `ξ` of
/// the worst end's `|P_t| − μ P_n` (or `−P_n` when rolling is held,
/// `mu = None`). A value at most zero is an admissible member.
///
/// # Errors
/// [`SpatialError::NotConverged`] if the search ends undecided (its best
/// value above [`super::MODE_SIGN_TOLERANCE`] but its lower bound not).
pub(super) fn deepest(fam: &Family, mu: Option<f64>) -> Result<Minimum, SpatialError> {
    let ends = fam.ends();
    let q = fam.null.ncols();
    let f = |xi: &DVector<f64>| {
        let lambda = fam.member(xi);
        let mut worst = (f64::NEG_INFINITY, DVector::zeros(q));
        for e in 0..ends {
            let (tx, ty, n) = (lambda[3 * e], lambda[3 * e + 1], lambda[3 * e + 2]);
            let row = |k: usize| fam.null.row(3 * e + k).transpose();
            let (value, grad) = match mu {
                Some(mu) => {
                    let t = tx.hypot(ty);
                    let dt = if t > 0.0 {
                        row(0) * (tx / t) + row(1) * (ty / t)
                    } else {
                        DVector::zeros(q)
                    };
                    (t - mu * n, dt - row(2) * mu)
                }
                None => (-n, -row(2)),
            };
            if value > worst.0 {
                worst = (value, grad);
            }
        }
        worst
    };
    let found = ellipsoid::minimize(
        &f,
        DVector::zeros(q),
        SEARCH_RADIUS,
        SEARCH_GAP,
        SEARCH_STEPS,
    );
    let tol = super::MODE_SIGN_TOLERANCE;
    if found.value > tol && found.lower_bound <= tol {
        return Err(SpatialError::NotConverged {
            what: "the search for cylinder ends' impulses inside their cones",
            tolerance: SEARCH_GAP,
            iterations: SEARCH_STEPS,
        });
    }
    Ok(found)
}
