//! Placing the loaded robot at rest from the engine's contact law: the f64
//! multibody's method (`caster-sim`'s `robot/rest.rs`, derived there) on
//! the f32 multibody. Each ground contact at rest is a spring of
//! compliance `h·cfm_coeff/(r·erp_inv_dt)`, `r` the point's projected mass
//! `1/(J M⁻¹ Jᵀ)` from the engine's own generalized mass matrix; the
//! support coordinates (the height, and with a free root roll and pitch)
//! move so that the springs carry the weight, every other coordinate
//! already balanced (checked); then [`REST_WARM_START_STEPS`] steps at the
//! rest pose give every contact the resting impulse for its warm start.
//! Everything the engine holds in f32 is read as f64 and the small solve
//! is done in f64; the displacement goes back into the engine as f32.
//!
//! Ball wheels only (a lying cylinder's line contact is not modelled): a
//! robot on cylinders settles instead ([`crate::F32_REST_SETTLE_S`]).

use caster_sim::{
    REST_WARM_START_STEPS, RestFailure, RestPoint, RestRecord, RestSolution, SimError,
    rest_compliance_m_per_n, solve_rest_equations,
};
use nalgebra::{DMatrix, DVector, Matrix3};
use rapier3d::prelude::*;

use crate::{RootMode, UrdfRobot, out3};

/// Generalized forces left unbalanced at rest by the coordinates the solve
/// does not move (N or N·m), in f32: the f64 robot's bound
/// (`caster_sim::REST_BALANCE_TOL`, 1e-8) is below f32's rounding of the
/// same sums (relative 6e-8 on weights of order 40 N and lever arms of
/// 0.1 m: 2e-7 at most; measured on the 38 configurations of `scenes/`,
/// 4.7e-8 at most). A robot that cannot rest where it stands leaves a
/// weight times a lever arm unbalanced, 1e-2 or more.
pub const F32_REST_BALANCE_TOL: f64 = 1e-5;

impl UrdfRobot {
    /// Place the robot at rest from the contact law (module docs).
    ///
    /// # Errors
    /// [`SimError::Rest`] if it cannot rest where it stands.
    pub(crate) fn place_from_contact_law(&mut self) -> Result<RestRecord, SimError> {
        let points = self.ground_points()?;
        let support = self.support_dofs();
        let rest = self.solve_rest(&points, &support)?;
        if rest.unbalanced_n.is_nan() || rest.unbalanced_n > F32_REST_BALANCE_TOL {
            return Err(SimError::Rest(RestFailure::Unbalanced));
        }
        self.move_support(&support, &rest.dq)?;
        let record = rest.record(&points, &|r| self.compliance_m_per_n(r));
        for _ in 0..REST_WARM_START_STEPS {
            self.world.step();
            self.stop();
            let points = self.ground_points()?;
            let rest = self.solve_rest(&points, &support)?;
            self.move_support(&support, &rest.dq)?;
        }
        self.check_finite()?;
        Ok(record)
    }

    /// The coordinates that carry the weight.
    fn support_dofs(&self) -> Vec<usize> {
        let p = self.dofs.platform;
        match self.settings.root {
            RootMode::HeldLevel => vec![p + 2],
            RootMode::Free => vec![p + 2, p + 3, p + 4],
        }
    }

    /// Displace the support coordinates by `dq`.
    fn move_support(&mut self, support: &[usize], dq: &[f64]) -> Result<(), SimError> {
        let mut disp: Vec<Real> = vec![0.0; self.multibody().ndofs()];
        for (s, &i) in support.iter().enumerate() {
            disp[i] = dq[s] as Real;
        }
        let bodies = &mut self.world.bodies;
        let (mb, _) = crate::multibody_mut_of(&mut self.world.multibody_joints, self.platform)?;
        mb.apply_displacements(&disp);
        mb.forward_kinematics(bodies, false);
        mb.update_rigid_bodies(bodies, true);
        Ok(())
    }

    /// Every ball wheel's lowest point on the ground plane `z = 0`.
    fn ground_points(&self) -> Result<Vec<RestPoint>, SimError> {
        let r_m = self.params.r_m;
        self.wheels
            .iter()
            .enumerate()
            .map(|(wheel, &body)| {
                let centre = out3(self.body_pose(body).translation);
                let point = [centre[0], centre[1], centre[2] - r_m];
                Ok(RestPoint {
                    wheel,
                    dist_m: point[2],
                    row: self.point_row(body, point)?,
                })
            })
            .collect()
    }

    /// `ẑ·v` of a material point of `body` over the generalized velocities.
    fn point_row(&self, body: RigidBodyHandle, point: [f64; 3]) -> Result<DVector<f64>, SimError> {
        let jac = self.body_jacobian(body)?;
        let c = out3(self.body_pose(body).translation);
        let d = [point[0] - c[0], point[1] - c[1], point[2] - c[2]];
        // (p − c) × ẑ = (d_y, −d_x, 0)
        let w = [0.0, 0.0, 1.0, d[1], -d[0], 0.0];
        Ok(DVector::from_fn(jac.ncols(), |col, _| {
            (0..6).map(|row| w[row] * jac[(row, col)]).sum()
        }))
    }

    /// A body's Jacobian as f64.
    fn body_jacobian(&self, body: RigidBodyHandle) -> Result<DMatrix<f64>, SimError> {
        let id = self.link_id(body)?;
        let jac = self.multibody().body_jacobian(id);
        Ok(DMatrix::from_fn(6, jac.ncols(), |r, c| {
            f64::from(jac[(r, c)])
        }))
    }

    /// `Σ J_bᵀ diag(m, I_world) J_b` plus the diagonal Rapier adds.
    fn mass_matrix(&self) -> Result<DMatrix<f64>, SimError> {
        let n = self.multibody().ndofs();
        let mut m = DMatrix::zeros(n, n);
        for h in self.bodies() {
            let rb = &self.world.bodies[h];
            let mp = &rb.mass_properties().local_mprops;
            let frame = self.body_pose(h).rotation * mp.principal_inertia_local_frame;
            let axes = [frame * Vector::X, frame * Vector::Y, frame * Vector::Z].map(out3);
            let r = Matrix3::from_fn(|i, j| axes[j][i]);
            let inertia =
                r * Matrix3::from_diagonal(&out3(mp.principal_inertia()).into()) * r.transpose();
            let mut block = DMatrix::zeros(6, 6);
            for i in 0..3 {
                block[(i, i)] = f64::from(rb.mass());
                for j in 0..3 {
                    block[(3 + i, 3 + j)] = inertia[(i, j)];
                }
            }
            let jac = self.body_jacobian(h)?;
            m += jac.transpose() * block * jac;
        }
        let h = self.substep_s();
        let mb = self.multibody();
        for i in 0..n {
            m[(i, i)] += f64::from(mb.damping()[i]) * h + f64::from(mb.armature()[i]);
        }
        Ok(m)
    }

    /// The generalized gravity force `Σ J_vᵀ m g`.
    fn gravity_force(&self) -> Result<DVector<f64>, SimError> {
        let g = out3(self.world.gravity);
        let mut q = DVector::zeros(self.multibody().ndofs());
        for h in self.bodies() {
            let m = f64::from(self.world.bodies[h].mass());
            let jac = self.body_jacobian(h)?;
            for col in 0..jac.ncols() {
                q[col] += m * (g[0] * jac[(0, col)] + g[1] * jac[(1, col)] + g[2] * jac[(2, col)]);
            }
        }
        Ok(q)
    }

    /// The solver's substep (s).
    fn substep_s(&self) -> f64 {
        let ip = &self.world.integration_parameters;
        f64::from(ip.dt) / ip.num_solver_iterations.max(1) as f64
    }

    /// The ground's rest compliance at a point of projected mass `r` (m/N).
    fn compliance_m_per_n(&self, r: f64) -> f64 {
        let h = self.world.integration_parameters.dt
            / self
                .world
                .integration_parameters
                .num_solver_iterations
                .max(1) as Real;
        let soft = &self.world.integration_parameters.static_contact_softness;
        rest_compliance_m_per_n(
            f64::from(h),
            f64::from(soft.cfm_coeff(h)),
            f64::from(soft.erp_inv_dt(h)),
            r,
        )
    }

    /// Solve the rest equations (`caster_sim::solve_rest_equations`).
    fn solve_rest(
        &self,
        points: &[RestPoint],
        support: &[usize],
    ) -> Result<RestSolution, SimError> {
        solve_rest_equations(
            self.mass_matrix()?,
            self.gravity_force()?,
            points,
            support,
            &|r| self.compliance_m_per_n(r),
        )
    }
}
