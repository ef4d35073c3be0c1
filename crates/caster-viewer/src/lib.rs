//! # caster-viewer
//!
//! Rerun recordings of caster-validate runs — the only crate that knows
//! rerun. A [`Recorder`] wraps a `rerun::RecordingStream` with the project's
//! conventions (Z up, a `sim_time` timeline and a `step` sequence, named
//! plots under `plots/`, a default blueprint shipped inside the recording);
//! [`SceneRecorder`] observes a wall-collision scene
//! ([`caster_registry::SceneObserver`]) and logs the robot in 3D, the contact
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
//! | `world/contact/point`, `world/contact/impulse_sim`, `world/contact/impulse_reference`, `world/contact/impulse_exact` | the wall contact and the impulse arrows: simulated, the scene's reference (the model it is judged against), the planar exact model where that is not the reference |
//! | `world/slip/wheel_{1,2,3}` | each wheel's contact slip velocity (arrow, 1 m per m/s) |
//! | `plots/twist/{vx,vy,wz}_{sim,reference}`, `plots/twist_error/{vx,vy,wz}` | platform twist, body frame, simulated and the reference's (spatial for a free root), and their difference |
//! | `plots/joint_rates/chain_{1,2,3}/{eta_dot,theta_dot,phi_dot}` | joint rates |
//! | `plots/wall_impulse/{step,cumulative,reference,exact,spatial}` | wall impulse per step, summed, the reference's, the planar exact model's, the spatial model's (free root) |
//! | `plots/energy/kinetic` | kinetic energy of the seven bodies |
//! | `log/verdict` | the scene's verdict with its key numbers |
//! | `log/residuals` | the impact's residuals, each law with its value and tolerance (error level when one is broken) |
#![warn(missing_docs)]

mod reproduction;
mod scene;
mod sink;
mod sweep;
pub use reproduction::record_reproduction;
pub use scene::{SceneRecorder, record_scene, record_scene_on, rrd_path, subject_recording_name};
use sink::on_path;
pub use sink::{CONNECT_TIMEOUT, DEFAULT_CONNECT_URL, FLUSH_TIMEOUT, Sink, check_viewer};
pub use sweep::{record_sweep, sweep_blueprint, sweep_recording_name};

use rerun::blueprint::{
    Blueprint, Horizontal, Spatial3DView, TextLogView, TimePanel, TimeSeriesView, Vertical,
};

/// The application id of every recording.
pub const APP_ID: &str = "caster-validate";

/// The Rerun SDK's version the recordings are written with (the `rerun`
/// crate's own, as it reports it): the version a viewer must be to open
/// them, native (`scripts/install-rerun.sh`) or web
/// (`scripts/install-rerun-web-viewer.sh`, for the report site).
#[must_use]
pub fn sdk_version() -> String {
    rerun::external::re_build_info::CrateVersion::LOCAL.to_string()
}
/// The simulated-time timeline.
pub const SIM_TIME: &str = "sim_time";
/// The step sequence.
pub const STEP: &str = "step";

/// A recording could not be made.
#[derive(Debug, thiserror::Error)]
pub enum ViewerError {
    /// Rerun refused to open the sink or to log.
    #[error("rerun: {0}")]
    Rerun(String),
    /// `--spawn` without a `rerun` executable on `PATH`.
    #[error(
        "cannot start a Rerun viewer: no `rerun` on PATH (install it with `pip install rerun-sdk==0.36.3`, or write a file with --rrd)"
    )]
    NoRerun,
    /// `--connect` where no viewer listens.
    #[error(
        "no Rerun viewer listens at {url}: {reason} (start one with `rerun`, or write a file with --rrd)"
    )]
    NoViewer {
        /// The address tried.
        url: String,
        /// Why it could not be reached.
        reason: String,
    },
    /// The viewer stopped taking data before the recording was delivered.
    #[error("the viewer did not take the recording within {seconds} s: {reason}")]
    Undelivered {
        /// The flush timeout (s).
        seconds: u64,
        /// Rerun's reason.
        reason: String,
    },
}

/// The recording id of run `run` recorded as `name`: the name and the
/// run's fingerprint (FNV-1a of everything it depends on), so that the same
/// run gets the same id and different runs different ids.
#[must_use]
pub fn recording_id(name: &str, run: &str) -> String {
    format!(
        "{APP_ID}/{name}/{}",
        caster_sweep::fingerprint(&format!(
            "{run}\ncaster {}\nrapier {}",
            env!("CARGO_PKG_VERSION"),
            caster_sim::RAPIER_VERSION
        ))
    )
}

impl From<rerun::RecordingStreamError> for ViewerError {
    fn from(e: rerun::RecordingStreamError) -> Self {
        Self::Rerun(e.to_string())
    }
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
            TimeSeriesView::new("twist error, sim − reference")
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
    /// Set when a flush timed out: the sink is stuck (a viewer that stopped
    /// reading), and rerun's own drop would wait for it for ever.
    abandoned: std::cell::Cell<bool>,
}

impl Drop for Recorder {
    fn drop(&mut self) {
        if self.abandoned.get() {
            // Rerun's drop flushes without a time limit: leave the stuck
            // stream's threads to end with the process rather than hang.
            std::mem::forget(std::mem::replace(
                &mut self.rec,
                rerun::RecordingStream::disabled(),
            ));
        }
    }
}

impl Recorder {
    /// Open a recording named `name` into `sink`, with the default
    /// blueprint. `run` is everything the recorded run depends on (the
    /// scene as run, the sweep's fingerprint and shard): its fingerprint is
    /// part of the recording id, so the same run always gets the same id
    /// and two different runs of one scene never merge in the viewer.
    ///
    /// # Errors
    /// [`ViewerError::Rerun`] if the sink cannot be opened.
    pub fn open(name: &str, run: &str, sink: &Sink) -> Result<Self, ViewerError> {
        Self::open_with(name, run, sink, default_blueprint())
    }

    /// [`Recorder::open`] with another layout.
    ///
    /// # Errors
    /// [`ViewerError::Rerun`] if the sink cannot be opened, [`ViewerError::NoRerun`]
    /// or [`ViewerError::NoViewer`] if the viewer is not there.
    pub fn open_with(
        name: &str,
        run: &str,
        sink: &Sink,
        blueprint: Blueprint,
    ) -> Result<Self, ViewerError> {
        let builder = Self::builder(name, run).with_blueprint(blueprint);
        let rec = match sink {
            Sink::File(path) => builder.save(path)?,
            Sink::Connect(url) => {
                let url = url.as_deref().unwrap_or(DEFAULT_CONNECT_URL);
                check_viewer(url)?;
                builder.connect_grpc_opts(url)?
            }
            Sink::Spawn if !on_path("rerun") => return Err(ViewerError::NoRerun),
            Sink::Spawn => builder.spawn()?,
        };
        Self::init(rec, name)
    }

    /// Open a recording into memory (for tests); the storage holds the messages.
    ///
    /// # Errors
    /// [`ViewerError::Rerun`] if rerun refuses.
    pub fn in_memory(name: &str) -> Result<(Self, rerun::sink::MemorySinkStorage), ViewerError> {
        let (rec, storage) = Self::builder(name, "")
            .with_blueprint(default_blueprint())
            .memory()?;
        Ok((Self::init(rec, name)?, storage))
    }

    fn builder(name: &str, run: &str) -> rerun::RecordingStreamBuilder {
        rerun::RecordingStreamBuilder::new(APP_ID).recording_id(recording_id(name, run))
    }

    fn init(rec: rerun::RecordingStream, name: &str) -> Result<Self, ViewerError> {
        rec.set_log_time_enabled(false); // no wall-clock timeline: recordings depend on the run only
        // A set recording id turns off rerun's properties chunk (its name and
        // wall-clock start time), so the viewer listed every recording as
        // `<unknown>`: send the name alone.
        rec.send_recording_name(name)?;
        rec.log_static("world", &rerun::ViewCoordinates::RIGHT_HAND_Z_UP())?;
        Ok(Self {
            rec,
            abandoned: std::cell::Cell::new(false),
        })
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

    /// Flush everything to the sink, waiting at most [`FLUSH_TIMEOUT`].
    ///
    /// # Errors
    /// [`ViewerError::Undelivered`] if the sink fails or does not take it
    /// in time (the stream is then abandoned, not waited for).
    pub fn flush(&self) -> Result<(), ViewerError> {
        self.rec.flush_with_timeout(FLUSH_TIMEOUT).map_err(|e| {
            self.abandoned.set(true);
            ViewerError::Undelivered {
                seconds: FLUSH_TIMEOUT.as_secs(),
                reason: e.to_string(),
            }
        })
    }
}

/// `f64` components as the `f32` rerun draws with (display precision).
pub(crate) fn f32s(v: [f64; 3]) -> [f32; 3] {
    v.map(|x| x as f32)
}
