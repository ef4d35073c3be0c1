//! The sensitivity study of `docs/validation.md`: every scene re-run with one
//! engine setting changed at a time, summarized as error statistics.

use caster_registry::Subject;
use caster_sim::RootMode;

use caster_registry::profiles::for_subject;
use caster_registry::validation::{ErrorStats, stats};
use caster_registry::{Profile, ProfileChoice, Selection, SubjectFilter, run_subjects};
use caster_registry::{RestitutionMode, Scene, SceneReport};

/// One engine setting changed (or none).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Change {
    /// The scenes' own settings.
    AsStated,
    /// The impact time step (s).
    Dt(f64),
    /// Solver substeps.
    Substeps(usize),
    /// Rapier's stabilization iterations.
    StabilizationIterations(usize),
    /// Rapier's PGS iterations per substep.
    PgsIterations(usize),
    /// Wheel friction coefficient.
    WheelFriction(f64),
    /// The root held level or free.
    Root(RootMode),
    /// MuJoCo's wall contact time constant, in steps (`[mujoco]`).
    MujocoWallTimeconstSteps(f64),
    /// MuJoCo's wall contact impedance (`solimp`'s `d0` and `d_width`).
    MujocoWallImpedance(f64),
    /// MuJoCo's wheels' ground contact time constant (s).
    MujocoGroundTimeconst(f64),
    /// MuJoCo's friction cone: elliptic (`true`) or pyramidal.
    MujocoEllipticCone(bool),
    /// MuJoCo's `impratio`.
    MujocoImpratio(f64),
    /// MuJoCo's `noslip_iterations`.
    MujocoNoslipIterations(u32),
}

impl Change {
    /// Apply the change to `scene` (its `[engine]` or its `[mujoco]` table).
    pub fn apply(self, scene: &mut Scene) {
        let (settings, mujoco) = (&mut scene.engine, &mut scene.mujoco);
        match self {
            Self::AsStated => {}
            Self::Dt(x) => settings.dt_s = x,
            Self::Substeps(n) => settings.substeps = n,
            Self::StabilizationIterations(n) => settings.stabilization_iterations = n,
            Self::PgsIterations(n) => settings.pgs_iterations = n,
            Self::WheelFriction(x) => settings.wheel_friction = x,
            Self::Root(r) => settings.root = r,
            Self::MujocoWallTimeconstSteps(x) => mujoco.wall_timeconst_steps = x,
            Self::MujocoWallImpedance(x) => {
                mujoco.wall_solimp[0] = x;
                mujoco.wall_solimp[1] = x;
            }
            Self::MujocoGroundTimeconst(x) => mujoco.ground_solref[0] = x,
            Self::MujocoEllipticCone(b) => mujoco.elliptic_cone = b,
            Self::MujocoImpratio(x) => mujoco.impratio = x,
            Self::MujocoNoslipIterations(n) => mujoco.noslip_iterations = n,
        }
    }

    /// Whether the change reaches `subject`'s engine: Rapier's solver
    /// settings (substeps, stabilization and PGS iterations) reach only the
    /// Rapier subjects (not MuJoCo, nor a child-process engine such as
    /// Bullet, whose adapter is sent no such setting), and MuJoCo's own
    /// (`caster_mujoco::MujocoSettings`, a scene's `[mujoco]` table) reach
    /// only MuJoCo.
    #[must_use]
    pub fn applies_to(self, subject: &str) -> bool {
        let rapier_solver = matches!(
            self,
            Self::Substeps(_) | Self::StabilizationIterations(_) | Self::PgsIterations(_)
        );
        let mujoco_only = matches!(
            self,
            Self::MujocoWallTimeconstSteps(_)
                | Self::MujocoWallImpedance(_)
                | Self::MujocoGroundTimeconst(_)
                | Self::MujocoEllipticCone(_)
                | Self::MujocoImpratio(_)
                | Self::MujocoNoslipIterations(_)
        );
        let rapier = [
            caster_registry::RapierMultibody::NAME,
            caster_registry::RapierImpulseJoints::NAME,
            caster_registry::RapierUrdfF32::NAME,
        ]
        .contains(&subject);
        let mujoco = subject == caster_registry::MUJOCO_NAME;
        (rapier || !rapier_solver) && (mujoco || !mujoco_only)
    }

    /// How the study's table names it.
    #[must_use]
    pub fn label(self) -> String {
        match self {
            Self::AsStated => "as the scenes state".to_owned(),
            Self::Dt(x) => format!("dt_s = {x}"),
            Self::Substeps(n) => format!("substeps = {n}"),
            Self::StabilizationIterations(n) => format!("stabilization_iterations = {n}"),
            Self::PgsIterations(n) => format!("pgs_iterations = {n}"),
            Self::WheelFriction(x) => format!("wheel_friction = {x}"),
            Self::Root(RootMode::HeldLevel) => "root (1 = free) = 0".to_owned(),
            Self::Root(RootMode::Free) => "root (1 = free) = 1".to_owned(),
            Self::MujocoWallTimeconstSteps(x) => format!("mujoco.wall_timeconst_steps = {x}"),
            Self::MujocoWallImpedance(x) => format!("mujoco.wall_solimp[0..2] = {x}"),
            Self::MujocoGroundTimeconst(x) => format!("mujoco.ground_solref[0] = {x}"),
            Self::MujocoEllipticCone(b) => format!("mujoco.elliptic_cone = {b}"),
            Self::MujocoImpratio(x) => format!("mujoco.impratio = {x}"),
            Self::MujocoNoslipIterations(n) => format!("mujoco.noslip_iterations = {n}"),
        }
    }
}

/// One variation of the engine settings.
#[derive(Debug, Clone)]
pub struct Variation {
    /// What was changed, e.g. `dt_s = 0.001`.
    pub label: String,
    /// The change.
    pub change: Change,
}

impl From<Change> for Variation {
    fn from(change: Change) -> Self {
        Self {
            label: change.label(),
            change,
        }
    }
}

/// The variations of the study: time step, substeps, stabilization and
/// PGS iterations, wheel friction, root held or free; and MuJoCo's own
/// (wall time constant and impedance, ground time constant, cone,
/// `impratio`, noslip iterations).
#[must_use]
pub fn default_variations() -> Vec<Variation> {
    let mut v = vec![Change::AsStated];
    v.extend([1e-3, 2.5e-4, 6.25e-5].map(Change::Dt));
    v.extend([1, 4, 16].map(Change::Substeps));
    v.extend([1, 4, 16, 32].map(Change::StabilizationIterations));
    v.extend([4, 16].map(Change::PgsIterations));
    v.extend([10.0, 100.0, 1000.0, 10000.0].map(Change::WheelFriction));
    v.extend([RootMode::HeldLevel, RootMode::Free].map(Change::Root));
    v.extend([4.0, 8.0].map(Change::MujocoWallTimeconstSteps));
    v.extend([0.9, 0.99].map(Change::MujocoWallImpedance));
    v.extend([0.005, 0.05].map(Change::MujocoGroundTimeconst));
    v.push(Change::MujocoEllipticCone(false));
    v.push(Change::MujocoImpratio(10.0));
    v.push(Change::MujocoNoslipIterations(10));
    v.into_iter().map(Variation::from).collect()
}

/// [`default_variations`] that reach `subject`'s engine ([`Change::applies_to`]).
#[must_use]
pub fn variations_for(subject: &str) -> Vec<Variation> {
    default_variations()
        .into_iter()
        .filter(|v| v.change.applies_to(subject))
        .collect()
}

/// One row of the study.
#[derive(Debug, Clone, serde::Serialize)]
pub struct SensitivityRow {
    /// The variation.
    pub label: String,
    /// Scenes passed / run.
    pub passed: usize,
    /// Scenes run.
    pub scenes: usize,
    /// Plastic + harness impulse vs each scene's reference (the exact model,
    /// the spatial model for a free root).
    pub exact_impulse: Option<ErrorStats>,
    /// Plastic + harness post-impact twist.
    pub twist: Option<ErrorStats>,
    /// Engine mode vs the two-mass explanation (the spatial one for a free root).
    pub engine_vs_two_mass: Option<ErrorStats>,
    /// Engine mode vs exact.
    pub engine_gap: Option<ErrorStats>,
}

/// Run every scene under every variation on `subject` (a name of
/// `caster_registry::SUBJECTS`), on the scenes that select it; a measured
/// subject's scenes start from its best profile, the variation over it.
///
/// # Errors
/// The subject's best profile cannot be applied to a scene.
pub fn study(
    scenes: &[(String, Scene)],
    variations: &[Variation],
    threads: usize,
    subject: &'static str,
) -> Result<Vec<SensitivityRow>, caster_registry::ProfileError> {
    let configured = scenes
        .iter()
        .map(|(id, s)| Ok((id.clone(), for_subject(s, subject, Profile::Best)?)))
        .collect::<Result<Vec<_>, caster_registry::ProfileError>>()?;
    let selection = Selection {
        subjects: SubjectFilter::Only(subject),
        profiles: ProfileChoice::Preconfigured,
    };
    Ok(variations
        .iter()
        .map(|v| {
            let varied: Vec<(String, Scene)> = configured
                .iter()
                .map(|(id, s)| {
                    let mut s = s.clone();
                    v.change.apply(&mut s);
                    (id.clone(), s)
                })
                .collect();
            let reports = run_subjects(&varied, threads, selection);
            // Every scene counts here, whatever its root: the root is one of the variations.
            let exact = |r: &&SceneReport| r.restitution_mode != RestitutionMode::Engine;
            let engine = |r: &&SceneReport| r.restitution_mode == RestitutionMode::Engine;
            let of = |f: fn(&SceneReport) -> Option<f64>, keep: &dyn Fn(&&SceneReport) -> bool| {
                stats(
                    reports
                        .iter()
                        .filter(|r| keep(r))
                        .filter_map(|r| f(r).map(|e| (r.scene.as_str(), e))),
                )
            };
            SensitivityRow {
                label: v.label.clone(),
                passed: reports.iter().filter(|r| r.passed).count(),
                scenes: reports.len(),
                exact_impulse: of(SceneReport::reference_rel_error, &exact),
                twist: of(|r| r.twist_rel_error, &exact),
                engine_vs_two_mass: of(SceneReport::two_mass_reference_rel_error, &engine),
                engine_gap: of(|r| r.impulse_rel_error, &engine),
            }
        })
        .collect())
}

/// The study as a Markdown table (percentages).
#[must_use]
pub fn to_markdown(rows: &[SensitivityRow]) -> String {
    let f = |s: &Option<ErrorStats>| {
        s.as_ref().map_or_else(
            || "— / —".to_owned(),
            |s| format!("{:.3} / {:.3}", s.median_abs * 100.0, s.worst_abs * 100.0),
        )
    };
    let mut md = String::from(
        "| variation | passed | plastic+harness impulse vs reference (exact; spatial for a free root), median / worst (%) | post-impact twist vs reference (%) | engine vs two-mass (spatial for a free root) (%) | engine vs exact (%) |\n|---|---|---|---|---|---|\n",
    );
    for r in rows {
        md += &format!(
            "| {} | {}/{} | {} | {} | {} | {} |\n",
            r.label,
            r.passed,
            r.scenes,
            f(&r.exact_impulse),
            f(&r.twist),
            f(&r.engine_vs_two_mass),
            f(&r.engine_gap)
        );
    }
    md
}

#[cfg(test)]
mod tests {
    use super::*;

    /// MuJoCo's study leaves out Rapier's solver settings (9 variations),
    /// Rapier's leaves out MuJoCo's (9).
    #[test]
    fn each_engines_solver_settings_are_varied_only_on_it() {
        let all = default_variations().len();
        let rapier = variations_for("rapier-multibody");
        assert_eq!(rapier.len(), all - 9);
        assert!(rapier.iter().all(|v| !v.label.starts_with("mujoco.")));
        let mujoco = variations_for(caster_registry::MUJOCO_NAME);
        assert_eq!(mujoco.len(), all - 9);
        assert!(mujoco.iter().all(|v| !v.label.starts_with("substeps")));
        assert_eq!(
            mujoco
                .iter()
                .filter(|v| v.label.starts_with("mujoco."))
                .count(),
            9
        );
    }

    /// A MuJoCo change lands in the scene's `[mujoco]` table, nowhere else.
    #[test]
    fn a_mujoco_change_changes_only_the_mujoco_table() {
        let text = "description = \"x\"\n[approach]\nphi_deg = [0, 0, 0]\nspeed_m_per_s = 1.0\n[wall]\nrestitution = 0.0\n";
        let base = Scene::from_toml_str(text, "x.toml").unwrap();
        let mut s = base.clone();
        Change::MujocoImpratio(10.0).apply(&mut s);
        assert_eq!(s.engine, base.engine);
        assert_eq!(s.mujoco.impratio, 10.0);
        assert_ne!(s.mujoco, base.mujoco);
    }
}
