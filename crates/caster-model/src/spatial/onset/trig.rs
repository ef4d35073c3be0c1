//! Real trigonometric polynomials of one angle and their roots, isolated
//! with certificates instead of sampled: `T(θ) = c₀ + Σₖ (aₖ cos kθ + bₖ
//! sin kθ)`, `k ≤ m`, has `|T''| ≤ M₂ = Σ k² (|aₖ| + |bₖ|)` everywhere, so on
//! an interval of half-width `w` about `c` Taylor's theorem bounds `T`
//! between `T(c) ± (|T'(c)| w + M₂ w²/2)` and `T'` between
//! `T'(c) ± M₂ w`. An interval where `T` cannot vanish holds no root; one
//! where `T'` cannot vanish holds at most one, and exactly one where `T`'s
//! ends differ in sign. Intervals that are neither are halved.
//!
//! A root where `T` only touches zero (a double root) is never certified:
//! the narrow interval about it is left undecided, for the caller to scan
//! as it did before.

use std::f64::consts::TAU;

use super::roots::{Guide, Root};

/// The most intervals one isolation examines before it gives up: far more
/// than a polynomial of degree 18 with simple roots needs (a few hundred).
const INTERVAL_BUDGET: usize = 20_000;

/// Intervals narrower than this (rad) that are still undecided hold a root
/// of multiplicity two or more, or two roots this close: left undecided.
const NARROWEST_HALF_WIDTH_RAD: f64 = 1e-11;

/// The rounding of an evaluation, relative to the coefficients' magnitude:
/// the recurrences for `cos kθ, sin kθ` lose a few ulps per order.
const ROUNDING: f64 = 1e-13;

/// A bound on the Lebesgue constant of trigonometric interpolation through
/// up to 37 equispaced samples (`1 + (2/π) ln N` ≈ 3.3): how much a fit
/// magnifies its samples' errors.
const LEBESGUE_BOUND: f64 = 4.0;

/// `c₀ + Σₖ (aₖ cos kθ + bₖ sin kθ)` as `[c₀, a₁, b₁, a₂, b₂, …]`.
#[derive(Debug, Clone)]
pub(super) struct Trig {
    c: Vec<f64>,
    /// The absolute error of the samples it was fitted from.
    noise: f64,
}

/// What an isolation found: certified simple roots, and the narrow
/// intervals it could not decide (a double root, or roots closer than
/// [`NARROWEST_HALF_WIDTH_RAD`]).
#[derive(Debug, Clone, PartialEq)]
pub(super) struct Isolation {
    pub(super) brackets: Vec<Bracket>,
    pub(super) undecided: Vec<(f64, f64)>,
}

/// A certified simple root: `T` changes sign once over `[lo, hi)`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Bracket {
    pub(super) lo: f64,
    pub(super) hi: f64,
}

impl Trig {
    /// From its coefficients `[c₀, a₁, b₁, …]`.
    pub(super) fn new(c: Vec<f64>) -> Self {
        debug_assert!(c.len() % 2 == 1, "c₀ and pairs (aₖ, bₖ)");
        Self { c, noise: 0.0 }
    }

    /// The polynomial of degree `m` through `2m + 1` equispaced samples,
    /// `values[i] = T(2πi/(2m + 1))` (the discrete Fourier transform, exact
    /// for a polynomial of that degree).
    pub(super) fn from_samples(values: &[f64]) -> Self {
        let n = values.len();
        let m = (n - 1) / 2;
        let unit: Vec<(f64, f64)> = (0..n)
            .map(|i| (TAU * i as f64 / n as f64).sin_cos())
            .collect();
        let mut c = vec![values.iter().sum::<f64>() / n as f64];
        for k in 1..=m {
            let (mut a, mut b) = (0.0, 0.0);
            for (i, v) in values.iter().enumerate() {
                let (s, co) = unit[(k * i) % n];
                a += v * co;
                b += v * s;
            }
            c.push(2.0 * a / n as f64);
            c.push(2.0 * b / n as f64);
        }
        Self { c, noise: 0.0 }
    }

    /// The same polynomial, fitted from samples each in error by up to
    /// `noise`: the fit is then in error by up to its Lebesgue constant
    /// times that ([`LEBESGUE_BOUND`]), its slope by `m` times more
    /// (Bernstein's inequality), and the isolation allows for both.
    pub(super) fn with_noise(mut self, noise: f64) -> Self {
        self.noise = noise;
        self
    }

    /// The degree `m`.
    pub(super) fn degree(&self) -> usize {
        (self.c.len() - 1) / 2
    }

    /// `T(θ)` and `T'(θ)`.
    pub(super) fn eval(&self, theta: f64) -> (f64, f64) {
        let t = self.taylor(theta);
        (t[0], t[1])
    }

    /// `T(θ)` and its first [`TAYLOR_ORDER`] derivatives.
    fn taylor(&self, theta: f64) -> [f64; TAYLOR_ORDER + 1] {
        let (s1, c1) = theta.sin_cos();
        let (mut ck, mut sk) = (1.0, 0.0);
        let mut t = [self.c[0], 0.0, 0.0, 0.0, 0.0];
        for (k, pair) in self.c[1..].chunks_exact(2).enumerate() {
            (ck, sk) = (ck * c1 - sk * s1, sk * c1 + ck * s1);
            let kf = (k + 1) as f64;
            // d/dθ (a cos kθ + b sin kθ) = k (b cos kθ − a sin kθ), and so on.
            let (even, odd) = (pair[0] * ck + pair[1] * sk, pair[1] * ck - pair[0] * sk);
            let k2 = kf * kf;
            t[0] += even;
            t[1] += kf * odd;
            t[2] -= k2 * even;
            t[3] -= k2 * kf * odd;
            t[4] += k2 * k2 * even;
        }
        t
    }

    /// `Σₖ kᵖ (|aₖ| + |bₖ|)` (with `|c₀|` for `p = 0`): a bound on `|T⁽ᵖ⁾|`.
    fn weighted(&self, p: i32) -> f64 {
        let pairs: f64 = self.c[1..]
            .chunks_exact(2)
            .enumerate()
            .map(|(k, pair)| ((k + 1) as f64).powi(p) * (pair[0].abs() + pair[1].abs()))
            .sum();
        pairs + if p == 0 { self.c[0].abs() } else { 0.0 }
    }

    /// Every simple root on `[0, 2π)`, each in a bracket of its own, in
    /// order, and the intervals left undecided; `None` if that takes more
    /// than [`INTERVAL_BUDGET`] intervals (a polynomial that is zero to
    /// rounding). On each interval the bounds are Taylor's to order
    /// [`TAYLOR_ORDER`] about its middle, the remainder bounded by the
    /// next derivative's global bound: local bounds, which a polynomial
    /// whose size varies by orders of magnitude around the circle needs.
    pub(super) fn isolate(&self) -> Option<Isolation> {
        let bounds = Bounds::of(self);
        let pieces = 4 * (self.degree() + 1);
        let mut stack: Vec<(f64, f64)> = (0..pieces)
            .rev()
            .map(|i| {
                (
                    TAU * i as f64 / pieces as f64,
                    TAU * (i + 1) as f64 / pieces as f64,
                )
            })
            .collect();
        let (mut brackets, mut undecided) = (Vec::new(), Vec::new());
        let mut examined = 0;
        while let Some((lo, hi)) = stack.pop() {
            examined += 1;
            if examined > INTERVAL_BUDGET {
                return None;
            }
            let (mid, half) = (0.5 * (lo + hi), 0.5 * (hi - lo));
            let t = self.taylor(mid);
            if t[0].abs() > bounds.reach(&t, half, 0) + bounds.value_error {
                continue;
            }
            if t[1].abs() > bounds.reach(&t, half, 1) + bounds.slope_error {
                let (at_lo, at_hi) = (self.eval(lo).0, self.eval(hi).0);
                if at_lo == 0.0 || at_lo * at_hi < 0.0 {
                    brackets.push(Bracket { lo, hi });
                }
                continue;
            }
            // Narrow enough to be a double root or two roots too close to
            // tell apart, or within rounding of zero across the interval.
            let in_noise =
                t[0].abs() <= bounds.value_error && t[1].abs() * half <= bounds.value_error;
            if half < NARROWEST_HALF_WIDTH_RAD || in_noise {
                match undecided.last_mut() {
                    Some((_, end)) if *end == lo => *end = hi,
                    _ => undecided.push((lo, hi)),
                }
                continue;
            }
            // Low half on top: brackets come out in order.
            stack.push((mid, hi));
            stack.push((lo, mid));
        }
        Some(Isolation {
            brackets,
            undecided,
        })
    }

    /// Where the roots are: the certified ones narrowed to `tolerance`
    /// (rad), each with how far the polynomial's error can move it (its
    /// value error over its slope), and the undecided intervals; `None`
    /// where the isolation gave up.
    pub(super) fn guide(&self, tolerance: f64) -> Option<Guide> {
        let isolation = self.isolate()?;
        let value_error = Bounds::of(self).value_error;
        let roots = isolation
            .brackets
            .into_iter()
            .map(|b| {
                let at = b.narrowed(self, tolerance).mid();
                let slope = self.eval(at).1.abs();
                let within = (value_error / slope).clamp(tolerance, ROOT_SPREAD_CAP_RAD);
                Root { at, within }
            })
            .collect();
        Some(Guide {
            roots,
            undecided: isolation.undecided,
        })
    }
}

/// The most a certified root's position is taken to be uncertain (rad); a
/// root this poorly determined is in a bracket the scan covers anyway.
const ROOT_SPREAD_CAP_RAD: f64 = 0.1;

/// Derivatives used in each interval's Taylor bound.
const TAYLOR_ORDER: usize = 4;

/// What [`Trig::isolate`] bounds each interval with.
struct Bounds {
    /// `Σ kᵖ (|aₖ| + |bₖ|)` for `p = 0 …` [`TAYLOR_ORDER`]` + 1`.
    weighted: [f64; TAYLOR_ORDER + 2],
    value_error: f64,
    slope_error: f64,
}

impl Bounds {
    fn of(t: &Trig) -> Self {
        let weighted: [f64; TAYLOR_ORDER + 2] = std::array::from_fn(|p| t.weighted(p as i32));
        let fit_error = LEBESGUE_BOUND * t.noise;
        Self {
            weighted,
            value_error: ROUNDING * weighted[0] + fit_error,
            slope_error: ROUNDING * weighted[1] + t.degree() as f64 * fit_error,
        }
    }

    /// How far derivative `from` of the polynomial can move from its value
    /// at an interval's middle over the interval (half-width `half`): the
    /// Taylor terms of the higher derivatives `t` there (each with its own
    /// rounding), and the remainder from the global bound.
    fn reach(&self, t: &[f64; TAYLOR_ORDER + 1], half: f64, from: usize) -> f64 {
        let mut reach = 0.0;
        let mut power = 1.0;
        for j in from + 1..=TAYLOR_ORDER {
            power *= half / (j - from) as f64;
            reach += (t[j].abs() + ROUNDING * self.weighted[j]) * power;
        }
        power *= half / (TAYLOR_ORDER + 1 - from) as f64;
        reach + self.weighted[TAYLOR_ORDER + 1] * power
    }
}

impl Bracket {
    /// The root to within `tolerance` (rad): Newton's method on `t`, kept
    /// inside the bracket (a step that leaves it, or does not halve it,
    /// bisects instead), so quadratic near a simple root and never worse
    /// than bisection.
    pub(super) fn narrowed(mut self, t: &Trig, tolerance: f64) -> Self {
        let sign_lo = t.eval(self.lo).0;
        if sign_lo == 0.0 {
            return Self {
                lo: self.lo,
                hi: self.lo,
            };
        }
        let mut x = self.mid();
        while self.hi - self.lo > tolerance {
            let (value, slope) = t.eval(x);
            if value == 0.0 {
                return Self { lo: x, hi: x };
            }
            if value * sign_lo > 0.0 {
                self.lo = x;
            } else {
                self.hi = x;
            }
            let step = value / slope;
            let newton = x - step;
            if newton > self.lo && newton < self.hi {
                if step.abs() < 0.5 * tolerance {
                    return Self {
                        lo: newton,
                        hi: newton,
                    };
                }
                x = newton;
            } else {
                x = self.mid();
            }
        }
        self
    }

    /// The bracket's middle.
    pub(super) fn mid(&self) -> f64 {
        0.5 * (self.lo + self.hi)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The Fourier fit through `2m + 1` samples is the polynomial, and its
    /// slope the derivative.
    #[test]
    fn samples_give_the_polynomial_and_its_slope() {
        let t = Trig::new(vec![0.3, -1.0, 0.5, 0.25, -0.75, 0.1, 0.2]);
        let n = 2 * t.degree() + 1;
        let samples: Vec<f64> = (0..n)
            .map(|i| t.eval(TAU * i as f64 / n as f64).0)
            .collect();
        let fitted = Trig::from_samples(&samples);
        for (a, b) in fitted.c.iter().zip(&t.c) {
            assert!((a - b).abs() < 1e-14, "{:?} vs {:?}", fitted.c, t.c);
        }
        for theta in [0.1, 1.7, 4.0] {
            let h = 1e-6;
            let slope = (t.eval(theta + h).0 - t.eval(theta - h).0) / (2.0 * h);
            assert!((t.eval(theta).1 - slope).abs() < 1e-8);
        }
    }

    /// `sin(9θ)` has its 18 roots at `kπ/9`, each bracketed once; with a
    /// constant added that makes its nine maxima double roots, none is
    /// certified and each is left undecided, in an interval no wider than
    /// where the polynomial is within rounding of zero.
    #[test]
    fn roots_are_bracketed_once_and_double_roots_left_undecided() {
        let mut c = vec![0.0; 19];
        c[18] = 1.0; // b₉
        let t = Trig::new(c.clone());
        let brackets = t.isolate().expect("simple roots").brackets;
        assert_eq!(brackets.len(), 18, "{brackets:?}");
        for (k, b) in brackets.iter().enumerate() {
            let root = k as f64 * std::f64::consts::PI / 9.0;
            let narrow = b.narrowed(&t, 1e-14);
            assert!((narrow.mid() - root).abs() < 1e-12, "{k}: {narrow:?}");
        }
        c[0] = -1.0;
        let double = Trig::new(c).isolate().expect("within the budget");
        assert!(double.brackets.is_empty(), "{double:?}");
        let maxima: Vec<f64> = (0..9)
            .map(|k| (0.5 + 2.0 * k as f64) * std::f64::consts::PI / 9.0)
            .collect();
        for m in maxima {
            assert!(
                double
                    .undecided
                    .iter()
                    .any(|(lo, hi)| *lo - 1e-9 <= m && m <= *hi + 1e-9),
                "{m}: {double:?}"
            );
        }
        // As narrow as the polynomial is within rounding of zero: far
        // inside any scan cell.
        assert!(
            double.undecided.iter().all(|(lo, hi)| hi - lo < 1e-6),
            "{double:?}"
        );
    }

    /// Two roots 1e-6 rad apart, far closer than any scan step, are two
    /// brackets.
    #[test]
    fn close_roots_are_told_apart() {
        // (cos θ − cos 1) − tiny: roots near ±1, split by 2e-6 at θ = 1.
        let (a, eps) = (1.0f64, 1e-6f64);
        // cos(θ − a) − cos(eps): roots a ± eps.
        let t = Trig::new(vec![-eps.cos(), a.cos(), a.sin()]);
        let brackets = t.isolate().expect("simple roots").brackets;
        assert_eq!(brackets.len(), 2, "{brackets:?}");
        assert!((brackets[0].narrowed(&t, 1e-15).mid() - (a - eps)).abs() < 1e-9);
        assert!((brackets[1].narrowed(&t, 1e-15).mid() - (a + eps)).abs() < 1e-9);
    }
}
