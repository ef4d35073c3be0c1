//! The ellipsoid method: the minimum of a convex function of a few
//! variables from its subgradients, deterministic and with a certificate.
//!
//! Used where a rigid contact problem is statically indeterminate (more
//! contact rows than the robot has velocities): the velocities are then
//! unique, the contact impulses an affine family `λ₀ + N ξ`, and whether
//! the family holds an impulse inside every friction cone is the convex
//! question "is `min_ξ max_e g_e(ξ) ≤ 0`?" ([`super::cylinder`]).
//!
//! Each step cuts the current ellipsoid `{x : (x − c)ᵀ P⁻¹ (x − c) ≤ 1}`
//! through its centre along the subgradient `g` and keeps the smallest
//! ellipsoid holding the half that contains the minimum. `f(c) − f* ≤
//! √(gᵀPg)` (the function cannot fall faster than its subgradient predicts
//! across the ellipsoid), which is the stopping test.

use nalgebra::{DMatrix, DVector};

/// What the method found.
#[derive(Debug, Clone)]
pub(crate) struct Minimum {
    /// The best point seen.
    pub x: DVector<f64>,
    /// The function there.
    pub value: f64,
    /// A lower bound on the minimum over the first ellipsoid (the best
    /// `f(c) − √(gᵀPg)` seen).
    pub lower_bound: f64,
}

/// A convex function's value and a subgradient at a point.
pub(crate) type Subgradient<'a> = &'a dyn Fn(&DVector<f64>) -> (f64, DVector<f64>);

/// Minimise the convex `f` (returning its value and a subgradient) over
/// the ball of radius `radius` about `start`, until the gap between the
/// best value and the lower bound is below `gap` or after `max_steps`.
pub(crate) fn minimize(
    f: Subgradient<'_>,
    start: DVector<f64>,
    radius: f64,
    gap: f64,
    max_steps: usize,
) -> Minimum {
    let k = start.len();
    let (v0, _) = f(&start);
    let mut best = Minimum {
        x: start.clone(),
        value: v0,
        lower_bound: f64::NEG_INFINITY,
    };
    if k == 0 {
        best.lower_bound = v0;
        return best;
    }
    let mut c = start;
    let mut p = DMatrix::identity(k, k) * (radius * radius);
    let kf = k as f64;
    for _ in 0..max_steps {
        let (value, g) = f(&c);
        if value < best.value {
            best.value = value;
            best.x = c.clone();
        }
        let pg = &p * &g;
        let width = g.dot(&pg).max(0.0).sqrt();
        best.lower_bound = best.lower_bound.max(value - width);
        if width == 0.0 || best.value - best.lower_bound <= gap {
            break;
        }
        let step = &pg / width;
        if k == 1 {
            // An interval: bisection.
            c -= &step * 0.5;
            p *= 0.25;
            continue;
        }
        c -= &step * (1.0 / (kf + 1.0));
        p = (&p - (&step * step.transpose()) * (2.0 / (kf + 1.0))) * (kf * kf / (kf * kf - 1.0));
        // Keep P symmetric against rounding.
        p = (&p + p.transpose()) * 0.5;
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A piecewise-linear convex function with a known minimum: the method
    /// finds it, and its lower bound is below it (the certificate holds).
    #[test]
    fn finds_the_minimum_of_a_max_of_planes() {
        // f(x, y) = max(x − 1, −x − 1, y − 2, −y): the first two are at
        // least −1 (at x = 0), the last two at least −1 (at y = 1).
        let f = |x: &DVector<f64>| {
            let pieces = [
                (x[0] - 1.0, DVector::from_vec(vec![1.0, 0.0])),
                (-x[0] - 1.0, DVector::from_vec(vec![-1.0, 0.0])),
                (x[1] - 2.0, DVector::from_vec(vec![0.0, 1.0])),
                (-x[1], DVector::from_vec(vec![0.0, -1.0])),
            ];
            pieces
                .into_iter()
                .fold((f64::NEG_INFINITY, DVector::zeros(2)), |a, b| {
                    if b.0 > a.0 { b } else { a }
                })
        };
        let m = minimize(&f, DVector::from_vec(vec![5.0, -7.0]), 20.0, 1e-12, 10_000);
        assert!((m.value + 1.0).abs() < 1e-10, "{}", m.value);
        assert!(m.lower_bound <= -1.0 + 1e-12, "{}", m.lower_bound);
    }

    /// One variable: bisection on |x − 3|.
    #[test]
    fn one_variable_is_bisection() {
        let f = |x: &DVector<f64>| {
            let d = x[0] - 3.0;
            (d.abs(), DVector::from_element(1, d.signum()))
        };
        let m = minimize(&f, DVector::zeros(1), 10.0, 1e-12, 200);
        assert!((m.x[0] - 3.0).abs() < 1e-11, "{}", m.x[0]);
    }
}
