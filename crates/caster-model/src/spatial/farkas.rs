//! A proof, before a mode's onset is solved, that it has none: Farkas'
//! alternative for its wheels' friction cones. Most modes in which wheels
//! start to slip are excluded this way, by one small factorization and a
//! few products per point of a small grid instead of their scans
//! (`docs/performance.md` has what it saves).
//!
//! ## Theory
//! In a mode at rest (no wheel sliding), with `a` the wall's column of `K`
//! and `p` the wheels' impulse rates, a consistent onset has, for every
//! wheel on the ground:
//! * starting to slip (`F`): `p_k` on its friction cone, so in the cone
//!   `C = {‖p_t‖ ≤ μ p_n}`, and its normal row `(a + K p)_n,k = 0`;
//! * sticking (`S`): `p_k ∈ C` and its three rows `(a + K p)_k = 0`;
//! * lifted (`L`): `p_k = 0` and `(a + K p)_n,k = s_k ≥ 0`.
//!
//! Relaxing the slipping wheels to the whole cone, that is a conic system
//! `A z = −a_R` over `z = (p_F, p_S, s_L)` in `C^F × C^S × R₊^L`, with `R`
//! those rows. By Farkas' alternative it has no solution if some `y` over
//! `R` has `a_R · y > 0`, `(K_{·R} y)_k ∈ C* = {μ ‖w_t‖ ≤ w_n}` for every
//! wheel of `F` and `S`, and `y_L ≤ 0`: for any solution
//! `0 ≤ Σ ⟨w_k, p_k⟩ − y_L · s_L = yᵀ A z = −a_R · y < 0`.
//!
//! The certificates searched are those whose `w` lies on the axis of `C*`
//! for the sticking wheels (`w_k = λ_k e_n`) with `w_n,k = λ_k` for the
//! slipping ones and `y_L = −λ_L`: `λ ≥ 0` on the simplex, one weight per
//! wheel on the ground, and `y` is linear in `λ` through the principal
//! block of `K` on `R \ L` (positive definite). A grid of
//! [`SIMPLEX_DIVISIONS`] on the simplex is checked, each point a few
//! products. With `λ_S = λ_L = 0` this is the normal rows of the
//! slipping wheels with the others eliminated.
//!
//! A certificate found is a proof, with a margin for rounding
//! ([`CERTIFICATE_MARGIN`]); one not found proves nothing, and the mode is
//! solved as before.

use nalgebra::{DMatrix, DVector, Vector2};

use super::rates::{Mode, Problem, WALL, nz, tx, ty};
use crate::kinematics::CHAINS;

/// Divisions of each side of the simplex of certificate weights (153
/// points for three wheels). Of the modes the 1000 first impacts of the
/// survey (`examples/coulomb_survey.rs`) try, 16 excludes 82.0 % of those
/// with one wheel starting to slip, 84.5 % with two and all with three; 4
/// gives 79.3 %, 82.0 % and all, 64 gives 82.5 %, 85.0 % and all.
pub const SIMPLEX_DIVISIONS: usize = 16;

/// A certificate must hold by this fraction of its terms' size: the
/// wall's side `a_R · y` and each cone condition `w_n − μ ‖w_t‖`. Far above
/// rounding (1e-15) and the modes' own tolerance
/// ([`super::rates::RATE_TOLERANCE`], 1e-10), so that no mode a solve would
/// accept is excluded.
pub const CERTIFICATE_MARGIN: f64 = 1e-6;

/// One weight's part of a certificate: its `a_R · y` and the tangential
/// `w_t` of each slipping wheel.
struct Part {
    wall: f64,
    tangential: [Vector2<f64>; CHAINS],
}

/// Whether `modes` at `c` provably has no consistent onset: every wheel at
/// rest or in the air, at least one starting to slip, and a certificate
/// of the module's theory found.
pub(super) fn onset_excluded(problem: &Problem, c: &DVector<f64>, modes: &[Mode; CHAINS]) -> bool {
    if problem.held || !modes.contains(&Mode::Slip) {
        return false;
    }
    let grounded: [bool; CHAINS] = std::array::from_fn(|i| problem.on_ground(c, i));
    let at_rest = (0..CHAINS).all(|i| !grounded[i] || problem.sliding_direction(c, i).is_none());
    if !at_rest {
        return false;
    }
    let wheels: Vec<usize> = (0..CHAINS).filter(|i| grounded[*i]).collect();
    parts(problem, modes, &wheels)
        .is_some_and(|parts| certified(problem.mu, modes, &wheels, &parts))
}

/// The rows `R \ L` of the system: each slipping wheel's normal, each
/// sticking wheel's three.
fn held_rows(modes: &[Mode; CHAINS], wheels: &[usize]) -> Vec<usize> {
    wheels
        .iter()
        .flat_map(|&i| match modes[i] {
            Mode::Slip => vec![nz(i)],
            Mode::Stick => vec![tx(i), ty(i), nz(i)],
            Mode::Lift => vec![],
        })
        .collect()
}

/// `y` for each wheel's unit weight, as its [`Part`]; `None` if the block
/// of `K` is singular.
fn parts(problem: &Problem, modes: &[Mode; CHAINS], wheels: &[usize]) -> Option<Vec<Part>> {
    let k = &problem.k;
    let rows = held_rows(modes, wheels);
    let block = DMatrix::from_fn(rows.len(), rows.len(), |a, b| k[(rows[a], rows[b])]);
    let chol = block.cholesky()?;
    let parts = wheels
        .iter()
        .map(|&j| {
            // y over R \ L from the prescribed w (or, for a lifted wheel,
            // from y_L = −1), and y's entry on the lifted row.
            let (rhs, lifted) = if modes[j] == Mode::Lift {
                (
                    DVector::from_fn(rows.len(), |a, _| k[(rows[a], nz(j))]),
                    Some(nz(j)),
                )
            } else {
                (
                    DVector::from_fn(rows.len(), |a, _| f64::from(rows[a] == nz(j))),
                    None,
                )
            };
            let y = chol.solve(&rhs);
            let row_dot = |r: usize| -> f64 {
                let held: f64 = rows.iter().zip(y.iter()).map(|(&q, v)| k[(r, q)] * v).sum();
                held - lifted.map_or(0.0, |l| k[(r, l)])
            };
            Part {
                wall: row_dot(WALL),
                tangential: std::array::from_fn(|i| Vector2::new(row_dot(tx(i)), row_dot(ty(i)))),
            }
        })
        .collect();
    Some(parts)
}

/// Whether some weight on the simplex grid makes a certificate.
fn certified(mu: f64, modes: &[Mode; CHAINS], wheels: &[usize], parts: &[Part]) -> bool {
    let n = SIMPLEX_DIVISIONS;
    let holds = |lambda: &[f64]| {
        let wall: f64 = parts.iter().zip(lambda).map(|(p, l)| p.wall * l).sum();
        let wall_size: f64 = parts
            .iter()
            .zip(lambda)
            .map(|(p, l)| p.wall.abs() * l)
            .sum();
        let largest = lambda.iter().fold(0.0f64, |m, l| m.max(*l));
        wall > CERTIFICATE_MARGIN * wall_size
            && wheels.iter().enumerate().all(|(slot, &i)| {
                modes[i] != Mode::Slip || {
                    let t: Vector2<f64> = parts
                        .iter()
                        .zip(lambda)
                        .map(|(p, l)| p.tangential[i] * *l)
                        .sum();
                    lambda[slot] - mu * t.norm() > CERTIFICATE_MARGIN * largest
                }
            })
    };
    match wheels.len() {
        1 => holds(&[1.0]),
        2 => (0..=n).any(|i| holds(&[i as f64, (n - i) as f64])),
        3 => (0..=n).any(|i| (0..=n - i).any(|j| holds(&[i as f64, j as f64, (n - i - j) as f64]))),
        _ => false,
    }
}

#[cfg(test)]
mod tests {
    use nalgebra::DMatrix;

    use super::super::onset::stream;
    use super::super::testing::{Stream, approaching, random_problem};
    use super::super::unique::modes_cheapest_first;
    use super::*;

    /// Over every mode with a wheel starting to slip of `problem`, how many
    /// a certificate excludes and how many have two or more slipping
    /// wheels; panics if an excluded mode has a consistent onset by the
    /// unpruned solve.
    fn excluded_modes(problem: &Problem) -> (usize, usize) {
        let c = approaching(problem);
        let (mut excluded, mut several) = (0, 0);
        for modes in modes_cheapest_first() {
            let slipping = modes.iter().filter(|m| **m == Mode::Slip).count();
            several += usize::from(slipping >= 2);
            if onset_excluded(problem, &c, &modes) {
                excluded += usize::from(slipping >= 2);
                let solved = problem.mode_rates_scanned(&c, &modes, 1);
                assert!(
                    solved.is_empty(),
                    "{modes:?} excluded, yet consistent at μ {}",
                    problem.mu
                );
            }
        }
        (excluded, several)
    }

    /// No mode the certificate excludes has a consistent onset, on the
    /// robot (μ from 0.05 to 2.05) and on contact matrices of no robot
    /// (`K = AAᵀ`, μ up to 3, where two or more solutions occur); and it
    /// excludes most modes of two and three slipping wheels.
    #[test]
    fn an_excluded_mode_has_no_onset() {
        let mut rng = Stream(7);
        let (mut excluded, mut several) = (0, 0);
        for _ in 0..30 {
            let (problem, _, _) = random_problem(&mut rng, 0.05, 0.05);
            let (e, s) = excluded_modes(&problem);
            (excluded, several) = (excluded + e, several + s);
        }
        assert!(
            2 * excluded > several,
            "{excluded} of {several} excluded on the robot"
        );
        let mut next = stream(3);
        for _ in 0..30 {
            let a = DMatrix::<f64>::from_fn(10, 10, |_, _| next());
            let problem = Problem {
                k: &a * a.transpose(),
                rows: 10,
                mu: 0.05 + 2.95 * next().abs(),
                held: false,
                v_zero: 1e-12,
            };
            excluded_modes(&problem);
        }
    }
}
