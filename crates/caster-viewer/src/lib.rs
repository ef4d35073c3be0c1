//! # caster-viewer
//!
//! Rerun recordings of caster-validate runs — the only crate that knows
//! rerun. A [`Recorder`] wraps a `rerun::RecordingStream` with the project's
//! conventions (Z up, a `sim_time` timeline and a `step` sequence, named
//! plots under `plots/`, a default blueprint shipped inside the recording);
//! [`SceneRecorder`] observes a wall-collision scene
//! ([`caster_harness::SceneObserver`]) and logs the robot in 3D, the contact
//! and the impulses (simulated and predicted side by side), the time series
//! and the verdict. Trajectory and sweep runs use [`Recorder`] directly.
//!
//! Entity tree:
//!
//! | path | what |
//! |---|---|
//! | `world/ground`, `world/wall` | static geometry |
//! | `world/robot/platform`, `…/platform/body`, `…/platform/bumper` | platform pose per step, its disc and bumper |
//! | `world/robot/link_{1,2,3}`, `world/robot/wheel_{1,2,3}` (`…/shape`) | each body's pose per step, its shape |
//! | `world/contact/point`, `world/contact/impulse_sim`, `world/contact/impulse_exact` | the wall contact and the impulse arrows |
//! | `world/slip/wheel_{1,2,3}` | each wheel's contact slip velocity (arrow, 1 m per m/s) |
//! | `plots/twist/{vx,vy,wz}_{sim,exact}`, `plots/twist_error/{vx,vy,wz}` | platform twist, body frame |
//! | `plots/joint_rates/chain_{1,2,3}/{eta_dot,theta_dot,phi_dot}` | joint rates |
//! | `plots/wall_impulse/{step,cumulative,exact}` | wall impulse per step, summed, predicted |
//! | `plots/energy/kinetic` | kinetic energy of the seven bodies |
//! | `log/verdict` | the scene's verdict with its key numbers |
#![warn(missing_docs)]

mod reproduction;
mod sweep;
pub use reproduction::record_reproduction;
pub use sweep::{record_sweep, sweep_blueprint};

use std::path::{Path, PathBuf};

use caster_harness::{
    Phase, RapierMultibody, Scene, SceneObserver, SceneReport, StepRecord, WallGeometry,
};
use caster_sim::{SimRobot, WheelShape};
use rerun::blueprint::{
    Blueprint, Horizontal, Spatial3DView, TextLogView, TimePanel, TimeSeriesView, Vertical,
};

/// The application id of every recording.
pub const APP_ID: &str = "caster-validate";
/// The simulated-time timeline.
pub const SIM_TIME: &str = "sim_time";
/// The step sequence.
pub const STEP: &str = "step";
/// Slip arrows: metres per m/s of slip.
const SLIP_ARROW_SCALE_S: f64 = 1.0;
/// Impulse arrows: metres per N·s.
const IMPULSE_ARROW_M_PER_N_S: f64 = 0.02;

/// A recording could not be made.
#[derive(Debug, thiserror::Error)]
pub enum ViewerError {
    /// Rerun refused to open the sink or to log.
    #[error("rerun: {0}")]
    Rerun(String),
}

impl From<rerun::RecordingStreamError> for ViewerError {
    fn from(e: rerun::RecordingStreamError) -> Self {
        Self::Rerun(e.to_string())
    }
}

/// Where a recording goes.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Sink {
    /// Write a `.rrd` file.
    File(PathBuf),
    /// Stream to a running viewer (default URL when `None`).
    Connect(Option<String>),
    /// Start a viewer (`rerun` on PATH) and stream to it.
    Spawn,
}

/// The default layout: the 3D view beside the plots and the verdict, the time
/// panel on `sim_time`.
#[must_use]
pub fn default_blueprint() -> Blueprint {
    Blueprint::new(Horizontal::new([
        Spatial3DView::new("robot").with_origin("/world").into(),
        Vertical::new([
            TimeSeriesView::new("twist (body frame)")
                .with_origin("/plots/twist")
                .into(),
            TimeSeriesView::new("twist error, sim − exact")
                .with_origin("/plots/twist_error")
                .into(),
            TimeSeriesView::new("joint rates")
                .with_origin("/plots/joint_rates")
                .into(),
            TimeSeriesView::new("wall impulse")
                .with_origin("/plots/wall_impulse")
                .into(),
            TextLogView::new("verdict").with_origin("/log").into(),
        ])
        .into(),
    ]))
    .with_time_panel(TimePanel::new().with_timeline(SIM_TIME))
}

/// A recording stream with the project's conventions.
#[derive(Debug)]
pub struct Recorder {
    rec: rerun::RecordingStream,
}

impl Recorder {
    /// Open a recording named `name` into `sink`, with the default blueprint.
    ///
    /// # Errors
    /// [`ViewerError::Rerun`] if the sink cannot be opened.
    pub fn open(name: &str, sink: &Sink) -> Result<Self, ViewerError> {
        Self::open_with(name, sink, default_blueprint())
    }

    /// [`Recorder::open`] with another layout.
    ///
    /// # Errors
    /// [`ViewerError::Rerun`] if the sink cannot be opened.
    pub fn open_with(name: &str, sink: &Sink, blueprint: Blueprint) -> Result<Self, ViewerError> {
        let builder = Self::builder(name).with_blueprint(blueprint);
        let rec = match sink {
            Sink::File(path) => builder.save(path)?,
            Sink::Connect(None) => builder.connect_grpc()?,
            Sink::Connect(Some(url)) => builder.connect_grpc_opts(url.clone())?,
            Sink::Spawn => builder.spawn()?,
        };
        Self::init(rec)
    }

    /// Open a recording into memory (for tests); the storage holds the messages.
    ///
    /// # Errors
    /// [`ViewerError::Rerun`] if rerun refuses.
    pub fn in_memory(name: &str) -> Result<(Self, rerun::sink::MemorySinkStorage), ViewerError> {
        let (rec, storage) = Self::builder(name)
            .with_blueprint(default_blueprint())
            .memory()?;
        Ok((Self::init(rec)?, storage))
    }

    fn builder(name: &str) -> rerun::RecordingStreamBuilder {
        // A recording id derived from the name: the same run gives the same id.
        rerun::RecordingStreamBuilder::new(APP_ID)
            .recording_id(format!("{APP_ID}/{name}"))
            .recording_name(name)
    }

    fn init(rec: rerun::RecordingStream) -> Result<Self, ViewerError> {
        rec.set_log_time_enabled(false); // no wall-clock timeline: recordings depend on the run only
        rec.log_static("world", &rerun::ViewCoordinates::RIGHT_HAND_Z_UP())?;
        Ok(Self { rec })
    }

    /// The underlying stream, for logging anything the helpers do not cover.
    #[must_use]
    pub fn stream(&self) -> &rerun::RecordingStream {
        &self.rec
    }

    /// Set the time of what follows.
    pub fn set_time(&self, step: u64, time_s: f64) {
        self.rec
            .set_time_sequence(STEP, i64::try_from(step).unwrap_or(i64::MAX));
        self.rec.set_duration_secs(SIM_TIME, time_s.max(0.0));
    }

    /// Name a time series once (static `SeriesLines`).
    ///
    /// # Errors
    /// [`ViewerError::Rerun`] if rerun refuses.
    pub fn name_series(&self, path: &str, name: &str) -> Result<(), ViewerError> {
        self.rec
            .log_static(path, &rerun::SeriesLines::new().with_names([name]))?;
        Ok(())
    }

    /// One value of a time series at the current time.
    ///
    /// # Errors
    /// [`ViewerError::Rerun`] if rerun refuses.
    pub fn scalar(&self, path: &str, value: f64) -> Result<(), ViewerError> {
        self.rec.log(path, &rerun::Scalars::single(value))?;
        Ok(())
    }

    /// A point in the 3D view at the current time (m).
    ///
    /// # Errors
    /// [`ViewerError::Rerun`] if rerun refuses.
    pub fn point(
        &self,
        path: &str,
        position_m: [f64; 3],
        radius_m: f64,
    ) -> Result<(), ViewerError> {
        self.rec.log(
            path,
            &rerun::Points3D::new([f32s(position_m)]).with_radii([radius_m as f32]),
        )?;
        Ok(())
    }

    /// A line of the text log at the current time.
    ///
    /// # Errors
    /// [`ViewerError::Rerun`] if rerun refuses.
    pub fn text(&self, path: &str, text: &str, ok: bool) -> Result<(), ViewerError> {
        let level = if ok {
            rerun::TextLogLevel::INFO
        } else {
            rerun::TextLogLevel::ERROR
        };
        self.rec
            .log(path, &rerun::TextLog::new(text).with_level(level))?;
        Ok(())
    }

    /// Flush everything to the sink.
    ///
    /// # Errors
    /// [`ViewerError::Rerun`] if the sink fails.
    pub fn flush(&self) -> Result<(), ViewerError> {
        self.rec
            .flush_blocking()
            .map_err(|e| ViewerError::Rerun(e.to_string()))
    }
}

fn f32s(v: [f64; 3]) -> [f32; 3] {
    // Rerun's geometry is f32: display precision only, never used for results.
    v.map(|x| x as f32)
}

fn pose_transform(pose: &caster_sim::Pose) -> rerun::Transform3D {
    let t = pose.translation;
    let q = pose.rotation;
    rerun::Transform3D::from_translation_rotation(
        f32s([t.x, t.y, t.z]),
        rerun::Quaternion::from_xyzw([q.x as f32, q.y as f32, q.z as f32, q.w as f32]),
    )
}

/// Records one wall-collision scene: attach it to
/// [`caster_harness::run_scene_observed`].
#[derive(Debug)]
pub struct SceneRecorder {
    rec: Recorder,
    wall: Option<WallGeometry>,
    exact_twist_after: Option<[f64; 3]>,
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
            exact_twist_after: None,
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

    fn log_geometry(&self, robot: &SimRobot, wall: &WallGeometry) -> Result<(), ViewerError> {
        let rec = self.rec.stream();
        let p = robot.params();
        let f = |x: f64| x as f32;
        rec.log_static(
            "world/ground",
            &rerun::Boxes3D::from_centers_and_half_sizes([[0.0, 0.0, -0.005]], [[0.5, 0.5, 0.005]])
                .with_colors([rerun::Color::from_rgb(90, 90, 90)]),
        )?;
        let [nx, ny] = wall.normal_in_world;
        let angle = f(ny.atan2(nx));
        rec.log_static(
            "world/wall",
            &rerun::Boxes3D::from_centers_and_half_sizes(
                [[
                    f(wall.point_m[0] - nx * 0.01),
                    f(wall.point_m[1] - ny * 0.01),
                    0.15,
                ]],
                [[0.01, 0.4, 0.15]],
            )
            .with_rotation_axis_angles([rerun::RotationAxisAngle::new(
                [0.0, 0.0, 1.0],
                rerun::Angle::from_radians(angle),
            )])
            .with_colors([rerun::Color::from_unmultiplied_rgba(200, 120, 60, 160)]),
        )?;
        rec.log_static(
            "world/robot/platform/body",
            &rerun::Cylinders3D::from_lengths_and_radii([0.01], [f(p.platform_radius_m)])
                .with_colors([rerun::Color::from_rgb(80, 140, 220)]),
        )?;
        let [bx, by] = wall.bumper_centre_in_body_m;
        rec.log_static(
            "world/robot/platform/bumper",
            &rerun::Ellipsoids3D::from_centers_and_radii(
                [[f(bx), f(by), 0.0]],
                [f(wall.bumper_radius_m)],
            )
            .with_colors([rerun::Color::from_unmultiplied_rgba(80, 140, 220, 60)]),
        )?;
        for i in 0..3 {
            rec.log_static(
                format!("world/robot/link_{}", i + 1),
                &rerun::Boxes3D::from_centers_and_half_sizes(
                    [[f(-(p.d_m - p.p_m) + p.d_m / 2.0), 0.0, 0.0]],
                    [[f(p.d_m / 2.0), 0.004, f(p.h_m / 2.0)]],
                )
                .with_colors([rerun::Color::from_rgb(200, 200, 60)]),
            )?;
            let width = match robot.settings().wheel_shape {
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
        for (path, name) in [
            ("plots/twist/vx_sim", "v_x sim (m/s)"),
            ("plots/twist/vy_sim", "v_y sim (m/s)"),
            ("plots/twist/wz_sim", "ω sim (rad/s)"),
            ("plots/twist/vx_exact", "v_x exact (m/s)"),
            ("plots/twist/vy_exact", "v_y exact (m/s)"),
            ("plots/twist/wz_exact", "ω exact (rad/s)"),
            ("plots/twist_error/vx", "v_x sim − exact (m/s)"),
            ("plots/twist_error/vy", "v_y sim − exact (m/s)"),
            ("plots/twist_error/wz", "ω sim − exact (rad/s)"),
            ("plots/wall_impulse/step", "wall impulse per step (N·s)"),
            ("plots/wall_impulse/cumulative", "wall impulse summed (N·s)"),
            ("plots/wall_impulse/exact", "exact model (N·s)"),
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

    fn log_step(&mut self, robot: &SimRobot, step: &StepRecord) -> Result<(), ViewerError> {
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
            let c = contact_in_world(&s, wall);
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
        if let (Some(exact), Phase::After) = (self.exact_twist_after, step.phase) {
            for (k, (sim, ex)) in ["vx", "vy", "wz"]
                .iter()
                .zip(s.twist_in_body.iter().zip(exact))
            {
                self.rec.scalar(&format!("plots/twist/{k}_exact"), ex)?;
                self.rec
                    .scalar(&format!("plots/twist_error/{k}"), sim - ex)?;
            }
        }
        Ok(())
    }

    /// Logged at the time of the impact's end (the last step logged).
    fn log_verdict(&mut self, robot: &SimRobot, r: &SceneReport) -> Result<(), ViewerError> {
        let rec = self.rec.stream();
        if let (Some(exact), Some(wall)) = (&r.analytic, &self.wall) {
            // The predicted impulse beside the simulated one, at the contact.
            let c = contact_in_world(&robot.state(), wall);
            let [nx, ny] = wall.normal_in_world;
            let len = exact.impulse_n_s * IMPULSE_ARROW_M_PER_N_S;
            rec.log_static(
                "world/contact/impulse_exact",
                &rerun::Arrows3D::from_vectors([f32s([nx * len, ny * len, 0.0])])
                    .with_origins([f32s([c[0], c[1], c[2] + 0.01])])
                    .with_colors([rerun::Color::from_rgb(60, 200, 90)])
                    .with_labels([format!("exact {:.4} N·s", exact.impulse_n_s)]),
            )?;
            rec.log_static(
                "plots/wall_impulse/exact",
                &rerun::Scalars::single(exact.impulse_n_s),
            )?;
        }
        let pct =
            |x: Option<f64>| x.map_or_else(|| "—".to_owned(), |v| format!("{:+.3} %", v * 100.0));
        let text = format!(
            "{} {}: e = {} ({}, bounce by {}); impulse exact {} N·s, sim {} N·s ({} from exact, {} from two-mass); incomplete model {} from exact; twist error {}; e_eff {}{}",
            r.scene,
            if r.passed { "PASS" } else { "FAIL" },
            r.restitution,
            r.restitution_mode,
            r.bounce_applied_by,
            r.analytic
                .as_ref()
                .map_or_else(|| "—".to_owned(), |a| format!("{:.5}", a.impulse_n_s)),
            r.sim
                .as_ref()
                .map_or_else(|| "—".to_owned(), |s| format!("{:.5}", s.impulse_n_s)),
            pct(r.impulse_rel_error),
            pct(r.two_mass_rel_error),
            pct(r.incomplete_rel_error),
            r.twist_rel_error
                .map_or_else(|| "—".to_owned(), |v| format!("{:.3} %", v * 100.0)),
            r.sim.as_ref().map_or_else(
                || "—".to_owned(),
                |s| format!("{:.4}", s.effective_restitution)
            ),
            if r.failures.is_empty() {
                String::new()
            } else {
                format!("; failures: {}", r.failures.join("; "))
            },
        );
        self.rec.text("log/verdict", &text, r.passed)?;
        Ok(())
    }
}

fn contact_in_world(s: &caster_sim::SimState, wall: &WallGeometry) -> [f64; 3] {
    let (sn, cs) = s.heading_rad.sin_cos();
    let [cx, cy] = wall.contact_in_body_m;
    [
        s.position_m[0] + cs * cx - sn * cy,
        s.position_m[1] + sn * cx + cs * cy,
        s.position_m[2],
    ]
}

impl SceneObserver for SceneRecorder {
    fn setup(&mut self, robot: &RapierMultibody, _scene: &Scene, wall: &WallGeometry) {
        self.wall = Some(*wall);
        let r = self.log_geometry(robot.robot(), wall);
        self.keep(r);
    }

    fn step(&mut self, robot: &RapierMultibody, step: &StepRecord) {
        let r = self.log_step(robot.robot(), step);
        self.keep(r);
    }

    fn finish(&mut self, robot: &RapierMultibody, report: &SceneReport) {
        self.exact_twist_after = report.analytic.as_ref().map(|a| a.twist_after);
        let r = self.log_verdict(robot.robot(), report);
        self.keep(r);
    }

    fn extra_time_s(&self) -> f64 {
        self.extra_time_s
    }
}

/// Record one scene into a sink and return its report.
///
/// # Errors
/// [`ViewerError::Rerun`] if the recording fails (the report is still
/// computed: the scene's verdict never depends on the viewer).
pub fn record_scene(
    id: &str,
    scene: &Scene,
    sink: &Sink,
    extra_time_s: f64,
) -> (SceneReport, Result<(), ViewerError>) {
    match Recorder::open(id, sink) {
        Ok(rec) => {
            let mut observer = SceneRecorder::new(rec, extra_time_s);
            let report = caster_harness::run_scene_observed(id, scene, &mut observer);
            (report, observer.close())
        }
        Err(e) => (caster_harness::run_scene(id, scene), Err(e)),
    }
}

/// The `.rrd` path of a scene inside a folder.
#[must_use]
pub fn rrd_path(dir: &Path, scene_id: &str) -> PathBuf {
    dir.join(format!("{scene_id}.rrd"))
}
