//! Natural-orthogonal-complement dynamics (Section 3.1, Eqs. 22–27) and its
//! algorithmic singularity.
//!
//! ## Theory
//! The nine chain joint rates `φ̇ = (η̇1, θ̇1, φ̇1, …, φ̇3)` are tied by the loop
//! closure "every chain gives the same platform twist":
//! `J1 φ̇1 = J2 φ̇2 = J3 φ̇3` (six equations). Split into independent
//! `φ_a = (θ1, θ2, φ3)` and dependent `φ_p = (η1, φ1, η2, φ2, η3, θ3)` rates,
//! this is `J_p φ̇_p = J_a φ̇_a` (Eq. 22), solved by inverting `J_p` (Eq. 23):
//! the algorithmic singularity is where `J_p` is singular. The twists of the
//! seven bodies are `t = G_p φ̇_p + G_a φ̇_a = G φ̇_a` (Eqs. 24–25), and
//! `GᵀMG φ̈_a + Gᵀ(MĠ + WMG) φ̇_a = τ` (Eq. 26; the paper prints `M φ̇` where
//! `M Ġ` is meant, errata E5).
//!
//! Twists are in the world frame taken to coincide with the platform frame at
//! this instant, so `Ġφ̇_a = (∂G/∂φ)φ̇ φ̇_a + ω k × (Gφ̇_a)` (the platform frame
//! turns at `ω`), and `W M t` is each body's `ω × Iω`. `∂G/∂φ_k` is exact (no
//! finite differences): `∂(J_p⁻¹) = −J_p⁻¹ ∂J_p J_p⁻¹`.

use nalgebra::{Matrix3, SMatrix, Vector3, Vector6};

use crate::bodies::{BODIES, PLATFORM, link, link_twist_map, mass_blocks, wheel, wheel_twist_map};
use crate::error::{ModelError, SINGULAR_CONDITION_LIMIT};
use crate::kinematics::{CHAINS, Trig, chain_jacobian_trig, condition_number};
use crate::params::RobotParams;

/// Number of chain joint rates.
const JOINTS: usize = 9;
/// Size of the generalized twist of the seven bodies.
const TWISTS: usize = 6 * BODIES;
/// Independent joints `(θ1, θ2, φ3)` in the chain-major joint order.
pub const INDEPENDENT: [usize; 3] = [1, 4, 8];
/// Dependent joints `(η1, φ1, η2, φ2, η3, θ3)`.
pub const DEPENDENT: [usize; 6] = [0, 2, 3, 5, 6, 7];

type Closure = SMatrix<f64, 6, JOINTS>;
type Generalized = SMatrix<f64, TWISTS, JOINTS>;

/// The natural-orthogonal-complement model at one configuration.
#[derive(Debug, Clone, PartialEq)]
pub struct NocModel {
    /// Condition number of `J_p` (Eq. 23). Infinite at the algorithmic singularity.
    pub jp_condition: f64,
    /// `G` (Eq. 25): the 42 body-twist components from `φ̇_a`.
    pub g: SMatrix<f64, TWISTS, 3>,
    /// `∂G/∂φ_k` for each steering angle.
    dg_dphi: [SMatrix<f64, TWISTS, 3>; CHAINS],
    /// `J_p⁻¹ J_a`: dependent rates from independent ones (Eq. 23).
    dependent_from_independent: SMatrix<f64, 6, 3>,
    mass: [nalgebra::Matrix6<f64>; BODIES],
}

/// Loop closure `[J1, −J2, 0; J1, 0, −J3]` (or its derivative in `φ_k`).
fn closure(params: &RobotParams, phi_rad: &[f64; CHAINS], deriv: Option<usize>) -> Closure {
    let jac = |i: usize| {
        let t = match deriv {
            None => Trig::value(phi_rad[i]),
            Some(k) if k == i => Trig::derivative(phi_rad[i]),
            Some(_) => return Matrix3::zeros(),
        };
        chain_jacobian_trig(params, i, t)
    };
    let mut l = Closure::zeros();
    let (j1, j2, j3) = (jac(0), jac(1), jac(2));
    l.fixed_view_mut::<3, 3>(0, 0).copy_from(&j1);
    l.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-j2));
    l.fixed_view_mut::<3, 3>(3, 0).copy_from(&j1);
    l.fixed_view_mut::<3, 3>(3, 6).copy_from(&(-j3));
    l
}

/// Body twists from all nine joint rates (or the derivative in `φ_k`). The
/// platform twist is read through chain 1 (`u = J1 φ̇1`).
fn twist_map(params: &RobotParams, phi_rad: &[f64; CHAINS], deriv: Option<usize>) -> Generalized {
    let mut t = Generalized::zeros();
    for (i, &phi) in phi_rad.iter().enumerate() {
        let trig = match deriv {
            None => Trig::value(phi),
            Some(k) if k == i => Trig::derivative(phi),
            Some(_) => continue,
        };
        t.fixed_view_mut::<6, 3>(6 * wheel(i), 3 * i)
            .copy_from(&wheel_twist_map(params, trig));
        t.fixed_view_mut::<6, 3>(6 * link(i), 3 * i)
            .copy_from(&link_twist_map(params, trig));
        if i == 0 {
            let j1 = chain_jacobian_trig(params, 0, trig);
            // platform [ω; v] = [0, 0, u_ω; u_x, u_y, 0]
            let base = 6 * PLATFORM;
            t.fixed_view_mut::<1, 3>(base + 2, 0).copy_from(&j1.row(2));
            t.fixed_view_mut::<1, 3>(base + 3, 0).copy_from(&j1.row(0));
            t.fixed_view_mut::<1, 3>(base + 4, 0).copy_from(&j1.row(1));
        }
    }
    t
}

fn split<const R: usize>(m: &SMatrix<f64, R, JOINTS>) -> (SMatrix<f64, R, 6>, SMatrix<f64, R, 3>) {
    let mut p = SMatrix::<f64, R, 6>::zeros();
    let mut a = SMatrix::<f64, R, 3>::zeros();
    for (c, &j) in DEPENDENT.iter().enumerate() {
        p.set_column(c, &m.column(j));
    }
    for (c, &j) in INDEPENDENT.iter().enumerate() {
        a.set_column(c, &m.column(j));
    }
    (p, a)
}

/// Condition number of `J_p` (Eq. 22–23) at a configuration. Never fails: for scans.
#[must_use]
pub fn jp_condition(params: &RobotParams, phi_rad: &[f64; CHAINS]) -> f64 {
    let (jp, _) = split(&closure(params, phi_rad, None));
    condition_number(&jp)
}

impl NocModel {
    /// Build `G` (Eq. 25) at steering angles `φ`.
    ///
    /// # Errors
    /// [`ModelError::Singular`] at the algorithmic singularity (`J_p` of Eq. 23
    /// with condition number above [`SINGULAR_CONDITION_LIMIT`]).
    pub fn new(params: &RobotParams, phi_rad: &[f64; CHAINS]) -> Result<Self, ModelError> {
        let l = closure(params, phi_rad, None);
        let (jp, minus_ja) = split(&l);
        let jp_condition = condition_number(&jp);
        let singular = || ModelError::Singular {
            what: "J_p of Eq. (23) (natural orthogonal complement, independent joints θ1, θ2, φ3)",
            condition: jp_condition,
            limit: SINGULAR_CONDITION_LIMIT,
        };
        if jp_condition.is_nan() || jp_condition > SINGULAR_CONDITION_LIMIT {
            return Err(singular());
        }
        let jp_lu = jp.lu();
        let ja = -minus_ja;
        let x = jp_lu.solve(&ja).ok_or_else(singular)?; // J_p⁻¹ J_a
        let t = twist_map(params, phi_rad, None);
        let (gp, ga) = split(&t);
        let g = ga + gp * x;
        let dg_dphi = std::array::from_fn(|k| {
            let (djp, minus_dja) = split(&closure(params, phi_rad, Some(k)));
            let dja = -minus_dja;
            let (dgp, dga) = split(&twist_map(params, phi_rad, Some(k)));
            // ∂X = J_p⁻¹ (∂J_a − ∂J_p X)
            let dx = jp_lu.solve(&(dja - djp * x)).unwrap_or_else(SMatrix::zeros);
            dga + dgp * x + gp * dx
        });
        Ok(Self {
            jp_condition,
            g,
            dg_dphi,
            dependent_from_independent: x,
            mass: mass_blocks(params, phi_rad),
        })
    }

    /// All nine joint rates, chain-major `(η̇_i, θ̇_i, φ̇_i)`, from `φ̇_a`.
    #[must_use]
    pub fn joint_rates(&self, actuator_rates: &Vector3<f64>) -> SMatrix<f64, JOINTS, 1> {
        let dep = self.dependent_from_independent * actuator_rates;
        let mut all = SMatrix::<f64, JOINTS, 1>::zeros();
        for (c, &j) in DEPENDENT.iter().enumerate() {
            all[j] = dep[c];
        }
        for (c, &j) in INDEPENDENT.iter().enumerate() {
            all[j] = actuator_rates[c];
        }
        all
    }

    /// The generalized inertia `I = GᵀMG` (Eqs. 26–27).
    #[must_use]
    pub fn inertia(&self) -> Matrix3<f64> {
        let mut i = Matrix3::zeros();
        for b in 0..BODIES {
            let gb = self.g.fixed_view::<6, 3>(6 * b, 0);
            i += gb.transpose() * self.mass[b] * gb;
        }
        i
    }

    /// The velocity term `C φ̇_a = Gᵀ(MĠ + WMG) φ̇_a` (Eqs. 26–27).
    #[must_use]
    pub fn velocity_term(&self, actuator_rates: &Vector3<f64>) -> Vector3<f64> {
        let rates = self.joint_rates(actuator_rates);
        let t = self.g * actuator_rates;
        let omega = t[6 * PLATFORM + 2];
        let mut gdot_rates = SMatrix::<f64, TWISTS, 1>::zeros();
        for k in 0..CHAINS {
            gdot_rates += self.dg_dphi[k] * actuator_rates * rates[3 * k + 2];
        }
        let mut out = Vector3::zeros();
        for b in 0..BODIES {
            let tb = Vector6::from_iterator(t.fixed_rows::<6>(6 * b).iter().copied());
            let w = tb.fixed_rows::<3>(0).into_owned();
            let v = tb.fixed_rows::<3>(3).into_owned();
            // world-frame rate of the twist: platform-frame rate + ω k × (·)
            let spin = |x: &Vector3<f64>| Vector3::new(-omega * x.y, omega * x.x, 0.0);
            let mut tdot =
                Vector6::from_iterator(gdot_rates.fixed_rows::<6>(6 * b).iter().copied());
            let (dw, dv) = (spin(&w), spin(&v));
            for r in 0..3 {
                tdot[r] += dw[r];
                tdot[3 + r] += dv[r];
            }
            let m = &self.mass[b];
            let inertia = m.fixed_view::<3, 3>(0, 0).into_owned();
            let gyro = w.cross(&(inertia * w)); // W M t, angular part
            let mut wrench = m * tdot;
            for r in 0..3 {
                wrench[r] += gyro[r];
            }
            let gb = self.g.fixed_view::<6, 3>(6 * b, 0);
            out += gb.transpose() * wrench;
        }
        out
    }

    /// Joint torques `τ = I φ̈_a + C φ̇_a` (Eq. 27).
    #[must_use]
    pub fn torque(
        &self,
        actuator_rates: &Vector3<f64>,
        actuator_accelerations: &Vector3<f64>,
    ) -> Vector3<f64> {
        self.inertia() * actuator_accelerations + self.velocity_term(actuator_rates)
    }
}
