//! What one scene reports: the setup, the model's predictions, what the
//! engine did, the errors between them and the verdict.

use caster_model::ImpulseResult;
pub use caster_subject::EngineReport;
use caster_subject::{ProfileRecord, RestRecord, SimState, SubjectFacts};

use serde::Serialize;

use crate::scene::{RestitutionMode, Scene, Start};

mod geometry;
mod judged;
pub use geometry::{Phase, StepRecord, WallGeometry};
pub use judged::{JudgedBy, Reference, ReferenceModel};

/// The model's prediction for one impact.
#[derive(Debug, Clone, Serialize)]
pub struct Prediction {
    /// Impulse magnitude (N·s).
    pub impulse_n_s: f64,
    /// Effective mass at the contact along the normal (kg).
    pub effective_mass_kg: f64,
    /// Twist after impact (v_x, v_y, ω), body frame.
    pub twist_after: [f64; 3],
    /// Kinetic energy lost, ½(1−e²) m_n v_n² (J).
    pub energy_lost_j: f64,
}

impl From<&ImpulseResult> for Prediction {
    fn from(r: &ImpulseResult) -> Self {
        Self {
            impulse_n_s: r.impulse_n_s,
            effective_mass_kg: r.effective_mass_kg,
            twist_after: r.twist_after,
            energy_lost_j: r.energy_lost_j,
        }
    }
}

/// The explanation of the engine's own restitution: compression with the
/// wheels rolling, the bounce re-solved with the wheels free to slide,
/// `J = m_c v + e m_free v`.
#[derive(Debug, Clone, Serialize)]
pub struct TwoMass {
    /// Effective mass with the wheels rolling (the exact model's) (kg).
    pub rolling_mass_kg: f64,
    /// Effective mass of the seven bodies with the wheels free to slide (kg).
    pub free_mass_kg: f64,
    /// `m_c |v_n| + e m_free |v_n|` (N·s).
    pub impulse_n_s: f64,
}

/// What the engine did.
#[derive(Debug, Clone, Serialize)]
pub struct Measured {
    /// Total impulse at the wall: the engine's plus, in harness mode, the
    /// restitution impulse the harness applied (N·s).
    pub impulse_n_s: f64,
    /// The engine's normal impulse at the wall summed over the episode (N·s).
    pub engine_impulse_n_s: f64,
    /// The restitution impulse applied by the harness (harness mode) (N·s).
    pub harness_impulse_n_s: f64,
    /// Tangential (friction) impulse at the wall, summed magnitudes (N·s).
    pub tangential_impulse_n_s: f64,
    /// Steps in which the wall carried impulse.
    pub impact_steps: usize,
    /// Twist just before contact, body frame.
    pub twist_before: [f64; 3],
    /// Twist just after the episode, body frame.
    pub twist_after: [f64; 3],
    /// Steering angles just before contact (degrees).
    pub phi_before_deg: [f64; 3],
    /// `(η̇, θ̇, φ̇)` per chain just before contact (rad/s).
    pub chain_rates_before: [[f64; 3]; 3],
    /// `(η̇, θ̇, φ̇)` per chain just after (rad/s).
    pub chain_rates_after: [[f64; 3]; 3],
    /// `−v_n⁺ / v_n⁻` at the contact point.
    pub effective_restitution: f64,
    /// Kinetic energy before minus after (J).
    pub energy_lost_j: f64,
    /// Worst wheel contact slip during the episode (m/s).
    pub max_slip_during_impact_m_per_s: f64,
    /// The impulse implied by the measured twist change through the exact
    /// inertia, `wᵀ[I_uu]Δu / |w|²` (N·s).
    pub momentum_impulse_n_s: f64,
}

/// `(η̇, θ̇, φ̇)` of each chain.
pub(crate) fn chain_rates_of(s: &SimState) -> [[f64; 3]; 3] {
    s.chains.map(|c| [c.eta_dot, c.theta_dot, c.phi_dot])
}

/// How the robot came to rest before it was set rolling.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct RestReport {
    /// `place` or `settle` (`run.start`).
    pub start: Start,
    /// Settling time (s), when settled.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub settle_s: Option<f64>,
    /// What placement computed, when placed: each ground contact's load,
    /// penetration and projected mass, the platform's drop and tilt.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub placed: Option<RestRecord>,
}

/// Everything reported for one scene.
#[derive(Debug, Clone, Serialize)]
pub struct SceneReport {
    /// The scene id (file stem).
    pub scene: String,
    /// The engine under test ([`caster_subject::Subject::NAME`]).
    pub subject: &'static str,
    /// The subject's settings profile and the engine options it set (left
    /// out for a scene run as stated, the judged subject's).
    #[serde(skip_serializing_if = "ProfileRecord::is_as_stated")]
    pub profile: ProfileRecord,
    /// Whether the subject's verdicts decide the exit status
    /// ([`caster_subject::Subject::JUDGED`]; not serialized).
    #[serde(skip)]
    pub judged: bool,
    /// What the scene is judged by (its `[tolerances]`).
    pub tolerances: crate::scene::Tolerances,
    /// The scene's description.
    pub description: String,
    /// Whether every check passed.
    pub passed: bool,
    /// What decides the verdict: the reference, or the residuals.
    pub judged_by: JudgedBy,
    /// Why the scene has no exact reference, when judged by its residuals.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub no_reference: Option<String>,
    /// Why not, one line per failed check (empty if passed).
    pub failures: Vec<String>,
    /// `engine`, `harness` or `plastic`.
    pub restitution_mode: RestitutionMode,
    /// Said plainly: who produced the bounce.
    pub bounce_applied_by: &'static str,
    /// Coefficient of restitution.
    pub restitution: f64,
    /// The exact model's prediction (Eqs. 59, 62, Eq. 45 inertia).
    pub analytic: Option<Prediction>,
    /// The model without wheel dynamics (Eq. 47 inertia).
    pub incomplete: Option<Prediction>,
    /// The two-mass explanation of the engine's restitution.
    pub two_mass: Option<TwoMass>,
    /// The joint rates after impact predicted by the exact model.
    pub analytic_chain_rates_after: Option<[[f64; 3]; 3]>,
    /// What the engine did.
    pub sim: Option<Measured>,
    /// `(J_sim − J_exact)/J_exact`.
    pub impulse_rel_error: Option<f64>,
    /// `(J_incomplete − J_exact)/J_exact`.
    pub incomplete_rel_error: Option<f64>,
    /// `(J_sim − J_two_mass)/J_two_mass`.
    pub two_mass_rel_error: Option<f64>,
    /// Post-impact twist error against the exact model, as a velocity:
    /// `|(Δv_x, Δv_y, Δω·R_b)| / |v_C⁻|` with `R_b` the bumper radius, so each
    /// component is the error of a point's velocity on the bumper rim.
    pub twist_rel_error: Option<f64>,
    /// `(J_momentum − J_sim)/J_sim`: the planar momentum check (held level
    /// only; a free root is judged by [`SceneReport::residuals`]' momentum).
    pub momentum_rel_error: Option<f64>,
    /// The impact's physical-consistency residuals from the engine's own
    /// numbers (`crate::consistency`), once it ran.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub residuals: Option<crate::consistency::ImpactResiduals>,
    /// The spatial model's prediction (free root only; `docs/spatial.md`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub spatial: Option<crate::spatial::SpatialPrediction>,
    /// The cylinder model's solution (a free root on cylinder wheels resting
    /// on both ends, every end sticking; `crate::cylinder`): shown beside
    /// the residuals that judge the scene.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cylinder: Option<crate::cylinder::CylinderPrediction>,
    /// `(J_sim − J_cylinder)/J_cylinder`, where it is computed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cylinder_rel_error: Option<f64>,
    /// The twist after against the cylinder model's, as
    /// [`SceneReport::twist_rel_error`], where it is computed.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cylinder_twist_rel_error: Option<f64>,
    /// What the scene is judged against (`crate::judge::reference`), once
    /// it ran: the first thing every view of the scene shows.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reference: Option<Reference>,
    /// `(J_sim − J_spatial)/J_spatial` (free root only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub spatial_rel_error: Option<f64>,
    /// `(J_c,sim − J_c,relaxed)/J_c,relaxed`: the engine's compression
    /// against the spatial model's under the relaxed law (free root,
    /// plastic or harness bounce only; an explanation, not judged).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub relaxed_rel_error: Option<f64>,
    /// A corner scene's two walls: each one's impulse over the impact.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub corner: Option<CornerImpact>,
    /// Every impact after the first, in order (a repeated-impact scene's
    /// `[repeat]`; empty otherwise). The scene passes only if each does.
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub later_impacts: Vec<LaterImpact>,
    /// Contact point, body frame, from C (m) and wall normal, body frame.
    pub contact_in_body_m: [f64; 2],
    /// Wall normal (from the wall into the robot), body frame.
    pub normal_in_body: [f64; 2],
    /// Engine parameters in force.
    pub engine: Option<EngineReport>,
    /// How the robot came to rest.
    pub rest: RestReport,
    /// Robot parameters.
    pub robot: caster_model::RobotParams,
}

impl SceneReport {
    /// The report before anything has run on `subject`: the scene's setup,
    /// no results.
    #[must_use]
    pub fn initial(
        id: &str,
        scene: &Scene,
        facts: &SubjectFacts,
        engine_bounce_by: &'static str,
    ) -> Self {
        let mode = scene.mode();
        Self {
            scene: id.to_owned(),
            subject: facts.name,
            profile: scene.profile.clone(),
            judged: facts.judged,
            tolerances: scene.tolerances,
            description: scene.description.clone(),
            passed: false,
            judged_by: JudgedBy::of(scene),
            no_reference: JudgedBy::why_not(scene).map(str::to_owned),
            failures: Vec::new(),
            restitution_mode: mode,
            bounce_applied_by: match mode {
                RestitutionMode::Engine => engine_bounce_by,
                _ => mode.bounce_applied_by(),
            },
            restitution: scene.wall.restitution,
            analytic: None,
            incomplete: None,
            two_mass: None,
            analytic_chain_rates_after: None,
            sim: None,
            impulse_rel_error: None,
            incomplete_rel_error: None,
            two_mass_rel_error: None,
            twist_rel_error: None,
            momentum_rel_error: None,
            residuals: None,
            spatial: None,
            cylinder: None,
            cylinder_rel_error: None,
            cylinder_twist_rel_error: None,
            reference: None,
            spatial_rel_error: None,
            relaxed_rel_error: None,
            later_impacts: Vec::new(),
            corner: None,
            contact_in_body_m: [0.0; 2],
            normal_in_body: scene.normal_in_body(),
            engine: None,
            rest: RestReport {
                start: scene.run.start,
                settle_s: (scene.run.start == Start::Settle).then(|| scene.run.settle_s()),
                placed: None,
            },
            robot: scene.robot,
        }
    }

    /// The simulated impulse against the scene's own reference for a plastic
    /// or harness bounce: the spatial model for a free root, the exact
    /// (planar) model otherwise.
    #[must_use]
    pub fn reference_rel_error(&self) -> Option<f64> {
        if self.spatial.is_some() {
            self.spatial_rel_error
        } else {
            self.impulse_rel_error
        }
    }

    /// The simulated impulse against the two-mass explanation of the
    /// engine's own bounce: the spatial one for a free root, the planar one
    /// otherwise.
    #[must_use]
    pub fn two_mass_reference_rel_error(&self) -> Option<f64> {
        match (&self.spatial, &self.sim) {
            (Some(s), Some(sim)) => {
                Some((sim.impulse_n_s - s.two_mass.impulse_n_s) / s.two_mass.impulse_n_s)
            }
            (Some(_), None) => None,
            (None, _) => self.two_mass_rel_error,
        }
    }

    /// What judged the scene, in words: its reference, or its residuals
    /// and why it has no exact reference.
    #[must_use]
    pub fn judged_by_text(&self) -> String {
        match (self.judged_by, &self.no_reference) {
            (JudgedBy::Residuals, Some(why)) => format!(
                "{} (no exact reference: {why}; the other models are shown for scale)",
                self.judged_by
            ),
            (judged_by, _) => judged_by.to_string(),
        }
    }

    /// Add a corner impact (or why it could not be assessed): its failures
    /// join the scene's.
    #[must_use]
    pub fn judge_corner(mut self, corner: Result<CornerImpact, crate::error::RunError>) -> Self {
        match corner {
            Ok(c) => {
                self.failures
                    .extend(c.failures.iter().map(|f| format!("corner: {f}")));
                self.passed = self.passed && c.failures.is_empty();
                self.corner = Some(c);
                self
            }
            Err(why) => self.failed(format!("corner: {why}")),
        }
    }

    /// Add a later impact: its failures join the scene's, each named by
    /// its impact and wall.
    pub fn push_later(&mut self, later: LaterImpact) {
        self.failures.extend(
            later
                .failures
                .iter()
                .map(|f| format!("impact {} (wall {}): {f}", later.impact, later.wall)),
        );
        self.passed = self.passed && later.passed;
        self.later_impacts.push(later);
    }

    /// The report as failed for `why`.
    #[must_use]
    pub fn failed(mut self, why: impl std::fmt::Display) -> Self {
        self.failures.push(why.to_string());
        self.passed = false;
        self
    }
}

/// An impact after the first in a repeated-impact scene, assessed as the
/// first is: its reference from the state measured just before it, what
/// the engine did, the errors, its residuals and its verdict.
#[derive(Debug, Clone, Serialize)]
pub struct LaterImpact {
    /// Which impact: 2, 3, …
    pub impact: usize,
    /// Which wall it met: 1 the first, 2 the second.
    pub wall: usize,
    /// Simulated time of the state just before it (s).
    pub time_before_s: f64,
    /// The fastest wheel slip in the state before it (m/s): the exact
    /// references assume the robot arrives rolling.
    pub slip_before_m_per_s: f64,
    /// Its reference, where the robot arrives rolling
    /// (`crate::judge::arrives_rolling`), else its residuals.
    pub judged_by: JudgedBy,
    /// The wall normal (from the wall into the robot), body frame, before it.
    pub normal_in_body: [f64; 2],
    /// Whether every check passed.
    pub passed: bool,
    /// One line per failed check.
    pub failures: Vec<String>,
    /// What it is judged against.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub reference: Option<Reference>,
    /// The exact model's prediction from the state before it.
    pub analytic: Prediction,
    /// The spatial model's (free root only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub spatial: Option<crate::spatial::SpatialPrediction>,
    /// The cylinder model's (cylinder wheels on a free root, where it has
    /// a solution).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub cylinder: Option<crate::cylinder::CylinderPrediction>,
    /// What the engine did.
    pub sim: Measured,
    /// `(J_sim − J_ref)/J_ref` against its reference (none when judged by
    /// its residuals).
    pub reference_rel_error: Option<f64>,
    /// Post-impact twist error against the reference's twist (as
    /// [`SceneReport::twist_rel_error`]; none when judged by its residuals).
    pub twist_rel_error: Option<f64>,
    /// Its residuals.
    pub residuals: crate::consistency::ImpactResiduals,
}

/// A corner impact: the bumper against two walls at once or nearly, each
/// wall's share of the impact as the engine reports it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CornerImpact {
    /// The turn from the first wall's normal to the second's (degrees).
    pub angle_deg: f64,
    /// When the bumper reached the second wall after the first (steps).
    pub offset_steps: f64,
    /// The second wall's normal (from the wall into the robot), body frame.
    pub second_normal_in_body: [f64; 2],
    /// Each wall's normal impulse over the impact, the engine's (N·s).
    pub wall_impulses_n_s: [f64; 2],
    /// The exact two-contact model's (a plastic wall, the root held level:
    /// the one corner impact with a single answer).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub exact: Option<CornerExact>,
    /// One line per check against it not met.
    pub failures: Vec<String>,
}

/// The exact two-contact plastic impact (`caster_model::corner`) from the
/// state before.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct CornerExact {
    /// Each wall's impulse (N·s).
    pub impulses_n_s: [f64; 2],
    /// The twist after, body frame.
    pub twist_after: [f64; 3],
    /// The engine's twist after against it, as [`SceneReport::twist_rel_error`].
    pub twist_rel_error: f64,
}
