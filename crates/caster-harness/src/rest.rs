//! The robot at rest: the part of a scene that depends only on its
//! [`RestSpec`].
//!
//! The robot is built with the scene's steering angles and brought to rest
//! on its wheels, by placement (the default: the engine's resting state
//! computed from its contact law, [`Subject::place_at_rest`]) or by settling
//! (left to sink for the settling time, then stopped: the reference). Two
//! scenes with the same specification come to rest as bit-identical robots,
//! so one copy serves both ([`RestCache`]). The specification's serialized
//! form *is* the cache key: whatever coming to rest reads is a field of it,
//! so nothing that changes the robot at rest can be left out of the key.

use std::collections::{HashMap, VecDeque};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, OnceLock, PoisonError};

use caster_model::RobotParams;
use caster_subject::MujocoSettings;
use caster_subject::{EngineOptions, EngineSettings, Placement, RestRecord};
use serde::Serialize;

use crate::error::RunError;
use crate::scene::{Scene, Start};
use caster_subject::steps::steps_in;
use caster_subject::{BuildSpec, Subject};

/// How the robot comes to rest, with what that reads.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum RestMethod {
    /// Placed at the engine's resting state.
    Place,
    /// Left to settle for a duration (s).
    Settle {
        /// Settling time (s).
        duration_s: f64,
    },
}

/// Everything coming to rest depends on; serialized, the [`RestCache`] key.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RestSpec {
    /// Robot parameters.
    pub robot: RobotParams,
    /// Steering angles `(φ1, φ2, φ3)` at rest (degrees).
    pub phi_deg: [f64; 3],
    /// Bumper centre offset from `C`, body frame (m).
    pub bumper_offset_m: [f64; 2],
    /// The engine settings while coming to rest: the scene's, at the
    /// settling step when settling.
    pub settings: EngineSettings,
    /// Placement or settling.
    pub method: RestMethod,
    /// MuJoCo's own settings (they change how the `mujoco` subject comes to
    /// rest; left out of the key while they are the defaults).
    #[serde(skip_serializing_if = "MujocoSettings::is_default")]
    pub mujoco: MujocoSettings,
    /// The engine options of the run's settings profile (a child-process
    /// adapter's; left out of the key while there are none).
    #[serde(skip_serializing_if = "EngineOptions::is_empty")]
    pub options: EngineOptions,
}

impl RestSpec {
    /// How `scene` comes to rest.
    #[must_use]
    pub fn of(scene: &Scene) -> Self {
        let (dt_s, method) = match scene.run.start {
            Start::Place => (scene.engine.dt_s, RestMethod::Place),
            Start::Settle => (
                scene.run.settle_dt_s(),
                RestMethod::Settle {
                    duration_s: scene.run.settle_s(),
                },
            ),
        };
        Self {
            robot: scene.robot,
            phi_deg: scene.approach.phi_deg,
            bumper_offset_m: scene.wall.bumper_offset_m,
            settings: EngineSettings {
                dt_s,
                ..scene.engine
            },
            method,
            mujoco: scene.mujoco,
            options: scene.profile.options.clone(),
        }
    }

    /// The cache key: the specification as JSON (floats shortest
    /// round-trip, so equal text means equal bits).
    #[must_use]
    pub fn key(&self) -> String {
        serde_json::to_string(self).unwrap_or_else(|e| format!("unserializable: {e}"))
    }

    /// The steps the clock advances while coming to rest: the settling
    /// time in settling steps; none for a placement (its warm-start steps
    /// move nothing).
    #[must_use]
    pub fn steps(&self) -> u64 {
        match self.method {
            RestMethod::Place => 0,
            RestMethod::Settle { duration_s } => steps_in(duration_s, self.settings.dt_s),
        }
    }

    /// Build the robot and bring it to rest; `on_step` sees every settling
    /// step. Returns the robot and, when placed, what placement computed.
    ///
    /// # Errors
    /// [`RunError::Build`], [`RunError::Place`] or [`RunError::Settle`].
    pub fn rest<S: Subject>(
        &self,
        on_step: &mut dyn FnMut(&S),
    ) -> Result<(S, Option<RestRecord>), RunError> {
        let placement = Placement {
            position_m: [0.0, 0.0],
            heading_rad: 0.0,
            phi_rad: caster_model::deg_to_rad(&self.phi_deg),
        };
        let mut subject = S::build(&BuildSpec {
            robot: &self.robot,
            settings: &self.settings,
            placement: &placement,
            bumper_offset_m: self.bumper_offset_m,
            mujoco: &self.mujoco,
            options: &self.options,
        })
        .map_err(RunError::Build)?;
        if self.method == RestMethod::Place {
            let record = subject.place_at_rest().map_err(RunError::Place)?;
            return Ok((subject, Some(record)));
        }
        for _ in 0..self.steps() {
            subject.step().map_err(RunError::Settle)?;
            on_step(&subject);
        }
        subject.stop();
        Ok((subject, None))
    }
}

/// A robot that a subject settled in place and that sank deeper than a
/// wheel's radius is not on its wheels ([`RunError::Sank`]): its ground
/// contact does not carry it (MuJoCo's pyramidal cone at μ = 1000).
pub(crate) fn sank(placed: Option<&RestRecord>, robot: &RobotParams) -> Option<RunError> {
    let placed = placed?;
    let limit_m = robot.r_m;
    (placed.settled_in_place_s.is_some() && placed.platform_drop_m > limit_m).then_some(
        RunError::Sank {
            drop_m: placed.platform_drop_m,
            limit_m,
        },
    )
}

/// The rest key of `scene` ([`RestSpec::key`]).
#[must_use]
pub fn rest_key(scene: &Scene) -> String {
    RestSpec::of(scene).key()
}

/// One robot at rest, computed once by whichever thread asks first.
type Slot<S> = Arc<OnceLock<Result<(S, Option<RestRecord>), RunError>>>;

/// The slots by key, and the keys in insertion order (the oldest is dropped first).
#[derive(Debug)]
struct Slots<S> {
    by_key: HashMap<String, Slot<S>>,
    order: VecDeque<String>,
}

/// Robots at rest shared by scenes with the same [`RestSpec`], bounded to
/// the most recent `capacity` keys. Safe to share between threads: a key
/// comes to rest once, others wait for it.
#[derive(Debug)]
pub struct RestCache<S> {
    entries: Mutex<Slots<S>>,
    capacity: usize,
    hits: AtomicUsize,
    misses: AtomicUsize,
}

impl<S: Subject> RestCache<S> {
    /// A cache of at most `capacity` robots at rest of subject `S` (at least one).
    #[must_use]
    pub fn for_subject(capacity: usize) -> Self {
        Self {
            entries: Mutex::new(Slots {
                by_key: HashMap::new(),
                order: VecDeque::new(),
            }),
            capacity: capacity.max(1),
            hits: AtomicUsize::new(0),
            misses: AtomicUsize::new(0),
        }
    }

    /// Scenes that found their robot at rest already there.
    #[must_use]
    pub fn hits(&self) -> usize {
        self.hits.load(Ordering::Relaxed)
    }

    /// Scenes that had to bring one to rest.
    #[must_use]
    pub fn misses(&self) -> usize {
        self.misses.load(Ordering::Relaxed)
    }

    /// The slot of `key`, made (and the oldest dropped) if new.
    fn slot(&self, key: String) -> Slot<S> {
        let mut guard = self.entries.lock().unwrap_or_else(PoisonError::into_inner);
        if let Some(slot) = guard.by_key.get(&key) {
            return Arc::clone(slot);
        }
        let slot: Slot<S> = Arc::new(OnceLock::new());
        guard.by_key.insert(key.clone(), Arc::clone(&slot));
        guard.order.push_back(key);
        while guard.order.len() > self.capacity {
            if let Some(old) = guard.order.pop_front() {
                guard.by_key.remove(&old);
            }
        }
        slot
    }

    /// A copy of the robot at rest as `spec` says (and what placement
    /// computed), bringing it to rest if no scene with the same
    /// specification has.
    ///
    /// # Errors
    /// The error of coming to rest, for every scene that shares it.
    pub fn at_rest(&self, spec: &RestSpec) -> Result<(S, Option<RestRecord>), RunError> {
        let slot = self.slot(spec.key());
        let mut made_here = false;
        let robot = slot.get_or_init(|| {
            made_here = true;
            spec.rest(&mut |_| {})
        });
        let counter = if made_here { &self.misses } else { &self.hits };
        counter.fetch_add(1, Ordering::Relaxed);
        robot.clone()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn record(drop_m: f64, settled: bool) -> RestRecord {
        RestRecord {
            contacts: Vec::new(),
            platform_drop_m: drop_m,
            platform_tilt_rad: [0.0; 2],
            warm_start_steps: 0,
            settled_in_place_s: settled.then_some(1.0),
        }
    }

    /// A settled robot that fell through the ground (MuJoCo's 4.906 m) is
    /// not at rest; one that sank half a millimetre into soft contacts is,
    /// and a robot placed from its contact law is never judged this way.
    #[test]
    fn a_robot_sunk_deeper_than_its_wheels_is_not_at_rest() {
        let robot = RobotParams::default();
        let e = sank(Some(&record(4.906, true)), &robot).expect("sank");
        assert!(matches!(e, RunError::Sank { limit_m, .. } if limit_m == robot.r_m));
        assert!(e.to_string().contains("sank 4.906000 m"), "{e}");
        assert_eq!(sank(Some(&record(5e-4, true)), &robot), None);
        assert_eq!(sank(Some(&record(4.906, false)), &robot), None);
        assert_eq!(sank(None, &robot), None);
    }
}
