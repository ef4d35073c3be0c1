//! How a configuration scores on a half of the scenes: scenes within the
//! targets first, then a smooth badness.

use caster_registry::{JudgedBy, SceneReport};

/// A scene's contribution to [`Score::badness`] at most: an error this
/// many times its tolerance counts as much as a scene that did not run.
pub const BADNESS_CAP: f64 = 20.0;
/// How much smaller a configuration's badness must be, relatively, to beat
/// another with as many scenes within the targets: a smaller change is the
/// noise of a solver's last iteration, not a better configuration, and
/// keeping it would fill the best file with settings that do nothing.
pub const BADNESS_MARGIN: f64 = 1e-3;
/// What one configuration gave on one half.
#[derive(Debug, Clone, PartialEq)]
pub struct Score {
    /// Scenes within the targets.
    pub passed: usize,
    /// Scenes run.
    pub scenes: usize,
    /// Median |impulse error from each scene's reference| over the scenes
    /// that have one and ran (`None`: none did).
    pub median_abs: Option<f64>,
    /// The mean over the scenes of each one's |impulse error from its
    /// reference| in units of its impulse tolerance, capped at
    /// [`BADNESS_CAP`] (a scene without a simulated impulse counts the
    /// cap; a scene judged by its residuals counts 0 when it passes, 1 when
    /// it fails): the tie-break between equal counts, smooth enough that
    /// a change that moves a failing scene towards its target counts.
    pub badness: f64,
}

impl Score {
    /// The score of some reports.
    #[must_use]
    pub fn of(reports: &[SceneReport]) -> Self {
        let error = |r: &SceneReport| {
            let (j, s) = r.reference.as_ref().zip(r.sim.as_ref())?;
            Some(j.impulse_rel_error(s.impulse_n_s))
        };
        let errors = reports
            .iter()
            .filter_map(|r| error(r).map(|e| (r.scene.as_str(), e)));
        let badness = reports
            .iter()
            .map(|r| match (r.judged_by, error(r)) {
                (JudgedBy::Residuals, _) => f64::from(u8::from(!r.passed)),
                (JudgedBy::Reference, Some(e)) => {
                    (e.abs() / r.tolerances.impulse_rel).min(BADNESS_CAP)
                }
                (JudgedBy::Reference, None) => BADNESS_CAP,
            })
            .sum::<f64>()
            / reports.len().max(1) as f64;
        Self {
            passed: reports.iter().filter(|r| r.passed).count(),
            scenes: reports.len(),
            median_abs: caster_registry::validation::stats(errors).map(|s| s.median_abs),
            badness,
        }
    }

    /// Whether this score is better than `other`: more scenes within the
    /// targets, or as many and a [`Score::badness`] smaller by more than
    /// [`BADNESS_MARGIN`].
    #[must_use]
    pub fn beats(&self, other: &Self) -> bool {
        if self.passed != other.passed {
            return self.passed > other.passed;
        }
        self.badness < other.badness * (1.0 - BADNESS_MARGIN)
    }
}
