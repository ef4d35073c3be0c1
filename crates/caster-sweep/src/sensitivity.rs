//! The sensitivity study of `docs/validation.md`: every scene re-run with one
//! engine setting changed at a time, summarized as error statistics.

use caster_sim::{EngineSettings, RootMode};

use caster_harness::validation::{ErrorStats, run_scenes, stats};
use caster_harness::{RestitutionMode, Scene, SceneReport};

/// One variation of the engine settings.
#[derive(Debug, Clone)]
pub struct Variation {
    /// What was changed, e.g. `dt_s = 0.001`.
    pub label: String,
    /// The change.
    pub apply: fn(&mut EngineSettings, f64),
    /// The value.
    pub value: f64,
}

/// The variations of the study: time step, substeps, stabilization
/// iterations, wheel friction, root held or free.
#[must_use]
pub fn default_variations() -> Vec<Variation> {
    let mut v = Vec::new();
    v.push(Variation {
        label: "as the scenes state".to_owned(),
        apply: |_, _| {},
        value: 0.0,
    });
    let mut add = |label: &str, apply: fn(&mut EngineSettings, f64), values: &[f64]| {
        for &value in values {
            v.push(Variation {
                label: format!("{label} = {value}"),
                apply,
                value,
            });
        }
    };
    add("dt_s", |s, x| s.dt_s = x, &[1e-3, 2.5e-4, 6.25e-5]);
    add(
        "substeps",
        |s, x| s.substeps = x as usize,
        &[1.0, 4.0, 16.0],
    );
    add(
        "stabilization_iterations",
        |s, x| s.stabilization_iterations = x as usize,
        &[1.0, 4.0, 16.0, 32.0],
    );
    add(
        "wheel_friction",
        |s, x| s.wheel_friction = x,
        &[10.0, 100.0, 1000.0, 10000.0],
    );
    add(
        "root (1 = free)",
        |s, x| {
            s.root = if x > 0.5 {
                RootMode::Free
            } else {
                RootMode::HeldLevel
            }
        },
        &[0.0, 1.0],
    );
    v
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
    /// Plastic + harness impulse vs exact.
    pub exact_impulse: Option<ErrorStats>,
    /// Plastic + harness post-impact twist.
    pub twist: Option<ErrorStats>,
    /// Engine mode vs the two-mass explanation.
    pub engine_vs_two_mass: Option<ErrorStats>,
    /// Engine mode vs exact.
    pub engine_gap: Option<ErrorStats>,
}

/// Run every scene under every variation.
#[must_use]
pub fn study(
    scenes: &[(String, Scene)],
    variations: &[Variation],
    threads: usize,
) -> Vec<SensitivityRow> {
    variations
        .iter()
        .map(|v| {
            let varied: Vec<(String, Scene)> = scenes
                .iter()
                .map(|(id, s)| {
                    let mut s = s.clone();
                    (v.apply)(&mut s.engine, v.value);
                    (id.clone(), s)
                })
                .collect();
            let reports = run_scenes(&varied, threads);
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
                exact_impulse: of(|r| r.impulse_rel_error, &exact),
                twist: of(|r| r.twist_rel_error, &exact),
                engine_vs_two_mass: of(|r| r.two_mass_rel_error, &engine),
                engine_gap: of(|r| r.impulse_rel_error, &engine),
            }
        })
        .collect()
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
        "| variation | passed | plastic+harness impulse vs exact, median / worst (%) | post-impact twist (%) | engine vs two-mass (%) | engine vs exact (%) |\n|---|---|---|---|---|---|\n",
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
