//! The validation summary: error statistics over groups of scenes (root ×
//! bounce), the targets on their medians, and the summary's table.

use serde::Serialize;

pub use crate::group::Group;
use crate::report::SceneReport;
use caster_subject::EngineBounce;

/// The target for the median impulse error of the plastic and
/// harness-mode scenes against the exact model (0.1 %). The worst case is
/// judged per scene by its own tolerance.
pub const MEDIAN_IMPULSE_REL_TARGET: f64 = 1e-3;

/// Statistics over a set of scenes.
#[derive(Debug, Clone, Serialize)]
pub struct ErrorStats {
    /// How many scenes.
    pub scenes: usize,
    /// Median of |error|.
    pub median_abs: f64,
    /// Worst |error|.
    pub worst_abs: f64,
    /// The scene with the worst error.
    pub worst_scene: String,
}

/// Median and worst |error| over `(scene, error)` pairs (`None` if empty).
#[must_use]
pub fn stats<'a>(items: impl Iterator<Item = (&'a str, f64)>) -> Option<ErrorStats> {
    let mut v: Vec<(&str, f64)> = items.map(|(s, e)| (s, e.abs())).collect();
    if v.is_empty() {
        return None;
    }
    v.sort_by(|a, b| a.1.total_cmp(&b.1));
    let n = v.len();
    let median = if n % 2 == 1 {
        v[n / 2].1
    } else {
        0.5 * (v[n / 2 - 1].1 + v[n / 2].1)
    };
    let (worst_scene, worst) = v[n - 1];
    Some(ErrorStats {
        scenes: n,
        median_abs: median,
        worst_abs: worst,
        worst_scene: worst_scene.to_owned(),
    })
}

/// The summary over all scenes.
#[derive(Debug, Clone, Serialize)]
pub struct Summary {
    /// Scenes run.
    pub scenes: usize,
    /// Scenes passed.
    pub passed: usize,
    /// Plastic and harness-mode scenes, root held level: simulated vs exact
    /// impulse (the target: median 0.1 %).
    pub exact_impulse: Option<ErrorStats>,
    /// Plastic and harness-mode scenes with a free root: the documented
    /// deviation of a robot that may pitch.
    pub free_root_exact_impulse: Option<ErrorStats>,
    /// Whether their median meets [`MEDIAN_IMPULSE_REL_TARGET`].
    pub exact_impulse_median_ok: bool,
    /// Engine-mode scenes, root held level: simulated vs exact impulse (the measured gap).
    pub engine_gap_to_exact: Option<ErrorStats>,
    /// Engine-mode scenes, root held level: simulated vs the two-mass explanation.
    pub engine_vs_two_mass: Option<ErrorStats>,
    /// All scenes: the model without wheel dynamics vs the exact model.
    pub incomplete_vs_exact: Option<ErrorStats>,
    /// Plastic and harness-mode scenes, root held level: post-impact twist error.
    pub twist: Option<ErrorStats>,
    /// Plastic and harness-mode scenes with a free root: simulated vs the
    /// spatial model's impulse, their reference (`docs/spatial.md`).
    pub free_root_spatial_impulse: Option<ErrorStats>,
    /// Whether their median meets [`MEDIAN_IMPULSE_REL_TARGET`] too.
    pub free_root_spatial_median_ok: bool,
    /// Plastic and harness-mode scenes with a free root: post-impact twist
    /// error against the spatial model.
    pub free_root_spatial_twist: Option<ErrorStats>,
    /// Engine-mode scenes with a free root: simulated vs the spatial
    /// two-mass explanation.
    pub free_root_engine_vs_spatial_two_mass: Option<ErrorStats>,
}

impl Summary {
    /// The summary of some scene reports.
    #[must_use]
    pub fn of(scenes: &[&SceneReport]) -> Self {
        let in_group = |g: Group| move |r: &&SceneReport| Group::of(r) == g;
        let judged_exact = in_group(Group::HeldExact);
        let free_exact = in_group(Group::FreeExact);
        let engine = in_group(Group::HeldEngine);
        let free_engine = in_group(Group::FreeEngine);
        let free_root_spatial_impulse = stats(
            scenes
                .iter()
                .copied()
                .filter(free_exact)
                .filter_map(|r| r.spatial_rel_error.map(|e| (r.scene.as_str(), e))),
        );
        let exact_impulse = stats(
            scenes
                .iter()
                .copied()
                .filter(judged_exact)
                .filter_map(|r| r.impulse_rel_error.map(|e| (r.scene.as_str(), e))),
        );
        Self {
            scenes: scenes.len(),
            passed: scenes.iter().filter(|r| r.passed).count(),
            exact_impulse_median_ok: exact_impulse
                .as_ref()
                .is_none_or(|s| s.median_abs <= MEDIAN_IMPULSE_REL_TARGET),
            exact_impulse,
            free_root_exact_impulse: stats(
                scenes
                    .iter()
                    .copied()
                    .filter(free_exact)
                    .filter_map(|r| r.impulse_rel_error.map(|e| (r.scene.as_str(), e))),
            ),
            engine_gap_to_exact: stats(
                scenes
                    .iter()
                    .copied()
                    .filter(engine)
                    .filter_map(|r| r.impulse_rel_error.map(|e| (r.scene.as_str(), e))),
            ),
            engine_vs_two_mass: stats(
                scenes
                    .iter()
                    .copied()
                    .filter(engine)
                    .filter_map(|r| r.two_mass_rel_error.map(|e| (r.scene.as_str(), e))),
            ),
            incomplete_vs_exact: stats(
                scenes
                    .iter()
                    .copied()
                    .filter_map(|r| r.incomplete_rel_error.map(|e| (r.scene.as_str(), e))),
            ),
            twist: stats(
                scenes
                    .iter()
                    .copied()
                    .filter(judged_exact)
                    .filter_map(|r| r.twist_rel_error.map(|e| (r.scene.as_str(), e))),
            ),
            free_root_spatial_median_ok: free_root_spatial_impulse
                .as_ref()
                .is_none_or(|s| s.median_abs <= MEDIAN_IMPULSE_REL_TARGET),
            free_root_spatial_impulse,
            free_root_spatial_twist: stats(
                scenes
                    .iter()
                    .copied()
                    .filter(free_exact)
                    .filter_map(|r| r.twist_rel_error.map(|e| (r.scene.as_str(), e))),
            ),
            free_root_engine_vs_spatial_two_mass: stats(
                scenes.iter().copied().filter(free_engine).filter_map(|r| {
                    r.two_mass_reference_rel_error()
                        .map(|e| (r.scene.as_str(), e))
                }),
            ),
        }
    }
}

impl Summary {
    /// The summary as a Markdown table, for a subject whose own bounce is
    /// judged against `bounce`: the engine-bounce row that is not its
    /// reference says so.
    #[must_use]
    pub fn to_markdown(&self, bounce: EngineBounce) -> String {
        let (gap, two_mass) = match bounce {
            EngineBounce::TwoMass => ("(the gap)", ""),
            EngineBounce::Exact => ("(its reference)", " (not its reference)"),
        };
        let s = self;
        let mut md = String::new();
        let line = |name: &str, st: &Option<ErrorStats>| {
            st.as_ref().map_or_else(String::new, |st| {
                format!(
                    "| {name} | {} | {:.3} | {:.3} | {} |\n",
                    st.scenes,
                    st.median_abs * 100.0,
                    st.worst_abs * 100.0,
                    st.worst_scene
                )
            })
        };
        md += "| comparison | scenes | median abs (%) | worst abs (%) | worst scene |\n|---|---|---|---|---|\n";
        md += &line(
            "held level, plastic + harness: sim vs exact impulse",
            &s.exact_impulse,
        );
        md += &line("held level, plastic + harness: post-impact twist", &s.twist);
        md += &line(
            &format!("held level, engine: sim vs exact impulse {gap}"),
            &s.engine_gap_to_exact,
        );
        md += &line(
            &format!("held level, engine: sim vs two-mass explanation{two_mass}"),
            &s.engine_vs_two_mass,
        );
        md += &line(
            "free root, plastic + harness: sim vs spatial impulse",
            &s.free_root_spatial_impulse,
        );
        md += &line(
            "free root, plastic + harness: post-impact twist vs spatial",
            &s.free_root_spatial_twist,
        );
        md += &line(
            &format!("free root, engine: sim vs spatial two-mass explanation{two_mass}"),
            &s.free_root_engine_vs_spatial_two_mass,
        );
        md += &line(
            "free root, plastic + harness: sim vs exact (planar) impulse",
            &s.free_root_exact_impulse,
        );
        md += &line("incomplete model vs exact impulse", &s.incomplete_vs_exact);
        md
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A summary whose engine-bounce rows all have figures.
    fn with_engine_rows() -> Summary {
        let some = || stats([("s", 0.01)].into_iter());
        let mut s = Summary::of(&[]);
        s.engine_gap_to_exact = some();
        s.engine_vs_two_mass = some();
        s.free_root_engine_vs_spatial_two_mass = some();
        s
    }

    /// A subject judged against the two-mass explanation reads the exact
    /// row as its gap; one whose bounce claims e reads it as its reference,
    /// and its two-mass rows say they are not.
    #[test]
    fn the_summary_marks_the_rows_that_are_not_the_subjects_reference() {
        let s = with_engine_rows();
        let rapier = s.to_markdown(EngineBounce::TwoMass);
        assert!(
            rapier.contains("sim vs exact impulse (the gap) |"),
            "{rapier}"
        );
        assert!(!rapier.contains("not its reference"), "{rapier}");
        let mujoco = s.to_markdown(EngineBounce::Exact);
        assert!(
            mujoco.contains("sim vs exact impulse (its reference) |"),
            "{mujoco}"
        );
        assert_eq!(
            mujoco.matches("(not its reference) |").count(),
            2,
            "{mujoco}"
        );
    }
}
