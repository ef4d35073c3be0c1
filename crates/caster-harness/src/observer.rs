//! What happens in a scene, step by step, for whoever records it: the
//! observer a scene run tells about the walls, every step and the report
//! (the viewer crate implements it; the harness knows nothing of any viewer).

use crate::report::{SceneReport, StepRecord, WallGeometry};
use crate::scene::Scene;

/// What happens in a scene, step by step: for recordings (the viewer crate
/// implements it; the harness knows nothing of any viewer).
pub trait SceneObserver<S> {
    /// Called once the robot is built and the wall is known, before rolling.
    fn setup(&mut self, _robot: &S, _scene: &Scene, _wall: &WallGeometry) {}
    /// Called with the second wall of a repeated-impact scene, after `setup`.
    fn second_wall(&mut self, _robot: &S, _wall: &WallGeometry) {}
    /// Called after every engine step.
    fn step(&mut self, _robot: &S, _step: &StepRecord) {}
    /// Called with the final report, before any extra steps.
    fn finish(&mut self, _robot: &S, _report: &SceneReport) {}
    /// Simulated time to keep stepping after the impact, for the recording
    /// only (the report is computed at the impact's end) (s).
    fn extra_time_s(&self) -> f64 {
        0.0
    }
}

/// An observer that observes nothing.
#[derive(Debug, Default)]
pub struct NoObserver;

impl<S> SceneObserver<S> for NoObserver {}
