//! The generalized momentum balance of an impact in the 12 velocities:
//!
//! `M⁺ν⁺ − M⁻ν⁻ = Σ_k [ J_wallᵀ P_wall + Σ_i J_iᵀ P_i + Q_g Δt − c ν_joint Δt ]_k`
//!
//! with every step's contact impulses through the spatial model's Jacobians
//! at the configuration the step started from (`Q_g = −g M e_z`, the
//! generalized gravity force; `c` the joint damping). The platform's rows
//! are its linear momentum and its angular momentum about `C`, in its
//! body frame: each state's are turned into one frame fixed in the world
//! (the body frame before the impact, about `C` there), so that the
//! platform's yaw and travel during the impact do not count as imbalance.

use caster_model::kinematics::CHAINS;
use caster_model::planar::rotate;
use caster_model::spatial::{ANGULAR, Jacobian3, LINEAR, NV, SpatialModel, Velocity};
use caster_subject::{RootMode, SimState};
use nalgebra::{DMatrix, DVector, Vector3};

use super::laws::Scale;
use super::{ImpactLog, ImpactSetting, vectors};
use crate::error::{ResidualsError, RunError};

/// The frame the balance is taken in: the platform's body frame before the
/// impact, origin at `C` there.
struct Common {
    heading_rad: f64,
    origin_m: Vector3<f64>,
}

impl Common {
    /// `x`, a 12-vector of momentum or impulse in `state`'s body frame with
    /// its angular rows about `state`'s `C`, in the common frame: the
    /// platform's rows turned by the yaw since, the angular ones moved to
    /// the common origin (`H_O = H_C + d × P`).
    fn of(&self, state: &SimState, x: &Velocity) -> Velocity {
        let turn = |v: Vector3<f64>| {
            let [a, b] = rotate(state.heading_rad - self.heading_rad, [v.x, v.y]);
            Vector3::new(a, b, v.z)
        };
        let offset = Vector3::from(state.position_m) - self.origin_m;
        let [dx, dy] = rotate(-self.heading_rad, [offset.x, offset.y]);
        let d = Vector3::new(dx, dy, offset.z);
        let linear = turn(x.fixed_rows::<3>(LINEAR).into());
        let angular = turn(x.fixed_rows::<3>(ANGULAR).into()) + d.cross(&linear);
        let mut out = *x;
        out.fixed_rows_mut::<3>(LINEAR).copy_from(&linear);
        out.fixed_rows_mut::<3>(ANGULAR).copy_from(&angular);
        out
    }
}

/// A world vector in `state`'s body frame (yaw only: the level frame).
fn to_body(state: &SimState, v: &Vector3<f64>) -> Vector3<f64> {
    let [x, y] = rotate(-state.heading_rad, [v.x, v.y]);
    Vector3::new(x, y, v.z)
}

/// A contact's wrench on one body: its impulse and the impulse's moment
/// about the world origin (world frame).
struct Wrench {
    impulse: Vector3<f64>,
    moment_about_origin: Vector3<f64>,
}

impl Wrench {
    fn of(p: &caster_subject::PairImpulse) -> Self {
        let (n, t) = vectors(p);
        Self {
            impulse: n + t,
            moment_about_origin: Vector3::from(p.moment_on_first_about_origin_in_world),
        }
    }

    /// Its generalized impulse on the body whose point `q` (body frame of
    /// `start`, from `C`) has the velocity Jacobian `linear` and whose
    /// angular velocity has `angular`: `J_qᵀ P + J_ωᵀ (M_O − r_q × P)`.
    fn generalized(
        &self,
        start: &SimState,
        q: &Vector3<f64>,
        linear: &Jacobian3,
        angular: &Jacobian3,
    ) -> Velocity {
        let r_q = in_world(start, q);
        let moment_about_q = self.moment_about_origin - r_q.cross(&self.impulse);
        linear.transpose() * to_body(start, &self.impulse)
            + angular.transpose() * to_body(start, &moment_about_q)
    }
}

/// Where a body-frame point of `start` (from `C`) is in the world.
fn in_world(start: &SimState, q: &Vector3<f64>) -> Vector3<f64> {
    let [x, y] = rotate(start.heading_rad, [q.x, q.y]);
    Vector3::from(start.position_m) + Vector3::new(x, y, q.z)
}

/// The generalized impulse of step `k`'s contacts, gravity and damping, in
/// the body frame of `start` (the state the step began from). Each
/// contact's wrench is taken about the model's contact point (the bumper's,
/// a wheel's lowest point), so a point contact there leaves no moment and a
/// line contact's (a cylinder wheel's) is its whole wrench.
fn step_impulse(
    setting: &ImpactSetting<'_>,
    start: &SimState,
    model: &SpatialModel,
    step: &super::ContactStep,
) -> Velocity {
    let o = &step.observation;
    let dt = o.now.state.time_s - start.time_s;
    let [nx, ny] = setting.normal_in_world;
    let q_wall = setting.contact(start).point_in_body;
    // Every wall's wrench: a second wall touched in the same step (the
    // bumper is rigid on the platform) acts through the same Jacobian.
    let mut wall = Wrench::of(&[o.wall, o.other_walls].into_iter().sum());
    // The harness's push acts at the bumper's contact point, along the normal.
    let push = Vector3::new(nx, ny, 0.0) * step.push_n_s;
    wall.impulse += push;
    wall.moment_about_origin += in_world(start, &q_wall).cross(&push);
    let platform = model.platform_point_jacobian(&q_wall);
    let mut g = wall.generalized(
        start,
        &q_wall,
        &platform,
        &model.platform_angular_jacobian(),
    );
    for i in 0..CHAINS {
        g += Wrench::of(&o.wheels[i]).generalized(
            start,
            &model.wheel_contact_point(i),
            &model.wheel_contact_jacobian(i),
            &model.wheel_angular_jacobian(i),
        );
    }
    g -= model.mass_matrix().column(LINEAR + 2) * (setting.settings.gravity_m_per_s2 * dt);
    let c = setting.settings.joint_damping;
    for row in 6..NV {
        g[row] -= c * o.now.state.spatial_velocity[row] * dt;
    }
    g
}

/// The balance's relative residual (`ImpactResiduals::momentum`).
pub(super) fn balance(
    setting: &ImpactSetting<'_>,
    log: &ImpactLog<'_>,
    scale: &Scale,
) -> Result<f64, RunError> {
    let pre = &log.pre.state;
    let common = Common {
        heading_rad: pre.heading_rad,
        origin_m: Vector3::from(pre.position_m),
    };
    let models = &scale.models;
    let mut start = pre;
    let mut imbalance = -(models[0].mass_matrix() * Velocity::from(pre.spatial_velocity));
    for (k, step) in log.steps.iter().enumerate() {
        imbalance -= common.of(start, &step_impulse(setting, start, &models[k], step));
        start = &step.observation.now.state;
    }
    let last = &models[models.len() - 1];
    imbalance += common.of(
        start,
        &(last.mass_matrix() * Velocity::from(start.spatial_velocity)),
    );
    let wall = models[0].wall_row(&setting.contact(pre)).transpose() * scale.impulse_n_s;
    let metric = Metric::new(&models[0], setting.settings.root)?;
    Ok(metric.norm(&imbalance) / metric.norm(&wall))
}

/// The kinetic metric `‖x‖ = √(xᵀ M⁻¹ x)` over the rows the root leaves
/// free (a held-level root's roll and pitch rows, which its hold balances,
/// left out).
struct Metric {
    rows: Vec<usize>,
    cholesky: nalgebra::Cholesky<f64, nalgebra::Dyn>,
}

impl Metric {
    fn new(model: &SpatialModel, root: RootMode) -> Result<Self, RunError> {
        let held = [ANGULAR, ANGULAR + 1];
        let rows: Vec<usize> = (0..NV)
            .filter(|r| root == RootMode::Free || !held.contains(r))
            .collect();
        let m = model.mass_matrix();
        let reduced = DMatrix::from_fn(rows.len(), rows.len(), |a, b| m[(rows[a], rows[b])]);
        let cholesky = reduced
            .cholesky()
            .ok_or(RunError::Residuals(ResidualsError::MassMatrix))?;
        Ok(Self { rows, cholesky })
    }

    fn norm(&self, x: &Velocity) -> f64 {
        let v = DVector::from_iterator(self.rows.len(), self.rows.iter().map(|&r| x[r]));
        v.dot(&self.cholesky.solve(&v)).max(0.0).sqrt()
    }
}
