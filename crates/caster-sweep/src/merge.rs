//! Merging the output folders of a sweep's shards into the outputs one
//! run gives, after checking that they belong together.

use std::path::{Path, PathBuf};

use crate::eval::csv_header;
use crate::output::write_outputs;
use crate::{Row, Shard, SweepError, SweepPlan};

/// Read a `points.csv`.
///
/// # Errors
/// The file and line of the first problem.
pub fn read_points_csv(path: &Path) -> Result<Vec<Row>, SweepError> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| SweepError::Input(format!("{}: cannot read: {e}", path.display())))?;
    let mut lines = text.lines();
    if lines.next() != Some(csv_header().as_str()) {
        return Err(SweepError::Input(format!(
            "{}:1: expected the sweep CSV header `{}`",
            path.display(),
            csv_header()
        )));
    }
    lines
        .enumerate()
        .map(|(n, l)| {
            Row::from_csv_line(l)
                .map_err(|e| SweepError::Input(format!("{}:{}: {e}", path.display(), n + 2)))
        })
        .collect()
}

fn summary_field<'a>(
    v: &'a serde_json::Value,
    key: &str,
    path: &Path,
) -> Result<&'a str, SweepError> {
    v.get(key)
        .and_then(serde_json::Value::as_str)
        .ok_or_else(|| SweepError::Input(format!("{}: no string `{key}`", path.display())))
}

/// One finished shard's output folder, read and checked against its own
/// sweep file.
struct ShardOutput {
    plan: SweepPlan,
    fingerprint: String,
    shard: Shard,
    rows: Vec<Row>,
}

/// Read `dir`: its summary's sweep, fingerprint and shard, its sweep file,
/// and its rows (as many as the shard holds, each of the shard).
fn read_shard(dir: &Path) -> Result<ShardOutput, SweepError> {
    let summary_path = dir.join("summary.json");
    let text = std::fs::read_to_string(&summary_path).map_err(|e| {
        SweepError::Input(format!(
            "{}: cannot read ({e}): is this a finished shard's output folder?",
            summary_path.display()
        ))
    })?;
    let summary: serde_json::Value = serde_json::from_str(&text).map_err(|e| {
        SweepError::Input(format!(
            "{}: not a sweep summary: {e}",
            summary_path.display()
        ))
    })?;
    let name = summary_field(&summary, "sweep", &summary_path)?;
    let fp = summary_field(&summary, "fingerprint", &summary_path)?;
    let shard: Shard = summary_field(&summary, "shard", &summary_path)?
        .parse()
        .map_err(|e| SweepError::Input(format!("{}: `shard`: {e}", summary_path.display())))?;
    let plan = SweepPlan {
        name: name.to_owned(),
        ..SweepPlan::from_file(&dir.join("sweep.toml"))?
    };
    if plan.fingerprint() != fp {
        return Err(SweepError::Input(format!(
            "{}: fingerprint {fp} does not match its sweep.toml under this version of caster ({}): the shard was run from another file or another build",
            summary_path.display(),
            plan.fingerprint()
        )));
    }
    let rows = read_points_csv(&dir.join("points.csv"))?;
    let expected = plan.shard_size(shard);
    if rows.len() as u64 != expected {
        return Err(SweepError::Input(format!(
            "{}: shard {shard} has {} rows, expected {expected}",
            dir.display(),
            rows.len()
        )));
    }
    if let Some(r) = rows.iter().find(|r| !plan.in_shard(shard, r.point)) {
        return Err(SweepError::Input(format!(
            "{}: point {} does not belong to shard {shard}",
            dir.display(),
            r.point
        )));
    }
    if let Some(why) = rows.iter().find_map(|r| plan.foreign_row(r)) {
        return Err(SweepError::Input(format!(
            "{}: {why}",
            dir.join("points.csv").display()
        )));
    }
    Ok(ShardOutput {
        plan,
        fingerprint: fp.to_owned(),
        shard,
        rows,
    })
}

/// `this` belongs with the shards already `seen` (the first of which is `first`).
fn check_fits(
    dir: &Path,
    this: &ShardOutput,
    first: Option<&ShardOutput>,
    seen: &[Shard],
) -> Result<(), SweepError> {
    let shard = this.shard;
    if let Some(first) = first {
        if first.fingerprint != this.fingerprint {
            return Err(SweepError::Input(format!(
                "{}: a shard of another sweep (fingerprint {}, expected {})",
                dir.display(),
                this.fingerprint,
                first.fingerprint
            )));
        }
        if first.shard.count != shard.count {
            return Err(SweepError::Input(format!(
                "{}: shard {shard} of a split into {}, the others are of {}",
                dir.display(),
                shard.count,
                first.shard.count
            )));
        }
    }
    if seen.contains(&shard) {
        return Err(SweepError::Input(format!(
            "{}: shard {shard} given twice",
            dir.display()
        )));
    }
    Ok(())
}

/// Merge the output folders of a sweep's shards into `out`: checks that
/// they come from one sweep (same file and code: the fingerprint), that
/// every shard `1..N` is there exactly once and complete, then writes what a
/// single run writes. Returns the plan, the rows and the files written.
///
/// # Errors
/// What does not fit, naming the folder ([`SweepError::Input`]); an output
/// that cannot be written ([`SweepError::Io`]).
pub fn merge_outputs(
    out: &Path,
    shard_dirs: &[PathBuf],
) -> Result<(SweepPlan, Vec<Row>, Vec<PathBuf>), SweepError> {
    let mut first: Option<ShardOutput> = None;
    let mut seen: Vec<Shard> = Vec::new();
    let mut rows: Vec<Row> = Vec::new();
    for dir in shard_dirs {
        let mut this = read_shard(dir)?;
        check_fits(dir, &this, first.as_ref(), &seen)?;
        rows.append(&mut this.rows);
        seen.push(this.shard);
        if first.is_none() {
            first = Some(this);
        }
    }
    let Some(first) = first else {
        return Err(SweepError::Input("no shard folders given".to_owned()));
    };
    let count = first.shard.count;
    let missing: Vec<String> = (1..=count)
        .filter(|k| !seen.iter().any(|s| s.number == *k))
        .map(|k| format!("{k}/{count}"))
        .collect();
    if !missing.is_empty() {
        return Err(SweepError::Input(format!(
            "shards missing: {}",
            missing.join(", ")
        )));
    }
    rows.sort_by_key(|r| r.point);
    if let Some(w) = rows.windows(2).find(|w| w[0].point == w[1].point) {
        return Err(SweepError::Input(format!(
            "point {} appears twice",
            w[0].point
        )));
    }
    let files = write_outputs(out, &first.plan, Shard::WHOLE, &rows)?;
    Ok((first.plan, rows, files))
}
