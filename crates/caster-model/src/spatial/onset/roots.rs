//! Root finding for the onset's ray conditions: a periodic scan with
//! bisection, the two branches of a direction eliminated in closed form,
//! and Newton's method on the torus.

use std::f64::consts::TAU;

use nalgebra::{Matrix3, Vector2, Vector3};

/// Bisection and Newton iterations: far more than f64's 52 bits need.
const ROOT_ITERATIONS: usize = 200;

/// Newton's method on the torus has settled when its step is below this
/// (rad): with a finite-difference Jacobian it converges linearly near
/// rounding, and the caller's ray check (`RAY_TOLERANCE`, 1e-9) needs far
/// less.
const NEWTON_STEP_RAD: f64 = 1e-13;

/// Newton's iterations from a cell's centre, each step capped at a cell: a
/// walk that has not settled in this many is far from a root or on its way
/// to one that its own cell's start finds. Counted on 2026-12-21 over the
/// main job's impacts (`caster validate`, three subjects) and over 3000
/// random impacts (`examples/coulomb_survey.rs`): of the walks that settle,
/// 96.6 % and 99.9 % do so within 20 iterations; the others (341 and 201
/// walks) crawl linearly toward a root, and 11 504 and 9 164 walks never
/// settle, at a cap of 40 most of the solver's time. Caps of 40, 20 and 10
/// give the same impacts bit for bit (every report of `caster validate`,
/// and the survey's digest of its 3000 impacts), as 200 and 40 did over
/// 1000 random impacts before.
const NEWTON_ITERATIONS: usize = 20;

/// The finite-difference step of Newton's Jacobian (rad): near the square
/// root of f64's precision for conditions of order one, so the Jacobian is
/// good to about 1e-7, which only slows the last steps to linear.
const JACOBIAN_STEP_RAD: f64 = 1e-7;

/// Wheel 0's condition with the other directions fixed, `u + v x + w y = 0`
/// in its direction `(x, y)`: a line that meets the unit circle in two
/// points (the two branches) where `v² + w² ≥ u²`.
#[derive(Debug, Clone, Copy)]
pub(super) struct Line {
    u: f64,
    v: f64,
    w: f64,
}

impl Line {
    pub(super) fn new(u: f64, v: f64, w: f64) -> Self {
        Self { u, v, w }
    }

    /// `v² + w² − u²`: the branches exist where it is `≥ 0` and meet where
    /// it is zero.
    fn discriminant(&self) -> f64 {
        self.v * self.v + self.w * self.w - self.u * self.u
    }

    /// The point of the unit circle on the line at signed root `r` (`±√D`
    /// on the two branches): the foot of the perpendicular from the origin,
    /// plus `r/ρ²` along the line. `None` for a line with no direction.
    fn point(&self, r: f64) -> Option<Vector2<f64>> {
        let rho2 = self.v * self.v + self.w * self.w;
        (rho2 > 0.0).then(|| {
            (Vector2::new(self.v, self.w) * (-self.u) + Vector2::new(-self.w, self.v) * r)
                .normalize()
        })
    }

    /// The branch on side `sign` (±1), `None` where the line misses the circle.
    pub(super) fn direction(&self, sign: f64) -> Option<Vector2<f64>> {
        let d = self.discriminant();
        if d >= 0.0 {
            self.point(sign * d.sqrt())
        } else {
            None
        }
    }
}

/// The unit vector at angle `theta`.
pub(super) fn unit(theta: f64) -> Vector2<f64> {
    let (s, c) = theta.sin_cos();
    Vector2::new(c, s)
}

/// The angle of sample `k` of `n`.
fn sample(k: usize, n: usize) -> f64 {
    TAU * k as f64 / n as f64
}

/// Roots of the periodic `h` on `[0, 2π)`: sign changes between samples,
/// bisected.
pub(super) fn scan_roots(h: &dyn Fn(f64) -> f64, n: usize) -> Vec<f64> {
    let values: Vec<f64> = (0..=n).map(|k| h(sample(k, n))).collect();
    let mut roots = Vec::new();
    for k in 0..n {
        let (lo, hi) = (sample(k, n), sample(k + 1, n));
        if values[k] == 0.0 {
            roots.push(lo);
        } else if values[k] * values[k + 1] < 0.0 {
            roots.push(bisect(h, lo, hi, values[k]));
        }
    }
    roots
}

/// A root of `h` in `[lo, hi]`, where `h(lo)` has the sign of `h_lo` and
/// `h(hi)` the other.
fn bisect(h: &dyn Fn(f64) -> f64, mut lo: f64, mut hi: f64, h_lo: f64) -> f64 {
    for _ in 0..ROOT_ITERATIONS {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        if h(mid) * h_lo > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// Roots of `residual(θ, ŝ₀)` along the curve where wheel 0's direction
/// `ŝ₀` solves `line(θ)`, as `(θ, ŝ₀)`. The curve is closed: on each
/// interval of `θ` where the branches exist it is one loop, out along one
/// branch and back along the other, and [`loop_roots`] scans it with a
/// parameter in which it is smooth through the points where the branches
/// meet. An interval too narrow for the `n` samples of `θ` (a wheel whose
/// direction barely moves the other's condition, as a nearly unloaded one)
/// is found from the discriminant's extremes between samples.
pub(super) fn branch_roots(
    line: &dyn Fn(f64) -> Line,
    residual: &dyn Fn(f64, Vector2<f64>) -> f64,
    n: usize,
) -> Vec<(f64, Vector2<f64>)> {
    let d = |theta: f64| line(theta).discriminant();
    let crossings = discriminant_crossings(&d, n);
    let mut roots = Vec::new();
    if crossings.is_empty() {
        if d(0.0) < 0.0 {
            return roots;
        }
        // Two separate loops, one per branch, each once around θ.
        for sign in [1.0, -1.0] {
            let at = |theta: f64| {
                let s0 = line(theta).direction(sign)?;
                Some((s0, residual(theta, s0)))
            };
            let h = |theta: f64| at(theta).map_or(f64::NAN, |(_, h)| h);
            for theta in scan_roots(&h, n) {
                roots.extend(at(theta).map(|(s0, _)| (theta, s0)));
            }
        }
        return roots;
    }
    for k in 0..crossings.len() {
        let a = crossings[k];
        let b = crossings.get(k + 1).copied().unwrap_or(crossings[0] + TAU);
        if d(0.5 * (a + b)) > 0.0 {
            roots.extend(loop_roots(line, residual, a, b, loop_samples(b - a, n)));
        }
    }
    roots
}

/// Samples of the loop over an interval `width` long (rad): as many as put
/// the middle of the loop, where it moves fastest in `θ`, at the scan's
/// spacing `2π/n` (`n·width/2`), and at least `n/8` on a narrow one.
fn loop_samples(width: f64, n: usize) -> usize {
    ((0.5 * width * n as f64).ceil() as usize).max(n / 8)
}

/// Roots along the loop over `[a, b]` where the branches exist: `θ(τ) =
/// a + (b − a)(1 − cos τ)/2` and the signed root `sign(sin τ) √D(θ(τ))`,
/// both smooth in `τ` where the branches meet (`τ = 0, π`), scanned over
/// `n` values of `τ` and bisected.
fn loop_roots(
    line: &dyn Fn(f64) -> Line,
    residual: &dyn Fn(f64, Vector2<f64>) -> f64,
    a: f64,
    b: f64,
    n: usize,
) -> Vec<(f64, Vector2<f64>)> {
    let at = |tau: f64| {
        let theta = a + (b - a) * 0.5 * (1.0 - tau.cos());
        let l = line(theta);
        let r = tau.sin().signum() * l.discriminant().max(0.0).sqrt();
        let s0 = l.point(r)?;
        Some((theta, s0, residual(theta, s0)))
    };
    let h = |tau: f64| at(tau).map_or(f64::NAN, |(_, _, h)| h);
    scan_roots(&h, n)
        .into_iter()
        .filter_map(|tau| at(tau).map(|(theta, s0, _)| (theta, s0)))
        .collect()
}

/// Every angle in `[0, 2π)` where the periodic `d` changes sign: between
/// samples that differ in sign, and on either side of an extreme between
/// samples of one sign that reaches the other (a narrow interval), sorted.
fn discriminant_crossings(d: &dyn Fn(f64) -> f64, n: usize) -> Vec<f64> {
    let values: Vec<f64> = (0..n).map(|k| d(sample(k, n))).collect();
    let positive = |v: f64| v >= 0.0;
    let root = |lo: f64, hi: f64| {
        let h = |t: f64| if positive(d(t)) { 1.0 } else { -1.0 };
        bisect(&h, lo, hi, h(lo))
    };
    let step = TAU / n as f64;
    let mut crossings = Vec::new();
    for k in 0..n {
        let (prev, here, next) = (values[(k + n - 1) % n], values[k], values[(k + 1) % n]);
        let theta = sample(k, n);
        if positive(here) != positive(next) {
            crossings.push(root(theta, theta + step));
        }
        let same = positive(prev) == positive(here) && positive(here) == positive(next);
        // Towards the other sign: a maximum of a negative run, a minimum of a positive one.
        let sign = if positive(here) { -1.0 } else { 1.0 };
        let extreme = sign * here >= sign * prev && sign * here >= sign * next;
        if same && extreme {
            let (left, right) = (theta - step, theta + step);
            let top = golden_maximum(&|t| sign * d(t), left, right);
            if positive(d(top)) != positive(here) {
                crossings.push(root(left, top));
                crossings.push(root(top, right));
            }
        }
    }
    let mut wrapped: Vec<f64> = crossings.into_iter().map(|t| t.rem_euclid(TAU)).collect();
    wrapped.sort_by(f64::total_cmp);
    wrapped
}

/// The maximum of `f` on `[lo, hi]` by golden-section search (exact for a
/// function with one maximum there, a local one otherwise).
fn golden_maximum(f: &dyn Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    let ratio = 0.5 * (5f64.sqrt() - 1.0);
    let mut x1 = hi - ratio * (hi - lo);
    let mut x2 = lo + ratio * (hi - lo);
    let (mut f1, mut f2) = (f(x1), f(x2));
    for _ in 0..ROOT_ITERATIONS {
        if f1 < f2 {
            lo = x1;
            (x1, f1) = (x2, f2);
            x2 = lo + ratio * (hi - lo);
            f2 = f(x2);
        } else {
            hi = x2;
            (x2, f2) = (x1, f1);
            x1 = hi - ratio * (hi - lo);
            f1 = f(x1);
        }
        if hi - lo <= f64::EPSILON * hi.abs().max(1.0) {
            break;
        }
    }
    0.5 * (lo + hi)
}

/// Conditions on the 3-torus that Newton's method can evaluate cheaply
/// where only one angle moved: a point keeps what it was computed from.
pub(super) trait TorusConditions {
    /// The conditions at one point and what they were computed from.
    type Point;
    /// The point at angles `t`.
    fn point(&self, t: Vector3<f64>) -> Self::Point;
    /// The conditions at `point`.
    fn value(point: &Self::Point) -> Vector3<f64>;
    /// The conditions at angles `t`, reusing what `from`'s angles equal to
    /// `t`'s determine (the same numbers as [`Self::point`]'s, bit for bit).
    fn moved(&self, from: &Self::Point, t: Vector3<f64>) -> Vector3<f64>;
}

/// Newton's method for a zero of `h` on the 3-torus from `start`, steps
/// capped at `cell`; `None` if it does not settle. The Jacobian is by
/// forward differences, one column per angle.
pub(super) fn newton_3d<H: TorusConditions>(
    h: &H,
    start: Vector3<f64>,
    cell: f64,
) -> Option<Vector3<f64>> {
    let mut t = start;
    for _ in 0..NEWTON_ITERATIONS {
        let here = h.point(t);
        let value = H::value(&here);
        let columns: [Vector3<f64>; 3] = std::array::from_fn(|c| {
            let mut d = Vector3::zeros();
            d[c] = JACOBIAN_STEP_RAD;
            h.moved(&here, t + d)
        });
        let jac = Matrix3::from_fn(|r, c| (columns[c][r] - value[r]) / JACOBIAN_STEP_RAD);
        let mut delta = jac.lu().solve(&(-value))?;
        if delta.norm() > cell {
            delta *= cell / delta.norm();
        }
        t += delta;
        if delta.norm() < NEWTON_STEP_RAD {
            return Some(t);
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_branches_lie_on_the_line_and_the_circle() {
        let (u, v, w) = (0.3, -0.8, 0.5);
        let line = Line::new(u, v, w);
        for sign in [1.0, -1.0] {
            let d = line.direction(sign).unwrap_or_else(|| unreachable!());
            assert!((u + v * d.x + w * d.y).abs() < 1e-14);
            assert!((d.norm() - 1.0).abs() < 1e-14);
        }
        assert!(Line::new(2.0, 1.0, 1.0).direction(1.0).is_none());
    }

    /// A discriminant positive only within 0.005° of 1 rad, far narrower
    /// than a scan step: both of its crossings are found.
    #[test]
    fn a_narrow_interval_between_samples_is_found() {
        let half_width = 0.005f64.to_radians();
        let d = |t: f64| (half_width * half_width - (t - 1.0).powi(2)).max(-1.0);
        let crossings = discriminant_crossings(&d, 720);
        assert_eq!(crossings.len(), 2, "{crossings:?}");
        assert!((crossings[0] - (1.0 - half_width)).abs() < 1e-12);
        assert!((crossings[1] - (1.0 + half_width)).abs() < 1e-12);
    }

    #[test]
    fn a_scan_finds_every_root_of_a_trigonometric_quadratic() {
        // 4 roots: sin(2θ) = 0, shifted off the samples.
        let roots = scan_roots(&|t: f64| (2.0 * t).sin() + 1e-3, super::super::SCAN_SAMPLES);
        assert_eq!(roots.len(), 4, "{roots:?}");
    }
}
