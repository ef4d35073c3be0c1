//! What decides `caster validate`'s exit status: the model checks, the
//! judged subject's scenes and medians, with `--judge-measured` each
//! measured subject's scenes, and with `--baseline` the regression gate
//! (`caster_registry::baseline`).

use std::io::Write;
use std::path::Path;

use caster_model::crosscheck::Check;
use caster_registry::ValidationReport;

use crate::{CliError, write_file};

/// This run against the baseline: printed, and written to
/// `<out>/baseline.md`.
pub(crate) fn gate(
    out_dir: &Path,
    threshold_pp: Option<f64>,
    verbose: bool,
    baseline: &caster_registry::Baseline,
    r: &ValidationReport,
    out: &mut dyn Write,
) -> Result<caster_registry::Comparison, CliError> {
    let thresholds = thresholds_of(threshold_pp);
    let comparison = caster_registry::baseline::compare(baseline, &r.scenes, thresholds);
    let shown = (!verbose).then_some(caster_registry::baseline::CHANGES_SHOWN);
    write!(out, "\n{}", comparison.to_text(shown))?;
    let path = out_dir.join("baseline.md");
    write_file(&path, &comparison.to_text(None))?;
    writeln!(out, "  every change: {}", path.display())?;
    Ok(comparison)
}

/// The gate's thresholds: `--baseline-threshold` (percentage points), or
/// the default.
pub(crate) fn thresholds_of(threshold_pp: Option<f64>) -> caster_registry::Thresholds {
    threshold_pp.map_or_else(caster_registry::Thresholds::default, |pp| {
        caster_registry::Thresholds {
            error_growth: pp / 100.0,
        }
    })
}

/// What decides the exit status.
pub(crate) struct Judged<'a> {
    pub(crate) checks: &'a [Check],
    pub(crate) report: Option<&'a ValidationReport>,
    pub(crate) comparison: Option<&'a caster_registry::Comparison>,
    /// `--judge-measured`: the measured subjects' targets decide too.
    pub(crate) measured_too: bool,
}

impl Judged<'_> {
    /// Why the run fails, one reason each; empty when it passes.
    fn failures(&self) -> Vec<String> {
        let mut why = Vec::new();
        let failed_checks = self.checks.iter().filter(|c| !c.passed).count();
        if failed_checks > 0 {
            why.push(format!(
                "{failed_checks} of {} model checks failed",
                self.checks.len()
            ));
        }
        if let Some(r) = self.report {
            why.extend(judged_failures(r));
            if self.measured_too {
                why.extend(
                    r.measured
                        .iter()
                        .filter(|m| m.summary.passed < m.summary.scenes)
                        .map(|m| {
                            format!(
                                "{} {}: {} of {} scenes outside their targets",
                                m.subject,
                                m.profile,
                                m.summary.scenes - m.summary.passed,
                                m.summary.scenes
                            )
                        }),
                );
            }
        }
        if let Some(c) = self.comparison {
            let regressions: Vec<_> = c.regressions().collect();
            if let Some(first) = regressions.first() {
                why.push(format!(
                    "{} scene runs regressed against the baseline {} (first: {})",
                    regressions.len(),
                    c.baseline.display(),
                    first.after.key
                ));
            }
        }
        why
    }
}

/// The judged subject's scenes and medians.
fn judged_failures(r: &ValidationReport) -> Vec<String> {
    let mut why = Vec::new();
    if r.summary.passed < r.summary.scenes {
        why.push(format!(
            "{} of {} scenes failed",
            r.summary.scenes - r.summary.passed,
            r.summary.scenes
        ));
    }
    if !r.summary.exact_impulse_median_ok {
        why.push(
            "the median impulse error of the plastic and harness scenes exceeds 0.1 %".to_owned(),
        );
    }
    if !r.summary.free_root_spatial_median_ok {
        why.push(
            "the median impulse error of the free-root plastic and harness scenes against the spatial model exceeds 0.1 %"
                .to_owned(),
        );
    }
    why
}

/// Exit 0 only if every model check and judged scene passed, the median
/// targets are met, and (when asked) every measured subject met its
/// targets and nothing regressed against the baseline.
pub(crate) fn verdict(judged: &Judged<'_>, out: &mut dyn Write) -> Result<(), CliError> {
    let why = judged.failures();
    if !why.is_empty() {
        return Err(CliError::failed(why.join("; ")));
    }
    let measured = |r: &ValidationReport| {
        r.measured
            .iter()
            .map(|m| {
                format!(
                    "{} {}: {} of {} within the targets",
                    m.subject, m.profile, m.summary.passed, m.summary.scenes
                )
            })
            .collect::<Vec<String>>()
            .join("; ")
    };
    let gated = judged.comparison.map_or(String::new(), |c| {
        format!(", and nothing regressed against {}", c.baseline.display())
    });
    match judged.report {
        // Only measured subjects ran, not judged by their targets: nothing
        // "passed"; say what was measured (the exit status is 0: a measured
        // subject's gaps are its own, docs/engines.md).
        Some(r) if r.summary.scenes == 0 && !judged.measured_too => writeln!(
            out,
            "The model checks passed; no judged subject ran, so no scene was judged (measured: {}){gated}.",
            measured(r)
        )?,
        Some(r) if judged.measured_too && !r.measured.is_empty() => writeln!(
            out,
            "All checks passed, the measured subjects judged by their own targets ({}){gated}.",
            measured(r)
        )?,
        _ => writeln!(out, "All checks passed{gated}.")?,
    }
    Ok(())
}
