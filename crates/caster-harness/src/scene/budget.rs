//! How much work a scene may ask for. Every input that sets an amount of
//! work (settling time and step, time limit, impact step, substeps and
//! solver iterations) is bounded here, so that no scene, sweep point or
//! reproduction scene can run for ever: a scene file beyond a bound is
//! refused where it is read, and a scene built in code (a sweep point) that
//! is beyond it ends as failed before its first step (`RunError::OverBudget`).
//!
//! The unit of work is one solver iteration of one substep: a step costs
//! `substeps × (pgs_iterations + stabilization_iterations)` of them. On the
//! reference machine (`docs/performance.md`) a rolling step at the defaults
//! (4 × (1 + 4) = 20 iterations) takes 65 µs, so an iteration costs about
//! 3.3 µs and [`MAX_SCENE_ITERATIONS`] is about a minute of work.

use caster_subject::EngineSettings;
use caster_subject::steps::{steps_in, steps_within};

use super::{RunLimits, Start};

/// Upper bound of `run.settle_s` (s): 33 times the default settling time
/// ([`super::DEFAULT_SETTLE_S`]), and 190 times the contact's slow time
/// constant; more is a typo (the hang was `settle_s = 1e9`).
pub const MAX_SETTLE_S: f64 = 10.0;

/// Upper bound of `run.time_limit_s` (s): 50 times the default (0.2 s); an
/// impact that starts within a quarter step needs a few milliseconds.
pub const MAX_TIME_LIMIT_S: f64 = 10.0;

/// Upper bound on the engine steps of one scene, settling included: 10 s
/// at a 0.1 ms step.
pub const MAX_SCENE_STEPS: u64 = 100_000;

/// Upper bound on the solver iterations of one scene (about a minute on
/// the reference machine; a default scene's worst case is 4 000, the most
/// expensive sensitivity variation's 217 600: 3 200 steps of 62.5 µs × 4
/// substeps × (1 + 16) iterations).
pub const MAX_SCENE_ITERATIONS: u64 = 20_000_000;

/// The most a scene can cost: its worst case, the whole time limit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Work {
    /// Settling steps (none when placed: its warm-start steps advance no clock).
    pub settle_steps: u64,
    /// Steps of the time limit at the impact step.
    pub impact_steps: u64,
    /// Solver iterations per step.
    pub iterations_per_step: u64,
}

/// A scene that asks for more work than a bound allows.
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum OverBudget {
    /// Too many engine steps.
    #[error(
        "{steps} engine steps ({settle} settling + {impact} to the time limit): expected at most {MAX_SCENE_STEPS} (shorten run.time_limit_s or run.settle_s, or lengthen the step)"
    )]
    Steps {
        /// Settling steps.
        settle: u64,
        /// Impact steps.
        impact: u64,
        /// Their sum.
        steps: u64,
    },
    /// Too many solver iterations.
    #[error(
        "{iterations} solver iterations ({steps} steps × {per_step} per step, substeps × (pgs + stabilization iterations)): expected at most {MAX_SCENE_ITERATIONS} (fewer substeps or iterations, or a shorter time limit)"
    )]
    Iterations {
        /// Engine steps.
        steps: u64,
        /// Iterations per step.
        per_step: u64,
        /// Their product (saturating).
        iterations: u64,
    },
}

impl Work {
    /// The worst case of a scene's run limits with its engine settings.
    #[must_use]
    pub fn of(run: &RunLimits, engine: &EngineSettings) -> Self {
        let settle_steps = match run.start {
            Start::Place => 0,
            Start::Settle => steps_in(run.settle_s(), run.settle_dt_s()),
        };
        let per = |n: usize| u64::try_from(n).unwrap_or(u64::MAX);
        Self {
            settle_steps,
            impact_steps: steps_within(run.time_limit_s, engine.dt_s),
            iterations_per_step: per(engine.substeps).saturating_mul(
                per(engine.pgs_iterations).saturating_add(per(engine.stabilization_iterations)),
            ),
        }
    }

    /// All engine steps.
    #[must_use]
    pub fn steps(&self) -> u64 {
        self.settle_steps.saturating_add(self.impact_steps)
    }

    /// All solver iterations (saturating).
    #[must_use]
    pub fn iterations(&self) -> u64 {
        self.steps().saturating_mul(self.iterations_per_step)
    }

    /// Within both bounds.
    ///
    /// # Errors
    /// [`OverBudget`], naming the bound exceeded.
    pub fn check(&self) -> Result<(), OverBudget> {
        let steps = self.steps();
        if steps > MAX_SCENE_STEPS {
            return Err(OverBudget::Steps {
                settle: self.settle_steps,
                impact: self.impact_steps,
                steps,
            });
        }
        if self.iterations() > MAX_SCENE_ITERATIONS {
            return Err(OverBudget::Iterations {
                steps,
                per_step: self.iterations_per_step,
                iterations: self.iterations(),
            });
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_scene_is_far_inside_its_budget() {
        let w = Work::of(&RunLimits::default(), &EngineSettings::default());
        assert_eq!(w.steps(), 200);
        assert_eq!(w.iterations(), 4_000);
        assert!(w.check().is_ok());
    }

    #[test]
    fn the_longest_settle_and_time_limit_fit_at_the_default_steps() {
        let run = RunLimits {
            start: Start::Settle,
            settle_s: Some(MAX_SETTLE_S),
            settle_dt_s: Some(1e-3),
            time_limit_s: MAX_TIME_LIMIT_S,
        };
        assert!(Work::of(&run, &EngineSettings::default()).check().is_ok());
    }

    #[test]
    fn a_fine_step_over_a_long_limit_is_too_many_steps() {
        let engine = EngineSettings {
            dt_s: 1e-6,
            ..EngineSettings::default()
        };
        let err = Work::of(&RunLimits::default(), &engine)
            .check()
            .unwrap_err();
        let impact = steps_within(0.2, 1e-6);
        assert!(impact > MAX_SCENE_STEPS);
        assert_eq!(
            err,
            OverBudget::Steps {
                settle: 0,
                impact,
                steps: impact
            }
        );
    }

    #[test]
    fn the_most_substeps_and_iterations_are_too_much_work_for_a_second() {
        let engine = EngineSettings {
            substeps: 256,
            pgs_iterations: 64,
            stabilization_iterations: 64,
            ..EngineSettings::default()
        };
        let run = RunLimits {
            time_limit_s: 1.0,
            ..RunLimits::default()
        };
        let err = Work::of(&run, &engine).check().unwrap_err();
        assert_eq!(
            err,
            OverBudget::Iterations {
                steps: 1000,
                per_step: 256 * 128,
                iterations: 1000 * 256 * 128
            }
        );
    }
}
