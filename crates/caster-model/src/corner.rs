//! The plastic impact of the bumper against two walls at once (a corner),
//! the root held level: the exact model's operational inertia `[I_uu]`
//! (Eq. 45, wheel dynamics included) and two unilateral frictionless wall
//! contacts (Eq. 61 twice). With `W = [w₁ w₂]` the contacts' wrench
//! directions and `u` the twist before, the impulses `Λ` solve the linear
//! complementarity problem
//!
//! `u⁺ = u + [I_uu]⁻¹ W Λ`, `0 ≤ Λ ⟂ Wᵀu⁺ ≥ 0`,
//!
//! whose matrix `D = Wᵀ[I_uu]⁻¹W` is positive definite for two independent
//! contacts, so its solution is unique: found here by its active sets. With
//! restitution a corner impact has no single answer (Newton's and Poisson's
//! laws differ, and the outcome depends on which contact comes first: the
//! set-valued limit of simultaneous impacts); without, it has this one.

use nalgebra::{Matrix2, Matrix3, Vector2, Vector3};

use crate::error::ModelError;
use crate::impulse::WallContact;

/// The plastic corner impact.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CornerImpulse {
    /// Each wall's impulse (N·s, ≥ 0), in the order of the contacts given.
    pub impulses_n_s: [f64; 2],
    /// The twist after, body frame.
    pub twist_after: [f64; 3],
    /// Each contact's normal velocity before (m/s, negative approaching).
    pub normal_velocities_before_m_per_s: [f64; 2],
}

/// The plastic impact against `contacts` at once, from `twist_in_body`,
/// with the operational inertia `inertia` (their restitution is ignored:
/// this is the impact without bounce).
///
/// # Errors
/// A contact that is not a contact ([`WallContact::validate`]), neither
/// approaching ([`ModelError::NotApproaching`]), or a singular inertia or
/// pair of contacts.
pub fn plastic_corner(
    inertia: &Matrix3<f64>,
    twist_in_body: &Vector3<f64>,
    contacts: [&WallContact; 2],
) -> Result<CornerImpulse, ModelError> {
    for c in contacts {
        c.validate()?;
    }
    let w = contacts.map(WallContact::wrench_direction);
    let b = Vector2::new(w[0].dot(twist_in_body), w[1].dot(twist_in_body));
    if !(b[0] < 0.0 || b[1] < 0.0) {
        return Err(ModelError::NotApproaching {
            normal_velocity_m_per_s: b[0].min(b[1]),
        });
    }
    let cholesky = inertia.cholesky().ok_or(ModelError::Singular {
        what: "the operational inertia [I_uu] of Eq. (59)",
        condition: f64::INFINITY,
        limit: crate::error::SINGULAR_CONDITION_LIMIT,
    })?;
    let i_inv_w = w.map(|wk| cholesky.solve(&wk));
    let d = Matrix2::new(
        w[0].dot(&i_inv_w[0]),
        w[0].dot(&i_inv_w[1]),
        w[1].dot(&i_inv_w[0]),
        w[1].dot(&i_inv_w[1]),
    );
    let lambda = active_set(&d, &b).ok_or(ModelError::Singular {
        what: "the corner's contact matrix Wᵀ[I_uu]⁻¹W",
        condition: f64::INFINITY,
        limit: crate::error::SINGULAR_CONDITION_LIMIT,
    })?;
    let after = twist_in_body + i_inv_w[0] * lambda[0] + i_inv_w[1] * lambda[1];
    Ok(CornerImpulse {
        impulses_n_s: [lambda[0], lambda[1]],
        twist_after: after.into(),
        normal_velocities_before_m_per_s: [b[0], b[1]],
    })
}

/// The solution of `0 ≤ Λ ⟂ DΛ + b ≥ 0` among the four active sets: both
/// contacts, either alone, none. `None` if `D` is singular where it must
/// be inverted.
fn active_set(d: &Matrix2<f64>, b: &Vector2<f64>) -> Option<Vector2<f64>> {
    // Rounding: a post velocity this far below zero (relative to the
    // approach) still counts as not approaching.
    let slack = 1e-12 * b.amax();
    if let Some(both) = d.try_inverse().map(|inv| -(inv * b))
        && both.iter().all(|&l| l >= 0.0)
    {
        return Some(both);
    }
    for k in 0..2 {
        let o = 1 - k;
        if d[(k, k)] <= 0.0 {
            return None;
        }
        let lk = (-b[k] / d[(k, k)]).max(0.0);
        if lk > 0.0 && b[o] + d[(o, k)] * lk >= -slack {
            let mut l = Vector2::zeros();
            l[k] = lk;
            return Some(l);
        }
    }
    (b.iter().all(|&v| v >= 0.0)).then(Vector2::zeros)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::RobotParams;
    use crate::impulse::impulse_for_inertia;
    use crate::operational::{WheelDynamics, operational_inertia};

    fn contact(normal: [f64; 2], point: [f64; 2]) -> WallContact {
        WallContact {
            contact_in_body: Vector2::from(point),
            normal_in_body: Vector2::from(normal).normalize(),
            restitution: 0.0,
        }
    }

    fn inertia(phi_deg: [f64; 3]) -> Matrix3<f64> {
        let phi = phi_deg.map(f64::to_radians);
        operational_inertia(&RobotParams::default(), &phi, WheelDynamics::Included)
    }

    /// A corner whose second wall the robot moves away from is the single
    /// wall's plastic impact (Eq. 62 with e = 0), to rounding.
    #[test]
    fn a_wall_the_robot_moves_away_from_takes_nothing() {
        let m = inertia([45.0, 45.0, 45.0]);
        // Travelling forward and to the left, away from a wall on the right.
        let u = Vector3::new(1.0, 0.5, 0.0);
        let front = contact([-1.0, 0.0], [0.15, 0.0]);
        let right = contact([0.0, 1.0], [0.0, -0.15]);
        let corner = plastic_corner(&m, &u, [&front, &right]).unwrap();
        let single = impulse_for_inertia(&m, &u, &front).unwrap();
        let after = Vector3::from(single.twist_after);
        assert!(
            right.wrench_direction().dot(&after) > 0.0,
            "still leaving it"
        );
        assert_eq!(corner.impulses_n_s[1], 0.0);
        assert!((corner.impulses_n_s[0] - single.impulse_n_s).abs() < 1e-12);
        for k in 0..3 {
            assert!((corner.twist_after[k] - single.twist_after[k]).abs() < 1e-12);
        }
    }

    /// Into a right-angled corner along its bisector: both walls take
    /// impulse, neither contact approaches after, and the answer is the one
    /// sequential plastic impacts converge to, wall after wall (projected
    /// Gauss–Seidel on the same problem, a second route to it).
    #[test]
    fn both_walls_stop_the_robot_as_sequential_impacts_converge_to() {
        let m = inertia([45.0, 45.0, 45.0]);
        let u = Vector3::new(1.0, 0.0, 0.0);
        let s = std::f64::consts::FRAC_1_SQRT_2;
        let a = contact([-s, -s], [0.15 * s, 0.15 * s]);
        let b = contact([-s, s], [0.15 * s, -0.15 * s]);
        let corner = plastic_corner(&m, &u, [&a, &b]).unwrap();
        assert!(corner.impulses_n_s.iter().all(|&l| l > 0.0), "{corner:?}");
        let after = Vector3::from(corner.twist_after);
        for c in [&a, &b] {
            assert!(c.wrench_direction().dot(&after).abs() < 1e-12);
        }
        let mut v = u;
        let mut total = [0.0; 2];
        for _ in 0..200 {
            for (k, c) in [&a, &b].iter().enumerate() {
                let w = c.wrench_direction();
                let vn = w.dot(&v);
                let i_inv_w = m.cholesky().unwrap().solve(&w);
                let dl = (-vn / w.dot(&i_inv_w)).max(-total[k]);
                total[k] += dl;
                v += i_inv_w * dl;
            }
        }
        for k in 0..2 {
            assert!(
                (total[k] - corner.impulses_n_s[k]).abs() < 1e-9 * corner.impulses_n_s[k],
                "{total:?} vs {corner:?}"
            );
        }
        let energy = |t: &Vector3<f64>| 0.5 * t.dot(&(m * t));
        assert!(energy(&after) < energy(&u));
    }
}
