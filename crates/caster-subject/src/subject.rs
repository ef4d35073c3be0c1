//! The engine boundary: what a scene run needs from a simulated robot.
//!
//! The harness drives a [`Subject`] (build, place at rest or settle, place
//! the wall, set it rolling, step, read state and contact impulses) and
//! never names an engine. Each engine's adapter is a crate of its own that
//! implements the trait: `caster-sim` (the Rapier multibody and the
//! impulse joints), `caster-sim-f32` (the URDF in Rapier's f32 build),
//! `caster-mujoco`, and `caster-process` for any engine that runs as a
//! child process. The state it reports ([`SimState`], [`PairImpulse`]) is
//! the engine's own measurement: nothing here computes it from the model.

use caster_model::RobotParams;
use parry3d_f64::math::Pose;
use serde::{Deserialize, Serialize};

use crate::mujoco::MujocoSettings;
use crate::profile::EngineOptions;
use crate::settings::{CombineRule, EngineSettings, RootMode, WheelShape};
use crate::state::{PairImpulse, Placement, RestRecord, SimError, SimState, WallMaterial};

/// The most walls a scene puts up: two (a corner, or two parallel walls
/// for repeated impacts). Every subject holds this many.
pub const MAX_WALLS: usize = 2;

/// What a subject needs to be built: the robot, its pose and steering, the
/// bumper's offset from `C`, and the engine settings in force while it comes to rest.
#[derive(Debug, Clone, Copy)]
pub struct BuildSpec<'a> {
    /// Robot parameters.
    pub robot: &'a RobotParams,
    /// Engine settings (the settling step's).
    pub settings: &'a EngineSettings,
    /// Pose and steering angles at rest.
    pub placement: &'a Placement,
    /// Bumper centre offset from `C`, body frame (m).
    pub bumper_offset_m: [f64; 2],
    /// MuJoCo's own settings (read by the `mujoco` subject only).
    pub mujoco: &'a MujocoSettings,
    /// The engine options of the run's settings profile, by the names the
    /// engine's adapter knows: sent to a child-process adapter, which
    /// refuses a name it does not know. An in-process subject's options are
    /// fields of `settings` and `mujoco` by the time it is built (the
    /// registry writes them there), so it reads none here.
    pub options: &'a EngineOptions,
}

/// What a subject's own bounce (`restitution_mode = "engine"`) is judged
/// against.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum EngineBounce {
    /// Rapier's end-of-step restitution pass, which re-solves the bouncing
    /// contact with the wheels free to slide: judged against the two-mass
    /// explanation, its twist not judged
    /// (`docs/upstream/rapier-restitution-pass-sliding-mass.md`).
    TwoMass,
    /// A bounce that claims the coefficient it was given: judged as the
    /// harness's bounce is, against the exact (or spatial) model, twist,
    /// momentum and effective restitution included.
    Exact,
}

/// A simulated robot the scene run can drive. Reads must not change the
/// simulation: a run that reads more often gives the same report.
pub trait Subject: Clone + Send + Sync + Sized {
    /// The subject's name in reports and JUnit files (`rapier-multibody`).
    const NAME: &'static str;
    /// What its own bounce is judged against.
    const ENGINE_BOUNCE: EngineBounce = EngineBounce::TwoMass;
    /// Who bounces in engine mode, said plainly in every report.
    const ENGINE_BOUNCE_BY: &'static str = "the engine (Rapier's restitution)";
    /// Whether its verdicts decide `caster validate`'s exit status. A
    /// measured subject runs every scene, is snapshotted, summarized and
    /// reported scene by scene with its failures, but a failure is its
    /// measured gap, not a broken build.
    const JUDGED: bool = false;
    /// Why it is measured, not judged (for reports; empty when judged).
    const MEASURED_BECAUSE: &'static str = "";

    /// Build the robot at rest, as `spec` says.
    ///
    /// # Errors
    /// The engine refused the robot or the settings.
    fn build(spec: &BuildSpec<'_>) -> Result<Self, SimError>;
    /// Advance one time step.
    ///
    /// # Errors
    /// The engine diverged (a non-finite state).
    fn step(&mut self) -> Result<(), SimError>;
    /// Put the robot, built touching the ground, into the engine's resting
    /// state on its wheels (pose, contact impulses for the next step's warm
    /// start, every velocity zero), without advancing the clock.
    ///
    /// # Errors
    /// The robot cannot rest where it stands, or the engine diverged.
    fn place_at_rest(&mut self) -> Result<RestRecord, SimError>;
    /// Stop every body (velocities to zero), keeping the pose.
    fn stop(&mut self);
    /// Change the time step.
    ///
    /// # Errors
    /// A time step the engine cannot use.
    fn set_dt(&mut self, dt_s: f64) -> Result<(), SimError>;
    /// Simulated time since the robot was built (s).
    fn time_s(&self) -> f64;
    /// Pose, twist and joint rates, as the engine holds them.
    fn state(&self) -> SimState;
    /// Kinetic energy of every body (J).
    fn kinetic_energy_j(&self) -> f64;
    /// Each wheel's contact-point slip velocity on the ground (m/s).
    fn wheel_slip_m_per_s(&self) -> [[f64; 2]; 3];
    /// The bumper's radius (m).
    fn bumper_radius_m(&self) -> f64;
    /// The floating-point precision the engine keeps its state in, which
    /// sets the rounding tolerances of the impact laws (double unless the
    /// subject says otherwise).
    fn precision(&self) -> Precision {
        Precision::Float64
    }
    /// The bumper's restitution and how it combines with the wall's.
    fn set_bumper_restitution(&mut self, restitution: f64, combine: CombineRule);
    /// Put one more wall (a half-space) through `point_m` with inward
    /// normal `normal_in_world`. Walls are numbered from 0 in the order
    /// they are added; a scene adds at most [`MAX_WALLS`] (a corner, or two
    /// parallel walls), and a subject that holds fewer refuses more at its
    /// next step with [`SimError`].
    fn add_wall(&mut self, point_m: [f64; 2], normal_in_world: [f64; 2], material: &WallMaterial);
    /// The impulse between the bumper and wall `wall` (0, 1, … in the
    /// order added) in the last step (zero for a wall not added).
    fn wall_impulse(&self, wall: usize) -> PairImpulse;
    /// The last step's impulses between each wheel and the ground (the
    /// impact's residuals read them, normal and tangential).
    fn wheel_ground_impulses(&self) -> [PairImpulse; 3];
    /// Set the platform rolling with this twist, every joint rate consistent
    /// with rolling.
    fn set_twist(&mut self, twist_in_body: &[f64; 3]);
    /// Apply an impulse to the platform at a point in the next step.
    fn push_platform(&mut self, impulse_in_world: [f64; 3], point_in_world: [f64; 3]);
    /// Every engine setting in force, for the report.
    fn engine_record(&self) -> EngineReport;
}

/// A subject observers can draw (the viewer records every Rapier subject
/// alike): its robot and its bodies' poses.
pub trait DrawnSubject: Subject {
    /// The robot parameters it was built from.
    fn params(&self) -> &RobotParams;
    /// Its wheels' collision shape.
    fn wheel_shape(&self) -> WheelShape;
    /// World poses `(platform, [link; 3], [wheel; 3])`.
    fn body_poses(&self) -> (Pose, [Pose; 3], [Pose; 3]);
}

/// An engine's record of every setting in force, as its adapter writes it:
/// what [`EngineReport`] is made of.
pub trait SettingsRecord: Serialize {
    /// The engine and its build, one line: `rapier: 0.36.1 (f64, …)`.
    fn headline(&self) -> String;
    /// The keys [`SettingsRecord::headline`] already shows.
    fn headline_keys(&self) -> &'static [&'static str];
    /// Whether the root was free or held level.
    fn root(&self) -> RootMode;
}

/// Every setting the subject's engine ran with, whatever the engine:
/// serialized as the engine's record itself.
#[derive(Debug, Clone, PartialEq)]
pub struct EngineReport {
    headline: String,
    headline_keys: &'static [&'static str],
    root: RootMode,
    record: serde_json::Value,
}

impl EngineReport {
    /// The report of an engine's record.
    #[must_use]
    pub fn of<R: SettingsRecord>(record: &R) -> Self {
        Self {
            headline: record.headline(),
            headline_keys: record.headline_keys(),
            root: record.root(),
            record: serde_json::to_value(record)
                .unwrap_or_else(|e| serde_json::Value::String(format!("unserializable: {e}"))),
        }
    }

    /// A report from its parts, as a subject in another process sends
    /// them (`crate::remote`): the keys are the receiving side's constant.
    #[must_use]
    pub fn from_parts(
        headline: String,
        headline_keys: &'static [&'static str],
        root: RootMode,
        record: serde_json::Value,
    ) -> Self {
        Self {
            headline,
            headline_keys,
            root,
            record,
        }
    }

    /// The engine and its build, one line: `rapier: 0.36.1 (f64, …)` or
    /// `mujoco: 3.17.0 (…)`.
    #[must_use]
    pub fn headline(&self) -> String {
        self.headline.clone()
    }

    /// Whether the root was free or held level.
    #[must_use]
    pub fn root(&self) -> RootMode {
        self.root
    }

    /// The keys [`EngineReport::headline`] already shows.
    #[must_use]
    pub fn headline_keys(&self) -> &'static [&'static str] {
        self.headline_keys
    }

    /// The record, as JSON.
    #[must_use]
    pub fn record(&self) -> &serde_json::Value {
        &self.record
    }
}

impl Serialize for EngineReport {
    fn serialize<S: serde::Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        self.record.serialize(serializer)
    }
}

/// What the harness reads of a subject without building it: its name, how
/// its own bounce is judged, whether it is judged.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct SubjectFacts {
    /// [`Subject::NAME`].
    pub name: &'static str,
    /// [`Subject::ENGINE_BOUNCE`].
    pub engine_bounce: EngineBounce,
    /// [`Subject::JUDGED`].
    pub judged: bool,
    /// [`Subject::MEASURED_BECAUSE`], `None` when judged.
    pub measured_because: Option<&'static str>,
}

impl SubjectFacts {
    /// The facts of subject `S`.
    #[must_use]
    pub fn of<S: Subject>() -> Self {
        Self {
            name: S::NAME,
            engine_bounce: S::ENGINE_BOUNCE,
            judged: S::JUDGED,
            measured_because: (!S::JUDGED).then_some(S::MEASURED_BECAUSE),
        }
    }
}

/// An engine's floating-point precision.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Precision {
    /// Double precision, every engine's but those that say otherwise.
    #[default]
    Float64,
    /// Single precision: every number the engine keeps rounds to 24 bits
    /// (Newton on Warp).
    Float32,
}

impl Precision {
    /// Whether it is double precision (for `skip_serializing_if`: reports
    /// of double-precision subjects leave it out).
    #[must_use]
    pub fn is_float64(&self) -> bool {
        *self == Self::Float64
    }
}
