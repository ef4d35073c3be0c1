//! Placing the robot at rest on its wheels: the state a long settle
//! converges to, computed from the engine's contact law instead of run.
//!
//! ## The engine's ground contact at rest
//! Rapier's contact is a soft constraint. In every substep of length `h`
//! its Gauss–Seidel update at one contact point is
//! `λ ← cf·(λ − r·(v + b))` (`generic_contact_constraint_element.rs`),
//! with `r = 1/(J M⁻¹ Jᵀ)` the point's projected mass, `v` its normal
//! velocity, `b = erp_inv_dt·dist` the bias of the separation `dist`
//! (negative in penetration) and `cf = 1/(1 + cfm_coeff)`, all from the
//! ground's `static_contact_softness`. At rest the update changes nothing
//! and leaves `v = 0` (positions stay put), so `b = −λ·cfm_coeff/r`: the
//! point sinks to
//!
//! `dist = −c·F`, `c = h·cfm_coeff/(r·erp_inv_dt)`,
//!
//! where `F = λ/h` is its normal force. With Rapier's `erp` and `cfm`
//! formulas `c` is exactly `1/(r·ω²)`, `ω` the softness's angular
//! frequency, whatever the step: at rest each point is a spring of
//! stiffness `r·ω²`. The rest state is where these springs carry the
//! weight: for the support coordinates `s` (the platform's height, and with
//! a free root its roll and pitch)
//!
//! `dist₀ + J_s·Δq_s + c·F = 0` at every point, `J_sᵀF + Q_s = 0`,
//!
//! with `Q` the generalized gravity force. Both are linear in `(F, Δq_s)`:
//! one small solve. Every other coordinate must already be balanced
//! (vertical forces at the wheels do no work on the steering, spin, `x`,
//! `y` or yaw coordinates); the solve checks that it is.
//!
//! Placing the robot there and stepping it at rest for a few steps, put
//! back at the rest pose after each (the engine's own warm start: Rapier
//! offers no way to write a contact's stored impulse), gives the state that
//! settling converges to. `tests/rest.rs` checks it against a long settle;
//! `docs/performance.md` says what placing does that settling did.
//!
//! Ball wheels only: a lying cylinder touches along a line, which Rapier
//! gives as three points sharing the load unevenly, and that is not
//! modelled here ([`PLACE_CYLINDER`]).

use super::*;
use nalgebra::{DMatrix, DVector, Matrix3};

/// Generalized forces left unbalanced at rest by coordinates the solve does
/// not move (N or N·m): the weights are of order 10 N and their lever arms
/// 0.1 m, so rounding is near 1e-14; anything near this bound is a robot
/// that cannot rest where it stands.
pub const REST_BALANCE_TOL: f64 = 1e-8;

/// Steps taken at the rest pose so that every ground contact holds the
/// impulse of the resting state for the next step (its warm start, and
/// with it the friction bound of the first rolling step). Each step brings
/// the solver's impulses about ten times closer to the resting ones:
/// measured with the root held level at Table 1 (1 ms steps), one step
/// leaves them 36 % off, two 4 %, three 0.3 %, four 2e-4 relative, and
/// after four the pose stays at rest to 4e-13 m over the next step, where
/// a 0.3 s settle is still 2e-7 m off (`tests/rest.rs` checks the bounds).
pub const REST_WARM_START_STEPS: usize = 4;

/// The solution of the rest equations.
#[derive(Debug, Clone, PartialEq)]
pub struct RestSolution {
    /// Normal force at each point (N).
    pub forces_n: Vec<f64>,
    /// The engine's projected mass at each point (kg).
    pub projected_mass_kg: Vec<f64>,
    /// Displacement of the support coordinates.
    pub dq: Vec<f64>,
    /// The largest generalized force the wheels leave unbalanced on the
    /// other coordinates (N or N·m).
    pub unbalanced_n: f64,
}

/// A ground contact of the touching pose, as the solve needs it.
#[derive(Debug, Clone, PartialEq)]
pub struct RestPoint {
    /// The wheel it belongs to.
    pub wheel: usize,
    /// Separation at the touching pose (m, negative in penetration).
    pub dist_m: f64,
    /// Normal-velocity row: `n·v_point = row·q̇`.
    pub row: DVector<f64>,
}

impl SimRobot {
    /// Put the robot at rest on its wheels (see the module docs), step it
    /// [`REST_WARM_START_STEPS`] times at rest, and stop it.
    ///
    /// # Errors
    /// [`SimError::Rest`] if the robot cannot rest where it stands (a
    /// singular support, a wheel that would pull, unbalanced coordinates),
    /// or a step's error.
    pub fn place_at_rest(&mut self) -> Result<RestRecord, SimError> {
        if self.settings.wheel_shape == WheelShape::Cylinder {
            return Err(SimError::Rest(RestFailure::CylinderWheels));
        }
        if self.joints == Joints::Impulse {
            return self.place_at_rest_impulse();
        }
        let points = self.ground_points();
        let support = self.support_dofs();
        let rest = self.solve_rest(&points, &support)?;
        // Level and touching, vertical forces do no work on the other
        // coordinates; the tilt of a free root brings lever arms of order
        // 1e-4 that ground friction carries, so only this first solve is checked.
        if rest.unbalanced_n.is_nan() || rest.unbalanced_n > REST_BALANCE_TOL {
            return Err(SimError::Rest(RestFailure::Unbalanced));
        }
        self.move_support(&support, &rest.dq)?;
        let record = self.rest_record(&points, &rest);
        self.warm_start()?;
        Ok(record)
    }

    /// Step at rest [`REST_WARM_START_STEPS`] times, each time stopping the
    /// robot and putting it back at the rest pose, so that the narrow phase
    /// keeps what it learnt, the contact impulses the next step starts from,
    /// while the pose stays at rest. (A warm start that let the robot move
    /// would leave a slow transient: the soft contact's slow mode decays in
    /// `2ζ/ω` ≈ 53 ms.) The clock does not advance: nothing moved.
    fn warm_start(&mut self) -> Result<(), SimError> {
        let support = self.support_dofs();
        for _ in 0..REST_WARM_START_STEPS {
            self.world.step();
            self.stop();
            let points = self.ground_points();
            let rest = self.solve_rest(&points, &support)?;
            self.move_support(&support, &rest.dq)?;
        }
        Ok(())
    }

    /// Displace the support coordinates by `dq`.
    fn move_support(&mut self, support: &[usize], dq: &[f64]) -> Result<(), SimError> {
        let mut disp = vec![0.0; self.ndofs()];
        for (s, &i) in support.iter().enumerate() {
            disp[i] = dq[s];
        }
        self.displace(&disp)
    }

    /// The coordinates that carry the weight: the height, and with a free
    /// root roll and pitch.
    fn support_dofs(&self) -> Vec<usize> {
        let p = self.dofs.platform;
        match self.settings.root {
            RootMode::HeldLevel => vec![p + 2],
            RootMode::Free => vec![p + 2, p + 3, p + 4],
        }
    }

    fn ndofs(&self) -> usize {
        self.multibody().0.ndofs()
    }

    /// Every ball wheel's lowest point on the ground plane `z = 0`, with
    /// its separation and normal-velocity row. Geometry, not the narrow
    /// phase: Rapier's collision update before a world's first step leaves
    /// its islands empty, and nothing would move.
    fn ground_points(&self) -> Vec<RestPoint> {
        let n = Vector::Z;
        self.wheels
            .iter()
            .enumerate()
            .map(|(wheel, &body)| {
                let point = self.body_pose(body).translation - n * self.params.r_m;
                RestPoint {
                    wheel,
                    dist_m: point.z,
                    row: self.point_row(body, point, n),
                }
            })
            .collect()
    }

    /// `n·v` of a material point of `body` as a row over the generalized
    /// velocities: `nᵀJ_v + ((p − c) × n)ᵀJ_ω` from the body Jacobian.
    fn point_row(&self, body: RigidBodyHandle, point: Vector, n: Vector) -> DVector<f64> {
        let (mb, _) = self.multibody();
        let id = Self::link_id(&self.world.multibody_joints, body).expect("robot body");
        let jac = mb.body_jacobian(id);
        let arm = (point - self.body_pose(body).translation).cross(n);
        let w = [n.x, n.y, n.z, arm.x, arm.y, arm.z];
        DVector::from_fn(mb.ndofs(), |col, _| {
            (0..6).map(|row| w[row] * jac[(row, col)]).sum()
        })
    }

    /// The engine's generalized mass matrix at rest: `Σ J_bᵀ diag(m, I_world) J_b`
    /// over the seven bodies, plus the diagonal Rapier adds (armature, and
    /// DoF damping times the substep).
    fn mass_matrix(&self) -> DMatrix<f64> {
        let (mb, _) = self.multibody();
        let n = mb.ndofs();
        let mut m = DMatrix::zeros(n, n);
        for h in self.bodies() {
            let rb = &self.world.bodies[h];
            let mp = &rb.mass_properties().local_mprops;
            let frame = self.body_pose(h).rotation * mp.principal_inertia_local_frame;
            let axes = [frame * Vector::X, frame * Vector::Y, frame * Vector::Z];
            let r = Matrix3::from_fn(|i, j| axes[j][i]);
            let inertia =
                r * Matrix3::from_diagonal(&mp.principal_inertia().into()) * r.transpose();
            let mut block = DMatrix::zeros(6, 6);
            for i in 0..3 {
                block[(i, i)] = rb.mass();
                for j in 0..3 {
                    block[(3 + i, 3 + j)] = inertia[(i, j)];
                }
            }
            let id = Self::link_id(&self.world.multibody_joints, h).expect("robot body");
            let jac = mb.body_jacobian(id);
            m += jac.transpose() * block * jac;
        }
        let h = self.substep_s();
        for i in 0..n {
            m[(i, i)] += mb.damping()[i] * h + compat::armature(mb, i);
        }
        m
    }

    /// The generalized gravity force `Σ J_vᵀ m g`.
    fn gravity_force(&self) -> DVector<f64> {
        let (mb, _) = self.multibody();
        let g = self.world.gravity;
        let mut q = DVector::zeros(mb.ndofs());
        for h in self.bodies() {
            let weight = g * self.world.bodies[h].mass();
            let id = Self::link_id(&self.world.multibody_joints, h).expect("robot body");
            let jac = mb.body_jacobian(id);
            for col in 0..mb.ndofs() {
                q[col] +=
                    weight.x * jac[(0, col)] + weight.y * jac[(1, col)] + weight.z * jac[(2, col)];
            }
        }
        q
    }

    /// The solver's substep (s).
    fn substep_s(&self) -> f64 {
        let ip = &self.world.integration_parameters;
        ip.dt / ip.num_solver_iterations.max(1) as f64
    }

    /// The ground's rest compliance at a point of projected mass `r` (m/N),
    /// from the engine's own softness ([`rest_compliance_m_per_n`]).
    pub(super) fn compliance_m_per_n(&self, r: f64) -> f64 {
        let h = self.substep_s();
        let soft = compat::static_softness(&self.world.integration_parameters);
        rest_compliance_m_per_n(h, soft.cfm_coeff(h), soft.erp_inv_dt(h), r)
    }

    /// Solve the rest equations for the point forces and the support
    /// displacement, and say how far the other coordinates are from balance.
    fn solve_rest(
        &self,
        points: &[RestPoint],
        support: &[usize],
    ) -> Result<RestSolution, SimError> {
        solve_rest_equations(
            self.mass_matrix(),
            self.gravity_force(),
            points,
            support,
            &|r| self.compliance_m_per_n(r),
        )
    }

    /// Move the generalized coordinates by `disp` and the bodies with them.
    fn displace(&mut self, disp: &[f64]) -> Result<(), SimError> {
        let bodies = &mut self.world.bodies;
        let (mb, _) = Self::multibody_mut_of(&mut self.world.multibody_joints, self.platform)?;
        mb.apply_displacements(disp);
        mb.forward_kinematics(bodies, false);
        mb.update_rigid_bodies(bodies, true);
        Ok(())
    }

    fn rest_record(&self, points: &[RestPoint], rest: &RestSolution) -> RestRecord {
        rest.record(points, &|r| self.compliance_m_per_n(r))
    }
}

/// A soft contact's compliance at rest, `h·cfm_coeff/(r·erp_inv_dt)` (m/N):
/// substep `h` (s), the softness's `cfm_coeff` and `erp_inv_dt` (1/s) at
/// that substep, and the point's projected mass `r` (kg) (the module docs
/// derive it). Every Rapier robot placed at rest reads its ground this way,
/// the f32 one (`caster-sim-f32`) with its own f32 softness widened.
#[must_use]
pub fn rest_compliance_m_per_n(
    h_s: f64,
    cfm_coeff: f64,
    erp_inv_dt_per_s: f64,
    projected_mass_kg: f64,
) -> f64 {
    h_s * cfm_coeff / (projected_mass_kg * erp_inv_dt_per_s)
}

/// The rest equations of any engine whose ground contact at rest is a
/// spring of compliance `compliance(r)` at a point of projected mass `r`
/// (the module docs): from the generalized mass matrix, the generalized
/// gravity force, the touching pose's points and the support coordinates,
/// the point forces, the support displacement and how far the other
/// coordinates are from balance. The f64 multibody and the f32 one
/// (`caster-sim-f32`) both solve theirs here.
///
/// # Errors
/// A singular mass matrix or support, or a point that would pull.
pub fn solve_rest_equations(
    mass: DMatrix<f64>,
    gravity: DVector<f64>,
    points: &[RestPoint],
    support: &[usize],
    compliance: &dyn Fn(f64) -> f64,
) -> Result<RestSolution, SimError> {
    let inv = mass
        .try_inverse()
        .ok_or(SimError::Rest(RestFailure::SingularMass))?;
    let (k, s) = (points.len(), support.len());
    let mut a = DMatrix::zeros(k + s, k + s);
    let mut rhs = DVector::zeros(k + s);
    let projected_mass_kg: Vec<f64> = points
        .iter()
        .map(|p| 1.0 / (p.row.transpose() * &inv * &p.row)[(0, 0)])
        .collect();
    for (i, p) in points.iter().enumerate() {
        a[(i, i)] = compliance(projected_mass_kg[i]);
        for (j, &dof) in support.iter().enumerate() {
            a[(i, k + j)] = p.row[dof];
            a[(k + j, i)] = p.row[dof];
        }
        rhs[i] = -p.dist_m;
    }
    for (j, &dof) in support.iter().enumerate() {
        rhs[k + j] = -gravity[dof];
    }
    let (forces, x) = solve_springs(a, &rhs, k)?;
    let mut residual = gravity;
    for (p, f) in points.iter().zip(&forces) {
        residual += &p.row * *f;
    }
    Ok(RestSolution {
        forces_n: forces,
        projected_mass_kg,
        dq: (0..s).map(|j| x[k + j]).collect(),
        unbalanced_n: residual.amax(),
    })
}

impl RestSolution {
    /// What placing computed, for the scene's record: each point's force,
    /// penetration (`force × compliance(r)`) and projected mass, the
    /// platform's drop and tilt (the support displacement), and the
    /// [`REST_WARM_START_STEPS`] that follow.
    #[must_use]
    pub fn record(&self, points: &[RestPoint], compliance: &dyn Fn(f64) -> f64) -> RestRecord {
        let contacts = points
            .iter()
            .zip(self.forces_n.iter().zip(&self.projected_mass_kg))
            .map(|(p, (&f, &r))| RestContact {
                wheel: p.wheel,
                normal_force_n: f,
                penetration_m: f * compliance(r),
                projected_mass_kg: r,
            })
            .collect();
        let dq = &self.dq;
        RestRecord {
            contacts,
            platform_drop_m: -dq[0],
            platform_tilt_rad: if dq.len() == 3 {
                [dq[1], dq[2]]
            } else {
                [0.0, 0.0]
            },
            warm_start_steps: REST_WARM_START_STEPS,
            settled_in_place_s: None,
        }
    }
}

/// Solve the rest equations `[diag(c) J_s; J_sᵀ 0]·(F, Δq_s) = rhs` (`k`
/// contact points first): the point forces and the whole solution.
///
/// # Errors
/// A singular support, or a point that would pull on the ground.
pub(super) fn solve_springs(
    a: DMatrix<f64>,
    rhs: &DVector<f64>,
    k: usize,
) -> Result<(Vec<f64>, DVector<f64>), SimError> {
    let x = a
        .lu()
        .solve(rhs)
        .ok_or(SimError::Rest(RestFailure::SingularSupport))?;
    let forces: Vec<f64> = (0..k).map(|i| x[i]).collect();
    if forces.iter().any(|f| f.is_nan() || *f <= 0.0) {
        return Err(SimError::Rest(RestFailure::WheelPulls));
    }
    Ok((forces, x))
}
