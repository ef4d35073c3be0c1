//! The wall's compression under the convex relaxation of Coulomb's law
//! (Anitescu's cone complementarity), the contact law MuJoCo solves in its
//! hard limit (`docs/upstream/mujoco-separating-contact-friction.md`).
//!
//! Coulomb's law with Signorini's condition lets a wheel that leaves the
//! ground go with no impulse, and lets a wheel on the ground slide with
//! its friction on the cone's edge. The relaxation replaces both by one
//! convex condition on each wheel's contact velocity `v = (v_x, v_y, v_z)`
//! after the impact and its impulse `p`:
//!
//! `p ∈ K = {p_z ≥ |p_xy| / μ}`, `v ∈ K* = {v_z ≥ μ |v_xy|}`, `pᵀv = 0`,
//!
//! so a wheel is free only if it leaves the ground faster than `μ` times its
//! sliding speed, and a wheel that slides must leave the ground at exactly
//! `μ` times its sliding speed. With the wall's plastic contact
//! (`Λ ≥ 0`, `w ν⁺ ≥ 0`, `Λ w ν⁺ = 0`) the impulses are the minimizer of the
//! dual problem `½ λᵀ A λ + λᵀ b` over those cones, `A = G M⁻¹ Gᵀ` and
//! `b = G ν⁻` for the rows `G` (wall, then each wheel's `x, y, z`), and
//! `ν⁺ = ν⁻ + M⁻¹ Gᵀ λ`: the post-impact velocity is the one nearest to
//! `ν⁻` in kinetic energy whose contact velocities lie in the dual cones.
//! It is solved here by accelerated projected gradient (FISTA with
//! restarts) to a fixed-point residual of [`RELAXED_RESIDUAL_TOLERANCE`].
//! With μ = 0 the cones are half-lines and it is the frictionless rigid
//! impact.

use nalgebra::{SMatrix, SVector, Vector2, Vector3};

use super::{CHAINS, SpatialError, SpatialModel, SpatialWallContact, Velocity, prepare_rolling};

/// Constraint rows: the wall, then each wheel's `x, y, z`.
const ROWS: usize = 1 + 3 * CHAINS;
type Impulses = SVector<f64, ROWS>;

/// The projected-gradient fixed-point residual `‖λ − Π(λ − ∇/L)‖` at which
/// the solve stops, relative to the approach's impulse scale `|v_n| / A₁₁`
/// (the wall's impulse with nothing else in contact). The problem is
/// convex and 10-dimensional; 1e-12 is far enough above the gradient's
/// round-off (1e-16 of its terms) to be reached in every scene, and the
/// tests' cone and complementarity checks (1e-8) hold at it.
pub const RELAXED_RESIDUAL_TOLERANCE: f64 = 1e-12;

/// The most iterations the solve may take before it reports failure.
pub const RELAXED_MAX_ITERATIONS: usize = 2_000_000;

/// A contact velocity below this fraction of the approach speed counts as
/// zero when a wheel's fate is named: the solve leaves velocities of order
/// `RELAXED_RESIDUAL_TOLERANCE` times the approach speed.
pub const RELAXED_FATE_TOLERANCE: f64 = 1e-9;

/// One wheel's part in the relaxed compression.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RelaxedWheel {
    /// Its ground impulse, body frame `(x, y, z)` (N·s), in the cone `K`.
    pub impulse_n_s: Vector3<f64>,
    /// Its contact velocity after the compression, body frame (m/s), in `K*`.
    pub contact_velocity_after_m_per_s: Vector3<f64>,
}

/// What the relaxed law makes of a wheel.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RelaxedFate {
    /// No impulse: it leaves the ground faster than μ times its sliding speed.
    Free,
    /// Impulse, and its contact velocity is zero.
    Rolling,
    /// Impulse while it leaves the ground, at `v_z = μ |v_xy|`: what
    /// Coulomb's law would let go.
    GlidingOff,
    /// Impulse while it slides on the ground (`v_z = 0`, as only μ = 0 allows).
    Sliding,
}

impl RelaxedFate {
    /// One letter: `F`, `R`, `G` or `S`.
    #[must_use]
    pub fn letter(self) -> char {
        match self {
            Self::Free => 'F',
            Self::Rolling => 'R',
            Self::GlidingOff => 'G',
            Self::Sliding => 'S',
        }
    }
}

impl RelaxedWheel {
    /// The wheel's fate, velocities compared with `speed_m_per_s` (the
    /// approach's normal speed).
    #[must_use]
    pub fn fate(&self, speed_m_per_s: f64) -> RelaxedFate {
        let v = self.contact_velocity_after_m_per_s;
        let zero = RELAXED_FATE_TOLERANCE * speed_m_per_s.abs();
        if self.impulse_n_s == Vector3::zeros() {
            RelaxedFate::Free
        } else if v.norm() <= zero {
            RelaxedFate::Rolling
        } else if v.z > zero {
            RelaxedFate::GlidingOff
        } else {
            RelaxedFate::Sliding
        }
    }
}

/// The wall's compression under the relaxed law.
#[derive(Debug, Clone, PartialEq)]
pub struct RelaxedCompression {
    /// The friction coefficient μ.
    pub mu: f64,
    /// The wall's impulse at the end of compression (N·s).
    pub compression_impulse_n_s: f64,
    /// Each wheel's impulse and contact velocity after.
    pub wheels: [RelaxedWheel; CHAINS],
    /// The 12-velocity after the compression.
    pub velocity_after: Velocity,
    /// Normal velocity of the bumper's contact point before (m/s, < 0).
    pub normal_velocity_before_m_per_s: f64,
    /// Iterations the solve took.
    pub iterations: usize,
}

impl RelaxedCompression {
    /// Each wheel's fate as a letter ([`RelaxedFate::letter`]), e.g. `"RGG"`.
    #[must_use]
    pub fn fates(&self) -> String {
        self.wheels
            .iter()
            .map(|w| w.fate(self.normal_velocity_before_m_per_s).letter())
            .collect()
    }
}

/// The wall's compression with the relaxed law at friction `mu`, from the
/// rolling velocity `nu_before` (free root).
///
/// # Errors
/// As [`super::impact`] for bad input, a robot not approaching or not
/// rolling; [`SpatialError::NotConverged`] if the solve does not reach its
/// tolerance within [`RELAXED_MAX_ITERATIONS`].
pub fn compression(
    model: &SpatialModel,
    nu_before: &Velocity,
    contact: &SpatialWallContact,
    mu: f64,
) -> Result<RelaxedCompression, SpatialError> {
    let (wall, v_n) = prepare_rolling(model, nu_before, contact)?;
    let mut g = SMatrix::<f64, ROWS, 12>::zeros();
    g.set_row(0, &wall);
    for i in 0..CHAINS {
        g.fixed_view_mut::<3, 12>(1 + 3 * i, 0)
            .copy_from(&model.wheel_contact_jacobian(i));
    }
    let minv_gt = SMatrix::<f64, 12, ROWS>::from_columns(
        &(0..ROWS)
            .map(|k| model.solve(&g.row(k).transpose()))
            .collect::<Vec<_>>(),
    );
    let a = g * minv_gt;
    let b = g * nu_before;
    let scale = v_n.abs() / a[(0, 0)];
    let (lambda, iterations) = solve_dual(&a, &b, mu, scale, RELAXED_MAX_ITERATIONS)?;
    let velocity_after = nu_before + minv_gt * lambda;
    let v = g * velocity_after;
    let wheels = std::array::from_fn(|i| RelaxedWheel {
        impulse_n_s: lambda.fixed_rows::<3>(1 + 3 * i).into(),
        contact_velocity_after_m_per_s: v.fixed_rows::<3>(1 + 3 * i).into(),
    });
    Ok(RelaxedCompression {
        mu,
        compression_impulse_n_s: lambda[0],
        wheels,
        velocity_after,
        normal_velocity_before_m_per_s: v_n,
        iterations,
    })
}

/// FISTA with gradient restarts on `½ λᵀAλ + λᵀb` over the product cone,
/// at most `max_iterations` steps.
fn solve_dual(
    a: &SMatrix<f64, ROWS, ROWS>,
    b: &Impulses,
    mu: f64,
    scale: f64,
    max_iterations: usize,
) -> Result<(Impulses, usize), SpatialError> {
    let step = 1.0 / a.symmetric_eigenvalues().max();
    let mut x = Impulses::zeros();
    let mut y = x;
    let mut t = 1.0_f64;
    for k in 1..=max_iterations {
        let next = project(&(y - (a * y + b) * step), mu);
        if (next - project(&(next - (a * next + b) * step), mu)).amax()
            <= RELAXED_RESIDUAL_TOLERANCE * scale
        {
            return Ok((next, k));
        }
        let t_next = 0.5 * (1.0 + (1.0 + 4.0 * t * t).sqrt());
        // Restart when the step goes against the gradient (O'Donoghue–Candès).
        if (a * y + b).dot(&(next - x)) > 0.0 {
            t = 1.0;
            y = next;
        } else {
            y = next + (next - x) * ((t - 1.0) / t_next);
            t = t_next;
        }
        x = next;
    }
    Err(SpatialError::NotConverged {
        what: "the relaxed law's cone solve",
        tolerance: RELAXED_RESIDUAL_TOLERANCE,
        iterations: max_iterations,
    })
}

/// Project onto `R₊ × K × K × K`.
fn project(lambda: &Impulses, mu: f64) -> Impulses {
    let mut out = *lambda;
    out[0] = out[0].max(0.0);
    for i in 0..CHAINS {
        let k = 1 + 3 * i;
        let p = project_cone(Vector2::new(out[k], out[k + 1]), out[k + 2], mu);
        out.fixed_rows_mut::<3>(k).copy_from(&p);
    }
    out
}

/// Euclidean projection of `(t, n)` onto the cone `|t| ≤ μ n`.
fn project_cone(t: Vector2<f64>, n: f64, mu: f64) -> Vector3<f64> {
    let s = t.norm();
    if s <= mu * n {
        return Vector3::new(t.x, t.y, n);
    }
    if mu * s <= -n {
        return Vector3::zeros();
    }
    let n_on = (n + mu * s) / (1.0 + mu * mu);
    let t_on = if s > 0.0 { t * (mu * n_on / s) } else { t };
    Vector3::new(t_on.x, t_on.y, n_on)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A solve cut short says so with a typed error, and the same problem
    /// with the real budget converges: a coupled positive-definite `A`
    /// (`I + CCᵀ/ROWS`) and an approaching wall, which no single projected
    /// step solves.
    #[test]
    fn a_solve_cut_short_reports_that_it_did_not_converge() {
        let c = SMatrix::<f64, ROWS, ROWS>::from_fn(|i, j| ((i * 7 + j * 3) % 5) as f64 - 2.0);
        let a = SMatrix::<f64, ROWS, ROWS>::identity() + c * c.transpose() / ROWS as f64;
        let mut b = Impulses::zeros();
        b[0] = -1.0;
        let cut = solve_dual(&a, &b, 0.5, 1.0, 1);
        assert!(
            matches!(cut, Err(SpatialError::NotConverged { iterations: 1, .. })),
            "{cut:?}"
        );
        let (lambda, k) = solve_dual(&a, &b, 0.5, 1.0, RELAXED_MAX_ITERATIONS).unwrap();
        assert!(k > 1 && lambda[0] > 0.0, "{k} {lambda}");
    }

    #[test]
    fn the_cone_projection_is_idempotent_and_lands_on_the_cone() {
        for (t, n, mu) in [
            (Vector2::new(3.0, -4.0), 1.0, 0.5),
            (Vector2::new(0.1, 0.0), 1.0, 0.5),
            (Vector2::new(1.0, 1.0), -5.0, 0.5),
            (Vector2::new(2.0, 0.0), 0.3, 0.0),
            (Vector2::new(2.0, 0.0), 0.0, 1000.0),
        ] {
            let p = project_cone(t, n, mu);
            let again = project_cone(p.xy(), p.z, mu);
            assert!((p - again).amax() < 1e-15, "{p} {again}");
            assert!(p.xy().norm() <= mu * p.z + 1e-15, "{p} outside the cone");
            // The residual is in the polar cone: orthogonal to the projection.
            let r = Vector3::new(t.x, t.y, n) - p;
            assert!(r.dot(&p).abs() < 1e-12, "{r} not orthogonal to {p}");
        }
    }
}
