//! This run against a baseline: which scene runs moved, and how.

use std::collections::BTreeMap;
use std::path::PathBuf;

use caster_harness::report::SceneReport;

use super::{Baseline, Run, RunKey, Thresholds};

/// How a scene run moved between the baseline and this run.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Move {
    /// Passed in the baseline, fails now.
    NowFails,
    /// Had an error from its reference, has none now (no impact).
    ErrorLost,
    /// Its `|error|` grew beyond the threshold.
    ErrorGrew,
    /// Failed in the baseline, passes now.
    NowPasses,
    /// Its `|error|` shrank beyond the threshold.
    ErrorShrank,
    /// No error on either side (no reference to judge it by), but its
    /// measured impulse moved by more than the threshold, relative to
    /// itself: listed, never a regression.
    ImpulseMoved,
}

impl Move {
    /// Whether the gate fails on it.
    #[must_use]
    pub fn is_regression(self) -> bool {
        matches!(self, Self::NowFails | Self::ErrorLost | Self::ErrorGrew)
    }

    /// Whether it is better (the verdict or the error).
    #[must_use]
    pub fn is_improvement(self) -> bool {
        matches!(self, Self::NowPasses | Self::ErrorShrank)
    }
}

/// One scene run that moved.
#[derive(Debug, Clone, PartialEq)]
pub struct Change {
    /// How.
    pub moved: Move,
    /// The run in the baseline.
    pub before: Run,
    /// The run now.
    pub after: Run,
}

impl Change {
    /// One line: the run, both verdicts and both errors.
    #[must_use]
    pub fn line(&self) -> String {
        let verdict = |r: &Run| if r.passed { "passed" } else { "FAILED" };
        let error = |r: &Run| {
            r.error
                .map_or_else(|| "no error".to_owned(), |e| format!("{:+.4} %", e * 100.0))
        };
        let mut line = format!(
            "{}: {} → {}, error {} → {}",
            self.after.key,
            verdict(&self.before),
            verdict(&self.after),
            error(&self.before),
            error(&self.after)
        );
        if let (Move::ImpulseMoved, Some(b), Some(a)) =
            (self.moved, self.before.impulse_n_s, self.after.impulse_n_s)
        {
            line += &format!(
                ", impulse {b:.6} → {a:.6} N·s ({:+.4} %)",
                100.0 * (a - b) / b
            );
        }
        if let (Move::NowFails, Some(f)) = (self.moved, &self.after.first_failure) {
            line += &format!(" ({f})");
        }
        line
    }
}

/// This run against the baseline.
#[derive(Debug, Clone)]
pub struct Comparison {
    /// The baseline file.
    pub baseline: PathBuf,
    /// Scene runs found in both.
    pub compared: usize,
    /// Every run that moved, regressions first, then by key.
    pub changes: Vec<Change>,
    /// Runs of the subjects and profiles this run ran that only the
    /// baseline has (a scene removed, or renamed).
    pub only_in_baseline: Vec<RunKey>,
    /// Runs only this run has (a new scene, subject or profile).
    pub only_now: Vec<RunKey>,
    /// `(subject, baseline version, this run's version)` where they differ.
    pub versions: Vec<(String, String, String)>,
}

/// How many regressions and improvements each the terminal lists (all
/// of them are in `<out>/baseline.md`, and on the terminal with
/// `--verbose`).
pub const CHANGES_SHOWN: usize = 10;

impl Comparison {
    /// The regressions.
    pub fn regressions(&self) -> impl Iterator<Item = &Change> {
        self.changes.iter().filter(|c| c.moved.is_regression())
    }

    /// What a person reads: the versions compared, the regressions and
    /// improvements (at most `shown` of each; `None`, every one) and the
    /// runs only one side has.
    #[must_use]
    pub fn to_text(&self, shown: Option<usize>) -> String {
        let shown = shown.unwrap_or(usize::MAX);
        let mut t = format!(
            "Against the baseline {}: {} scene runs compared",
            self.baseline.display(),
            self.compared
        );
        for (subject, before, after) in &self.versions {
            t += &format!("; {subject} {before} → {after}");
        }
        t += "\n";
        let regressions: Vec<&Change> = self.regressions().collect();
        let improvements: Vec<&Change> = self
            .changes
            .iter()
            .filter(|c| c.moved.is_improvement())
            .collect();
        let unjudged: Vec<&Change> = self
            .changes
            .iter()
            .filter(|c| c.moved == Move::ImpulseMoved)
            .collect();
        if regressions.is_empty() {
            t += "  no regression\n";
        } else {
            t += &listed("regressed", &regressions, shown);
        }
        if !improvements.is_empty() {
            t += &listed("improved", &improvements, shown);
        }
        if !unjudged.is_empty() {
            t += &listed("moved with no reference to judge them by", &unjudged, shown);
        }
        for (what, keys) in [
            ("only in the baseline", &self.only_in_baseline),
            ("new in this run", &self.only_now),
        ] {
            if !keys.is_empty() {
                t += &format!("  {} {what} (not compared)", keys.len());
                t += &format!(": {}\n", keys[0]);
            }
        }
        t
    }
}

/// `  N <what>:` and the first `shown` lines, then how many more.
fn listed(what: &str, changes: &[&Change], shown: usize) -> String {
    let mut t = format!("  {} {what}:\n", changes.len());
    for c in changes.iter().take(shown) {
        t += &format!("    {}\n", c.line());
    }
    if changes.len() > shown {
        t += &format!("    and {} more\n", changes.len() - shown);
    }
    t
}

/// How one run moved, if it did.
fn moved(before: &Run, after: &Run, thresholds: Thresholds) -> Option<Move> {
    match (before.passed, after.passed) {
        (true, false) => return Some(Move::NowFails),
        (false, true) => return Some(Move::NowPasses),
        _ => {}
    }
    match (before.error, after.error) {
        (Some(_), None) => Some(Move::ErrorLost),
        (Some(b), Some(a)) if a.abs() - b.abs() > thresholds.error_growth => Some(Move::ErrorGrew),
        (Some(b), Some(a)) if b.abs() - a.abs() > thresholds.error_growth => {
            Some(Move::ErrorShrank)
        }
        (None, None) => match (before.impulse_n_s, after.impulse_n_s) {
            (Some(b), Some(a)) if (a - b).abs() > thresholds.error_growth * b.abs() => {
                Some(Move::ImpulseMoved)
            }
            _ => None,
        },
        _ => None,
    }
}

/// This run's reports against the baseline: only the subjects and
/// profiles this run ran are looked for in it.
#[must_use]
pub fn compare(baseline: &Baseline, now: &[SceneReport], thresholds: Thresholds) -> Comparison {
    let now: BTreeMap<RunKey, Run> = now
        .iter()
        .map(|r| {
            let run = Run::of(r);
            (run.key.clone(), run)
        })
        .collect();
    compare_runs(baseline, &now, thresholds)
}

/// [`compare`] of runs already read (another saved report's: a release
/// against the one before it).
#[must_use]
pub fn compare_runs(
    baseline: &Baseline,
    now: &BTreeMap<RunKey, Run>,
    thresholds: Thresholds,
) -> Comparison {
    let ran = |k: &RunKey| {
        now.keys()
            .any(|n| n.subject == k.subject && n.profile == k.profile)
    };
    let mut changes = Vec::new();
    let mut versions = BTreeMap::new();
    let mut compared = 0;
    for (key, after) in now {
        let Some(before) = baseline.runs.get(key) else {
            continue;
        };
        compared += 1;
        if let (Some(b), Some(a)) = (&before.version, &after.version)
            && b != a
        {
            versions.insert(key.subject.clone(), (b.clone(), a.clone()));
        }
        if let Some(m) = moved(before, after, thresholds) {
            changes.push(Change {
                moved: m,
                before: before.clone(),
                after: after.clone(),
            });
        }
    }
    changes.sort_by(|a, b| (a.moved, &a.after.key).cmp(&(b.moved, &b.after.key)));
    Comparison {
        baseline: baseline.path.clone(),
        compared,
        changes,
        only_in_baseline: baseline
            .runs
            .keys()
            .filter(|k| ran(k) && !now.contains_key(*k))
            .cloned()
            .collect(),
        only_now: now
            .keys()
            .filter(|k| !baseline.runs.contains_key(*k))
            .cloned()
            .collect(),
        versions: versions.into_iter().map(|(s, (b, a))| (s, b, a)).collect(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::baseline::{ERROR_GROWTH, RunKey};

    fn run(scene: &str, passed: bool, error: Option<f64>) -> Run {
        Run {
            key: RunKey {
                scene: scene.to_owned(),
                subject: "bullet".to_owned(),
                profile: "best".to_owned(),
            },
            passed,
            error,
            impulse_n_s: error.map(|e| 10.0 * (1.0 + e)),
            version: None,
            first_failure: None,
        }
    }

    /// A verdict that flips is the move, whatever the error did; an error
    /// that grows by less than the threshold is no move.
    #[test]
    fn moves_are_verdicts_first_then_errors_beyond_the_threshold() {
        let t = Thresholds::default();
        let m = |b: Run, a: Run| moved(&b, &a, t);
        assert_eq!(
            m(run("a", true, Some(0.01)), run("a", false, Some(0.0))),
            Some(Move::NowFails)
        );
        assert_eq!(
            m(run("a", false, Some(0.0)), run("a", true, Some(0.01))),
            Some(Move::NowPasses)
        );
        assert_eq!(
            m(run("a", true, Some(-0.001)), run("a", true, Some(0.0012))),
            Some(Move::ErrorGrew)
        );
        assert_eq!(
            m(
                run("a", true, Some(0.001)),
                run("a", true, Some(-0.001 - 0.5 * ERROR_GROWTH))
            ),
            None
        );
        assert_eq!(
            m(run("a", false, Some(0.2)), run("a", false, Some(0.1))),
            Some(Move::ErrorShrank)
        );
        assert_eq!(
            m(run("a", false, Some(0.2)), run("a", false, None)),
            Some(Move::ErrorLost)
        );
        assert!(Move::ErrorLost.is_regression() && !Move::ErrorShrank.is_regression());
    }

    /// Without a reference on either side, an impulse that moves beyond
    /// the threshold (relative to itself) is listed as moved, never as a
    /// regression; one that moves less is no move.
    #[test]
    fn an_impulse_without_a_reference_that_moves_is_listed_not_judged() {
        let t = Thresholds::default();
        let with = |j: f64| Run {
            impulse_n_s: Some(j),
            ..run("c", false, None)
        };
        assert_eq!(
            moved(&with(10.0), &with(11.09), t),
            Some(Move::ImpulseMoved)
        );
        assert_eq!(
            moved(&with(10.0), &with(10.0 * (1.0 + 0.5 * ERROR_GROWTH)), t),
            None
        );
        assert!(!Move::ImpulseMoved.is_regression() && !Move::ImpulseMoved.is_improvement());
        let change = Change {
            moved: Move::ImpulseMoved,
            before: with(10.0),
            after: with(11.09),
        };
        assert!(
            change
                .line()
                .ends_with("impulse 10.000000 → 11.090000 N·s (+10.9000 %)"),
            "{}",
            change.line()
        );
    }

    /// A long list is cut at `shown` and says how many more.
    #[test]
    fn a_long_list_is_cut_and_counted() {
        let change = Change {
            moved: Move::NowFails,
            before: run("a", true, None),
            after: run("a", false, None),
        };
        let many = vec![&change; CHANGES_SHOWN + 2];
        let text = listed("regressed", &many, CHANGES_SHOWN);
        assert_eq!(text.lines().count(), 1 + CHANGES_SHOWN + 1, "{text}");
        assert!(text.ends_with("    and 2 more\n"), "{text}");
        assert_eq!(
            listed("regressed", &many, usize::MAX).lines().count(),
            1 + many.len()
        );
    }
}
