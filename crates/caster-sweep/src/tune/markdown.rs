//! A search as Markdown (`docs/tuning/<subject>.md`): the halves, the
//! defaults and the best on each, every trial.

use super::{BADNESS_CAP, Score, Tuned};

/// The search as Markdown: the halves, defaults and best on each, every
/// trial.
#[must_use]
pub fn to_markdown(t: &Tuned, space_file: &str) -> String {
    let pct = |s: &Score| {
        s.median_abs
            .map_or_else(|| "—".to_owned(), |m| format!("{:.3} %", m * 100.0))
    };
    let mut md = format!(
        "<!-- Written by `caster tune --subject {s} --write`; do not edit by hand. -->\n\n\
         # Tuning `{s}`\n\n\
         Coordinate descent over `{space_file}` from the engine's defaults, with pairs of changes \
         where no single one helps, scored on the tuning half (scenes within the targets, then the \
         badness below), the held-out half never seen by the search ({n_t} and {n_h} scenes; the halves \
         deal the scene families, a scene's id without its bounce, alternately in name order).\n\n\
         | configuration | tuning half: within the targets | median error | held-out half: within the targets | median error |\n\
         |---|---|---|---|---|\n",
        s = t.subject,
        n_t = t.halves.0.len(),
        n_h = t.halves.1.len(),
    );
    for (label, (a, b)) in [("defaults", &t.defaults), ("best", &t.chosen)] {
        md += &format!(
            "| {label} | {} of {} | {} | {} of {} | {} |\n",
            a.passed,
            a.scenes,
            pct(a),
            b.passed,
            b.scenes,
            pct(b)
        );
    }
    md += &format!("\nThe best configuration: {}.\n\n", t.best.summary());
    md += &format!(
        "## Every trial\n\nEach trial changes the configuration kept so far; badness is the mean over the tuning half of each scene's |impulse error| in units of its tolerance, capped at {BADNESS_CAP} (the tie-break between equal counts).\n\n\
         | round | change | within the targets (tuning half) | median error | badness | kept |\n|---|---|---|---|---|---|\n"
    );
    for trial in &t.trials {
        md += &format!(
            "| {} | {} | {} of {} | {} | {:.3} | {} |\n",
            trial.round,
            trial.changes_text(),
            trial.score.passed,
            trial.score.scenes,
            pct(&trial.score),
            trial.score.badness,
            if trial.kept { "yes" } else { "" }
        );
    }
    md
}
