//! `caster tune`: the best configuration of a measured subject over its
//! engine's own documented settings (`settings/<subject>.space.toml`),
//! found by coordinate descent on a fixed half of the scenes and reported
//! on the other half too, so that the choice is not fitted to the scenes it
//! is scored on (`docs/engines.md`, "Defaults and best").
//!
//! The halves are `caster_registry::halves`': the scene families dealt
//! alternately in name order.

use std::collections::HashMap;

mod markdown;
mod score;

pub use markdown::to_markdown;
pub use score::{BADNESS_CAP, BADNESS_MARGIN, Score};

use caster_registry::halves::{Half, halves_of};
use caster_registry::profiles::{SearchRecord, Space};
use caster_registry::{
    EngineOptions, OptionValue, Profile, ProfileChoice, ProfileRecord, Scene, SceneReport,
    Selection, SubjectFilter, configure_with, run_subjects,
};

/// How many options' best single changes the search tries in pairs when no
/// single change helps: every option of a space this size (120 pairs for
/// 16), since an option that changes nothing alone may be the one another
/// needs (Bullet's anisotropic friction acts only on a compliant contact).
pub const PAIR_CANDIDATES: usize = 16;

/// Scenes with their ids, as `load_scenes` gives them.
pub type Scenes = Vec<(String, Scene)>;

/// The scenes split into (tuning half, held-out half), each in input order.
#[must_use]
pub fn split(scenes: &[(String, Scene)]) -> (Scenes, Scenes) {
    let ids: Vec<&str> = scenes.iter().map(|(id, _)| id.as_str()).collect();
    let halves = halves_of(&ids);
    let (tune, held): (Vec<_>, Vec<_>) = scenes
        .iter()
        .cloned()
        .zip(halves)
        .partition(|(_, h)| *h == Half::Tune);
    (
        tune.into_iter().map(|(s, _)| s).collect(),
        held.into_iter().map(|(s, _)| s).collect(),
    )
}

/// One configuration the search evaluated.
#[derive(Debug, Clone, PartialEq)]
pub struct Trial {
    /// Its round (0: the defaults).
    pub round: usize,
    /// The options changed from the configuration it was tried against,
    /// each with its value (`None`: back at its default); empty for the
    /// defaults, two for a pair.
    pub changes: Vec<(String, Option<OptionValue>)>,
    /// The whole configuration.
    pub options: EngineOptions,
    /// What it gave on the tuning half.
    pub score: Score,
    /// Whether it became the search's current configuration.
    pub kept: bool,
}

impl Trial {
    /// Its changes as `name = value`, joined by ` and ` (`defaults` for none).
    #[must_use]
    pub fn changes_text(&self) -> String {
        if self.changes.is_empty() {
            return "defaults".to_owned();
        }
        self.changes
            .iter()
            .map(|(k, v)| {
                format!(
                    "{k} = {}",
                    v.as_ref()
                        .map_or_else(|| "default".to_owned(), ToString::to_string)
                )
            })
            .collect::<Vec<_>>()
            .join(" and ")
    }
}

/// What the search found.
#[derive(Debug, Clone)]
pub struct Tuned {
    /// The subject.
    pub subject: String,
    /// Every configuration tried, in order.
    pub trials: Vec<Trial>,
    /// The best configuration.
    pub best: EngineOptions,
    /// The defaults on (tuning, held-out) halves.
    pub defaults: (Score, Score),
    /// The best on (tuning, held-out) halves.
    pub chosen: (Score, Score),
    /// The scene ids of each half.
    pub halves: (Vec<String>, Vec<String>),
}

impl Tuned {
    /// The search record a best file keeps.
    #[must_use]
    pub fn record(&self) -> SearchRecord {
        SearchRecord {
            evaluations: self.trials.len(),
            tune_scenes: self.chosen.0.scenes,
            tune_passed_defaults: self.defaults.0.passed,
            tune_passed: self.chosen.0.passed,
            held_out_scenes: self.chosen.1.scenes,
            held_out_passed_defaults: self.defaults.1.passed,
            held_out_passed: self.chosen.1.passed,
        }
    }
}

/// Run `scenes` on `subject` with `options` (a custom profile over the
/// engine's defaults).
///
/// # Errors
/// An option the subject's engine table refuses.
pub fn evaluate(
    scenes: &[(String, Scene)],
    subject: &'static str,
    options: &EngineOptions,
    threads: usize,
) -> Result<Vec<SceneReport>, String> {
    let record = ProfileRecord {
        profile: Profile::Custom,
        options: options.clone(),
    };
    let configured = scenes
        .iter()
        .map(|(id, s)| {
            configure_with(s, subject, record.clone())
                .map(|s| (id.clone(), s))
                .map_err(|e| e.to_string())
        })
        .collect::<Result<Vec<_>, String>>()?;
    let selection = Selection {
        subjects: SubjectFilter::Only(subject),
        profiles: ProfileChoice::Preconfigured,
    };
    Ok(run_subjects(&configured, threads, selection))
}

/// The search: from the engine's defaults, each option of `space` in turn
/// set to each of its values (and back to its default), the others kept,
/// keeping a change that scores better on the tuning half ([`Score::beats`]);
/// when a round keeps no single change, each option's best single change
/// of the round (least badness), for the [`PAIR_CANDIDATES`] best options,
/// is tried with each other's, since some settings help only together. At most
/// `space.rounds` rounds, fewer when one changes nothing. `progress` hears
/// of every trial.
///
/// # Errors
/// An option value the subject refuses.
pub fn tune(
    scenes: &[(String, Scene)],
    subject: &'static str,
    space: &Space,
    threads: usize,
    progress: &mut dyn FnMut(&Trial),
) -> Result<Tuned, String> {
    let (tune_half, held_out) = split(scenes);
    let mut search = Search {
        scenes: &tune_half,
        subject,
        threads,
        seen: HashMap::new(),
        trials: Vec::new(),
        current: EngineOptions::none(),
        best: None,
        progress,
    };
    search.try_changes(0, &[])?;
    for round in 1..=space.rounds {
        let pass = search.single_pass(round, space)?;
        if !pass.kept_any && !search.pair_pass(round, &pass.tried)? {
            break;
        }
    }
    let held = |o: &EngineOptions| -> Result<Score, String> {
        Ok(Score::of(&evaluate(&held_out, subject, o, threads)?))
    };
    let defaults_tune = search.trials[0].score.clone();
    let chosen_tune = search.best.clone().unwrap_or_else(|| defaults_tune.clone());
    let best = search.current.clone();
    Ok(Tuned {
        subject: subject.to_owned(),
        trials: search.trials,
        defaults: (defaults_tune, held(&EngineOptions::none())?),
        chosen: (chosen_tune, held(&best)?),
        best,
        halves: (
            tune_half.into_iter().map(|(id, _)| id).collect(),
            held_out.into_iter().map(|(id, _)| id).collect(),
        ),
    })
}

/// One option of the space set to one value (`None`: its default): the
/// engine options it sets, each with its value and its default.
#[derive(Debug, Clone)]
struct Change {
    label: String,
    value: Option<OptionValue>,
    parts: Vec<(String, Option<OptionValue>, Option<OptionValue>)>,
}

/// The search's state: the current configuration and its score, every
/// configuration scored so far.
struct Search<'a> {
    scenes: &'a [(String, Scene)],
    subject: &'static str,
    threads: usize,
    seen: HashMap<String, Score>,
    trials: Vec<Trial>,
    current: EngineOptions,
    best: Option<Score>,
    progress: &'a mut dyn FnMut(&Trial),
}

impl Search<'_> {
    /// Score the current configuration with `changes` applied, keep it if
    /// it beats the current one, and say so. `None` when the changes
    /// change nothing.
    fn try_changes(&mut self, round: usize, changes: &[Change]) -> Result<Option<Score>, String> {
        let candidate = changes
            .iter()
            .flat_map(|c| c.parts.iter())
            .fold(self.current.clone(), |o, (k, v, d)| {
                with_value(&o, k, v.as_ref(), d.as_ref())
            });
        if !changes.is_empty() && candidate == self.current {
            return Ok(None);
        }
        let key = serde_json::to_string(&candidate).unwrap_or_default();
        let score = match self.seen.get(&key) {
            Some(s) => s.clone(),
            None => {
                let s = Score::of(&evaluate(
                    self.scenes,
                    self.subject,
                    &candidate,
                    self.threads,
                )?);
                self.seen.insert(key, s.clone());
                s
            }
        };
        // A change back to an option's default is kept unless it loses
        // (fewer settings for the same result); any other must win.
        let back = !changes.is_empty() && changes.iter().all(|c| c.value.is_none());
        let kept = self.best.as_ref().is_none_or(|b| {
            if back {
                !b.beats(&score)
            } else {
                score.beats(b)
            }
        });
        if kept {
            self.current = candidate.clone();
            self.best = Some(score.clone());
        }
        let trial = Trial {
            round,
            changes: changes
                .iter()
                .map(|c| (c.label.clone(), c.value.clone()))
                .collect(),
            options: candidate,
            score: score.clone(),
            kept,
        };
        (self.progress)(&trial);
        self.trials.push(trial);
        Ok(Some(score))
    }

    /// Every option at every value in turn, each kept if it beats the
    /// configuration of the moment.
    fn single_pass(&mut self, round: usize, space: &Space) -> Result<Pass, String> {
        let mut pass = Pass {
            kept_any: false,
            tried: Vec::new(),
        };
        for option in &space.options {
            let values = std::iter::once(None).chain(option.values.iter().cloned().map(Some));
            for value in values {
                let change = Change {
                    label: option.name.clone(),
                    value: value.clone(),
                    parts: option.parts(value.as_ref()),
                };
                let before = self.current.clone();
                if let Some(score) = self.try_changes(round, std::slice::from_ref(&change))? {
                    if self.current == before {
                        pass.tried.push((change, score));
                    } else {
                        pass.kept_any = true;
                    }
                }
            }
        }
        // Most promising first by badness alone: a change that moves
        // failing scenes towards their targets may pass them together with
        // another, even if alone it passes fewer.
        pass.tried
            .sort_by(|a, b| a.1.badness.total_cmp(&b.1.badness));
        Ok(pass)
    }

    /// After a round that kept no single change: the best
    /// [`PAIR_CANDIDATES`] single changes of different options, two at a
    /// time. Whether a pair was kept (then the search goes on).
    fn pair_pass(&mut self, round: usize, singles: &[(Change, Score)]) -> Result<bool, String> {
        let mut picked: Vec<&Change> = Vec::new();
        for (c, _) in singles {
            if picked.len() == PAIR_CANDIDATES {
                break;
            }
            if picked.iter().all(|p| p.label != c.label) {
                picked.push(c);
            }
        }
        let before = self.current.clone();
        for i in 0..picked.len() {
            for j in i + 1..picked.len() {
                self.try_changes(round, &[picked[i].clone(), picked[j].clone()])?;
            }
        }
        Ok(self.current != before)
    }
}

/// What a pass of single changes did: whether it kept one, and the ones
/// it tried and did not keep, smallest badness first.
struct Pass {
    kept_any: bool,
    tried: Vec<(Change, Score)>,
}

/// `options` with `name` set to `value`, or left out (at the engine's
/// default) for `None` or a value equal to the default.
fn with_value(
    options: &EngineOptions,
    name: &str,
    value: Option<&OptionValue>,
    default: Option<&OptionValue>,
) -> EngineOptions {
    let mut out = options.clone();
    out.0.remove(name);
    match value {
        Some(v) if !default.is_some_and(|d| d.same_as(v)) => out.with(name, v.clone()),
        _ => out,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn more_passes_beat_a_smaller_badness_and_ties_go_to_the_smaller_badness() {
        let s = |passed, m| Score {
            passed,
            scenes: 10,
            median_abs: None,
            badness: m,
        };
        assert!(s(5, 0.1).beats(&s(4, 0.001)));
        assert!(s(5, 0.01).beats(&s(5, 0.02)));
        assert!(!s(5, 0.02).beats(&s(5, 0.02)));
        // Within the margin: not better.
        assert!(!s(5, 0.02 * (1.0 - 0.5 * BADNESS_MARGIN)).beats(&s(5, 0.02)));
    }

    #[test]
    fn a_value_equal_to_the_default_is_left_out() {
        let none = EngineOptions::none();
        let d = OptionValue::Float(0.2);
        assert!(
            with_value(&none, "x", Some(&OptionValue::Int(0)), None)
                .get("x")
                .is_some()
        );
        assert!(with_value(&none, "x", Some(&OptionValue::Float(0.2)), Some(&d)).is_empty());
        let set = none.with("x", OptionValue::Float(1.0));
        assert!(with_value(&set, "x", None, Some(&d)).is_empty());
    }
}
