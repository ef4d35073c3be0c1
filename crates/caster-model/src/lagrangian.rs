//! An independent second derivation: the robot as a constrained Lagrangian
//! system in holonomic coordinates. It shares no formula with the paper.
//!
//! ## Theory
//! Coordinates `q = (x, y, β, φ1, φ2, φ3, θ1, θ2, θ3)`: the world position of
//! `C`, the platform heading, the steering angles and the wheel spins. Every
//! centre of mass is `(x, y) + Σ_t R(ψ_t) c_t` with `ψ_t` linear in `q` (the
//! platform heading `β`, or a link heading `η_i = β − φ_i`) and `c_t` constant,
//! so velocities and accelerations follow from differentiating positions:
//! `ṗ = J q̇`, `p̈ = J q̈ − Σ_t ψ̇_t² R(ψ_t) c_t`. The kinetic energy gives the
//! mass matrix `M(q) = Σ m JᵀJ + Σ I h hᵀ`, and the inertial generalized force
//! is `M q̈ + Σ m Jᵀ(J̇q̇)`. (Rotational terms carry no velocity product: each
//! body's vertical rate is a fixed combination of `q̇`, the wheels are
//! axisymmetric, so their gyroscopic moments are horizontal and do no work in
//! any planar motion.)
//!
//! Six rolling constraints (each wheel centre moves at `r θ̇_i` along its
//! heading) `A(q) q̇ = 0` leave three degrees of freedom, parametrized by the
//! body-frame twist `u`: `q̇ = S u` with `A S = 0`. Then
//! * `[I_uu] = SᵀMS`, the effective inertia at `C`;
//! * `T_u = Sᵀ(M q̈ + Σ m Jᵀ J̇q̇)` for a motion `(u, u̇)`, with `q̈` from
//!   `A q̈ + Ȧq̇ = 0`;
//! * a wall impulse solves the KKT system `[M Aᵀ; A 0][Δq̇; −λ̂] = [J_cᵀn; 0]`
//!   with Newton's restitution at the contact, never forming `[I_uu]`.

use nalgebra::{Matrix2, Matrix3, SMatrix, SVector, Vector2, Vector3};

use crate::error::{ModelError, SINGULAR_CONDITION_LIMIT};
use crate::impulse::{ImpulseResult, WallContact};
use crate::kinematics::{CHAINS, condition_number};
use crate::operational::WheelDynamics;
use crate::params::RobotParams;

/// Number of generalized coordinates.
pub const NQ: usize = 9;
/// Index of `x`.
pub const X: usize = 0;
/// Index of `y`.
pub const Y: usize = 1;
/// Index of the platform heading `β`.
pub const BETA: usize = 2;

/// Index of steering angle `φ_i`.
#[must_use]
pub const fn phi(chain: usize) -> usize {
    3 + chain
}

/// Index of wheel spin `θ_i`.
#[must_use]
pub const fn theta(chain: usize) -> usize {
    6 + chain
}

/// A vector in coordinate space.
pub type Coords = SVector<f64, NQ>;
type MassMatrix = SMatrix<f64, NQ, NQ>;
type Constraints = SMatrix<f64, 6, NQ>;
type PointJacobian = SMatrix<f64, 2, NQ>;

fn rot(angle: f64) -> Matrix2<f64> {
    let (s, c) = angle.sin_cos();
    Matrix2::new(c, -s, s, c)
}

fn perp(v: &Vector2<f64>) -> Vector2<f64> {
    Vector2::new(-v.y, v.x)
}

fn unit(index: usize) -> Coords {
    let mut e = Coords::zeros();
    e[index] = 1.0;
    e
}

/// A point `(x, y) + Σ_t R(ψ_t·q) c_t` moving with the robot.
#[derive(Debug, Clone)]
struct Point {
    terms: Vec<(Coords, Vector2<f64>)>,
}

impl Point {
    fn jacobian(&self, q: &Coords) -> PointJacobian {
        let mut j = PointJacobian::zeros();
        j[(0, X)] = 1.0;
        j[(1, Y)] = 1.0;
        for (psi, c) in &self.terms {
            let d = rot(psi.dot(q)) * perp(c);
            j += d * psi.transpose();
        }
        j
    }

    /// `J̇ q̇`: the acceleration of the point at `q̈ = 0`.
    fn velocity_product(&self, q: &Coords, qdot: &Coords) -> Vector2<f64> {
        self.terms.iter().fold(Vector2::zeros(), |acc, (psi, c)| {
            let rate = psi.dot(qdot);
            acc - rot(psi.dot(q)) * c * (rate * rate)
        })
    }
}

/// The constrained Lagrangian model.
#[derive(Debug, Clone)]
pub struct LagrangianModel {
    params: RobotParams,
    /// `(mass, centre of mass)` of each body.
    masses: Vec<(f64, Point)>,
    /// `(inertia, rate direction h)`: rotational energy `½ I (h·q̇)²`.
    rotors: Vec<(f64, Coords)>,
    /// Wheel centres `O_i`.
    wheel_centres: [Point; CHAINS],
}

impl LagrangianModel {
    /// Build the model. With [`WheelDynamics::Ignored`] the wheels and links
    /// are massless (the platform alone carries inertia); the rolling
    /// constraints remain.
    #[must_use]
    pub fn new(params: &RobotParams, wheels: WheelDynamics) -> Self {
        let chain_scale = if wheels == WheelDynamics::Included {
            1.0
        } else {
            0.0
        };
        let beta = unit(BETA);
        let mut masses = vec![(params.platform_mass_kg, Point { terms: Vec::new() })];
        let mut rotors = vec![(params.platform_inertia_vertical_kg_m2(), beta)];
        let wheel_centres = std::array::from_fn(|i| {
            let [ax, ay] = params.steering_axis_in_body(i);
            let heading = beta - unit(phi(i)); // η_i = β − φ_i
            let at = |dist: f64| Point {
                terms: vec![
                    (beta, Vector2::new(ax, ay)),
                    (heading, Vector2::new(dist, 0.0)),
                ],
            };
            let centre = at(params.d_m);
            masses.push((chain_scale * params.wheel_mass_kg, centre.clone()));
            masses.push((
                chain_scale * params.link_mass_kg,
                at(params.d_m - params.p_m),
            ));
            rotors.push((chain_scale * params.wheel_inertia_vertical_kg_m2(), heading));
            rotors.push((chain_scale * params.link_inertia_vertical_kg_m2(), heading));
            rotors.push((
                chain_scale * params.wheel_inertia_spin_kg_m2(),
                unit(theta(i)),
            ));
            centre
        });
        Self {
            params: *params,
            masses,
            rotors,
            wheel_centres,
        }
    }

    /// Coordinates for a pose `(x, y, β)` and steering angles (wheel spins 0).
    #[must_use]
    pub fn coordinates(phi_rad: &[f64; CHAINS], pose: [f64; 3]) -> Coords {
        let mut q = Coords::zeros();
        q[X] = pose[0];
        q[Y] = pose[1];
        q[BETA] = pose[2];
        for i in 0..CHAINS {
            q[phi(i)] = phi_rad[i];
        }
        q
    }

    /// Mass matrix `M(q)` from the kinetic energy of the seven bodies.
    #[must_use]
    pub fn mass_matrix(&self, q: &Coords) -> MassMatrix {
        let mut m = MassMatrix::zeros();
        for (mass, point) in &self.masses {
            let j = point.jacobian(q);
            m += j.transpose() * j * *mass;
        }
        for (inertia, h) in &self.rotors {
            m += h * h.transpose() * *inertia;
        }
        m
    }

    /// Kinetic energy `½ q̇ᵀ M q̇` (J).
    #[must_use]
    pub fn kinetic_energy(&self, q: &Coords, qdot: &Coords) -> f64 {
        0.5 * qdot.dot(&(self.mass_matrix(q) * qdot))
    }

    fn wheel_heading(q: &Coords, chain: usize) -> f64 {
        q[BETA] - q[phi(chain)]
    }

    /// Rolling constraints `A(q)`: rows `2i, 2i+1` say `Ȯ_i − r θ̇_i (cos η_i, sin η_i) = 0`.
    #[must_use]
    pub fn constraint_matrix(&self, q: &Coords) -> Constraints {
        let mut a = Constraints::zeros();
        for i in 0..CHAINS {
            let mut rows = self.wheel_centres[i].jacobian(q);
            let eta = Self::wheel_heading(q, i);
            rows[(0, theta(i))] -= self.params.r_m * eta.cos();
            rows[(1, theta(i))] -= self.params.r_m * eta.sin();
            a.fixed_view_mut::<2, NQ>(2 * i, 0).copy_from(&rows);
        }
        a
    }

    /// `Ȧ q̇` of the rolling constraints.
    fn constraint_velocity_product(&self, q: &Coords, qdot: &Coords) -> SVector<f64, 6> {
        let mut out = SVector::<f64, 6>::zeros();
        for i in 0..CHAINS {
            let eta = Self::wheel_heading(q, i);
            let eta_dot = qdot[BETA] - qdot[phi(i)];
            let roll = self.params.r_m * qdot[theta(i)] * eta_dot;
            let v = self.wheel_centres[i].velocity_product(q, qdot)
                - Vector2::new(-eta.sin(), eta.cos()) * roll;
            out[2 * i] = v.x;
            out[2 * i + 1] = v.y;
        }
        out
    }

    /// Solve the six constraints for the dependent rates (steering, spins),
    /// given `(ẋ, ẏ, β̇)` or their accelerations, with `rhs_extra` added.
    fn solve_dependent(
        &self,
        q: &Coords,
        independent: &Vector3<f64>,
        rhs_extra: &SVector<f64, 6>,
    ) -> Result<Coords, ModelError> {
        let a = self.constraint_matrix(q);
        let a_ind = a.fixed_view::<6, 3>(0, 0);
        let a_dep = a.fixed_view::<6, 6>(0, 3).into_owned();
        let rhs = -(a_ind * independent) - rhs_extra;
        let condition = condition_number(&a_dep);
        let singular = || ModelError::Singular {
            what: "the rolling-constraint block for steering and spin rates",
            condition,
            limit: SINGULAR_CONDITION_LIMIT,
        };
        if condition.is_nan() || condition > SINGULAR_CONDITION_LIMIT {
            return Err(singular());
        }
        let dep = a_dep.lu().solve(&rhs).ok_or_else(singular)?;
        let mut out = Coords::zeros();
        out.fixed_rows_mut::<3>(0).copy_from(independent);
        out.fixed_rows_mut::<6>(3).copy_from(&dep);
        Ok(out)
    }

    /// `(ẋ, ẏ, β̇)` of a body-frame twist at heading `β`.
    fn independent_rates(q: &Coords, twist_in_body: &Vector3<f64>) -> Vector3<f64> {
        let v = rot(q[BETA]) * twist_in_body.xy();
        Vector3::new(v.x, v.y, twist_in_body.z)
    }

    /// Coordinate rates `q̇` for a body-frame twist, consistent with rolling.
    ///
    /// # Errors
    /// [`ModelError::Singular`] if the constraints cannot be solved (never for `d, r > 0`).
    pub fn rates_for_twist(
        &self,
        q: &Coords,
        twist_in_body: &Vector3<f64>,
    ) -> Result<Coords, ModelError> {
        self.solve_dependent(
            q,
            &Self::independent_rates(q, twist_in_body),
            &SVector::zeros(),
        )
    }

    /// Each chain's `(η̇, θ̇, φ̇)` for a body-frame twist (compare Eqs. 13–15).
    ///
    /// # Errors
    /// As [`LagrangianModel::rates_for_twist`].
    pub fn chain_rates(
        &self,
        q: &Coords,
        twist_in_body: &Vector3<f64>,
    ) -> Result<[Vector3<f64>; CHAINS], ModelError> {
        let qdot = self.rates_for_twist(q, twist_in_body)?;
        Ok(std::array::from_fn(|i| {
            Vector3::new(qdot[BETA] - qdot[phi(i)], qdot[theta(i)], qdot[phi(i)])
        }))
    }

    /// The body-frame twist of a coordinate rate.
    #[must_use]
    pub fn twist_of(q: &Coords, qdot: &Coords) -> Vector3<f64> {
        let v = rot(q[BETA]).transpose() * Vector2::new(qdot[X], qdot[Y]);
        Vector3::new(v.x, v.y, qdot[BETA])
    }

    /// `S(q)`: `q̇ = S u` for every twist `u` (columns: unit twists).
    ///
    /// # Errors
    /// As [`LagrangianModel::rates_for_twist`].
    pub fn twist_basis(&self, q: &Coords) -> Result<SMatrix<f64, NQ, 3>, ModelError> {
        let mut s = SMatrix::<f64, NQ, 3>::zeros();
        for c in 0..3 {
            s.set_column(c, &self.rates_for_twist(q, &Vector3::ith(c, 1.0))?);
        }
        Ok(s)
    }

    /// Effective inertia at `C`, body frame: `SᵀMS` (compare Eq. 45).
    ///
    /// # Errors
    /// As [`LagrangianModel::rates_for_twist`].
    pub fn operational_inertia(&self, q: &Coords) -> Result<Matrix3<f64>, ModelError> {
        let s = self.twist_basis(q)?;
        Ok(s.transpose() * self.mass_matrix(q) * s)
    }

    /// Inertial generalized force `M q̈ + Σ m Jᵀ J̇q̇`.
    fn inertial_force(&self, q: &Coords, qdot: &Coords, qddot: &Coords) -> Coords {
        let mut f = self.mass_matrix(q) * qddot;
        for (mass, point) in &self.masses {
            f += point.jacobian(q).transpose() * point.velocity_product(q, qdot) * *mass;
        }
        f
    }

    /// Coordinate accelerations for a body-frame motion `(u, u̇)`.
    fn accelerations(
        &self,
        q: &Coords,
        qdot: &Coords,
        twist_in_body: &Vector3<f64>,
        twist_rate_in_body: &Vector3<f64>,
    ) -> Result<Coords, ModelError> {
        // d/dt [R(β) v] = R(β)(v̇ + ω k × v)
        let v = twist_in_body.xy();
        let a = rot(q[BETA]) * (twist_rate_in_body.xy() + perp(&v) * twist_in_body.z);
        let independent = Vector3::new(a.x, a.y, twist_rate_in_body.z);
        self.solve_dependent(q, &independent, &self.constraint_velocity_product(q, qdot))
    }

    /// Operational force `T_u = (F_x, F_y, M_z)` at `C`, body frame, for a
    /// motion `(u, u̇)` with no other external force (compare Eq. 44).
    ///
    /// # Errors
    /// As [`LagrangianModel::rates_for_twist`].
    pub fn operational_force(
        &self,
        q: &Coords,
        twist_in_body: &Vector3<f64>,
        twist_rate_in_body: &Vector3<f64>,
    ) -> Result<Vector3<f64>, ModelError> {
        let qdot = self.rates_for_twist(q, twist_in_body)?;
        let qddot = self.accelerations(q, &qdot, twist_in_body, twist_rate_in_body)?;
        Ok(self.twist_basis(q)?.transpose() * self.inertial_force(q, &qdot, &qddot))
    }

    /// Actuator rows `(θ1, θ2, φ3)` of `S`: `φ̇_a = Bᵀ S u`.
    fn actuator_map(&self, s: &SMatrix<f64, NQ, 3>) -> Result<Matrix3<f64>, ModelError> {
        let mut b = Matrix3::zeros();
        for (row, idx) in [theta(0), theta(1), phi(2)].into_iter().enumerate() {
            b.set_row(row, &s.row(idx));
        }
        let condition = condition_number(&b);
        if condition.is_nan() || condition > SINGULAR_CONDITION_LIMIT {
            return Err(ModelError::Singular {
                what: "the actuator map (θ1, θ2, φ3) of the Lagrangian model",
                condition,
                limit: SINGULAR_CONDITION_LIMIT,
            });
        }
        Ok(b)
    }

    /// Actuator torques `(τ_θ1, τ_θ2, τ_φ3)` for a joint-space motion
    /// `(φ̇_a, φ̈_a)` (compare Eqs. 27 and 52): `SᵀB τ = T_u`.
    ///
    /// # Errors
    /// [`ModelError::Singular`] on the actuator singularity.
    pub fn actuator_torque_for_joint_motion(
        &self,
        q: &Coords,
        actuator_rates: &Vector3<f64>,
        actuator_accelerations: &Vector3<f64>,
    ) -> Result<Vector3<f64>, ModelError> {
        let s = self.twist_basis(q)?;
        let b = self.actuator_map(&s)?;
        let lu = b.lu();
        let singular = || ModelError::Singular {
            what: "the actuator map (θ1, θ2, φ3) of the Lagrangian model",
            condition: f64::INFINITY,
            limit: SINGULAR_CONDITION_LIMIT,
        };
        let twist = lu.solve(actuator_rates).ok_or_else(singular)?;
        let qdot = s * twist;
        // φ̈_a = Bᵀ q̈, q̈ = S u̇ + q̈₀ (q̈₀: accelerations at u̇ = 0)
        let qddot0 = self.accelerations(q, &qdot, &twist, &Vector3::zeros())?;
        let base = Vector3::new(qddot0[theta(0)], qddot0[theta(1)], qddot0[phi(2)]);
        let twist_rate = lu
            .solve(&(actuator_accelerations - base))
            .ok_or_else(singular)?;
        let t_u = self.operational_force(q, &twist, &twist_rate)?;
        b.transpose().lu().solve(&t_u).ok_or_else(singular)
    }

    /// Effective mass at a contact along its normal with the wheels free to
    /// slide (no rolling constraints): `1/(nᵀ J_c M⁻¹ J_cᵀ n)` (kg). What an
    /// impulse sees that is resolved without the ground's friction.
    ///
    /// # Errors
    /// [`ModelError::Singular`] if `M` cannot be inverted (massless chains).
    pub fn free_effective_mass(
        &self,
        q: &Coords,
        contact: &WallContact,
    ) -> Result<f64, ModelError> {
        let point = Point {
            terms: vec![(unit(BETA), contact.contact_in_body)],
        };
        let jc = point.jacobian(q);
        let n_world = rot(q[BETA]) * contact.normal_in_body;
        let g = jc.transpose() * n_world;
        let x = self.mass_matrix(q).cholesky().ok_or(ModelError::Singular {
            what: "the unconstrained mass matrix M(q)",
            condition: f64::INFINITY,
            limit: SINGULAR_CONDITION_LIMIT,
        })?;
        Ok(1.0 / g.dot(&x.solve(&g)))
    }

    /// A wall impulse from the constrained impulse equations (KKT), with
    /// Newton's restitution at the contact.
    ///
    /// # Errors
    /// As [`crate::impulse::impulse_for_inertia`].
    pub fn impulse(
        &self,
        q: &Coords,
        twist_in_body: &Vector3<f64>,
        contact: &WallContact,
    ) -> Result<ImpulseResult, ModelError> {
        contact.validate()?;
        let qdot = self.rates_for_twist(q, twist_in_body)?;
        let point = Point {
            terms: vec![(unit(BETA), contact.contact_in_body)],
        };
        let jc = point.jacobian(q);
        let n_world = rot(q[BETA]) * contact.normal_in_body;
        let v_n = n_world.dot(&(jc * qdot));
        if v_n.is_nan() || v_n >= 0.0 {
            return Err(ModelError::NotApproaching {
                normal_velocity_m_per_s: v_n,
            });
        }
        let m = self.mass_matrix(q);
        let a = self.constraint_matrix(q);
        let mut kkt = SMatrix::<f64, 15, 15>::zeros();
        kkt.fixed_view_mut::<NQ, NQ>(0, 0).copy_from(&m);
        kkt.fixed_view_mut::<NQ, 6>(0, NQ).copy_from(&a.transpose());
        kkt.fixed_view_mut::<6, NQ>(NQ, 0).copy_from(&a);
        let mut rhs = SVector::<f64, 15>::zeros();
        rhs.fixed_rows_mut::<NQ>(0)
            .copy_from(&(jc.transpose() * n_world));
        let sol = kkt.lu().solve(&rhs).ok_or(ModelError::Singular {
            what: "the constrained impulse (KKT) system",
            condition: f64::INFINITY,
            limit: SINGULAR_CONDITION_LIMIT,
        })?;
        let dq_unit = sol.fixed_rows::<NQ>(0).into_owned();
        let inverse_mass = n_world.dot(&(jc * dq_unit));
        let effective_mass_kg = 1.0 / inverse_mass;
        let e = contact.restitution;
        let impulse_n_s = -(1.0 + e) * v_n * effective_mass_kg;
        let qdot_after = qdot + dq_unit * impulse_n_s;
        let energy_lost_j = self.kinetic_energy(q, &qdot) - self.kinetic_energy(q, &qdot_after);
        Ok(ImpulseResult {
            impulse_n_s,
            effective_mass_kg,
            normal_velocity_before_m_per_s: v_n,
            twist_before: (*twist_in_body).into(),
            twist_after: Self::twist_of(q, &qdot_after).into(),
            energy_lost_j,
        })
    }
}
