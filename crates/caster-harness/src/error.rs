//! Why a scene could not produce a verdict. Each ends the scene as failed,
//! its message the report's failure line; the other scenes of a run go on.

use caster_model::ModelError;
use caster_subject::SimError;

/// Kinetic energy may not grow beyond this factor during a run: nothing in
/// a scene adds energy, so more is a diverging simulation or a bounce that
/// gives back more than it took.
pub const ENERGY_GROWTH_LIMIT: f64 = 1.01;

/// A scene that ended without a complete measurement.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum RunError {
    /// The scene asks for more work than its budget allows (a scene built
    /// in code: a file beyond it is refused where it is read).
    #[error("not run: {0}")]
    OverBudget(crate::scene::budget::OverBudget),
    /// The engine refused the robot or its settings.
    #[error("cannot build the robot: {0}")]
    Build(SimError),
    /// The engine could not place the robot at rest.
    #[error("while placing the robot at rest: {0}")]
    Place(SimError),
    /// The engine failed while the robot settled.
    #[error("while settling: {0}")]
    Settle(SimError),
    /// A subject that settles the robot in place let it sink by more than
    /// a wheel's radius: its ground contact does not carry the robot, and
    /// no scene on it means anything (MuJoCo's pyramidal cone at μ = 1000,
    /// `docs/upstream/mujoco-pyramidal-high-friction.md`).
    #[error(
        "the robot sank {drop_m:.6} m into the ground while the subject settled it (more than a wheel's radius, {limit_m} m): the engine's ground contact does not carry it"
    )]
    Sank {
        /// How far the platform dropped while settling (m).
        drop_m: f64,
        /// The most it may drop: the wheel radius (m).
        limit_m: f64,
    },
    /// The engine refused the impact time step.
    #[error("cannot set the impact time step: {0}")]
    ImpactStep(SimError),
    /// The engine failed during the approach or the impact.
    #[error("{0}")]
    Step(SimError),
    /// Kinetic energy grew beyond the run's limit (nothing in a scene adds
    /// energy). A blow-up and a bounce that gives back a little more than
    /// it took both end here; the message says by how much.
    #[error(
        "the simulation gained energy: kinetic energy grew from {start_j:.6} J to {now_j:.6} J ({:+.2} %; nothing in a scene adds energy, and a run stops beyond {:+.0} %)",
        100.0 * (now_j / start_j - 1.0),
        100.0 * (ENERGY_GROWTH_LIMIT - 1.0)
    )]
    EnergyGrowth {
        /// At the start of the approach (J).
        start_j: f64,
        /// Now (J).
        now_j: f64,
    },
    /// The engine reported a reading that is not a finite number.
    #[error("the simulation diverged: the engine's {reading} is not a finite number at {time_s} s")]
    NonFinite {
        /// Which reading ([`crate::episode::Observation::non_finite`]).
        reading: &'static str,
        /// Simulated time (s).
        time_s: f64,
    },
    /// The time limit ran out before the impact ended.
    #[error("no complete impact within the time limit of {limit_s} s (impact {}started)", if *.started { "" } else { "never " })]
    NoImpact {
        /// The scene's time limit (s).
        limit_s: f64,
        /// Whether the wall carried any impulse.
        started: bool,
    },
    /// The model refused the state measured just before contact.
    #[error("the model refused the pre-impact state: {0}")]
    Model(ModelError),
    /// The free (wheels-sliding) effective mass could not be computed.
    #[error("cannot compute the free effective mass: {0}")]
    FreeMass(ModelError),
    /// The bumper has no single contact with the wall (a scene built in
    /// code: a file with such a wall is refused where it is read).
    #[error("no single bumper contact: {0}")]
    Bumper(crate::scene::BumperError),
    /// The spatial model (free root) has no single answer for this impact.
    #[error("spatial model: {0}")]
    Spatial(caster_model::spatial::SpatialError),
    /// The impact's residuals cannot be measured.
    #[error("cannot measure the impact's residuals: {0}")]
    Residuals(ResidualsError),
}

/// Why an impact's residuals cannot be measured (`crate::consistency`).
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum ResidualsError {
    /// No wall impulse, or no approach, to make the residuals relative to.
    #[error(
        "an impact needs wall impulse and an approach: J = {impulse_n_s} N·s, v_n = {normal_velocity_m_per_s} m/s"
    )]
    NoImpact {
        /// The wall impulse summed over the steps (N·s).
        impulse_n_s: f64,
        /// The wall contact's normal velocity before (m/s).
        normal_velocity_m_per_s: f64,
    },
    /// The spatial mass matrix the balance is measured in is not positive
    /// definite (never for valid parameters).
    #[error("the spatial mass matrix is not positive definite")]
    MassMatrix,
}
