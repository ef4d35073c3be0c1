//! Settling: the part of a scene that depends only on its [`SettleSpec`].
//!
//! The robot is built at rest with the scene's steering angles, left to
//! sink onto its wheels for the settling time, and stopped. Two scenes with
//! the same specification settle to bit-identical robots, so one settled
//! copy serves both ([`SettleCache`]). The specification's serialized form
//! *is* the cache key: whatever settling reads is a field of it, so nothing
//! that changes the settled robot can be left out of the key.

use std::collections::{HashMap, VecDeque};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, OnceLock, PoisonError};

use caster_model::RobotParams;
use caster_sim::{EngineSettings, Placement};
use serde::Serialize;

use crate::engine::{BuildSpec, Subject};
use crate::error::RunError;
use crate::scene::Scene;
use caster_sim::steps::steps_in;

/// Everything settling depends on; serialized, the [`SettleCache`] key.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SettleSpec {
    /// Robot parameters.
    pub robot: RobotParams,
    /// Steering angles `(φ1, φ2, φ3)` at rest (degrees).
    pub phi_deg: [f64; 3],
    /// Bumper centre offset from `C`, body frame (m).
    pub bumper_offset_m: [f64; 2],
    /// The engine settings while settling (the scene's, at the settling step).
    pub settings: EngineSettings,
    /// Settling time (s).
    pub duration_s: f64,
}

impl SettleSpec {
    /// The settling of `scene`.
    #[must_use]
    pub fn of(scene: &Scene) -> Self {
        Self {
            robot: scene.robot,
            phi_deg: scene.approach.phi_deg,
            bumper_offset_m: scene.wall.bumper_offset_m,
            settings: EngineSettings {
                dt_s: scene.run.settle_dt_s,
                ..scene.engine
            },
            duration_s: scene.run.settle_s,
        }
    }

    /// The cache key: the specification as JSON (floats shortest
    /// round-trip, so equal text means equal bits).
    #[must_use]
    pub fn key(&self) -> String {
        serde_json::to_string(self).unwrap_or_else(|e| format!("unserializable: {e}"))
    }

    /// Settling steps: the settling time in steps of the settling step.
    #[must_use]
    pub fn steps(&self) -> u64 {
        steps_in(self.duration_s, self.settings.dt_s)
    }

    /// Build the robot and settle it; `on_step` sees every step.
    ///
    /// # Errors
    /// [`RunError::Build`] or [`RunError::Settle`].
    pub fn settle<S: Subject>(&self, on_step: &mut dyn FnMut(&S)) -> Result<S, RunError> {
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
        })
        .map_err(RunError::Build)?;
        for _ in 0..self.steps() {
            subject.step().map_err(RunError::Settle)?;
            on_step(&subject);
        }
        subject.stop();
        Ok(subject)
    }
}

/// The settle key of `scene` ([`SettleSpec::key`]).
#[must_use]
pub fn settle_key(scene: &Scene) -> String {
    SettleSpec::of(scene).key()
}

/// One settled robot, computed once by whichever thread asks first.
type Slot<S> = Arc<OnceLock<Result<S, RunError>>>;

/// The slots by key, and the keys in insertion order (the oldest is dropped first).
#[derive(Debug)]
struct Slots<S> {
    by_key: HashMap<String, Slot<S>>,
    order: VecDeque<String>,
}

/// Settled robots shared by scenes with the same [`SettleSpec`], bounded to
/// the most recent `capacity` keys. Safe to share between threads: a key
/// settles once, others wait for it.
#[derive(Debug)]
pub struct SettleCache<S = crate::engine::RapierMultibody> {
    entries: Mutex<Slots<S>>,
    capacity: usize,
    hits: AtomicUsize,
    misses: AtomicUsize,
}

impl SettleCache {
    /// A cache of at most `capacity` settled Rapier robots (at least one).
    #[must_use]
    pub fn new(capacity: usize) -> Self {
        Self::for_subject(capacity)
    }
}

impl<S: Subject> SettleCache<S> {
    /// A cache of at most `capacity` settled robots of subject `S` (at least one).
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

    /// Scenes that found their settled robot already there.
    #[must_use]
    pub fn hits(&self) -> usize {
        self.hits.load(Ordering::Relaxed)
    }

    /// Scenes that had to settle one.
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

    /// A copy of the robot settled as `spec` says, settling it if no scene
    /// with the same specification has.
    ///
    /// # Errors
    /// The settling's error, for every scene that shares it.
    pub fn settled(&self, spec: &SettleSpec) -> Result<S, RunError> {
        let slot = self.slot(spec.key());
        let mut settled_here = false;
        let robot = slot.get_or_init(|| {
            settled_here = true;
            spec.settle(&mut |_| {})
        });
        let counter = if settled_here {
            &self.misses
        } else {
            &self.hits
        };
        counter.fetch_add(1, Ordering::Relaxed);
        robot.clone()
    }
}
