//! Kinematics of the three caster chains (Section 2, Eqs. 1–21).
//!
//! ## Theory
//! Chain `i` is instantaneously a serial chain from the ground with joint
//! rates `φ̇_i = (η̇_i, θ̇_i, φ̇_i)`: `η` the wheel heading in the world, `θ` the
//! wheel spin, `φ` the steering angle between the link and the body `x` axis.
//! The platform twist at `C` in the body frame, `u = (v_x, v_y, ω)`, is
//! `u = [G_φ^u] φ̇_i` (Eqs. 10–12), and `φ̇_i = [G_u^φ] u` (Eqs. 13–15).
//! Every entry of these matrices is of the form `α + β sin φ + γ cos φ`, so a
//! derivative with respect to `φ` is the same formula evaluated with
//! `(sin, cos, 1) → (cos, −sin, 0)`; [`Trig`] carries that triple.
//!
//! Printed Eq. (14) has a sign error in its first row; the code implements the
//! true inverse (see `docs/errata.md`, E1) and keeps the printed form in
//! [`chain_jacobian_inverse_as_printed`] for the record.

use nalgebra::{Matrix3, Vector3};

use crate::error::{ModelError, SINGULAR_CONDITION_LIMIT};
use crate::params::RobotParams;

/// Number of caster chains.
pub const CHAINS: usize = 3;

/// The row of `φ̇_i = (η̇, θ̇, φ̇)` that chain `i` contributes to the paper's
/// actuator set `φ_a = (θ1, θ2, φ3)` (Eqs. 18, 20, 21).
pub const ACTUATOR_ROWS: [usize; CHAINS] = [1, 1, 2];

/// A 3×3×3 array of "planes": `planes[m]` is a 3×3 matrix, and the array acts
/// on a vector by `(xᵀ planes[m] x)_m`. Used for the Hessians (Eqs. 16, 17, 21)
/// and the inertia power arrays (Eqs. 46, 54).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tensor3 {
    /// One 3×3 plane per output component.
    pub planes: [Matrix3<f64>; 3],
}

impl Tensor3 {
    /// All zeros.
    #[must_use]
    pub fn zeros() -> Self {
        Self {
            planes: [Matrix3::zeros(); 3],
        }
    }

    /// `(xᵀ P_m x)_m`.
    #[must_use]
    pub fn quadratic(&self, x: &Vector3<f64>) -> Vector3<f64> {
        Vector3::from_fn(|m, _| x.dot(&(self.planes[m] * x)))
    }

    /// Element-wise sum.
    #[must_use]
    pub fn add(&self, other: &Self) -> Self {
        Self {
            planes: std::array::from_fn(|m| self.planes[m] + other.planes[m]),
        }
    }

    /// Largest absolute entry (for comparisons in tests).
    #[must_use]
    pub fn max_abs(&self) -> f64 {
        self.planes.iter().map(Matrix3::amax).fold(0.0, f64::max)
    }
}

/// `(sin φ, cos φ, k)`: with `k = 1` a trig-linear entry `α + β sin φ + γ cos φ`
/// evaluates to its value, with [`Trig::derivative`] to its `φ`-derivative.
#[derive(Debug, Clone, Copy)]
pub struct Trig {
    s: f64,
    c: f64,
    k: f64,
}

impl Trig {
    /// The value at `φ`.
    #[must_use]
    pub fn value(phi_rad: f64) -> Self {
        let (s, c) = phi_rad.sin_cos();
        Self { s, c, k: 1.0 }
    }

    /// The `∂/∂φ` at `φ`.
    #[must_use]
    pub fn derivative(phi_rad: f64) -> Self {
        let (s, c) = phi_rad.sin_cos();
        Self {
            s: c,
            c: -s,
            k: 0.0,
        }
    }

    /// `sin φ` (or its derivative).
    #[must_use]
    pub fn sin(&self) -> f64 {
        self.s
    }

    /// `cos φ` (or its derivative).
    #[must_use]
    pub fn cos(&self) -> f64 {
        self.c
    }

    /// `1` for a value, `0` for a derivative (multiplies constant terms).
    #[must_use]
    pub fn one(&self) -> f64 {
        self.k
    }
}

/// The vector `A_iC = C − A_i` in the body frame (Eqs. 4–6).
fn steering_axis_to_centre(params: &RobotParams, chain: usize) -> (f64, f64) {
    let [ax, ay] = params.steering_axis_in_body(chain);
    (-ax, -ay)
}

/// Chain Jacobian `[_iG_φ^u]`, `u = J φ̇_i` (Eqs. 10–12), as a trig-linear form.
#[must_use]
pub fn chain_jacobian_trig(params: &RobotParams, chain: usize, t: Trig) -> Matrix3<f64> {
    let (cx, cy) = steering_axis_to_centre(params, chain);
    let (d, r) = (params.d_m, params.r_m);
    let (s, c, k) = (t.s, t.c, t.k);
    Matrix3::new(
        -d * s - cy * k,
        r * c,
        -cy * k, //
        -d * c + cx * k,
        -r * s,
        cx * k, //
        k,
        0.0,
        k,
    )
}

/// Chain Jacobian `[_iG_φ^u]`: the platform twist `u` from the chain's joint
/// rates `(η̇, θ̇, φ̇)`, Eqs. (10)–(12).
#[must_use]
pub fn chain_jacobian(params: &RobotParams, chain: usize, phi_rad: f64) -> Matrix3<f64> {
    chain_jacobian_trig(params, chain, Trig::value(phi_rad))
}

/// Inverse chain Jacobian `[_iG_u^φ]` as a trig-linear form (Eqs. 13–15, with
/// Eq. 14 corrected: errata E1).
#[must_use]
pub fn chain_jacobian_inverse_trig(params: &RobotParams, chain: usize, t: Trig) -> Matrix3<f64> {
    let (cx, cy) = steering_axis_to_centre(params, chain);
    let (d, r) = (params.d_m, params.r_m);
    let (s, c, k) = (t.s, t.c, t.k);
    let inv_dr = 1.0 / (d * r);
    inv_dr
        * Matrix3::new(
            -r * s,
            -r * c,
            r * (c * cx - s * cy), //
            d * c,
            -d * s,
            d * (c * cy + s * cx), //
            r * s,
            r * c,
            d * r * k + r * (s * cy - c * cx),
        )
}

/// Inverse chain Jacobian `[_iG_u^φ]`: the chain's joint rates `(η̇, θ̇, φ̇)`
/// from the platform twist `u`, Eqs. (13)–(15). Never singular for `d, r > 0`.
///
/// Eq. (14) as printed has `+ (l/2) r cos φ2` in its first row where the true
/// inverse of Eq. (11) has `− (l/2) r cos φ2` (errata E1).
#[must_use]
pub fn chain_jacobian_inverse(params: &RobotParams, chain: usize, phi_rad: f64) -> Matrix3<f64> {
    chain_jacobian_inverse_trig(params, chain, Trig::value(phi_rad))
}

/// Eqs. (13)–(15) exactly as printed, Eq. (14)'s sign error included. Kept only
/// so that tests and `docs/errata.md` can show the difference (E1).
#[must_use]
pub fn chain_jacobian_inverse_as_printed(
    params: &RobotParams,
    chain: usize,
    phi_rad: f64,
) -> Matrix3<f64> {
    let mut g = chain_jacobian_inverse(params, chain, phi_rad);
    if chain == 1 {
        let (s, c) = phi_rad.sin_cos();
        let (d, r, l, a) = (params.d_m, params.r_m, params.l_m, params.a_m);
        // Printed: (l/2) r cos φ2 − a r sin φ2, over d r.
        g[(0, 2)] = (l / 2.0 * r * c - a * r * s) / (d * r);
    }
    g
}

/// `∂[_iG_u^φ]/∂φ_i`.
#[must_use]
pub fn chain_jacobian_inverse_dphi(
    params: &RobotParams,
    chain: usize,
    phi_rad: f64,
) -> Matrix3<f64> {
    chain_jacobian_inverse_trig(params, chain, Trig::derivative(phi_rad))
}

/// Second-order influence coefficients `[_iH_φφ^u]` (Eq. 16): plane `m` holds
/// `∂(G_φ^u)_{m j}/∂φ_k`. The Jacobian depends only on the steering angle (joint
/// index 2), so only column 2 of each plane is non-zero, and
/// `u̇ = [G_φ^u] φ̈ + φ̇ᵀ [H_φφ^u] φ̇`.
#[must_use]
pub fn chain_hessian(params: &RobotParams, chain: usize, phi_rad: f64) -> Tensor3 {
    let dj = chain_jacobian_trig(params, chain, Trig::derivative(phi_rad));
    let mut h = Tensor3::zeros();
    for m in 0..3 {
        for j in 0..3 {
            h.planes[m][(j, 2)] = dj[(m, j)];
        }
    }
    h
}

/// Inverse Hessian `[_iH_uu^φ] = −[G_u^φ]ᵀ([G_u^φ] ∘ [H_φφ^u])[G_u^φ]` (Eq. 17):
/// `φ̈_i = [G_u^φ] u̇ + uᵀ [H_uu^φ] u`.
#[must_use]
pub fn chain_inverse_hessian(params: &RobotParams, chain: usize, phi_rad: f64) -> Tensor3 {
    let g = chain_jacobian_inverse(params, chain, phi_rad);
    let h = chain_hessian(params, chain, phi_rad);
    // Generalized dot product: (G ∘ H)_p = Σ_m G_pm H_m.
    let gt = g.transpose();
    Tensor3 {
        planes: std::array::from_fn(|p| {
            let mixed = (0..3).fold(Matrix3::zeros(), |acc, m| acc + g[(p, m)] * h.planes[m]);
            -(gt * mixed * g)
        }),
    }
}

/// The joint rates `(η̇, θ̇, φ̇)` of each chain for a platform twist
/// (Eqs. 13–15). Index: chain.
#[must_use]
pub fn chain_rates(
    params: &RobotParams,
    phi_rad: &[f64; CHAINS],
    twist_in_body: &Vector3<f64>,
) -> [Vector3<f64>; CHAINS] {
    std::array::from_fn(|i| chain_jacobian_inverse(params, i, phi_rad[i]) * twist_in_body)
}

/// 2-norm condition number (largest over smallest singular value); infinite
/// for an exactly singular matrix.
#[must_use]
pub fn condition_number<const N: usize>(m: &nalgebra::SMatrix<f64, N, N>) -> f64 {
    let sv = nalgebra::DMatrix::from_column_slice(N, N, m.as_slice()).singular_values();
    let max = sv.max();
    let min = sv.min();
    if min > 0.0 { max / min } else { f64::INFINITY }
}

/// The actuator Jacobian `[G_u^a]` (Eqs. 18, 20): rows `θ̇1`, `θ̇2`, `φ̇3` of the
/// inverse chain Jacobians. Eq. (20) prints the row index `2` for all three
/// chains; the third must be row 3 (`φ3`), as Eq. (21) has it (errata E2).
#[must_use]
pub fn actuator_jacobian(params: &RobotParams, phi_rad: &[f64; CHAINS]) -> Matrix3<f64> {
    let mut ga = Matrix3::zeros();
    for i in 0..CHAINS {
        let g = chain_jacobian_inverse(params, i, phi_rad[i]);
        ga.set_row(i, &g.row(ACTUATOR_ROWS[i]));
    }
    ga
}

/// Condition number of the actuator Jacobian `[G_u^a]`. Infinite on the
/// actuator singularity. Never fails: for scans.
#[must_use]
pub fn actuator_condition(params: &RobotParams, phi_rad: &[f64; CHAINS]) -> f64 {
    condition_number(&actuator_jacobian(params, phi_rad))
}

/// The independent-joint Hessian `[H_uu^a]` (Eq. 21): planes of the chains'
/// inverse Hessians for `θ1`, `θ2`, `φ3`, so `φ̈_a = [G_u^a] u̇ + uᵀ[H_uu^a] u` (Eq. 19).
#[must_use]
pub fn actuator_hessian(params: &RobotParams, phi_rad: &[f64; CHAINS]) -> Tensor3 {
    Tensor3 {
        planes: std::array::from_fn(|i| {
            chain_inverse_hessian(params, i, phi_rad[i]).planes[ACTUATOR_ROWS[i]]
        }),
    }
}

/// Kinematics of the paper's actuator set at one configuration, checked for
/// the actuator singularity.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ActuatorKinematics {
    /// `[G_u^a]`: `φ̇_a = [G_u^a] u` (Eq. 18).
    pub jacobian: Matrix3<f64>,
    /// `[G_a^u] = [G_u^a]⁻¹`: `u = [G_a^u] φ̇_a` (the `[G_a^*]` of Eqs. 51–54).
    pub jacobian_inverse: Matrix3<f64>,
    /// `[H_uu^a]` (Eq. 21).
    pub hessian: Tensor3,
    /// Condition number of `[G_u^a]`.
    pub condition: f64,
}

/// The actuator kinematics `(θ1, θ2, φ3)` at a configuration.
///
/// # Errors
/// [`ModelError::Singular`] when `[G_u^a]` is singular here (condition number
/// above [`SINGULAR_CONDITION_LIMIT`]): these actuators cannot produce every
/// platform twist, and joint-space quantities do not exist.
pub fn actuator_kinematics(
    params: &RobotParams,
    phi_rad: &[f64; CHAINS],
) -> Result<ActuatorKinematics, ModelError> {
    let jacobian = actuator_jacobian(params, phi_rad);
    let condition = condition_number(&jacobian);
    let singular = || ModelError::Singular {
        what: "the actuator Jacobian [G_u^a] of Eq. (18) for (θ1, θ2, φ3)",
        condition,
        limit: SINGULAR_CONDITION_LIMIT,
    };
    if condition.is_nan() || condition > SINGULAR_CONDITION_LIMIT {
        return Err(singular());
    }
    let jacobian_inverse = jacobian.try_inverse().ok_or_else(singular)?;
    Ok(ActuatorKinematics {
        jacobian,
        jacobian_inverse,
        hessian: actuator_hessian(params, phi_rad),
        condition,
    })
}

/// Where the actuator set `(θ1, θ2, φ3)` is singular along `φ3`, for fixed `φ1`, `φ2`.
#[derive(Debug, Clone, PartialEq)]
pub enum SingularPhi3 {
    /// For no `φ3`.
    Never,
    /// At these `φ3` (radians, in `(−π, π]`).
    At(Vec<f64>),
    /// For every `φ3` (rows `θ1` and `θ2` of `[G_u^a]` are parallel).
    Always,
}

/// Relative size below which `det [G_u^a]` counts as identically zero in
/// [`actuator_singular_phi3`]: a few hundred ulps of the row-norm product.
const DET_ZERO_REL: f64 = 1e-13;

/// The steering angles `φ3` at which the actuator set `(θ1, θ2, φ3)` is
/// singular for given `φ1`, `φ2`.
///
/// `det [G_u^a]` is trig-linear in `φ3` (only the third row depends on it):
/// `det = k0 + k_s sin φ3 + k_c cos φ3`, solved in closed form.
#[must_use]
pub fn actuator_singular_phi3(params: &RobotParams, phi1_rad: f64, phi2_rad: f64) -> SingularPhi3 {
    let g1 = chain_jacobian_inverse(params, 0, phi1_rad);
    let g2 = chain_jacobian_inverse(params, 1, phi2_rad);
    let det_with = |t: Trig| {
        let g3 = chain_jacobian_inverse_trig(params, 2, t);
        let mut m = Matrix3::zeros();
        m.set_row(0, &g1.row(1));
        m.set_row(1, &g2.row(1));
        m.set_row(2, &g3.row(2));
        m.determinant()
    };
    // Determinant is affine in (k, s, c): read its coefficients off three evaluations.
    let k0 = det_with(Trig {
        s: 0.0,
        c: 0.0,
        k: 1.0,
    });
    let ks = det_with(Trig {
        s: 1.0,
        c: 0.0,
        k: 0.0,
    });
    let kc = det_with(Trig {
        s: 0.0,
        c: 1.0,
        k: 0.0,
    });
    let row3_scale = (1.0 + params.b_m / params.d_m) / params.d_m;
    let scale = g1.row(1).norm() * g2.row(1).norm() * row3_scale;
    // ks sin + kc cos = rho cos(φ − δ), rho = hypot(ks, kc), δ = atan2(ks, kc).
    let rho = ks.hypot(kc);
    if rho <= DET_ZERO_REL * scale {
        return if k0.abs() <= DET_ZERO_REL * scale {
            SingularPhi3::Always
        } else {
            SingularPhi3::Never
        };
    }
    if k0.abs() > rho {
        return SingularPhi3::Never;
    }
    let delta = ks.atan2(kc);
    let alpha = (-k0 / rho).clamp(-1.0, 1.0).acos();
    let wrap = |x: f64| {
        let y = x.rem_euclid(std::f64::consts::TAU);
        if y > std::f64::consts::PI {
            y - std::f64::consts::TAU
        } else {
            y
        }
    };
    let mut roots = vec![wrap(delta + alpha), wrap(delta - alpha)];
    roots.dedup_by(|a, b| (*a - *b).abs() < 1e-15);
    SingularPhi3::At(roots)
}

/// Which of the two wheel placements that roll correctly about a given
/// centre of rotation to choose.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CasterSense {
    /// The wheel centre trails its steering axis (`e · v_A < 0`): the
    /// passively stable caster.
    Trailing,
    /// The wheel centre leads its steering axis.
    Leading,
}

/// Steering angles that make a rotation at yaw rate `ω` (sign only matters)
/// about the point `icr_in_body` (body frame, m) a motion with `φ̇ = 0` on
/// every chain: each wheel's rolling direction `e_i` is perpendicular to
/// `O_i − P`, i.e. `e_i · (A_i − P) = −d`.
///
/// # Errors
/// [`ModelError::InvalidInput`] if `ω = 0` or the centre lies within `d` of a
/// steering axis (no wheel placement rolls about it).
pub fn steering_for_rotation_about(
    params: &RobotParams,
    icr_in_body: [f64; 2],
    yaw_rate_rad_per_s: f64,
    sense: CasterSense,
) -> Result<[f64; CHAINS], ModelError> {
    if !(yaw_rate_rad_per_s.is_finite()
        && yaw_rate_rad_per_s != 0.0
        && icr_in_body.iter().all(|x| x.is_finite()))
    {
        return Err(ModelError::InvalidInput {
            name: "yaw_rate_rad_per_s",
            expected: format!(
                "a finite non-zero yaw rate and a finite centre, got ω = {yaw_rate_rad_per_s}, P = {icr_in_body:?}"
            ),
        });
    }
    let mut phi = [0.0; CHAINS];
    for (i, slot) in phi.iter_mut().enumerate() {
        let [ax, ay] = params.steering_axis_in_body(i);
        let (dx, dy) = (ax - icr_in_body[0], ay - icr_in_body[1]);
        let dist = dx.hypot(dy);
        if dist < params.d_m {
            return Err(ModelError::InvalidInput {
                name: "icr_in_body",
                expected: format!(
                    "a centre of rotation at least d = {} m from every steering axis; it is {dist} m from A{}",
                    params.d_m,
                    i + 1
                ),
            });
        }
        let delta = dy.atan2(dx);
        let alpha = (-params.d_m / dist).acos();
        // velocity of A_i for the rotation: ω k × (A_i − P)
        let (vax, vay) = (-yaw_rate_rad_per_s * dy, yaw_rate_rad_per_s * dx);
        let trailing = |psi: f64| psi.cos() * vax + psi.sin() * vay < 0.0;
        let candidates = [delta + alpha, delta - alpha];
        let psi = match sense {
            CasterSense::Trailing => candidates.into_iter().find(|&p| trailing(p)),
            CasterSense::Leading => candidates.into_iter().find(|&p| !trailing(p)),
        }
        .unwrap_or(candidates[0]);
        // the link points along (cos φ, −sin φ): its angle is −φ
        *slot = (-psi).rem_euclid(std::f64::consts::TAU);
    }
    Ok(phi)
}

/// Steering angles for a straight translation along `direction_rad` (body
/// frame, angle of `(v_x, v_y)`) with `φ̇ = 0`: every wheel rolls along the
/// motion, its centre trailing or leading its steering axis.
#[must_use]
pub fn steering_for_translation(direction_rad: f64, sense: CasterSense) -> [f64; CHAINS] {
    // trailing: the link (A → O) points against the motion
    let psi = match sense {
        CasterSense::Trailing => direction_rad + std::f64::consts::PI,
        CasterSense::Leading => direction_rad,
    };
    [(-psi).rem_euclid(std::f64::consts::TAU); CHAINS]
}
