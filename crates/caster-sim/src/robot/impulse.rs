//! The robot on impulse joints: seven free rigid bodies whose velocities
//! are the state. Here are the reads and writes that differ from the
//! multibody's: the steering angle from the bodies' poses, the 12 spatial
//! velocities from the bodies' velocities, each body's velocity set from
//! them, and coming to rest.
//!
//! ## Reading the joint coordinates
//! With the platform's rotation `R`, link `i`'s `R_l` and the wheel's
//! angular velocity `ω_w`:
//! - `φ_i`: the link's `x` axis in the platform frame is `(cos φ, −sin φ)`
//!   (`mod.rs`), so `φ = atan2(−x_y, x_x)`, unwrapped to within π of its
//!   value at build (a multibody accumulates its joint coordinate; a scene
//!   turns a caster far less than half a turn);
//! - `φ̇_i = −(ω_l − ω)·R ẑ` (a positive `φ̇` turns the link about `−z`);
//! - `θ̇_i = (ω_w − ω_l)·R_l ŷ`, `R_l ŷ` the axle.
//!
//! Impulse joints hold only as well as their solver: these are the
//! projections of the bodies' velocities on the joints' free axes, and the
//! rest of the relative motion (the joints' violation) is what
//! [`SimRobot::joint_violation_m_per_s`] reports.
//!
//! ## Coming to rest
//! The contact law at rest is the multibody's (`rest.rs`: each point a
//! spring of compliance `h·cfm_coeff/(r·erp_inv_dt)`), with two
//! differences. The contact's projected mass `r` is the wheel's alone,
//! `1/(1/m + (a×n)ᵀI⁻¹(a×n))`: Rapier solves contacts and joints as separate
//! rows, so a contact row sees only its own body. The support coordinates
//! are rigid motions of the whole robot about `C`: the height, and with a
//! free root roll and pitch. The joints are not rigid, so the placed robot
//! is then stepped at rest without advancing the clock, at 1 ms
//! ([`IMPULSE_SETTLE_COARSE_DT_S`]) when the scene's step is finer and with
//! one stabilization iteration: for [`IMPULSE_SAG_S`], while the chain sags
//! to its resting residual; then it is placed again (the same solve, from
//! the sagged chain) and stopped, and stepped to [`IMPULSE_REST_SETTLE_S`];
//! then stepped [`IMPULSE_SETTLE_FINE_STEPS`] times at the scene's own step
//! and settings.
//! Placing again removes what a settle alone leaves to the contacts' slow,
//! overdamped recovery (their depth converges by a factor of about 3 in
//! 0.1 s), which a 1 s settle had not quite finished.

use super::*;
use nalgebra::{DMatrix, DVector};

/// The support solve's Newton iterations: the rows are linear in the small
/// rotation, the pose exact in it; two solves leave the second-order
/// remainder (tilts of order 1e-4 rad) below 1e-12 m.
const REST_SUPPORT_SOLVES: usize = 2;

/// How long the placed robot on impulse joints is stepped at rest before
/// it is placed again (s). The contact springs are solved exactly, but the
/// joints are not rigid: at the defaults (1 ms, 4 substeps, 1 PGS
/// iteration) the chain sags a further 36 µm and its joints shudder (a
/// relative velocity of 0.16 on the first step, m/s or rad/s, 2e-3 after
/// 0.1 s), while the contacts, disturbed, recover their depth slowly.
pub const IMPULSE_SAG_S: f64 = 0.1;

/// How long, in all, the placed robot is stepped at rest at the coarse
/// step (s). Traced on one scene, placed again at [`IMPULSE_SAG_S`], the
/// platform's height came within 1e-9 m of where a whole second of
/// settling (this constant's value until 2026-12-21) ends 0.075 s later;
/// settled alone it was 2e-7 m away at 0.1 s. Longer settles do not
/// converge further: on impulse joints at rest some body's velocity grows
/// slowly (to about 1e-3 in 1 s, the solver's residual), and the robot
/// creeps, most of all with no ground friction (`docs/engines.md`).
pub const IMPULSE_REST_SETTLE_S: f64 = 0.2;

/// The time step of the settle (s), when the scene's is finer: the sag is
/// a static balance of soft joint and contact rows, reached at 1 ms in a
/// fraction of the steps. Its balance depends on the solver's substep a
/// little (a settle at 4 ms moved wall impulses by up to 21 %, a different
/// rest), so the settle ends with [`IMPULSE_SETTLE_FINE_STEPS`] at the
/// scene's own step. Measured over the 105 shipped scenes against the
/// whole settle at the scene's step and settings: wall impulses moved by
/// 5.1e-5 median, 0.40 % at worst (`freeroot-mu000-fig11-oblique30-harness`),
/// against this subject's own gap of −20 % to +3 %; no verdict changed
/// (`docs/performance.md`).
pub const IMPULSE_SETTLE_COARSE_DT_S: f64 = 0.001;

/// The solver's stabilization iterations while the sag settles: the
/// balance is a fixed point of the steps, whatever the iterations within
/// one (16, the scenes' setting, and 1 gave wall impulses 4.9e-7 apart at
/// the median over the 105 scenes, 0.07 % at worst), and a step costs about
/// half as much with one.
pub const IMPULSE_SETTLE_STABILIZATION_ITERATIONS: usize = 1;

/// Steps at the scene's own step and settings that end the settle, so that
/// the contact and joint impulses the next step starts from are the scene
/// step's. The chain's balance at the finer step is not quite the coarse
/// one's: at 0.25 ms the next step at rest moves the platform by up to
/// 6e-8 m after 20 of these steps and 4.4e-9 m after 50
/// (`tests/impulse_joints.rs`); placing it again at the finer step first
/// changed neither.
pub const IMPULSE_SETTLE_FINE_STEPS: u64 = 50;

impl SimRobot {
    /// `φ` of each chain from the link's and platform's poses.
    pub(super) fn phi_rad_impulse(&self) -> [f64; CHAINS] {
        let to_platform = self.platform_pose().rotation.inverse();
        std::array::from_fn(|i| {
            let x = to_platform * (self.body_pose(self.links[i]).rotation * Vector::X);
            let measured = (-x.y).atan2(x.x);
            let phi0 = self.phi0_rad[i];
            let turn = std::f64::consts::TAU;
            phi0 + (measured - phi0 + std::f64::consts::PI).rem_euclid(turn) - std::f64::consts::PI
        })
    }

    /// The 12 spatial velocities from the bodies' velocities (module docs).
    pub(super) fn spatial_velocity_impulse(&self) -> [f64; 12] {
        let (v_world, w_world) = self.platform_velocity_world();
        let rotation = self.platform_pose().rotation;
        let to_body = rotation.inverse();
        let (v, w) = (to_body * v_world, to_body * w_world);
        let up = rotation * Vector::Z;
        let mut nu = [v.x, v.y, v.z, w.x, w.y, w.z, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        for i in 0..CHAINS {
            let (_, w_link) = self.body_velocity(self.links[i]);
            let (_, w_wheel) = self.body_velocity(self.wheels[i]);
            let axle = self.body_pose(self.links[i]).rotation * Vector::Y;
            nu[6 + i] = -(w_link - w_world).dot(up);
            nu[9 + i] = (w_wheel - w_link).dot(axle);
        }
        nu
    }

    /// Set every body's velocity from the velocity of `C` and the
    /// platform's angular velocity (world frame) and each chain's steering
    /// and spin rates: the rigid-body kinematics of the chain, so that every
    /// joint holds exactly at the start.
    pub(super) fn set_body_velocities(
        &mut self,
        v_c: Vector,
        w: Vector,
        steer: [f64; CHAINS],
        spin: [f64; CHAINS],
    ) {
        let platform = self.platform_pose();
        let c = platform.translation;
        let up = platform.rotation * Vector::Z;
        let mut velocities = vec![(
            self.platform,
            v_c + w.cross(self.platform_com_from_c_world()),
            w,
        )];
        for i in 0..CHAINS {
            let [ax, ay] = self.params.steering_axis_in_body(i);
            let a = platform * v3(ax, ay, 0.0);
            let v_a = v_c + w.cross(a - c);
            let w_link = w - up * steer[i];
            let link = self.body_pose(self.links[i]);
            let wheel = self.body_pose(self.wheels[i]);
            let axle = link.rotation * Vector::Y;
            velocities.push((
                self.links[i],
                v_a + w_link.cross(link.translation - a),
                w_link,
            ));
            velocities.push((
                self.wheels[i],
                v_a + w_link.cross(wheel.translation - a),
                w_link + axle * spin[i],
            ));
        }
        for (h, v, w) in velocities {
            if let Some(rb) = self.world.bodies.get_mut(h) {
                rb.set_linvel(v, true);
                rb.set_angvel(w, true);
            }
        }
    }

    /// The largest relative velocity any joint lets through on a locked
    /// axis, at its anchor (m/s) or about it (rad/s, the larger of the two
    /// numbers): zero on a multibody, the solver's residual on impulse joints.
    #[must_use]
    pub fn joint_violation_m_per_s(&self) -> f64 {
        if self.joints == Joints::Multibody {
            return 0.0;
        }
        let platform = self.platform_pose();
        let up = platform.rotation * Vector::Z;
        let (v_pl, w_pl) = self.body_velocity(self.platform);
        let com_pl = platform.translation + self.platform_com_from_c_world();
        let at = |v: Vector, w: Vector, com: Vector, p: Vector| v + w.cross(p - com);
        let mut worst: f64 = 0.0;
        for i in 0..CHAINS {
            let [ax, ay] = self.params.steering_axis_in_body(i);
            let a = platform * v3(ax, ay, 0.0);
            let link = self.body_pose(self.links[i]);
            let wheel = self.body_pose(self.wheels[i]);
            let (v_l, w_l) = self.body_velocity(self.links[i]);
            let (v_w, w_w) = self.body_velocity(self.wheels[i]);
            let axle = link.rotation * Vector::Y;
            let steer_gap = at(v_l, w_l, link.translation, a) - at(v_pl, w_pl, com_pl, a);
            let steer_turn = (w_l - w_pl) - up * (w_l - w_pl).dot(up);
            let spin_gap = v_w - at(v_l, w_l, link.translation, wheel.translation);
            let spin_turn = (w_w - w_l) - axle * (w_w - w_l).dot(axle);
            for x in [steer_gap, steer_turn, spin_gap, spin_turn] {
                worst = worst.max(x.length());
            }
        }
        worst
    }

    /// [`SimError::Diverged`] if any body's velocity or pose is not finite.
    pub(super) fn check_finite_impulse(&self) -> Result<(), SimError> {
        let finite = self.bodies().into_iter().all(|h| {
            let rb = &self.world.bodies[h];
            rb.linvel().is_finite() && rb.angvel().is_finite() && rb.translation().is_finite()
        });
        if finite {
            Ok(())
        } else {
            Err(SimError::Diverged {
                time_s: self.time_s,
                what: "a body velocity",
            })
        }
    }

    /// Come to rest on impulse joints (module docs), then step at rest,
    /// placed again once the chain has sagged ([`SimRobot::settle_in_place`]),
    /// so that the joints sag to their residual and contacts and joints hold
    /// their resting impulses.
    pub(super) fn place_at_rest_impulse(&mut self) -> Result<RestRecord, SimError> {
        let mut total = [0.0; 3];
        let mut contacts = Vec::new();
        for _ in 0..REST_SUPPORT_SOLVES {
            let rest = self.solve_rest_impulse()?;
            self.move_rigidly(&rest.dq);
            for (t, d) in total.iter_mut().zip(rest.dq) {
                *t += d;
            }
            contacts = rest.contacts;
        }
        let height = self.platform_pose().translation.z;
        self.settle_in_place()?;
        let record = RestRecord {
            contacts,
            platform_drop_m: -total[0] + (height - self.platform_pose().translation.z),
            platform_tilt_rad: [total[1], total[2]],
            warm_start_steps: usize::try_from(self.settle_steps()).unwrap_or(usize::MAX),
            settled_in_place_s: Some(IMPULSE_REST_SETTLE_S),
        };
        self.check_finite_impulse()?;
        Ok(record)
    }

    /// Step the placed robot at rest without advancing the clock, placing
    /// it again after its chain has sagged (module docs), then stop it: the
    /// joints hold their resting residual and every contact and joint its
    /// resting impulse.
    fn settle_in_place(&mut self) -> Result<(), SimError> {
        let dt = self.settings.dt_s;
        let coarse_dt = IMPULSE_SETTLE_COARSE_DT_S.max(dt);
        let ip = &mut self.world.integration_parameters;
        let stabilization = ip.num_internal_stabilization_iterations;
        ip.num_internal_stabilization_iterations = IMPULSE_SETTLE_STABILIZATION_ITERATIONS;
        ip.dt = coarse_dt;
        let sag_steps = crate::steps::steps_in(IMPULSE_SAG_S, coarse_dt);
        self.step_in_place(sag_steps);
        self.place_again()?;
        let rest_steps = crate::steps::steps_in(IMPULSE_REST_SETTLE_S, coarse_dt);
        self.step_in_place(rest_steps.saturating_sub(sag_steps));
        let ip = &mut self.world.integration_parameters;
        ip.num_internal_stabilization_iterations = stabilization;
        ip.dt = dt;
        self.step_in_place(IMPULSE_SETTLE_FINE_STEPS);
        self.stop();
        self.check_finite_impulse()
    }

    /// `n` steps of the world at rest, the clock left where it is.
    fn step_in_place(&mut self, n: u64) {
        for _ in 0..n {
            self.world.step();
        }
    }

    /// Solve the rest equations again from the chain as it now is, move the
    /// robot rigidly to their solution and stop it.
    fn place_again(&mut self) -> Result<(), SimError> {
        for _ in 0..REST_SUPPORT_SOLVES {
            let rest = self.solve_rest_impulse()?;
            self.move_rigidly(&rest.dq);
        }
        self.stop();
        Ok(())
    }

    /// The steps [`SimRobot::settle_in_place`] takes, coarse and fine.
    fn settle_steps(&self) -> u64 {
        let coarse_dt = IMPULSE_SETTLE_COARSE_DT_S.max(self.settings.dt_s);
        crate::steps::steps_in(IMPULSE_REST_SETTLE_S, coarse_dt) + IMPULSE_SETTLE_FINE_STEPS
    }

    /// One solve of the rest equations over the whole robot's rigid
    /// support motions.
    fn solve_rest_impulse(&self) -> Result<RestImpulse, SimError> {
        let c = self.platform_pose().translation;
        let free = self.settings.root == RootMode::Free;
        let s = if free { 3 } else { 1 };
        let row = |p: Vector| -> [f64; 3] { [1.0, p.y - c.y, -(p.x - c.x)] };
        let k = CHAINS;
        let mut a = DMatrix::zeros(k + s, k + s);
        let mut rhs = DVector::zeros(k + s);
        let mut projected = [0.0; CHAINS];
        for i in 0..k {
            let centre = self.body_pose(self.wheels[i]).translation;
            let point = centre - Vector::Z * self.params.r_m;
            projected[i] = self.wheel_projected_mass_kg(i, point);
            a[(i, i)] = self.compliance_m_per_n(projected[i]);
            let r = row(point);
            for j in 0..s {
                a[(i, k + j)] = r[j];
                a[(k + j, i)] = r[j];
            }
            rhs[i] = -point.z;
        }
        let g = self.settings.gravity_m_per_s2;
        for h in self.bodies() {
            let rb = &self.world.bodies[h];
            let com = rb.mass_properties().world_com;
            let r = row(com);
            for j in 0..s {
                // Q = −m g ∂z/∂q_s; the row is ∂z/∂q_s.
                rhs[k + j] += rb.mass() * g * r[j];
            }
        }
        let (forces, x) = super::rest::solve_springs(a, &rhs, k)?;
        let contacts = (0..k)
            .map(|i| RestContact {
                wheel: i,
                normal_force_n: forces[i],
                penetration_m: forces[i] * self.compliance_m_per_n(projected[i]),
                projected_mass_kg: projected[i],
            })
            .collect();
        let mut dq = [0.0; 3];
        for (j, d) in dq.iter_mut().enumerate().take(s) {
            *d = x[k + j];
        }
        Ok(RestImpulse { contacts, dq })
    }

    /// The wheel's own projected mass at a ground point, `1/(1/m + (a×n)ᵀI⁻¹(a×n))`.
    fn wheel_projected_mass_kg(&self, i: usize, point: Vector) -> f64 {
        let rb = &self.world.bodies[self.wheels[i]];
        let mp = rb.mass_properties();
        let arm = (point - mp.world_com).cross(Vector::Z);
        let inv_inertia = mp.effective_world_inv_inertia;
        1.0 / (1.0 / rb.mass() + arm.dot(inv_inertia * arm))
    }

    /// Move every body rigidly: up by `dq[0]`, rolled by `dq[1]` and pitched
    /// by `dq[2]` about `C` (the support coordinates of the rest solve).
    fn move_rigidly(&mut self, dq: &[f64; 3]) {
        let c = self.platform_pose().translation;
        let turn = Rotation::from_scaled_axis(v3(dq[1], dq[2], 0.0));
        let motion = Pose::from_translation(c + Vector::Z * dq[0])
            * Pose::from_rotation(turn)
            * Pose::from_translation(-c);
        for h in self.bodies() {
            let pose = motion * self.body_pose(h);
            if let Some(rb) = self.world.bodies.get_mut(h) {
                rb.set_position(pose, false);
            }
        }
    }
}

/// The rest solve on impulse joints.
struct RestImpulse {
    contacts: Vec<RestContact>,
    /// Height, roll, pitch (the last two zero held level).
    dq: [f64; 3],
}
