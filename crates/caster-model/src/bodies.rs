//! The seven rigid bodies and their twists (Eqs. 28–38, Fig. 2).
//!
//! Every twist here is a 6-vector `[ω; v]` (angular velocity, velocity of the
//! body's centre of mass), expressed in the platform frame. Bodies are indexed
//! [`PLATFORM`], then wheel and link of each chain ([`wheel`], [`link`]).
//!
//! Mass blocks are 6×6 `diag(I, m·1)` with `I` the inertia tensor about the
//! centre of mass in the platform frame; the kinetic energy of Eq. (28) is
//! `½ tᵀ M t`. The platform's roll and pitch inertias are not given by the
//! paper and never enter the planar model (its angular velocity is vertical),
//! so they are zero here.

use nalgebra::{Matrix3, Matrix6, SMatrix, Vector3, Vector6};

use crate::kinematics::{CHAINS, Trig, chain_jacobian_inverse};
use crate::params::RobotParams;

/// Number of rigid bodies: platform, three links, three wheels.
pub const BODIES: usize = 7;
/// Index of the platform.
pub const PLATFORM: usize = 0;

/// Index of chain `i`'s wheel.
#[must_use]
pub const fn wheel(chain: usize) -> usize {
    1 + 2 * chain
}

/// Index of chain `i`'s offset link.
#[must_use]
pub const fn link(chain: usize) -> usize {
    2 + 2 * chain
}

/// A 6×3 map from a chain's joint rates `(η̇, θ̇, φ̇)` to a body twist `[ω; v]`.
pub type TwistMap = SMatrix<f64, 6, 3>;

/// Wheel twist from the chain's joint rates, Eqs. (32)–(33), trig-linear in `φ`:
/// `ω = η̇ k + θ̇ (sin φ i + cos φ j)`, `v = r θ̇ (cos φ i − sin φ j)`.
#[must_use]
pub fn wheel_twist_map(params: &RobotParams, t: Trig) -> TwistMap {
    let (s, c, k, r) = (t.sin(), t.cos(), t.one(), params.r_m);
    let mut b = TwistMap::zeros();
    b[(2, 0)] = k; // ω_z = η̇
    b[(0, 1)] = s; // ω along the axle = θ̇
    b[(1, 1)] = c;
    b[(3, 1)] = r * c; // v = r θ̇ e
    b[(4, 1)] = -r * s;
    b
}

/// Offset-link twist from the chain's joint rates, Eqs. (34)–(35):
/// `ω = η̇ k`, `v = v_O + η̇ k × (−p cos φ i + p sin φ j)`.
#[must_use]
pub fn link_twist_map(params: &RobotParams, t: Trig) -> TwistMap {
    let (s, c, k, r, p) = (t.sin(), t.cos(), t.one(), params.r_m, params.p_m);
    let mut b = TwistMap::zeros();
    b[(2, 0)] = k;
    b[(3, 0)] = -p * s;
    b[(4, 0)] = -p * c;
    b[(3, 1)] = r * c;
    b[(4, 1)] = -r * s;
    b
}

/// Rolling direction `e = (cos φ, −sin φ, 0)` and axle `a = (sin φ, cos φ, 0)`
/// of a wheel at steering angle `φ`, in the platform frame.
fn wheel_axes(phi_rad: f64) -> (Vector3<f64>, Vector3<f64>) {
    let (s, c) = phi_rad.sin_cos();
    (Vector3::new(c, -s, 0.0), Vector3::new(s, c, 0.0))
}

fn mass_block(inertia: Matrix3<f64>, mass: f64) -> Matrix6<f64> {
    let mut m = Matrix6::zeros();
    m.fixed_view_mut::<3, 3>(0, 0).copy_from(&inertia);
    m.fixed_view_mut::<3, 3>(3, 3)
        .copy_from(&(Matrix3::identity() * mass));
    m
}

/// The 6×6 mass blocks of the seven bodies at steering angles `φ`, platform frame.
#[must_use]
pub fn mass_blocks(params: &RobotParams, phi_rad: &[f64; CHAINS]) -> [Matrix6<f64>; BODIES] {
    let k = Vector3::z();
    let mut blocks = [Matrix6::zeros(); BODIES];
    blocks[PLATFORM] = mass_block(
        k * k.transpose() * params.platform_inertia_vertical_kg_m2(),
        params.platform_mass_kg,
    );
    for (i, &phi) in phi_rad.iter().enumerate() {
        let (e, a) = wheel_axes(phi);
        let [w_roll, w_spin, w_vert] = params.wheel_inertia_kg_m2;
        let iw =
            e * e.transpose() * w_roll + a * a.transpose() * w_spin + k * k.transpose() * w_vert;
        blocks[wheel(i)] = mass_block(iw, params.wheel_mass_kg);
        let [l_along, l_across, l_vert] = params.link_inertia_kg_m2;
        let il =
            e * e.transpose() * l_along + a * a.transpose() * l_across + k * k.transpose() * l_vert;
        blocks[link(i)] = mass_block(il, params.link_mass_kg);
    }
    blocks
}

/// The twists `[ω; v]` of all seven bodies for a platform twist `u`, from the
/// chains' joint rates (Eqs. 13–15, 32–35).
#[must_use]
pub fn body_twists(
    params: &RobotParams,
    phi_rad: &[f64; CHAINS],
    twist_in_body: &Vector3<f64>,
) -> [Vector6<f64>; BODIES] {
    let mut t = [Vector6::zeros(); BODIES];
    t[PLATFORM] = Vector6::new(
        0.0,
        0.0,
        twist_in_body.z,
        twist_in_body.x,
        twist_in_body.y,
        0.0,
    );
    for (i, &phi) in phi_rad.iter().enumerate() {
        let rates = chain_jacobian_inverse(params, i, phi) * twist_in_body;
        t[wheel(i)] = wheel_twist_map(params, Trig::value(phi)) * rates;
        t[link(i)] = link_twist_map(params, Trig::value(phi)) * rates;
    }
    t
}

/// Kinetic energy summed over the seven bodies, Eqs. (28)–(29) (J).
#[must_use]
pub fn kinetic_energy_of_bodies(
    params: &RobotParams,
    phi_rad: &[f64; CHAINS],
    twist_in_body: &Vector3<f64>,
) -> f64 {
    let t = body_twists(params, phi_rad, twist_in_body);
    let m = mass_blocks(params, phi_rad);
    (0..BODIES).map(|b| 0.5 * t[b].dot(&(m[b] * t[b]))).sum()
}
