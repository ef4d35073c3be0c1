//! The spatial impact model: the robot as seven rigid bodies in 3D with 12
//! generalized velocities, hitting a wall with its bumper while each wheel
//! rests on the ground through a unilateral contact (see `docs/spatial.md`).
//!
//! ## Theory
//! `ν = (v_C, ω, φ̇_1..3, ψ̇_1..3)`: the velocity of `C` and the platform's
//! angular velocity (body frame at impact), the steering rates and the wheel
//! spins. The mass matrix `M = Σ m J_vᵀJ_v + J_ωᵀ I J_ω` comes from each
//! body's point and angular Jacobians ([`bodies`]). Over a vanishing contact
//! time finite forces (gravity, the ground's static reactions) do no
//! impulse, so `M Δν = w Λ + Σ_i J_iᵀ P_i`, where `w` is the wall contact's
//! row, `Λ` the wall impulse, `J_i` wheel `i`'s contact Jacobian (tangential
//! `x`, `y`, normal `z`) and `P_i` its ground impulse.
//!
//! The wall is frictionless with Poisson's restitution `e`. Each wheel's
//! normal is unilateral (`P_n ≥ 0`, separation velocity `≥ 0`, not both
//! positive). Two ground friction laws ([`FrictionLaw`]):
//! * **rolling held** (μ → ∞): a wheel that stays rolls through the impact;
//!   one that lifts has no contact. The problem is linear and homogeneous in
//!   `Λ` (the robot rolls on the ground before), so the mode (which wheels
//!   stay) is the same throughout, is found by trying all 2³ modes
//!   ([`rolling`]), and Poisson's and Newton's restitution coincide;
//! * **Coulomb**: `|P_t| ≤ μ P_n` at every instant of the impact, solved
//!   by Darboux–Keller integration over the wall's normal impulse with
//!   stick, slip and lift tracked at each wheel ([`coulomb`]).

pub mod bodies;
pub mod coulomb;
pub mod cylinder;
mod ellipsoid;
mod farkas;
mod onset;
mod outcome;
mod rates;
pub mod relaxed;
pub mod residuals;
pub mod rolling;
#[cfg(test)]
mod testing;
mod unique;

use nalgebra::{Cholesky, DMatrix, DVector, SMatrix, Vector2, Vector3};
use serde::Serialize;

pub use bodies::{
    ANGULAR, Jacobian3, LINEAR, MassMatrix, NV, SpatialGeometry, Velocity, spin, steer,
};
pub use outcome::{LIFT_VELOCITY_TOLERANCE, SpatialError, SpatialImpact, WheelImpulse};
pub use residuals::{Law, RESIDUAL_TOLERANCE, Residuals};

use outcome::ImpactParts;

use crate::error::{ModelError, SINGULAR_CONDITION_LIMIT};
use crate::impulse::WallContact;
use crate::kinematics::CHAINS;
use crate::params::RobotParams;
use bodies::ChainGeometry;

/// How the platform may move.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum Root {
    /// A free rigid body (six velocities).
    Free,
    /// Roll and pitch held by an ideal joint, as the simulation's held-level
    /// root; every wheel then stays on the ground, and since nothing can
    /// then move vertically the ground takes no impulse: its normal impulses
    /// are zero and so, under Coulomb's law, is its friction.
    HeldLevel,
}

/// The ground friction law at the wheels.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "kebab-case", tag = "law")]
pub enum FrictionLaw {
    /// μ → ∞: a wheel on the ground rolls without slipping through the impact.
    RollingHeld,
    /// Coulomb friction with coefficient `mu` on every wheel.
    Coulomb {
        /// The friction coefficient μ ≥ 0.
        mu: f64,
    },
}

impl std::fmt::Display for FrictionLaw {
    /// As reports and the viewer name it: "rolling held", "Coulomb μ = 0.6".
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::RollingHeld => f.write_str("rolling held"),
            Self::Coulomb { mu } => write!(f, "Coulomb μ = {mu}"),
        }
    }
}

/// The wall contact in 3D.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpatialWallContact {
    /// Contact point on the platform, body frame, from `C` (m); `z` is the
    /// bumper height above `C`.
    pub point_in_body: Vector3<f64>,
    /// Unit horizontal wall normal, body frame, from the wall into the robot.
    pub normal_in_body: Vector2<f64>,
    /// Restitution `e` in `[0, 1]` (Poisson's: restitution impulse = `e` × compression impulse).
    pub restitution: f64,
}

impl SpatialWallContact {
    /// The planar contact lifted to the bumper's contact height.
    #[must_use]
    pub fn at_bumper_height(params: &RobotParams, contact: &WallContact) -> Self {
        let z = params.bumper_contact_height_m() - params.platform_height_m();
        Self {
            point_in_body: Vector3::new(contact.contact_in_body.x, contact.contact_in_body.y, z),
            normal_in_body: contact.normal_in_body,
            restitution: contact.restitution,
        }
    }

    fn planar(&self) -> WallContact {
        WallContact {
            contact_in_body: self.point_in_body.xy(),
            normal_in_body: self.normal_in_body,
            restitution: self.restitution,
        }
    }
}

/// The robot at the impact configuration: mass matrix and contact Jacobians.
#[derive(Debug, Clone)]
pub struct SpatialModel {
    params: RobotParams,
    geometry: SpatialGeometry,
    phi_rad: [f64; CHAINS],
    chains: [ChainGeometry; CHAINS],
    mass: MassMatrix,
    cholesky: Cholesky<f64, nalgebra::Const<NV>>,
}

/// A row of the constraint or contact Jacobian.
pub type Row = SMatrix<f64, 1, NV>;

impl SpatialModel {
    /// Build at steering angles `φ`.
    ///
    /// # Errors
    /// [`ModelError::InvalidInput`] for invalid parameters or a non-positive
    /// roll/pitch inertia; [`ModelError::Singular`] if the mass matrix is not
    /// positive definite (it always is for valid parameters).
    pub fn new(
        params: &RobotParams,
        geometry: &SpatialGeometry,
        phi_rad: &[f64; CHAINS],
    ) -> Result<Self, ModelError> {
        params.validate().map_err(|e| ModelError::InvalidInput {
            name: "params",
            expected: e.to_string(),
        })?;
        let i_rp = geometry.platform_roll_pitch_inertia_kg_m2;
        if !(i_rp.is_finite() && i_rp > 0.0) {
            return Err(ModelError::InvalidInput {
                name: "platform_roll_pitch_inertia_kg_m2",
                expected: format!("a finite number > 0, got {i_rp}"),
            });
        }
        if !phi_rad.iter().all(|p| p.is_finite()) {
            return Err(ModelError::InvalidInput {
                name: "phi",
                expected: "finite steering angles".to_owned(),
            });
        }
        let chains = std::array::from_fn(|i| ChainGeometry::new(params, i, phi_rad[i]));
        let mass = bodies::mass_matrix(&bodies::bodies(params, geometry, &chains));
        let cholesky = mass.cholesky().ok_or(ModelError::Singular {
            what: "the spatial mass matrix M",
            condition: f64::INFINITY,
            limit: SINGULAR_CONDITION_LIMIT,
        })?;
        Ok(Self {
            params: *params,
            geometry: *geometry,
            phi_rad: *phi_rad,
            chains,
            mass,
            cholesky,
        })
    }

    /// The parameters the model was built from.
    #[must_use]
    pub fn params(&self) -> &RobotParams {
        &self.params
    }

    /// The 3D mass properties beyond the parameters.
    #[must_use]
    pub fn geometry(&self) -> &SpatialGeometry {
        &self.geometry
    }

    /// The steering angles (rad).
    #[must_use]
    pub fn phi_rad(&self) -> [f64; CHAINS] {
        self.phi_rad
    }

    /// The 12×12 mass matrix `M` (kinetic energy `½νᵀMν`).
    #[must_use]
    pub fn mass_matrix(&self) -> &MassMatrix {
        &self.mass
    }

    /// `M⁻¹ x`.
    #[must_use]
    pub fn solve(&self, x: &Velocity) -> Velocity {
        self.cholesky.solve(x)
    }

    /// Kinetic energy `½νᵀMν` (J).
    #[must_use]
    pub fn kinetic_energy_j(&self, nu: &Velocity) -> f64 {
        0.5 * nu.dot(&(self.mass * nu))
    }

    /// Linear momentum and angular momentum about `C` of the seven bodies,
    /// `Σ m v` and `Σ (r × m v + I ω)`, body frame: an independent
    /// check of the mass matrix (an impulse `J` at a point `q` changes them by
    /// `J` and `q × J`).
    #[must_use]
    pub fn momentum(&self, nu: &Velocity) -> (Vector3<f64>, Vector3<f64>) {
        let bodies = bodies::bodies(&self.params, &self.geometry, &self.chains);
        let centres = self.body_centres();
        bodies.iter().zip(centres).fold(
            (Vector3::zeros(), Vector3::zeros()),
            |(lin, ang), (b, r)| {
                let p = b.linear * nu * b.mass_kg;
                (
                    lin + p,
                    ang + r.cross(&p) + b.inertia_kg_m2 * (b.angular * nu),
                )
            },
        )
    }

    /// The bodies' centres of mass, in the order of [`bodies::bodies`].
    fn body_centres(&self) -> Vec<Vector3<f64>> {
        let mut out = vec![bodies::platform_centre(&self.params)];
        for c in &self.chains {
            out.push(c.link_centre);
            out.push(c.wheel_centre);
        }
        out
    }

    /// Ground contact point of wheel `i` (body frame, from `C`, m).
    #[must_use]
    pub fn wheel_contact_point(&self, chain: usize) -> Vector3<f64> {
        self.chains[chain].contact
    }

    /// Contact Jacobian of wheel `i`: the velocity of the wheel's material
    /// point at the ground, rows (tangential `x`, tangential `y`, normal `z`).
    #[must_use]
    pub fn wheel_contact_jacobian(&self, chain: usize) -> Jacobian3 {
        let geometry = &self.chains[chain];
        bodies::wheel_point(geometry, chain, &geometry.contact)
    }

    /// Velocity Jacobian of a point fixed on the platform at `point_in_body`
    /// (body frame, from `C`): `v_C + ω × q`.
    #[must_use]
    pub fn platform_point_jacobian(&self, point_in_body: &Vector3<f64>) -> Jacobian3 {
        bodies::platform_point(point_in_body)
    }

    /// Angular velocity Jacobian of the platform (the rows `ω`).
    #[must_use]
    pub fn platform_angular_jacobian(&self) -> Jacobian3 {
        bodies::angular_jacobian(None, false)
    }

    /// Wheel `i`'s axle direction `a_i`, body frame (unit, horizontal).
    #[must_use]
    pub fn wheel_axle(&self, chain: usize) -> Vector3<f64> {
        self.chains[chain].axle
    }

    /// Velocity Jacobian of a point fixed on wheel `i` at `point_in_body`
    /// (body frame, from `C`).
    #[must_use]
    pub fn wheel_point_jacobian(&self, chain: usize, point_in_body: &Vector3<f64>) -> Jacobian3 {
        bodies::wheel_point(&self.chains[chain], chain, point_in_body)
    }

    /// Angular velocity Jacobian of wheel `i`: `ω − φ̇_i ẑ + ψ̇_i a_i`.
    #[must_use]
    pub fn wheel_angular_jacobian(&self, chain: usize) -> Jacobian3 {
        bodies::angular_jacobian(Some((&self.chains[chain], chain)), true)
    }

    /// The wall contact's row: `w ν` is the normal velocity of the platform's
    /// material point at the contact (negative: approaching).
    #[must_use]
    pub fn wall_row(&self, contact: &SpatialWallContact) -> Row {
        let n = Vector3::new(contact.normal_in_body.x, contact.normal_in_body.y, 0.0);
        n.transpose() * bodies::platform_point(&contact.point_in_body)
    }

    /// The wall's effective mass with no ground contact at all (the robot
    /// in the air, its joints free), `1/(w M⁻¹ wᵀ)` (kg): the mass Rapier's
    /// restitution pass bounces (`docs/spatial.md`).
    #[must_use]
    pub fn free_flying_mass_kg(&self, contact: &SpatialWallContact) -> f64 {
        let w = self.wall_row(contact);
        1.0 / (w * self.solve(&w.transpose()))[0]
    }

    /// The rows a held-level root on its wheels holds at zero: roll and
    /// pitch rates (the hold) and heave (the wheels on the ground, whose three
    /// normal rows are then all `v_z`: one row, not three).
    #[must_use]
    pub fn held_level_rows() -> [Row; 3] {
        let mut roll = Row::zeros();
        roll[ANGULAR] = 1.0;
        let mut pitch = Row::zeros();
        pitch[ANGULAR + 1] = 1.0;
        let mut heave = Row::zeros();
        heave[LINEAR + 2] = 1.0;
        [roll, pitch, heave]
    }

    /// The 12-velocity of the robot rolling on the ground with planar twist
    /// `u = (v_x, v_y, ω_z)` (body frame): no heave, roll or pitch, and each
    /// chain's steering and spin rates from its own two rolling rows.
    ///
    /// # Errors
    /// [`ModelError::Singular`] at a steering angle where a chain cannot roll
    /// (never for `d, r > 0`).
    pub fn rolling_velocity(&self, twist_in_body: &Vector3<f64>) -> Result<Velocity, ModelError> {
        let mut nu = Velocity::zeros();
        nu[LINEAR] = twist_in_body.x;
        nu[LINEAR + 1] = twist_in_body.y;
        nu[ANGULAR + 2] = twist_in_body.z;
        for i in 0..CHAINS {
            let j = self.wheel_contact_jacobian(i);
            let a = nalgebra::Matrix2::new(
                j[(0, steer(i))],
                j[(0, spin(i))],
                j[(1, steer(i))],
                j[(1, spin(i))],
            );
            let rhs = -(j.fixed_rows::<2>(0) * nu);
            let rates = a.lu().solve(&rhs).ok_or(ModelError::Singular {
                what: "a chain's rolling rows",
                condition: f64::INFINITY,
                limit: SINGULAR_CONDITION_LIMIT,
            })?;
            nu[steer(i)] = rates.x;
            nu[spin(i)] = rates.y;
        }
        Ok(nu)
    }

    /// The contact velocity of every wheel, rows (`x`, `y`, `z`) (m/s).
    #[must_use]
    pub fn wheel_contact_velocities(&self, nu: &Velocity) -> [Vector3<f64>; CHAINS] {
        std::array::from_fn(|i| self.wheel_contact_jacobian(i) * nu)
    }
}

/// How far (relative to the approach speed) a wheel's contact velocity may be
/// from zero for the robot to count as rolling on the ground before the
/// impact. The reference's input is built from a planar twist
/// ([`SpatialModel::rolling_velocity`]), whose residual is rounding (~1e-16).
pub const ROLLING_INPUT_TOLERANCE: f64 = 1e-9;

/// Check the inputs shared by every law and return the wall row and its
/// normal velocity.
fn prepare(
    model: &SpatialModel,
    nu_before: &Velocity,
    contact: &SpatialWallContact,
) -> Result<(Row, f64), SpatialError> {
    contact.planar().validate()?;
    if !contact.point_in_body.z.is_finite() {
        return Err(ModelError::InvalidInput {
            name: "contact",
            expected: "a finite bumper height".to_owned(),
        }
        .into());
    }
    if !nu_before.iter().all(|v| v.is_finite()) {
        return Err(ModelError::InvalidInput {
            name: "nu_before",
            expected: "a finite velocity".to_owned(),
        }
        .into());
    }
    let row = model.wall_row(contact);
    let v_n = (row * nu_before)[0];
    if v_n.is_nan() || v_n >= 0.0 {
        return Err(ModelError::NotApproaching {
            normal_velocity_m_per_s: v_n,
        }
        .into());
    }
    Ok((row, v_n))
}

/// [`prepare`], for the laws that need the robot rolling on the ground
/// before the impact (rolling held, the relaxed law).
fn prepare_rolling(
    model: &SpatialModel,
    nu_before: &Velocity,
    contact: &SpatialWallContact,
) -> Result<(Row, f64), SpatialError> {
    let (row, v_n) = prepare(model, nu_before, contact)?;
    for (i, v) in model.wheel_contact_velocities(nu_before).iter().enumerate() {
        if v.norm() > ROLLING_INPUT_TOLERANCE * v_n.abs() {
            return Err(SpatialError::NotRolling {
                wheel: i + 1,
                speed_m_per_s: v.norm(),
            });
        }
    }
    Ok((row, v_n))
}

/// The spatial impact under `law`. Rolling held needs the robot rolling
/// before; Coulomb's law also takes wheels sliding (not moving into the
/// ground). The impact returned keeps every law it claims to
/// ([`SpatialImpact::residuals`]).
///
/// # Errors
/// [`SpatialError`]: bad input, no approach, a velocity that does not roll
/// (rolling held) or moves a wheel into the ground, a rigid impact with no
/// single solution, or an answer that breaks its own residuals.
pub fn impact(
    model: &SpatialModel,
    nu_before: &Velocity,
    contact: &SpatialWallContact,
    root: Root,
    law: FrictionLaw,
) -> Result<SpatialImpact, SpatialError> {
    match law {
        FrictionLaw::RollingHeld => rolling::impact(model, nu_before, contact, root),
        FrictionLaw::Coulomb { mu } => coulomb::impact(model, nu_before, contact, root, mu),
    }
}

/// The planar twist `(v_x, v_y, ω_z)` of a 12-velocity (body frame).
pub(crate) fn planar_twist(nu: &Velocity) -> [f64; 3] {
    [nu[LINEAR], nu[LINEAR + 1], nu[ANGULAR + 2]]
}

/// The roll and pitch rates and the heave of a 12-velocity.
pub(crate) fn roll_pitch_heave(nu: &Velocity) -> [f64; 3] {
    [nu[ANGULAR], nu[ANGULAR + 1], nu[LINEAR + 2]]
}

/// A mode name: one letter per wheel.
fn mode_name(letters: [char; CHAINS]) -> String {
    letters.iter().collect()
}

/// The velocity change and constraint impulses for a unit wall impulse with
/// the constraint rows `rows` held at zero velocity change:
/// `Δν = M⁻¹(wᵀ + Aᵀλ)`, `(A M⁻¹ Aᵀ) λ = −A M⁻¹ wᵀ`.
fn unit_response(
    model: &SpatialModel,
    wall: &Row,
    rows: &[Row],
) -> Result<(Velocity, DVector<f64>), ModelError> {
    let minv_w = model.solve(&wall.transpose());
    if rows.is_empty() {
        return Ok((minv_w, DVector::zeros(0)));
    }
    let minv_a: Vec<Velocity> = rows.iter().map(|r| model.solve(&r.transpose())).collect();
    let k = rows.len();
    let delassus = DMatrix::from_fn(k, k, |a, b| (rows[a] * minv_a[b])[0]);
    let rhs = DVector::from_fn(k, |a, _| -(rows[a] * minv_w)[0]);
    let lambda = delassus
        .cholesky()
        .map(|c| c.solve(&rhs))
        .ok_or(ModelError::Singular {
            what: "the contact Delassus matrix A M⁻¹ Aᵀ",
            condition: f64::INFINITY,
            limit: SINGULAR_CONDITION_LIMIT,
        })?;
    let dv = minv_a
        .iter()
        .zip(lambda.iter())
        .fold(minv_w, |acc, (m, l)| acc + m * *l);
    Ok((dv, lambda))
}
