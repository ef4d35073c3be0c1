//! The speed–accuracy frontier of `docs/engines.md`: the twelve plastic and
//! harness-bounce scenes of Figs. 8–11 ([`FRONTIER_SCENES`]) on every
//! subject at several impact time steps ([`FRONTIER_DT_S`]), each point's
//! error against the exact model beside its cost per scene, measured side
//! by side in one run on one thread.
//!
//! The errors are deterministic (each scene's report is). The costs are
//! wall-clock medians of repeated runs on a shared machine: compare them
//! within one run, as ratios, never across runs.

use std::time::Instant;

use caster_plot::{Plot, Series};
use caster_registry::validation::stats;
use caster_registry::{
    DrawnSubject, ForSubject, KNOWN_SUBJECTS, RestCache, Scene, SceneReport, run_scene_cached,
    with_subject,
};

/// The twelve scenes: Figs. 8–11 head-on plastic, head-on with the
/// harness's bounce, and 45° oblique with the harness's bounce, all judged
/// against the exact model with the root held level.
pub const FRONTIER_SCENES: [&str; 12] = [
    "fig08-headon-plastic",
    "fig08-headon-harness",
    "fig08-oblique-45-harness",
    "fig09-headon-plastic",
    "fig09-headon-harness",
    "fig09-oblique-45-harness",
    "fig10-headon-plastic",
    "fig10-headon-harness",
    "fig10-oblique-45-harness",
    "fig11-headon-plastic",
    "fig11-headon-harness",
    "fig11-oblique-45-harness",
];

/// The impact time steps (s): 1 ms to 62.5 µs, halving.
pub const FRONTIER_DT_S: [f64; 5] = [1e-3, 5e-4, 2.5e-4, 1.25e-4, 6.25e-5];

/// The worst impulse error a point must meet to count as accurate: the
/// scenes' own per-scene tolerance (0.5 %).
pub const FRONTIER_WORST_TARGET: f64 = 5e-3;

/// One subject at one time step.
#[derive(Debug, Clone, serde::Serialize)]
pub struct FrontierPoint {
    /// The subject.
    pub subject: &'static str,
    /// The impact time step (s).
    pub dt_s: f64,
    /// Scenes within their tolerances, of [`FRONTIER_SCENES`].
    pub passed: usize,
    /// Median |impulse error| against the exact model.
    pub median_impulse_abs: f64,
    /// Worst |impulse error|.
    pub worst_impulse_abs: f64,
    /// Worst post-impact twist error.
    pub worst_twist_abs: f64,
    /// Scenes that gave no impulse error (stopped before or during the
    /// impact, e.g. on a gain of energy): left out of the statistics above,
    /// and a point with any cannot reach the target.
    pub without_error: usize,
    /// Median wall time of one scene from a robot at rest (the experiment:
    /// rolling, impact, prediction, judging), over scenes and repeats (s).
    pub scene_s: f64,
    /// Median wall time of coming to rest, once per scene (s).
    pub rest_s: f64,
}

/// Why the frontier cannot run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FrontierError {
    /// A scene of [`FRONTIER_SCENES`] is not in the folder.
    #[error("the frontier needs scene `{0}` (Figs. 8–11), which is not in the scene folder")]
    MissingScene(&'static str),
    /// A measured subject's best profile cannot be applied.
    #[error(transparent)]
    Profile(#[from] caster_registry::ProfileError),
}

/// The twelve scenes out of a loaded folder.
///
/// # Errors
/// [`FrontierError::MissingScene`] for the first one missing.
pub fn frontier_scenes(all: &[(String, Scene)]) -> Result<Vec<(String, Scene)>, FrontierError> {
    FRONTIER_SCENES
        .iter()
        .map(|name| {
            all.iter()
                .find(|(id, _)| id == name)
                .cloned()
                .ok_or(FrontierError::MissingScene(name))
        })
        .collect()
}

/// Every subject at every time step, `repeats` timed runs of each scene
/// from rest (at least one); a measured subject at its best profile.
///
/// # Errors
/// [`FrontierError::Profile`]: a measured subject's best profile cannot be
/// applied to a scene.
pub fn frontier(
    scenes: &[(String, Scene)],
    dts: &[f64],
    repeats: usize,
) -> Result<Vec<FrontierPoint>, FrontierError> {
    let mut out = Vec::new();
    for subject in caster_registry::subjects() {
        for &dt in dts {
            // A measured subject runs at its best configuration.
            let at_dt = scenes
                .iter()
                .map(|(id, s)| {
                    let mut s = s.clone();
                    s.engine.dt_s = dt;
                    let best = caster_registry::Profile::Best;
                    Ok((
                        id.clone(),
                        caster_registry::profiles::for_subject(&s, subject, best)?,
                    ))
                })
                .collect::<Result<Vec<(String, Scene)>, FrontierError>>()?;
            let point = with_subject(
                subject,
                Measure {
                    scenes: &at_dt,
                    repeats,
                },
            );
            out.push(point.at(subject, dt));
        }
    }
    Ok(out)
}

/// What one subject gives at one time step, before it is named.
struct Measured {
    reports: Vec<SceneReport>,
    scene_s: Vec<f64>,
    rest_s: Vec<f64>,
}

impl Measured {
    fn at(mut self, subject: &'static str, dt_s: f64) -> FrontierPoint {
        let impulse = stats(
            self.reports
                .iter()
                .filter_map(|r| Some((r.scene.as_str(), r.impulse_rel_error?))),
        );
        let twist = stats(
            self.reports
                .iter()
                .filter_map(|r| Some((r.scene.as_str(), r.twist_rel_error?))),
        );
        let without_error = self
            .reports
            .iter()
            .filter(|r| r.impulse_rel_error.is_none())
            .count();
        FrontierPoint {
            subject,
            dt_s,
            passed: self.reports.iter().filter(|r| r.passed).count(),
            median_impulse_abs: impulse.as_ref().map_or(f64::NAN, |s| s.median_abs),
            worst_impulse_abs: impulse.as_ref().map_or(f64::NAN, |s| s.worst_abs),
            worst_twist_abs: twist.as_ref().map_or(f64::NAN, |s| s.worst_abs),
            without_error,
            scene_s: median(&mut self.scene_s),
            rest_s: median(&mut self.rest_s),
        }
    }
}

/// [`measure`] on the subject [`with_subject`] names.
struct Measure<'a> {
    scenes: &'a [(String, Scene)],
    repeats: usize,
}

impl ForSubject for Measure<'_> {
    type Out = Measured;
    fn run<S: DrawnSubject + 'static>(self) -> Measured {
        measure::<S>(self.scenes, self.repeats)
    }
}

/// Each scene: come to rest once (timed), then `repeats` timed runs from
/// that robot at rest; the report is the first run's (every run's is the
/// same, bit for bit).
fn measure<S: DrawnSubject>(scenes: &[(String, Scene)], repeats: usize) -> Measured {
    let mut m = Measured {
        reports: Vec::new(),
        scene_s: Vec::new(),
        rest_s: Vec::new(),
    };
    for (id, scene) in scenes {
        let cache = RestCache::<S>::for_subject(1);
        let start = Instant::now();
        let first = run_scene_cached(id, scene, &cache);
        let with_rest = start.elapsed().as_secs_f64();
        let mut runs = Vec::new();
        for _ in 0..repeats.max(1) {
            let start = Instant::now();
            let _ = run_scene_cached(id, scene, &cache);
            runs.push(start.elapsed().as_secs_f64());
        }
        let scene_s = median(&mut runs.clone());
        m.rest_s.push((with_rest - scene_s).max(0.0));
        m.scene_s.extend(runs);
        m.reports.push(first);
    }
    m
}

fn median(v: &mut [f64]) -> f64 {
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// The coarsest time step at which `subject`'s worst impulse error meets
/// [`FRONTIER_WORST_TARGET`], if any. (Coarsest, not cheapest: a scene
/// from rest is a handful of steps, so its cost hardly moves with the time
/// step and the cheapest point would be the machine's noise.)
#[must_use]
pub fn coarsest_accurate<'a>(
    points: &'a [FrontierPoint],
    subject: &str,
) -> Option<&'a FrontierPoint> {
    points
        .iter()
        .filter(|p| {
            p.subject == subject
                && p.without_error == 0
                && p.worst_impulse_abs <= FRONTIER_WORST_TARGET
        })
        .max_by(|a, b| a.dt_s.total_cmp(&b.dt_s))
}

/// The time step every shipped Figs. 8–11 scene uses (s): where the
/// subjects' costs are compared.
pub const SCENES_DT_S: f64 = 2.5e-4;

/// The table and the statement of which subject reaches the target, at what
/// cost, and the cost ratio between subjects.
#[must_use]
pub fn to_markdown(points: &[FrontierPoint]) -> String {
    let mut md = String::from(
        "| subject | dt (s) | passed | median impulse error (%) | worst impulse error (%) | worst twist error (%) | no error (scenes) | per scene from rest (µs) | coming to rest (ms) |\n|---|---|---|---|---|---|---|---|---|\n",
    );
    for p in points {
        md += &format!(
            "| {} | {} | {}/{} | {:.3} | {:.3} | {:.3} | {} | {:.0} | {:.1} |\n",
            p.subject,
            p.dt_s,
            p.passed,
            FRONTIER_SCENES.len(),
            p.median_impulse_abs * 100.0,
            p.worst_impulse_abs * 100.0,
            p.worst_twist_abs * 100.0,
            p.without_error,
            p.scene_s * 1e6,
            p.rest_s * 1e3
        );
    }
    md += "\n";
    let best: Vec<(&str, Option<&FrontierPoint>)> = KNOWN_SUBJECTS
        .iter()
        .filter(|s| points.iter().any(|p| p.subject == **s))
        .map(|s| (*s, coarsest_accurate(points, s)))
        .collect();
    for (subject, p) in &best {
        md += &match p {
            Some(p) => format!(
                "- `{subject}` reaches {:.1} % worst from dt = {} s down, {:.0} µs per scene from rest there.\n",
                FRONTIER_WORST_TARGET * 100.0,
                p.dt_s,
                p.scene_s * 1e6
            ),
            None => {
                let least = points
                    .iter()
                    .filter(|p| p.subject == *subject)
                    .map(|p| p.worst_impulse_abs)
                    .fold(f64::INFINITY, f64::min);
                format!(
                    "- `{subject}` does not reach {:.1} % worst at any of these time steps (its best worst error is {:.2} %).\n",
                    FRONTIER_WORST_TARGET * 100.0,
                    least * 100.0
                )
            }
        };
    }
    let at_scenes_dt: Vec<&FrontierPoint> = points
        .iter()
        .filter(|p| (p.dt_s - SCENES_DT_S).abs() < 1e-15)
        .collect();
    if let [a, others @ ..] = at_scenes_dt.as_slice() {
        for b in others {
            md += &format!(
                "- At the scenes' dt = {SCENES_DT_S} s, `{}` costs {:.2}× `{}` per scene from rest and {:.0}× its time to come to rest.\n",
                b.subject,
                b.scene_s / a.scene_s,
                a.subject,
                b.rest_s / a.rest_s
            );
        }
    }
    md
}

/// The frontier as CSV (one row per point).
#[must_use]
pub fn to_csv(points: &[FrontierPoint]) -> String {
    let mut csv = String::from(
        "subject,dt_s,passed,median_impulse_abs,worst_impulse_abs,worst_twist_abs,without_error,scene_s,rest_s\n",
    );
    for p in points {
        csv += &format!(
            "{},{},{},{},{},{},{},{},{}\n",
            p.subject,
            p.dt_s,
            p.passed,
            p.median_impulse_abs,
            p.worst_impulse_abs,
            p.worst_twist_abs,
            p.without_error,
            p.scene_s,
            p.rest_s
        );
    }
    csv
}

/// The figure: worst impulse error against cost per scene, both as log10,
/// one series per subject, one marker per time step.
#[must_use]
pub fn figure(points: &[FrontierPoint]) -> String {
    // One colour per subject: a subject added without one does not compile.
    const COLOURS: [&str; KNOWN_SUBJECTS.len()] = [
        "#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#17becf",
        "#bcbd22", "#7f7f7f", "#aec7e8", "#ffbb78", "#98df8a",
    ];
    let series = KNOWN_SUBJECTS
        .iter()
        .zip(COLOURS)
        .filter(|(s, _)| points.iter().any(|p| p.subject == **s))
        .map(|(s, color)| Series {
            name: (*s).to_owned(),
            points: points
                .iter()
                .filter(|p| p.subject == *s && p.worst_impulse_abs.is_finite())
                .map(|p| {
                    (
                        (p.scene_s * 1e6).log10(),
                        (p.worst_impulse_abs * 100.0).log10(),
                    )
                })
                .collect(),
            color,
            markers: true,
        })
        .collect();
    Plot {
        title: "Speed–accuracy frontier: Figs. 8–11, plastic and harness bounce".to_owned(),
        x_label: "log10 cost per scene from rest (µs)".to_owned(),
        y_label: "log10 worst |impulse error| (%)".to_owned(),
        series,
        equal_aspect: false,
    }
    .to_svg()
}
