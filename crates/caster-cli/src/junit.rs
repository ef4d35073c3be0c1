//! `caster validate --junit FILE`: the run as JUnit XML, the format CI
//! systems (GitLab, Jenkins, GitHub's test reporters) show per test. One
//! suite for the model cross-checks (a test case per check), one for the
//! wall-collision scenes (a test case per scene), one for the summary's
//! median target. A failure's message is its first reason and its body
//! every reason, each with the measured and the allowed value; properties
//! carry the engine, the subject and each scene's errors and tolerances.
//! No timings: the file is deterministic, like every report.

use std::fmt::Write as _;

use caster_model::crosscheck::Check;
use caster_registry::validation::MEDIAN_IMPULSE_REL_TARGET;
use caster_registry::{SceneReport, ValidationReport};

/// One test case.
struct Case {
    name: String,
    classname: &'static str,
    properties: Vec<(String, String)>,
    /// Why it failed: the first line is the message.
    failure: Option<Vec<String>>,
}

/// XML 1.0 text or attribute content: the five entities escaped, and the
/// control characters XML cannot hold replaced.
fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            '\t' | '\n' | '\r' => out.push(c),
            c if (c as u32) < 0x20 => out.push('\u{FFFD}'),
            c => out.push(c),
        }
    }
    out
}

fn number(x: Option<f64>) -> String {
    x.map_or_else(|| "none".to_owned(), |v| format!("{v:e}"))
}

fn check_case(c: &Check) -> Case {
    Case {
        name: c.name.to_owned(),
        classname: "caster.model",
        properties: vec![
            ("compared".to_owned(), c.compared.to_owned()),
            ("cases".to_owned(), c.cases.to_string()),
            (
                "worst_rel_diff".to_owned(),
                format!("{:e}", c.worst_rel_diff),
            ),
            ("tolerance".to_owned(), format!("{:e}", c.tolerance)),
        ],
        failure: (!c.passed).then(|| {
            vec![format!(
                "worst relative difference {:e} exceeds the tolerance {:e} over {} cases ({})",
                c.worst_rel_diff, c.tolerance, c.cases, c.compared
            )]
        }),
    }
}

fn scene_case(r: &SceneReport) -> Case {
    let t = &r.tolerances;
    let reference = r.reference.as_ref();
    let properties = [
        // What the scene is judged against, first; `impulse_rel_error`
        // below is against the planar exact model whatever the root.
        (
            "reference",
            reference.map_or_else(|| "none".to_owned(), |j| j.impulse_model.to_string()),
        ),
        (
            "judged_by",
            match r.judged_by {
                caster_registry::JudgedBy::Reference => "reference",
                caster_registry::JudgedBy::Residuals => "residuals",
            }
            .to_owned(),
        ),
        (
            "reference_impulse_n_s",
            number(reference.map(|j| j.impulse_n_s)),
        ),
        (
            "impulse_rel_error_vs_reference",
            number(
                reference
                    .zip(r.sim.as_ref())
                    .map(|(j, s)| j.impulse_rel_error(s.impulse_n_s)),
            ),
        ),
        ("restitution_mode", r.restitution_mode.name().to_owned()),
        ("bounce_applied_by", r.bounce_applied_by.to_owned()),
        ("impulse_rel_error", number(r.impulse_rel_error)),
        ("impulse_rel_tolerance", format!("{:e}", t.impulse_rel)),
        ("twist_rel_error", number(r.twist_rel_error)),
        ("twist_rel_tolerance", format!("{:e}", t.twist_rel)),
        ("momentum_rel_error", number(r.momentum_rel_error)),
        ("momentum_rel_tolerance", format!("{:e}", t.momentum_rel)),
        (
            "restitution_abs_tolerance",
            format!("{:e}", t.restitution_abs),
        ),
    ];
    let mut properties: Vec<(String, String)> = properties
        .into_iter()
        .map(|(k, v)| (k.to_owned(), v))
        .collect();
    if !r.profile.is_as_stated() {
        properties.push(("settings_profile".to_owned(), r.profile.profile.to_string()));
        properties.push(("settings_options".to_owned(), r.profile.options.summary()));
    }
    if let Some(res) = &r.residuals {
        for row in res.rows() {
            let key = row.law.name().replace('-', "_");
            properties.push((format!("residual_{key}"), format!("{:e}", row.value)));
            properties.push((
                format!("residual_{key}_tolerance"),
                format!("{:e}", row.tolerance),
            ));
        }
        properties.push((
            "residuals_broken".to_owned(),
            res.broken_text().unwrap_or_else(|| "none".to_owned()),
        ));
    }
    if let Some(c) = &r.corner {
        for k in 0..2 {
            properties.push((
                format!("corner_wall_{}_impulse_n_s", k + 1),
                format!("{:e}", c.wall_impulses_n_s[k]),
            ));
            if let Some(e) = &c.exact {
                properties.push((
                    format!("corner_wall_{}_exact_impulse_n_s", k + 1),
                    format!("{:e}", e.impulses_n_s[k]),
                ));
            }
        }
    }
    for l in &r.later_impacts {
        let k = l.impact;
        properties.push((format!("impact_{k}_wall"), l.wall.to_string()));
        properties.push((format!("impact_{k}_passed"), l.passed.to_string()));
        properties.push((
            format!("impact_{k}_judged_by"),
            match l.judged_by {
                caster_registry::JudgedBy::Reference => "reference",
                caster_registry::JudgedBy::Residuals => "residuals",
            }
            .to_owned(),
        ));
        if let (Some(j), Some(t)) = (l.reference_rel_error, l.twist_rel_error) {
            properties.push((format!("impact_{k}_reference_rel_error"), format!("{j:e}")));
            properties.push((format!("impact_{k}_twist_rel_error"), format!("{t:e}")));
        }
        properties.push((
            format!("impact_{k}_residuals_broken"),
            l.residuals
                .broken_text()
                .unwrap_or_else(|| "none".to_owned()),
        ));
    }
    Case {
        name: caster_registry::validation::scene_label(r),
        classname: "caster.scenes",
        properties,
        failure: (!r.passed).then(|| {
            if r.failures.is_empty() {
                vec!["failed without a reason (a bug: every failure names one)".to_owned()]
            } else {
                r.failures.clone()
            }
        }),
    }
}

/// The median targets: held level against the exact model, free root
/// against the spatial model.
fn median_cases(report: &ValidationReport) -> Vec<Case> {
    let s = &report.summary;
    vec![
        median_case(
            "median impulse error, plastic and harness scenes held level",
            s.exact_impulse.as_ref().map(|e| e.median_abs),
            s.exact_impulse_median_ok,
        ),
        median_case(
            "median impulse error against the spatial model, plastic and harness scenes with a free root",
            s.free_root_spatial_impulse.as_ref().map(|e| e.median_abs),
            s.free_root_spatial_median_ok,
        ),
    ]
}

fn median_case(name: &str, median: Option<f64>, ok: bool) -> Case {
    Case {
        name: name.to_owned(),
        classname: "caster.summary",
        properties: vec![
            ("median_abs".to_owned(), number(median)),
            (
                "target".to_owned(),
                format!("{MEDIAN_IMPULSE_REL_TARGET:e}"),
            ),
        ],
        failure: (!ok).then(|| {
            vec![format!(
                "median |impulse error| {} exceeds the target {MEDIAN_IMPULSE_REL_TARGET:e}",
                number(median)
            )]
        }),
    }
}

fn suite(xml: &mut String, name: &str, properties: &[(String, String)], cases: &[Case]) {
    let failures = cases.iter().filter(|c| c.failure.is_some()).count();
    let _ = writeln!(
        xml,
        "  <testsuite name=\"{}\" tests=\"{}\" failures=\"{failures}\" errors=\"0\" skipped=\"0\">",
        escape(name),
        cases.len()
    );
    write_properties(xml, "    ", properties);
    for c in cases {
        let _ = writeln!(
            xml,
            "    <testcase name=\"{}\" classname=\"{}\">",
            escape(&c.name),
            c.classname
        );
        write_properties(xml, "      ", &c.properties);
        if let Some(why) = &c.failure {
            let _ = writeln!(
                xml,
                "      <failure message=\"{}\" type=\"{}\">{}</failure>",
                escape(&why[0]),
                c.classname,
                escape(&why.join("\n"))
            );
        }
        xml.push_str("    </testcase>\n");
    }
    xml.push_str("  </testsuite>\n");
}

fn write_properties(xml: &mut String, indent: &str, properties: &[(String, String)]) {
    if properties.is_empty() {
        return;
    }
    let _ = writeln!(xml, "{indent}<properties>");
    for (k, v) in properties {
        let _ = writeln!(
            xml,
            "{indent}  <property name=\"{}\" value=\"{}\"/>",
            escape(k),
            escape(v)
        );
    }
    let _ = writeln!(xml, "{indent}</properties>");
}

/// The run as JUnit XML: the model checks, and the scenes and the summary
/// when they ran (`report` is `None` with `--model-only`).
#[must_use]
pub fn junit(checks: &[Check], report: Option<&ValidationReport>) -> String {
    let mut xml = String::from("<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n");
    let check_cases: Vec<Case> = checks.iter().map(check_case).collect();
    let scene_cases: Vec<Case> = report
        .map(|r| {
            r.scenes
                .iter()
                .filter(|s| caster_registry::is_judged(s.subject))
                .map(scene_case)
                .collect()
        })
        .unwrap_or_default();
    let measured_cases: Vec<(String, Vec<Case>)> = report
        .map(|r| {
            r.measured
                .iter()
                .map(|m| {
                    let cases = r
                        .scenes
                        .iter()
                        .filter(|s| s.subject == m.subject && s.profile.profile == m.profile)
                        .map(scene_case)
                        .collect();
                    (
                        format!(
                            "wall-collision scenes, {} {} ({})",
                            m.subject, m.profile, m.because
                        ),
                        cases,
                    )
                })
                .collect()
        })
        .unwrap_or_default();
    let summary_cases: Vec<Case> = report.map(median_cases).unwrap_or_default();
    let mut all = vec![&check_cases, &scene_cases, &summary_cases];
    all.extend(measured_cases.iter().map(|(_, c)| c));
    let tests: usize = all.iter().map(|c| c.len()).sum();
    let failures: usize = all
        .iter()
        .flat_map(|c| c.iter())
        .filter(|c| c.failure.is_some())
        .count();
    let _ = writeln!(
        xml,
        "<testsuites name=\"caster validate\" tests=\"{tests}\" failures=\"{failures}\" errors=\"0\">"
    );
    let version = vec![("caster".to_owned(), env!("CARGO_PKG_VERSION").to_owned())];
    suite(&mut xml, "model cross-checks", &version, &check_cases);
    if let Some(r) = report {
        let mut engine = version.clone();
        engine.push((
            "engine".to_owned(),
            format!("rapier3d-f64 {}", caster_sim::RAPIER_VERSION),
        ));
        let mut subjects: Vec<&str> = r
            .scenes
            .iter()
            .map(|s| s.subject)
            .filter(|s| caster_registry::is_judged(s))
            .collect();
        subjects.sort_unstable();
        subjects.dedup();
        engine.push(("subject".to_owned(), subjects.join(",")));
        suite(&mut xml, "wall-collision scenes", &engine, &scene_cases);
        suite(&mut xml, "summary", &version, &summary_cases);
        for (name, cases) in &measured_cases {
            suite(&mut xml, name, &version, cases);
        }
    }
    xml.push_str("</testsuites>\n");
    xml
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn text_and_attributes_are_escaped_and_control_characters_replaced() {
        assert_eq!(
            escape("a<b & \"c\" 'd'>"),
            "a&lt;b &amp; &quot;c&quot; &apos;d&apos;&gt;"
        );
        assert_eq!(escape("x\u{1}y\tz"), "x\u{FFFD}y\tz");
        assert_eq!(escape("ω·%"), "ω·%");
    }
}
