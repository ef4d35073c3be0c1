//! Two wheels starting to slip: wheel 1's condition is affine in wheel
//! 0's direction, so for each angle of wheel 1 it is a line that meets the
//! unit circle in two points (the branches), and wheel 0's condition is
//! scanned along the closed loops the branches make.

use std::f64::consts::TAU;

use nalgebra::Vector2;

use super::OnsetSystem;
use super::polynomial::OWN_TERMS;
use super::roots::{
    Guide, NARROWED_RAD, ROOT_ITERATIONS, Root, add_missed, bisect, sample, scan_roots_guided, unit,
};
use super::trig::Trig;
use crate::kinematics::CHAINS;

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

    /// The discriminant ([`Self::discriminant`]) and the size of its
    /// terms, `v² + w² + u²`, the scale of its rounding.
    pub(super) fn discriminant_and_scale(&self) -> (f64, f64) {
        let (u2, rho2) = (self.u * self.u, self.v * self.v + self.w * self.w);
        (rho2 - u2, rho2 + u2)
    }

    /// The resultant of the line and the quadratic `h(ŝ) = p · (1, x, y,
    /// x², xy, y²)` on the circle, `ρ⁸ h(ŝ₊) h(ŝ₋)` at the line's two points
    /// `ŝ± = (X ± √D Y)/ρ²` (`X = −u (v, w)`, `Y = (−w, v)`, `ρ² = v² + w²`):
    /// with `ρ⁴ h(ŝ±) = P ± √D Q` it is `P² − D Q²`, a polynomial in the
    /// coefficients, real and zero exactly where a real point of the line
    /// on the circle is a root of `h` (or both points are, or `D < 0` and
    /// `P = Q = 0`). With the size of its terms, `P² + |D| Q²`.
    pub(super) fn resultant(&self, p: &[f64; OWN_TERMS]) -> (f64, f64) {
        let (u, v, w) = (self.u, self.v, self.w);
        let rho2 = v * v + w * w;
        let d = rho2 - u * u;
        let (x, y) = ((-u * v, -u * w), (-w, v));
        let q = |z: (f64, f64)| p[3] * z.0 * z.0 + p[4] * z.0 * z.1 + p[5] * z.1 * z.1;
        let cross =
            2.0 * p[3] * x.0 * y.0 + p[4] * (x.0 * y.1 + x.1 * y.0) + 2.0 * p[5] * x.1 * y.1;
        let big_p = p[0] * rho2 * rho2 + rho2 * (p[1] * x.0 + p[2] * x.1) + q(x) + d * q(y);
        let big_q = rho2 * (p[1] * y.0 + p[2] * y.1) + cross;
        (
            big_p * big_p - d * big_q * big_q,
            big_p * big_p + d.abs() * big_q * big_q,
        )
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

/// What isolating the two-wheel problem's polynomials found, each `None`
/// where the isolation gave up: the discriminant's roots (the loops'
/// ends), and the solutions (roots of the resultant in `θ`) with their
/// branch signs where known (`None`: where the branches meet, both), with
/// the intervals of `θ` left undecided.
#[derive(Debug, Clone, Default)]
pub(super) struct Isolated {
    pub(super) crossings: Option<Guide>,
    pub(super) solutions: Option<Solutions>,
}

/// The two-wheel solutions in `θ`: each root with its branch sign where
/// known, and the intervals left undecided.
#[derive(Debug, Clone, Default)]
pub(super) struct Solutions {
    pub(super) roots: Vec<(Root, Option<f64>)>,
    pub(super) undecided: Vec<(f64, f64)>,
}

impl Isolated {
    /// Where the solutions on branch `sign` are (angles `θ`).
    fn on_branch(&self, sign: f64) -> Option<Guide> {
        let solutions = self.solutions.as_ref()?;
        let mut guide = Guide {
            roots: Vec::new(),
            undecided: solutions.undecided.clone(),
        };
        for (root, branch) in &solutions.roots {
            match branch {
                Some(s) if *s == sign => guide.roots.push(*root),
                Some(_) => {}
                None => guide
                    .undecided
                    .push((root.at - root.within, root.at + root.within)),
            }
        }
        Some(guide)
    }

    /// Where the solutions on the loop over `[a, b]` are, as values of its
    /// parameter `τ` ([`loop_roots`]): `θ = a + (b − a)(1 − cos τ)/2` with
    /// `τ ∈ [0, π]` on branch `+1` and `[π, 2π)` on `−1`. A root's interval
    /// and an undecided interval are clipped to the loop (a root just
    /// beyond its end, by its uncertainty, is at the end); a root whose
    /// branch is not known, and an undecided interval, are on both.
    fn on_loop(&self, a: f64, b: f64) -> Option<Guide> {
        let solutions = self.solutions.as_ref()?;
        let half = |theta: f64| (1.0 - 2.0 * (theta - a) / (b - a)).clamp(-1.0, 1.0).acos();
        // Each copy of `[lo, hi]` (turned by a whole turn or not) that meets
        // the loop, clipped to it, as `τ ∈ [0, π]` with the turn.
        let spans = |lo: f64, hi: f64| {
            [-TAU, 0.0, TAU].into_iter().filter_map(move |turn| {
                let (lo, hi) = (lo + turn, hi + turn);
                (hi >= a && lo <= b).then(|| (half(lo.max(a)), half(hi.min(b)), turn))
            })
        };
        let mut guide = Guide::default();
        let both = |(t0, t1): (f64, f64), guide: &mut Guide| {
            guide.undecided.push((t0, t1));
            guide.undecided.push((TAU - t1, TAU - t0));
        };
        for (root, branch) in &solutions.roots {
            for (t0, t1, turn) in spans(root.at - root.within, root.at + root.within) {
                let tau = half((root.at + turn).clamp(a, b));
                let within = (tau - t0).max(t1 - tau);
                match branch {
                    Some(s) if *s > 0.0 => guide.roots.push(Root { at: tau, within }),
                    Some(_) => guide.roots.push(Root {
                        at: TAU - tau,
                        within,
                    }),
                    None => both((t0, t1), &mut guide),
                }
            }
        }
        for &(lo, hi) in &solutions.undecided {
            for (t0, t1, _) in spans(lo, hi) {
                both((t0, t1), &mut guide);
            }
        }
        Some(guide)
    }
}

impl OnsetSystem {
    /// The two-wheel problem's roots, isolated: the discriminant of wheel
    /// 1's line (trigonometric degree 4 in wheel 1's angle: the line's
    /// coefficients are quadratic in its direction) and the resultant of
    /// the line with wheel 0's condition (degree 18: `P` is of degree 9,
    /// `Q` of 7, [`Line::resultant`]), each fitted through `2m + 1`
    /// samples. A root of the resultant is a solution on the branch where
    /// wheel 0's condition is the smaller.
    pub(super) fn isolated_two(&self) -> Isolated {
        let at = |theta: f64| {
            let mut s = [Vector2::zeros(); CHAINS];
            s[1] = unit(theta);
            (self.eliminate(1, &s), self.conditions.partials(0, &s))
        };
        let guide = |degree: usize, f: &Sampled| {
            let n = 2 * degree + 1;
            let mut scale: f64 = 0.0;
            let values: Vec<f64> = (0..n)
                .map(|i| {
                    let (line, p) = at(TAU * i as f64 / n as f64);
                    let (value, size) = f(&line, &p);
                    scale = scale.max(size);
                    value
                })
                .collect();
            Trig::from_samples(&values)
                .with_noise(SAMPLE_ROUNDING * scale)
                .guide(NARROWED_RAD)
        };
        let crossings = guide(DISCRIMINANT_DEGREE, &|line, _| {
            line.discriminant_and_scale()
        });
        let solutions = guide(RESULTANT_DEGREE, &|line, p| line.resultant(p)).map(|g| {
            // Where the branches meet, rounding can put a root just off the
            // circle (no branch): its cells are scanned on both.
            let roots = g
                .roots
                .into_iter()
                .map(|root| (root, self.branch_of(root.at, &at(root.at).0)))
                .collect();
            Solutions {
                roots,
                undecided: g.undecided,
            }
        });
        Isolated {
            crossings,
            solutions,
        }
    }

    /// The branch (sign) at `theta` on which wheel 0's condition vanishes:
    /// the one where it is the smaller; `None` where the line misses the
    /// circle.
    fn branch_of(&self, theta: f64, line: &Line) -> Option<f64> {
        let residual = |sign: f64| {
            let s0 = line.direction(sign)?;
            let mut s = [Vector2::zeros(); CHAINS];
            s[0] = s0;
            s[1] = unit(theta);
            Some(self.condition(0, &s).abs())
        };
        let (plus, minus) = (residual(1.0)?, residual(-1.0)?);
        Some(if plus <= minus { 1.0 } else { -1.0 })
    }
}

/// A polynomial of wheel 1's angle from the line and wheel 0's condition's
/// coefficients there: its value and the size of its terms.
type Sampled = dyn Fn(&Line, &[f64; OWN_TERMS]) -> (f64, f64);

/// The two-wheel discriminant's and resultant's trigonometric degrees in
/// wheel 1's angle ([`OnsetSystem::isolated_two`]).
const DISCRIMINANT_DEGREE: usize = 4;
const RESULTANT_DEGREE: usize = 18;

/// A sample of a polynomial evaluated from products of coefficients is in
/// error by up to this much of its terms' size (a few ulps per product).
const SAMPLE_ROUNDING: f64 = 1e-13;

/// Roots of `residual(θ, ŝ₀)` along the curve where wheel 0's direction
/// `ŝ₀` solves `line(θ)`, as `(θ, ŝ₀)`. The curve is closed: on each
/// interval of `θ` where the branches exist it is one loop, out along one
/// branch and back along the other, and [`loop_roots`] scans it with a
/// parameter in which it is smooth through the points where the branches
/// meet. An interval too narrow for the `n` samples of `θ` (a wheel whose
/// direction barely moves the other's condition, as a nearly unloaded one)
/// is found from the discriminant's extremes between samples. Every scan
/// is guided by the `isolated` roots ([`scan_roots_guided`]): the same
/// roots as the full scans, bit for bit, and any they miss.
pub(super) fn branch_roots(
    line: &dyn Fn(f64) -> Line,
    residual: &dyn Fn(f64, Vector2<f64>) -> f64,
    n: usize,
    isolated: &Isolated,
) -> Vec<(f64, Vector2<f64>)> {
    let d = |theta: f64| line(theta).discriminant();
    let crossings = crossings_guided(&d, n, isolated.crossings.as_ref());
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
            for theta in scan_roots_guided(&h, n, isolated.on_branch(sign)) {
                roots.extend(at(theta).map(|(s0, _)| (theta, s0)));
            }
        }
        return roots;
    }
    for k in 0..crossings.len() {
        let a = crossings[k];
        let b = crossings.get(k + 1).copied().unwrap_or(crossings[0] + TAU);
        if d(0.5 * (a + b)) > 0.0 {
            let taus = isolated.on_loop(a, b);
            roots.extend(loop_roots(
                line,
                residual,
                (a, b),
                loop_samples(b - a, n),
                taus,
            ));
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
/// `n` values of `τ` and bisected, guided by the isolated roots `taus`.
fn loop_roots(
    line: &dyn Fn(f64) -> Line,
    residual: &dyn Fn(f64, Vector2<f64>) -> f64,
    (a, b): (f64, f64),
    n: usize,
    taus: Option<Guide>,
) -> Vec<(f64, Vector2<f64>)> {
    let at = |tau: f64| {
        let theta = a + (b - a) * 0.5 * (1.0 - tau.cos());
        let l = line(theta);
        let r = tau.sin().signum() * l.discriminant().max(0.0).sqrt();
        let s0 = l.point(r)?;
        Some((theta, s0, residual(theta, s0)))
    };
    let h = |tau: f64| at(tau).map_or(f64::NAN, |(_, _, h)| h);
    scan_roots_guided(&h, n, taus)
        .into_iter()
        .filter_map(|tau| at(tau).map(|(theta, s0, _)| (theta, s0)))
        .collect()
}

/// [`discriminant_crossings`], guided by where the discriminant's roots
/// are (`None`: the full scan): only the samples within two of a root or
/// an undecided interval are examined (a crossing is pushed at sample `k`
/// only for a root between samples `k − 1` and `k + 1`), which gives the
/// full scan's crossings bit for bit, and every certified root none of them
/// accounts for is added.
fn crossings_guided(d: &dyn Fn(f64) -> f64, n: usize, guide: Option<&Guide>) -> Vec<f64> {
    let Some(guide) = guide else {
        return discriminant_crossings(d, n);
    };
    let value = |k: usize| d(sample(k % n, n));
    let mut found = crossings_at(d, n, &guide.cells(n, 2), &value);
    add_missed(&mut found, &guide.angles(), TAU / n as f64);
    found.sort_by(f64::total_cmp);
    found
}

/// Every angle in `[0, 2π)` where the periodic `d` changes sign: between
/// samples that differ in sign, and on either side of an extreme between
/// samples of one sign that reaches the other (a narrow interval), sorted.
fn discriminant_crossings(d: &dyn Fn(f64) -> f64, n: usize) -> Vec<f64> {
    let values: Vec<f64> = (0..n).map(|k| d(sample(k, n))).collect();
    let all: Vec<usize> = (0..n).collect();
    crossings_at(d, n, &all, &|k| values[k % n])
}

/// The crossings that samples `at` (sorted) give, `value(k)` being `d` at
/// sample `k` (any `k < 2n`, wrapping).
fn crossings_at(
    d: &dyn Fn(f64) -> f64,
    n: usize,
    at: &[usize],
    value: &dyn Fn(usize) -> f64,
) -> Vec<f64> {
    let positive = |v: f64| v >= 0.0;
    let root = |lo: f64, hi: f64| {
        let h = |t: f64| if positive(d(t)) { 1.0 } else { -1.0 };
        bisect(&h, lo, hi, h(lo))
    };
    let step = TAU / n as f64;
    let mut crossings = Vec::new();
    for &k in at {
        let (prev, here, next) = (value(k + n - 1), value(k), value(k + 1));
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

#[cfg(test)]
mod tests {
    use super::*;

    /// The resultant is `ρ⁸ h(ŝ₊) h(ŝ₋)` at the line's two points.
    #[test]
    fn the_resultant_is_the_product_over_the_two_points() {
        let line = Line::new(0.3, -0.8, 0.5);
        let p = [0.2, -0.7, 0.4, 1.1, -0.3, 0.6];
        let h = |s: Vector2<f64>| {
            p[0] + p[1] * s.x + p[2] * s.y + p[3] * s.x * s.x + p[4] * s.x * s.y + p[5] * s.y * s.y
        };
        let (plus, minus) = (line.direction(1.0), line.direction(-1.0));
        let (plus, minus) = (
            plus.unwrap_or_else(|| unreachable!()),
            minus.unwrap_or_else(|| unreachable!()),
        );
        let rho8 = (0.8f64 * 0.8 + 0.5 * 0.5).powi(4);
        let (resultant, scale) = line.resultant(&p);
        assert!(
            (resultant - rho8 * h(plus) * h(minus)).abs() < 1e-14 * scale,
            "{resultant}"
        );
    }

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
}
