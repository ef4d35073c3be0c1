//! Root finding for the onset's ray conditions: a periodic scan with
//! bisection (guided by isolated roots where they are known), and Newton's
//! method on the torus.

use std::f64::consts::TAU;

use nalgebra::{Matrix3, Vector2, Vector3};

/// Bisection and Newton iterations: far more than f64's 52 bits need.
pub(super) const ROOT_ITERATIONS: usize = 200;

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

/// The unit vector at angle `theta`.
pub(super) fn unit(theta: f64) -> Vector2<f64> {
    let (s, c) = theta.sin_cos();
    Vector2::new(c, s)
}

/// The angle of sample `k` of `n`.
pub(super) fn sample(k: usize, n: usize) -> f64 {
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

/// How closely isolated roots are narrowed before they name their cells
/// (rad): far inside a cell of even a 16× refined scan.
pub(super) const NARROWED_RAD: f64 = 1e-12;

/// A certified simple root, known to within `within` (rad) of `at`: its
/// polynomial's root narrowed, moved by as much as the polynomial's error
/// over its slope there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Root {
    pub(super) at: f64,
    pub(super) within: f64,
}

/// Where a function's roots are, from a certified isolation: its simple
/// roots, and the narrow intervals the isolation left undecided.
#[derive(Debug, Clone, Default)]
pub(super) struct Guide {
    pub(super) roots: Vec<Root>,
    pub(super) undecided: Vec<(f64, f64)>,
}

impl Guide {
    /// The cells of an `n`-cell scan of `[0, 2π)` that can hold a root:
    /// those that meet each root's interval or an undecided one, and
    /// `reach` more each side, sorted and each once.
    pub(super) fn cells(&self, n: usize, reach: usize) -> Vec<usize> {
        let step = TAU / n as f64;
        let cell = |a: f64| (a.rem_euclid(TAU) / step).floor() as usize % n;
        let mut cells = Vec::new();
        let roots = self
            .roots
            .iter()
            .map(|r| (r.at - r.within, r.at + r.within));
        for (lo, hi) in roots.chain(self.undecided.iter().copied()) {
            let (first, last) = (cell(lo), cell(hi));
            let count = if hi - lo >= TAU {
                n
            } else {
                (last + n - first) % n + 1
            };
            for k in 0..count + 2 * reach {
                cells.push((first + n * reach + k - reach) % n);
            }
        }
        cells.sort_unstable();
        cells.dedup();
        cells
    }

    /// The one root whose certified interval lies in `[lo, hi]` where no
    /// other root's and no undecided interval meets it (either turned by a
    /// whole turn: an interval about 0 meets the last cell too).
    fn only_root_in(&self, lo: f64, hi: f64) -> Option<Root> {
        let meets = |a: f64, b: f64| [-TAU, 0.0, TAU].iter().any(|t| b + t >= lo && a + t <= hi);
        if self.undecided.iter().any(|(a, b)| meets(*a, *b)) {
            return None;
        }
        let mut near = self
            .roots
            .iter()
            .filter(|r| meets(r.at - r.within, r.at + r.within));
        let root = *near.next()?;
        let inside = root.at - root.within > lo && root.at + root.within < hi;
        (inside && near.next().is_none()).then_some(root)
    }

    /// The roots' angles.
    pub(super) fn angles(&self) -> Vec<f64> {
        self.roots.iter().map(|r| r.at).collect()
    }
}

/// The roots [`scan_roots`] finds, from the `guide` to where `h`'s roots
/// are (`None`: the full scan): only the cells that can hold a root are
/// scanned, with the same operations as the full scan, so the roots are
/// the full scan's, bit for bit (every root the full scan finds is in a
/// cell where `h` changes sign, so in a cell with a certified root or an
/// undecided interval); then every certified root that no scanned root
/// accounts for is added (two roots in one cell, which the scan cannot see).
pub(super) fn scan_roots_guided(
    h: &dyn Fn(f64) -> f64,
    n: usize,
    guide: Option<Guide>,
) -> Vec<f64> {
    let Some(guide) = guide else {
        return scan_roots(h, n);
    };
    let mut roots = scan_cells(h, n, &guide.cells(n, 1), &guide);
    add_missed(&mut roots, &guide.angles(), TAU / n as f64);
    roots
}

/// Add to `found` the `certified` roots it misses: each found root accounts
/// for the nearest certified root within `step` (rad) not yet accounted for.
pub(super) fn add_missed(found: &mut Vec<f64>, certified: &[f64], step: f64) {
    let mut used = vec![false; certified.len()];
    for r in found.iter() {
        let nearest = certified
            .iter()
            .enumerate()
            .filter(|(i, _)| !used[*i])
            .map(|(i, e)| (i, angle_between(*r, *e)))
            .filter(|(_, d)| *d < step)
            .min_by(|a, b| a.1.total_cmp(&b.1));
        if let Some((i, _)) = nearest {
            used[i] = true;
        }
    }
    let missed: Vec<f64> = certified
        .iter()
        .zip(&used)
        .filter(|(_, u)| !**u)
        .map(|(e, _)| *e)
        .collect();
    found.extend(missed);
}

/// The distance between two angles around the circle (rad).
pub(super) fn angle_between(a: f64, b: f64) -> f64 {
    let d = (a - b).rem_euclid(TAU);
    d.min(TAU - d)
}

/// [`scan_roots`] over the cells `cells` only (sorted), each end evaluated
/// once; a cell's bisection is told the certified root it holds, if it
/// holds exactly one and no undecided interval ([`bisect_known`]).
fn scan_cells(h: &dyn Fn(f64) -> f64, n: usize, cells: &[usize], guide: &Guide) -> Vec<f64> {
    let mut roots = Vec::new();
    // A cell's upper end is the next cell's lower one.
    let mut last: Option<(usize, f64)> = None;
    for &k in cells {
        let (lo, hi) = (sample(k, n), sample(k + 1, n));
        let at_lo = match last {
            Some((j, v)) if j == k => v,
            _ => h(lo),
        };
        let at_hi = h(hi);
        last = Some((k + 1, at_hi));
        if at_lo == 0.0 {
            roots.push(lo);
        } else if at_lo * at_hi < 0.0 {
            let known = guide.only_root_in(lo, hi);
            roots.push(match known {
                Some(root) => bisect_known(h, (lo, hi), at_lo, root),
                None => bisect(h, lo, hi, at_lo),
            });
        }
    }
    roots
}

/// [`bisect`]'s result, found with fewer evaluations where the root is
/// known to within `root.within`: a midpoint farther than
/// [`KNOWN_ROOT_MARGIN`] times that from the root is on the side the root
/// says (the cell holds no other root), so only the midpoints near it are
/// evaluated, and the halvings are [`bisect`]'s own. The final bracket is
/// checked (its ends of opposite signs); if it is not a bracket, a side
/// was told wrong and the full bisection runs.
fn bisect_known(h: &dyn Fn(f64) -> f64, (lo, hi): (f64, f64), h_lo: f64, root: Root) -> f64 {
    let margin = KNOWN_ROOT_MARGIN * root.within;
    let (mut a, mut b) = (lo, hi);
    for _ in 0..ROOT_ITERATIONS {
        let mid = 0.5 * (a + b);
        if mid <= a || mid >= b {
            break;
        }
        let below = if mid < root.at - margin {
            true
        } else if mid > root.at + margin {
            false
        } else {
            h(mid) * h_lo > 0.0
        };
        if below {
            a = mid;
        } else {
            b = mid;
        }
    }
    let bracket = (a == lo || h(a) * h_lo > 0.0) && (b == hi || h(b) * h_lo <= 0.0);
    if bracket {
        0.5 * (a + b)
    } else {
        bisect(h, lo, hi, h_lo)
    }
}

/// How many times its uncertainty from a known root a midpoint must be to
/// take its side from the root.
const KNOWN_ROOT_MARGIN: f64 = 4.0;

/// A root of `h` in `[lo, hi]`, where `h(lo)` has the sign of `h_lo` and
/// `h(hi)` the other.
pub(super) fn bisect(h: &dyn Fn(f64) -> f64, mut lo: f64, mut hi: f64, h_lo: f64) -> f64 {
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
    fn a_scan_finds_every_root_of_a_trigonometric_quadratic() {
        // 4 roots: sin(2θ) = 0, shifted off the samples.
        let roots = scan_roots(&|t: f64| (2.0 * t).sin() + 1e-3, super::super::SCAN_SAMPLES);
        assert_eq!(roots.len(), 4, "{roots:?}");
    }
}
