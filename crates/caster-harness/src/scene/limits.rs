//! How the robot comes to rest and how long a scene may run: the `[run]`
//! table, its defaults and its checks against the engine settings (the
//! bounds and the work budget are in [`super::budget`]).

use caster_subject::EngineSettings;
use serde::{Deserialize, Serialize};

use super::budget;
use super::located::{SceneError, error_at};
use super::values::{optional_nonnegative, optional_positive, positive};

/// How the robot comes to rest on its wheels before it is set rolling.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Start {
    /// Placed directly at the engine's resting state, computed from its
    /// contact law (`SimRobot::place_at_rest`): the default.
    #[default]
    Place,
    /// Built touching the ground and left to sink onto its wheels for
    /// `run.settle_s` at `run.settle_dt_s`: the reference placement is
    /// checked against.
    Settle,
}

impl Start {
    /// The name used in files and reports.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Place => "place",
            Self::Settle => "settle",
        }
    }
}

/// Settling time when `run.start = "settle"` leaves `run.settle_s` out (s):
/// about six times the soft ground contact's slow time constant `2ζ/ω`
/// (53 ms at Rapier's default static contact softness).
pub const DEFAULT_SETTLE_S: f64 = 0.3;

/// Settling step when `run.start = "settle"` leaves `run.settle_dt_s` out
/// (s): settling only brings the robot to rest, so it need not use the
/// scene's (finer) impact step.
pub const DEFAULT_SETTLE_DT_S: f64 = 1e-3;

/// How the robot comes to rest, and the time limits.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RunLimits {
    /// How the robot comes to rest before it is set rolling.
    pub start: Start,
    /// Settling time, only with `start = "settle"` (s; default [`DEFAULT_SETTLE_S`]).
    #[serde(
        deserialize_with = "optional_nonnegative",
        skip_serializing_if = "Option::is_none"
    )]
    pub settle_s: Option<f64>,
    /// Settling step, only with `start = "settle"` (s; default [`DEFAULT_SETTLE_DT_S`]).
    #[serde(
        deserialize_with = "optional_positive",
        skip_serializing_if = "Option::is_none"
    )]
    pub settle_dt_s: Option<f64>,
    /// Simulated time allowed from setting it rolling to the end of the impact (s).
    #[serde(deserialize_with = "positive")]
    pub time_limit_s: f64,
}

impl Default for RunLimits {
    /// Placed at rest; 0.2 s is ample for an impact that starts within one step.
    fn default() -> Self {
        Self {
            start: Start::Place,
            settle_s: None,
            settle_dt_s: None,
            time_limit_s: 0.2,
        }
    }
}

impl RunLimits {
    /// Settling time in force with `start = "settle"` (s).
    #[must_use]
    pub fn settle_s(&self) -> f64 {
        self.settle_s.unwrap_or(DEFAULT_SETTLE_S)
    }

    /// Settling step in force with `start = "settle"` (s).
    #[must_use]
    pub fn settle_dt_s(&self) -> f64 {
        self.settle_dt_s.unwrap_or(DEFAULT_SETTLE_DT_S)
    }

    /// The run limits checked against the engine settings: settling time
    /// and time limit within their bounds ([`budget::MAX_SETTLE_S`],
    /// [`budget::MAX_TIME_LIMIT_S`]), settling keys only when the robot
    /// settles (a placed scene would silently ignore them), cylinder wheels
    /// never placed (`caster_subject::PLACE_CYLINDER`), and the scene's worst
    /// case within its work budget ([`budget::Work::check`]).
    ///
    /// # Errors
    /// [`SceneError`] at the offending key.
    pub fn check(
        &self,
        engine: &EngineSettings,
        text: &str,
        origin: &str,
    ) -> Result<(), SceneError> {
        self.check_bounds(text, origin)?;
        self.check_start(engine, text, origin)?;
        self.check_work(engine, text, origin)
    }

    fn check_bounds(&self, text: &str, origin: &str) -> Result<(), SceneError> {
        for (key, value, max) in [
            ("settle_s", self.settle_s, budget::MAX_SETTLE_S),
            (
                "settle_dt_s",
                self.settle_dt_s,
                caster_subject::settings::MAX_DT_S,
            ),
            (
                "time_limit_s",
                Some(self.time_limit_s),
                budget::MAX_TIME_LIMIT_S,
            ),
        ] {
            if let Some(v) = value
                && v > max
            {
                return Err(error_at(
                    text,
                    origin,
                    "run",
                    key,
                    format!("run.{key} = {v}: expected at most {max} s"),
                ));
            }
        }
        Ok(())
    }

    fn check_start(
        &self,
        engine: &EngineSettings,
        text: &str,
        origin: &str,
    ) -> Result<(), SceneError> {
        if self.start == Start::Settle {
            return Ok(());
        }
        if engine.wheel_shape == caster_subject::WheelShape::Cylinder {
            return Err(error_at(
                text,
                origin,
                "engine",
                "wheel_shape",
                format!(
                    "engine.wheel_shape = \"cylinder\": {}",
                    caster_subject::PLACE_CYLINDER
                ),
            ));
        }
        for (key, given) in [
            ("settle_s", self.settle_s.is_some()),
            ("settle_dt_s", self.settle_dt_s.is_some()),
        ] {
            if given {
                return Err(error_at(
                    text,
                    origin,
                    "run",
                    key,
                    format!(
                        "run.{key} applies only when the robot settles: add run.start = \"settle\", or leave run.{key} out (the robot is placed at rest)"
                    ),
                ));
            }
        }
        Ok(())
    }

    /// The worst case of these limits with `engine` within the work
    /// budget, the error at the key that sets the most work.
    ///
    /// # Errors
    /// [`SceneError`] at `run.time_limit_s`, `run.settle_s` or `engine.substeps`.
    pub fn check_work(
        &self,
        engine: &EngineSettings,
        text: &str,
        origin: &str,
    ) -> Result<(), SceneError> {
        let work = budget::Work::of(self, engine);
        let Err(over) = work.check() else {
            return Ok(());
        };
        let (table, key) = match over {
            budget::OverBudget::Steps { settle, impact, .. } if settle > impact => {
                ("run", "settle_s")
            }
            budget::OverBudget::Steps { .. } => ("run", "time_limit_s"),
            budget::OverBudget::Iterations { .. } => ("engine", "substeps"),
        };
        Err(error_at(
            text,
            origin,
            table,
            key,
            format!("the scene's work budget is exceeded: {over}"),
        ))
    }
}
