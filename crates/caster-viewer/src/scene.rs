//! Recording a wall-collision scene: [`SceneRecorder`] observes the run
//! (a [`caster_registry::SceneObserver`]) and logs the robot in 3D, the
//! contact and the impulses, the time series and the verdict.

use std::path::{Path, PathBuf};

use caster_registry::{
    DrawnSubject, ForSubject, NoObserver, Phase, RapierMultibody, Scene, SceneObserver,
    SceneReport, StepRecord, Subject, WallGeometry, run_scene_on,
};
use caster_sim::{Bumper, Outline, SimRobot, WheelShape};

use crate::{Recorder, Sink, ViewerError, f32s};

mod bumper;
mod entry;
mod verdict;

use bumper::log_bumper;
pub use entry::{record_scene, record_scene_on, rrd_path, subject_recording_name};

/// Slip arrows: metres per m/s of slip.
const SLIP_ARROW_SCALE_S: f64 = 1.0;
/// Impulse arrows: metres per N·s.
const IMPULSE_ARROW_M_PER_N_S: f64 = 0.02;
/// Ground impulses per step are the weight times the step (≈ 5 mN·s at
/// 0.25 ms) outside the impact: their arrows are drawn this many times
/// longer than the wall's, so the wheels' static loads show too.
const MIN_STEP_FOR_ARROWS: f64 = 0.01;

fn pose_transform(pose: &caster_sim::Pose) -> rerun::Transform3D {
    let t = pose.translation;
    let q = pose.rotation;
    rerun::Transform3D::from_translation_rotation(
        f32s([t.x, t.y, t.z]),
        rerun::Quaternion::from_xyzw([q.x as f32, q.y as f32, q.z as f32, q.w as f32]),
    )
}

/// Records one wall-collision scene: attach it to
/// [`caster_registry::run_scene_observed`].
#[derive(Debug)]
pub struct SceneRecorder {
    rec: Recorder,
    wall: Option<WallGeometry>,
    /// The twist after the impact of the model the scene is judged against.
    reference_twist_after: Option<[f64; 3]>,
    cumulative_impulse_n_s: f64,
    extra_time_s: f64,
    /// The first error rerun reported, if any (logging never stops the run).
    error: Option<String>,
}

impl SceneRecorder {
    /// Record into `rec`, continuing `extra_time_s` after the impact so that
    /// the bounce can be watched.
    #[must_use]
    pub fn new(rec: Recorder, extra_time_s: f64) -> Self {
        Self {
            rec,
            wall: None,
            reference_twist_after: None,
            cumulative_impulse_n_s: 0.0,
            extra_time_s,
            error: None,
        }
    }

    /// Finish: flush, and report the first logging error, if any.
    ///
    /// # Errors
    /// [`ViewerError::Rerun`] if logging or flushing failed.
    pub fn close(self) -> Result<(), ViewerError> {
        self.rec.flush()?;
        match self.error {
            Some(e) => Err(ViewerError::Rerun(e)),
            None => Ok(()),
        }
    }

    fn keep(&mut self, r: Result<(), ViewerError>) {
        if let (Err(e), None) = (r, &self.error) {
            self.error = Some(e.to_string());
        }
    }

    fn log_geometry<S: DrawnSubject>(
        &self,
        robot: &S,
        wall: &WallGeometry,
    ) -> Result<(), ViewerError> {
        let rec = self.rec.stream();
        let p = robot.params();
        let f = |x: f64| x as f32;
        let (centre, half) = ground_patch(robot.state().position_m, wall);
        rec.log_static(
            "world/ground",
            &rerun::Boxes3D::from_centers_and_half_sizes(
                [[f(centre[0]), f(centre[1]), -0.005]],
                [[f(half), f(half), 0.005]],
            )
            .with_colors([rerun::Color::from_rgb(90, 90, 90)]),
        )?;
        log_wall(rec, "world/wall", wall)?;
        rec.log_static(
            "world/robot/platform/body",
            &rerun::Cylinders3D::from_lengths_and_radii([0.01], [f(p.platform_radius_m)])
                .with_colors([rerun::Color::from_rgb(80, 140, 220)]),
        )?;
        log_bumper(rec, &wall.bumper)?;
        for i in 0..3 {
            rec.log_static(
                format!("world/robot/link_{}", i + 1),
                &rerun::Boxes3D::from_centers_and_half_sizes(
                    [[f(-(p.d_m - p.p_m) + p.d_m / 2.0), 0.0, 0.0]],
                    [[f(p.d_m / 2.0), 0.004, f(p.h_m / 2.0)]],
                )
                .with_colors([rerun::Color::from_rgb(200, 200, 60)]),
            )?;
            let width = match robot.wheel_shape() {
                WheelShape::Ball => 2.0 * p.r_m,
                WheelShape::Cylinder => SimRobot::wheel_width_m(p),
            };
            // rerun's cylinders stand on local +Z; the wheel's axle is its local +Y.
            rec.log_static(
                format!("world/robot/wheel_{}/shape", i + 1),
                &rerun::Transform3D::from_rotation(rerun::RotationAxisAngle::new(
                    [1.0, 0.0, 0.0],
                    rerun::Angle::from_degrees(90.0),
                )),
            )?;
            rec.log_static(
                format!("world/robot/wheel_{}/shape", i + 1),
                &rerun::Cylinders3D::from_lengths_and_radii([f(width)], [f(p.r_m)])
                    .with_colors([rerun::Color::from_rgb(40, 40, 40)]),
            )?;
        }
        self.name_plots()
    }

    /// The plots' display names.
    fn name_plots(&self) -> Result<(), ViewerError> {
        for (path, name) in [
            ("plots/twist/vx_sim", "v_x sim (m/s)"),
            ("plots/twist/vy_sim", "v_y sim (m/s)"),
            ("plots/twist/wz_sim", "ω sim (rad/s)"),
            ("plots/twist/vx_reference", "v_x reference (m/s)"),
            ("plots/twist/vy_reference", "v_y reference (m/s)"),
            ("plots/twist/wz_reference", "ω reference (rad/s)"),
            ("plots/twist_error/vx", "v_x sim − reference (m/s)"),
            ("plots/twist_error/vy", "v_y sim − reference (m/s)"),
            ("plots/twist_error/wz", "ω sim − reference (rad/s)"),
            ("plots/wall_impulse/step", "wall impulse per step (N·s)"),
            ("plots/wall_impulse/cumulative", "wall impulse summed (N·s)"),
            ("plots/wall_impulse/reference", "reference (N·s)"),
            ("plots/wall_impulse/exact", "exact planar model (N·s)"),
            ("plots/energy/kinetic", "kinetic energy (J)"),
        ] {
            self.rec.name_series(path, name)?;
        }
        for i in 1..=3 {
            for (k, sym) in [("eta_dot", "η̇"), ("theta_dot", "θ̇"), ("phi_dot", "φ̇")] {
                self.rec.name_series(
                    &format!("plots/joint_rates/chain_{i}/{k}"),
                    &format!("chain {i} {sym} (rad/s)"),
                )?;
            }
        }
        Ok(())
    }

    fn log_step<S: DrawnSubject>(
        &mut self,
        robot: &S,
        step: &StepRecord,
    ) -> Result<(), ViewerError> {
        self.rec.set_time(step.step, step.time_s);
        let rec = self.rec.stream();
        let (platform, links, wheels) = robot.body_poses();
        rec.log("world/robot/platform", &pose_transform(&platform))?;
        for i in 0..3 {
            rec.log(
                format!("world/robot/link_{}", i + 1),
                &pose_transform(&links[i]),
            )?;
            rec.log(
                format!("world/robot/wheel_{}", i + 1),
                &pose_transform(&wheels[i]),
            )?;
        }
        if step.phase == Phase::Settle {
            return Ok(()); // the plots start when the robot is set rolling
        }
        let s = robot.state();
        let [vx, vy, wz] = s.twist_in_body;
        self.rec.scalar("plots/twist/vx_sim", vx)?;
        self.rec.scalar("plots/twist/vy_sim", vy)?;
        self.rec.scalar("plots/twist/wz_sim", wz)?;
        for (i, c) in s.chains.iter().enumerate() {
            self.rec.scalar(
                &format!("plots/joint_rates/chain_{}/eta_dot", i + 1),
                c.eta_dot,
            )?;
            self.rec.scalar(
                &format!("plots/joint_rates/chain_{}/theta_dot", i + 1),
                c.theta_dot,
            )?;
            self.rec.scalar(
                &format!("plots/joint_rates/chain_{}/phi_dot", i + 1),
                c.phi_dot,
            )?;
        }
        self.rec
            .scalar("plots/energy/kinetic", robot.kinetic_energy_j())?;
        if matches!(step.phase, Phase::Impact | Phase::After) {
            self.log_ground(robot, &wheels)?;
        }
        self.log_contact(robot, &wheels, &s, step)
    }

    /// Each wheel's ground impulse this step (normal and tangential plots, an
    /// arrow at its contact) and its clearance above the ground, so that a
    /// lifted wheel shows as a clearance above zero and no impulse: from the
    /// impact on (the approach would triple the recording for static loads).
    fn log_ground<S: DrawnSubject>(
        &mut self,
        robot: &S,
        wheels: &[caster_sim::Pose; 3],
    ) -> Result<(), ViewerError> {
        let r = robot.params().r_m;
        let impulses = robot.wheel_ground_impulses();
        for (i, w) in wheels.iter().enumerate() {
            let k = i + 1;
            let contact = impulses[i];
            self.rec.scalar(
                &format!("plots/ground_impulse/wheel_{k}/normal"),
                contact.normal_n_s,
            )?;
            self.rec.scalar(
                &format!("plots/ground_impulse/wheel_{k}/tangential"),
                contact.tangential_n_s,
            )?;
            self.rec.scalar(
                &format!("plots/wheel_clearance_m/wheel_{k}"),
                w.translation.z - r,
            )?;
            let [nx, ny, nz] = contact.normal_on_first_in_world;
            let len = IMPULSE_ARROW_M_PER_N_S / MIN_STEP_FOR_ARROWS;
            self.rec.stream().log(
                format!("world/ground_impulse/wheel_{k}"),
                &rerun::Arrows3D::from_vectors([f32s([nx * len, ny * len, nz * len])])
                    .with_origins([f32s([w.translation.x, w.translation.y, 0.0])])
                    .with_colors([rerun::Color::from_rgb(70, 120, 230)]),
            )?;
        }
        Ok(())
    }

    /// Wheel slip arrows, the wall impulse (plots and arrow), and after the
    /// impact the exact twist beside the simulated one.
    fn log_contact<S: DrawnSubject>(
        &mut self,
        robot: &S,
        wheels: &[caster_sim::Pose; 3],
        s: &caster_sim::SimState,
        step: &StepRecord,
    ) -> Result<(), ViewerError> {
        let rec = self.rec.stream();
        let slips = robot.wheel_slip_m_per_s();
        for (i, w) in wheels.iter().enumerate() {
            let o = w.translation;
            let [sx, sy] = slips[i];
            rec.log(
                format!("world/slip/wheel_{}", i + 1),
                &rerun::Arrows3D::from_vectors([f32s([
                    sx * SLIP_ARROW_SCALE_S,
                    sy * SLIP_ARROW_SCALE_S,
                    0.0,
                ])])
                .with_origins([f32s([o.x, o.y, 0.0])]),
            )?;
        }
        let impulse = step.wall_normal_impulse_n_s + step.harness_push_n_s;
        if step.phase != Phase::Settle {
            self.cumulative_impulse_n_s += impulse;
            self.rec.scalar("plots/wall_impulse/step", impulse)?;
            self.rec
                .scalar("plots/wall_impulse/cumulative", self.cumulative_impulse_n_s)?;
        }
        if let (Some(wall), true) = (&self.wall, impulse > 0.0) {
            let c = contact_in_world(robot, s, wall);
            let [nx, ny] = wall.normal_in_world;
            rec.log(
                "world/contact/point",
                &rerun::Points3D::new([f32s(c)]).with_radii([0.004]),
            )?;
            let len = impulse * IMPULSE_ARROW_M_PER_N_S;
            rec.log(
                "world/contact/impulse_sim",
                &rerun::Arrows3D::from_vectors([f32s([nx * len, ny * len, 0.0])])
                    .with_origins([f32s(c)])
                    .with_colors([rerun::Color::from_rgb(230, 60, 60)]),
            )?;
        }
        if let (Some(reference), Phase::After) = (self.reference_twist_after, step.phase) {
            for (k, (sim, ex)) in ["vx", "vy", "wz"]
                .iter()
                .zip(s.twist_in_body.iter().zip(reference))
            {
                self.rec.scalar(&format!("plots/twist/{k}_reference"), ex)?;
                self.rec
                    .scalar(&format!("plots/twist_error/{k}"), sim - ex)?;
            }
        }
        Ok(())
    }
}

/// The wall contact in the world, at the bumper's height.
fn contact_in_world<S: DrawnSubject>(
    robot: &S,
    s: &caster_sim::SimState,
    wall: &WallGeometry,
) -> [f64; 3] {
    let [cx, cy] = caster_model::planar::rotate(s.heading_rad, wall.contact_in_body_m);
    let p = robot.params();
    let above_c = p.bumper_contact_height_m() - p.platform_height_m();
    [
        s.position_m[0] + cx,
        s.position_m[1] + cy,
        s.position_m[2] + above_c,
    ]
}

impl<S: DrawnSubject> SceneObserver<S> for SceneRecorder {
    fn setup(&mut self, robot: &S, _scene: &Scene, wall: &WallGeometry) {
        self.wall = Some(*wall);
        let r = self.log_geometry(robot, wall);
        self.keep(r);
    }

    fn second_wall(&mut self, _robot: &S, wall: &WallGeometry) {
        let r = log_wall(self.rec.stream(), "world/wall_2", wall);
        self.keep(r.map_err(ViewerError::from));
    }

    fn step(&mut self, robot: &S, step: &StepRecord) {
        let r = self.log_step(robot, step);
        self.keep(r);
    }

    fn finish(&mut self, robot: &S, report: &SceneReport) {
        self.reference_twist_after = report
            .reference
            .as_ref()
            .map(|j| j.twist_after)
            .or_else(|| report.analytic.as_ref().map(|a| a.twist_after));
        let r = self.log_verdict(robot, report);
        self.keep(r);
    }

    fn extra_time_s(&self) -> f64 {
        self.extra_time_s
    }
}

/// The ground drawn around the robot and its wall, no larger: the 3D
/// view frames everything drawn, so a wide ground or wall leaves the
/// robot (0.2 m across) small in the middle of the view.
const GROUND_MARGIN_M: f64 = 0.12;
/// How far the robot reaches from C on the ground (m): the wheels' and
/// the bumper's reach beyond the 0.1 m platform, rounded up.
const ROBOT_REACH_M: f64 = 0.15;
/// The smallest half-size of the ground patch (m).
const GROUND_MIN_HALF_M: f64 = 0.25;
/// The wall's half-width and half-height as drawn (m): a patch of the
/// plane around the contact, a little higher than the bumper.
const WALL_DRAWN_HALF_M: [f64; 2] = [0.2, 0.06];

/// The ground patch: centred between the robot and the wall's point,
/// reaching both, the robot's [`ROBOT_REACH_M`] included, with
/// [`GROUND_MARGIN_M`] to spare.
fn ground_patch(robot_m: [f64; 3], wall: &WallGeometry) -> ([f64; 2], f64) {
    let centre = [
        0.5 * (robot_m[0] + wall.point_m[0]),
        0.5 * (robot_m[1] + wall.point_m[1]),
    ];
    let reach = (0.5 * (robot_m[0] - wall.point_m[0]).hypot(robot_m[1] - wall.point_m[1])).max(0.0);
    (
        centre,
        (reach + ROBOT_REACH_M + GROUND_MARGIN_M).max(GROUND_MIN_HALF_M),
    )
}

/// A wall as a thin box behind its plane, turned to its normal.
fn log_wall(
    rec: &rerun::RecordingStream,
    path: &str,
    wall: &WallGeometry,
) -> Result<(), rerun::RecordingStreamError> {
    let f = |x: f64| x as f32;
    let [nx, ny] = wall.normal_in_world;
    let angle = f(ny.atan2(nx));
    rec.log_static(
        path,
        &rerun::Boxes3D::from_centers_and_half_sizes(
            [[
                f(wall.point_m[0] - nx * 0.01),
                f(wall.point_m[1] - ny * 0.01),
                f(WALL_DRAWN_HALF_M[1]),
            ]],
            [[0.01, f(WALL_DRAWN_HALF_M[0]), f(WALL_DRAWN_HALF_M[1])]],
        )
        .with_rotation_axis_angles([rerun::RotationAxisAngle::new(
            [0.0, 0.0, 1.0],
            rerun::Angle::from_radians(angle),
        )])
        .with_colors([rerun::Color::from_unmultiplied_rgba(200, 120, 60, 160)]),
    )
}
