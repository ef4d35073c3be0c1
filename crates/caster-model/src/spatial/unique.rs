//! A proof, before any mode is tried, that Coulomb's rate problem at rest
//! has at most one solution: when it holds, the first consistent mode is
//! the answer and the others need not be solved.
//!
//! ## Theory
//! With every wheel on the ground and at rest (every impact from rolling,
//! at its start), the rate problem is the frictional contact problem
//! `v = K r + b` over the wheels' impulse rates `r` (three per wheel) with
//! Coulomb's law in De Saxcé's form: per wheel, `r_k` in the cone
//! `C = {‖r_t‖ ≤ μ r_n}`, the modified velocity `v̂_k = v_k + μ ‖v_t,k‖ n`
//! in its dual `C* = {μ ‖v̂_t‖ ≤ v̂_n}`, and `⟨r_k, v̂_k⟩ = 0`. Its
//! solutions are exactly the modes' consistent rates of [`super::rates`]:
//! sticking (`v_k = 0`, `r_k ∈ C`), slipping along a ray (`r_t = −μ r_n ŝ`,
//! `v_t = α ŝ`, `α ≥ 0`, `v_n = 0`) and lifted (`r_k = 0`, `v_n ≥ 0`).
//!
//! For two solutions `r¹`, `r²`, per wheel `⟨v̂¹ − v̂², r¹ − r²⟩ =
//! −⟨v̂¹, r²⟩ − ⟨v̂², r¹⟩ ≤ 0` (each term a cone against its dual), so with
//! `x = r¹ − r²` and any positive weights `d_k`
//!
//! `Σ_k d_k ⟨(K x)_k, x_k⟩ ≤ μ Σ_k d_k ‖(K x)_t,k‖ |x_n,k|`,
//!
//! since `|‖v¹_t‖ − ‖v²_t‖| ≤ ‖v¹_t − v²_t‖`. By `2ab ≤ ε a² + b²/ε` the
//! right side is at most `xᵀ B x` with `B = (μ/2) Σ_k d_k (ε T_kᵀ T_k +
//! E_kᵀ E_k / ε)` (`T_k` wheel `k`'s tangential rows of `K`, `E_k` its
//! normal's selector). If `sym(D K) − B` is positive definite for some
//! `ε > 0`, only `x = 0` satisfies the inequality: the solution is unique.
//! [`unique_at_rest`] tries a few `ε` by Cholesky's factorization, with a
//! margin for rounding ([`UNIQUENESS_MARGIN`]); unit weights `d_k` (a
//! search over the weights and one `ε` per wheel raised the largest
//! certified `μ` of 500 survey impacts from 0.56 to 0.58 on average: not
//! worth its cost).
//!
//! ## Reach
//! The bound is the monotonicity of the cone pairs, so it certifies small
//! `μ` only: over the 3000 impacts of the survey
//! (`examples/coulomb_survey.rs`) the largest `μ` the bound can certify is
//! 0.50 to 0.59, and with the margin it certifies 737 of them (24.6 %). Above it the full
//! search runs, as before; no impact of the survey was found to have two
//! solutions.

use nalgebra::{DVector, SMatrix};

use super::rates::{Mode, Problem, WALL};
use crate::kinematics::CHAINS;

/// The certificate holds only if `sym(K) − B(ε)` stays positive definite
/// after this fraction of `K`'s largest entry is taken off its diagonal.
/// The search accepts rates that meet each condition to
/// [`super::rates::RATE_TOLERANCE`] (1e-10); with the quadratic form that
/// far inside, a second set of rates it would accept lies within about
/// 1e-10 / 1e-2 of the solution, the size of
/// [`super::rates::SAME_RATE_TOLERANCE`] within which the search counts two
/// rates as one. Over the survey's 3000 impacts it certifies 737 (1e-6:
/// 780, 1e-3: 779).
pub const UNIQUENESS_MARGIN: f64 = 1e-2;

/// The `ε` of the certificate, times `1/‖K‖`, tried in this order: the
/// best over a fine grid (10^(−6…6) in tenths of a decade) was 6.3 or 7.9
/// for the survey's impacts that a coarser grid missed; a grid of half
/// decades from 0.001 to 1000 certified 454 of its 3000 impacts, this one
/// 780 (at a margin of 1e-6).
const EPSILON_SCALES: [f64; 16] = [
    6.31, 7.94, 5.01, 10.0, 3.98, 12.6, 3.16, 15.8, 2.51, 20.0, 1.58, 1.0, 31.6, 0.5, 0.1, 100.0,
];

/// The wheels' rows of the contact matrix.
const WHEEL_ROWS: usize = 3 * CHAINS;

type Wheels = SMatrix<f64, WHEEL_ROWS, WHEEL_ROWS>;

/// Whether the rate problem at `c` provably has at most one solution: a
/// free root with every wheel on the ground and at rest, and the
/// certificate of the module's theory holding at one of the `ε` tried.
pub(super) fn unique_at_rest(problem: &Problem, c: &DVector<f64>) -> bool {
    if problem.held || problem.mu == 0.0 {
        return false;
    }
    let at_rest =
        (0..CHAINS).all(|i| problem.on_ground(c, i) && problem.sliding_direction(c, i).is_none());
    if !at_rest {
        return false;
    }
    let k = Wheels::from_fn(|a, b| problem.k[(WALL + 1 + a, WALL + 1 + b)]);
    let scale = k.amax();
    let sym = (k + k.transpose()) * 0.5 - Wheels::identity() * (UNIQUENESS_MARGIN * scale);
    let (tangential, normal) = bound_parts(&k);
    let norm = k.norm();
    EPSILON_SCALES.iter().any(|s| {
        let eps = s / norm;
        let bound = (tangential * eps + normal / eps) * (0.5 * problem.mu);
        (sym - bound).cholesky().is_some()
    })
}

/// `Σ_k T_kᵀ T_k` (each wheel's tangential rows of `K`) and
/// `Σ_k E_kᵀ E_k` (the normals' selector), in wheel rows.
fn bound_parts(k: &Wheels) -> (Wheels, Wheels) {
    let mut tangential = Wheels::zeros();
    let mut normal = Wheels::zeros();
    for i in 0..CHAINS {
        for r in [3 * i, 3 * i + 1] {
            let row = k.row(r);
            tangential += row.transpose() * row;
        }
        normal[(3 * i + 2, 3 * i + 2)] = 1.0;
    }
    (tangential, normal)
}

/// Every mode of three wheels on the ground and at rest, the cheapest to
/// solve first: by how many wheels start to slip (none: one linear solve;
/// one: a scan; two: closed loops; three: the torus grid).
pub(super) fn modes_cheapest_first() -> Vec<[Mode; CHAINS]> {
    let mut modes: Vec<[Mode; CHAINS]> = (0..27usize)
        .map(|code| {
            std::array::from_fn(|i| {
                [Mode::Stick, Mode::Slip, Mode::Lift][code / 3usize.pow(i as u32) % 3]
            })
        })
        .collect();
    modes.sort_by_key(|m| m.iter().filter(|w| **w == Mode::Slip).count());
    modes
}

#[cfg(test)]
mod tests {
    use nalgebra::DMatrix;

    use super::super::onset::stream;
    use super::super::rates::SAME_RATE_TOLERANCE;
    use super::super::testing::{Stream, approaching, random_problem};
    use super::*;

    /// The theorem on contact matrices of no robot (`K = AAᵀ`, `A` random,
    /// μ from 0.05 to 3): every problem certified has exactly one solution
    /// by the full search, and none of those the full search finds two or
    /// more solutions of is certified. Both kinds occur.
    #[test]
    fn a_certified_problem_has_one_solution_and_a_non_unique_one_is_never_certified() {
        let mut next = stream(5);
        let (mut certified, mut several) = (0, 0);
        for _ in 0..300 {
            let a = DMatrix::<f64>::from_fn(10, 10, |_, _| next());
            let mu = 0.05 + 2.95 * next().abs();
            let problem = Problem {
                k: &a * a.transpose(),
                rows: 10,
                mu,
                held: false,
                v_zero: 1e-12,
            };
            let c = approaching(&problem);
            let all = problem.every_consistent_mode(&c);
            if unique_at_rest(&problem, &c) {
                certified += 1;
                assert_eq!(
                    all.len(),
                    1,
                    "certified at μ {mu}, yet {} solutions",
                    all.len()
                );
            }
            several += usize::from(all.len() > 1);
        }
        assert!(
            certified > 0 && several > 0,
            "{certified} certified, {several} non-unique"
        );
    }

    /// On the robot, where the certificate holds, the modes tried cheapest
    /// first give the full search's one solution: the same mode, the same
    /// rates (to the tolerance that makes two modes one). It holds for
    /// most configurations at μ ≤ 0.45 and for none at μ = 2.
    #[test]
    fn certified_impacts_take_the_full_searchs_mode() {
        let mut rng = Stream(43);
        let mut certified = 0;
        for _ in 0..40 {
            let (mut problem, phi, _) = random_problem(&mut rng, 0.05, 0.05);
            problem.mu = 0.05 + 0.4 * rng.next();
            let c = approaching(&problem);
            if unique_at_rest(&problem, &c) {
                certified += 1;
                let (short, all) = (
                    problem.consistent_modes(&c),
                    problem.every_consistent_mode(&c),
                );
                assert_eq!(all.len(), 1, "φ {phi:?}");
                assert_eq!(short.len(), 1, "φ {phi:?}");
                assert_eq!(short[0].name(), all[0].name(), "φ {phi:?}");
                assert!((&short[0].dp - &all[0].dp).amax() < SAME_RATE_TOLERANCE);
            }
            problem.mu = 2.0;
            assert!(
                !unique_at_rest(&problem, &c),
                "certified at μ = 2, φ {phi:?}"
            );
        }
        assert!(certified > 30, "only {certified} of 40 certified");
    }
}
