//! Running a sweep (or one shard of it) on several threads, with a journal
//! that survives an interruption: every finished point is appended to
//! `progress.csv` in the output folder (flushed at least every
//! [`FLUSH_INTERVAL`]); a later run of the same sweep and shard reads it
//! and evaluates only the points not in it. Results never depend on the
//! number of threads or on what was resumed: a point's row depends only on
//! the sweep and the point's number.

use std::io::{BufRead as _, Seek as _, Write as _};
use std::path::Path;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::time::{Duration, Instant};

use caster_registry::{DrawnSubject, ForSubject, RestCache, Subject, with_subject};

use crate::error::SweepError;
use crate::eval::csv_header;
use crate::{Row, Shard, SweepPlan, evaluate};

/// The journal's file name inside the output folder.
pub const JOURNAL_FILE: &str = "progress.csv";
/// The longest a finished point waits in memory before it is on disk: what
/// a `kill -9` can lose (an interrupt by Ctrl-C or SIGTERM loses nothing).
pub const FLUSH_INTERVAL: Duration = Duration::from_millis(250);
/// How often the progress callback is called at least while points are slow.
const POLL: Duration = Duration::from_millis(100);

/// How to run.
#[derive(Debug)]
pub struct RunOptions<'a> {
    /// Which part of the sweep.
    pub shard: Shard,
    /// Worker threads (at least one).
    pub threads: usize,
    /// Where the journal (and later the outputs) go.
    pub out_dir: &'a Path,
    /// Discard an existing journal instead of resuming from it.
    pub fresh: bool,
    /// Set to stop taking new points (Ctrl-C); points being evaluated finish.
    pub cancel: &'a AtomicBool,
}

/// What a run did.
#[derive(Debug)]
pub struct SweepOutcome {
    /// The shard's rows done so far (resumed and new), sorted by point.
    pub rows: Vec<Row>,
    /// Points in the shard.
    pub shard_size: u64,
    /// Whether every point of the shard is done.
    pub complete: bool,
    /// Rows found in the journal.
    pub resumed: u64,
    /// Rows evaluated by this run.
    pub evaluated: u64,
    /// Engine points that found their robot at rest cached / had to bring one to rest.
    pub rest_hits: usize,
    /// See `rest_hits`.
    pub rest_misses: usize,
}

fn journal_header(plan: &SweepPlan, shard: Shard) -> String {
    format!(
        "# caster sweep journal: sweep={} fingerprint={} shard={shard}",
        plan.name,
        plan.fingerprint()
    )
}

/// Read the journal: its complete rows, and the byte length they end at (a
/// last line cut short by a kill is dropped).
fn read_journal(
    path: &Path,
    plan: &SweepPlan,
    shard: Shard,
) -> Result<(Vec<Row>, u64), SweepError> {
    let file = std::fs::File::open(path)
        .map_err(|e| SweepError::io(path, "cannot read the journal", &e))?;
    let mut reader = std::io::BufReader::new(file);
    let header = journal_header(plan, shard);
    let mut rows = Vec::new();
    let mut good_len: u64 = 0;
    let mut line = String::new();
    let mut n = 0usize;
    loop {
        line.clear();
        let read = reader
            .read_line(&mut line)
            .map_err(|e| SweepError::io(path, "cannot read the journal", &e))?;
        if read == 0 || !line.ends_with('\n') {
            break; // end, or a line cut short
        }
        n += 1;
        let text = line.trim_end_matches(['\n', '\r']);
        match n {
            1 if text != header => {
                return Err(SweepError::Input(format!(
                    "{}: the journal belongs to another sweep, shard or build (`{text}`, expected `{header}`): run with --fresh to discard it",
                    path.display()
                )));
            }
            2 if text != csv_header() => {
                return Err(SweepError::Input(format!(
                    "{}:2: expected the sweep CSV header",
                    path.display()
                )));
            }
            1 | 2 => {}
            _ => {
                let row = Row::from_csv_line(text).map_err(|e| {
                    SweepError::Input(format!(
                        "{}:{n}: {e} (run with --fresh to discard the journal)",
                        path.display()
                    ))
                })?;
                if !plan.in_shard(shard, row.point) {
                    return Err(SweepError::Input(format!(
                        "{}:{n}: point {} is not in shard {shard} of this sweep",
                        path.display(),
                        row.point
                    )));
                }
                if let Some(why) = plan.foreign_row(&row) {
                    return Err(SweepError::Input(format!(
                        "{}:{n}: {why} (run with --fresh to discard the journal)",
                        path.display()
                    )));
                }
                rows.push(row);
            }
        }
        good_len += read as u64;
    }
    if n < 2 {
        good_len = 0; // not even a header: start the file over
    }
    Ok((rows, good_len))
}

/// The journal, open for appending after its last complete row.
struct Journal {
    writer: std::io::BufWriter<std::fs::File>,
    path: std::path::PathBuf,
}

impl Journal {
    /// Open `path`, cut it to `good_len` bytes, and write the header if that is 0.
    fn open(
        path: &Path,
        good_len: u64,
        plan: &SweepPlan,
        shard: Shard,
    ) -> Result<Self, SweepError> {
        let err = |e: std::io::Error| SweepError::io(path, "cannot write the journal", &e);
        let mut file = std::fs::OpenOptions::new()
            .create(true)
            .write(true)
            .truncate(false)
            .open(path)
            .map_err(err)?;
        file.set_len(good_len).map_err(err)?;
        file.seek(std::io::SeekFrom::End(0)).map_err(err)?;
        let mut journal = Self {
            writer: std::io::BufWriter::new(file),
            path: path.to_owned(),
        };
        if good_len == 0 {
            let header = format!("{}\n{}", journal_header(plan, shard), csv_header());
            writeln!(journal.writer, "{header}").map_err(err)?;
        }
        journal.flush()?;
        Ok(journal)
    }

    fn error(&self, e: &std::io::Error) -> SweepError {
        SweepError::io(&self.path, "cannot write the journal", e)
    }

    fn append(&mut self, row: &Row) -> Result<(), SweepError> {
        writeln!(self.writer, "{}", row.to_csv_line()).map_err(|e| self.error(&e))
    }

    fn flush(&mut self) -> Result<(), SweepError> {
        self.writer.flush().map_err(|e| self.error(&e))
    }
}

/// The journal's rows of this shard, each point once, and which of the
/// shard's points they cover (by position in the shard).
fn resume(
    plan: &SweepPlan,
    opts: &RunOptions<'_>,
    path: &Path,
) -> Result<(Vec<Row>, Vec<bool>, u64), SweepError> {
    let shard = opts.shard;
    let group = plan.group_size();
    let (mut rows, good_len) = if !opts.fresh && path.exists() {
        read_journal(path, plan, shard)?
    } else {
        (Vec::new(), 0)
    };
    let index_in_shard =
        |point: u64| (point / group - (shard.number - 1)) / shard.count * group + point % group;
    // the shard size is bounded by MAX_POINTS: the casts are exact
    let mut done = vec![false; plan.shard_size(shard) as usize];
    rows.retain(|r| {
        let slot = &mut done[index_in_shard(r.point) as usize];
        let first = !*slot;
        *slot = true;
        first // a point journaled twice (two runs at once) counts once
    });
    Ok((rows, done, good_len))
}

/// A worker: take one group of points at a time (its points share a
/// robot at rest) and send each point not yet done, until the shard is
/// dealt out or the run is cancelled.
fn work<S: Subject>(
    plan: &SweepPlan,
    opts: &RunOptions<'_>,
    done: &[bool],
    cursor: &AtomicU64,
    cache: &RestCache<S>,
    tx: &std::sync::mpsc::Sender<Row>,
) {
    let (shard, group) = (opts.shard, plan.group_size());
    let groups = shard.groups(plan.groups());
    while !opts.cancel.load(Ordering::Relaxed) {
        let j = cursor.fetch_add(1, Ordering::Relaxed);
        if j >= groups {
            return;
        }
        let first = shard.group(j) * group;
        // The subject axis is outermost and changes settling, so a group's
        // points share a subject: this pass takes `S`'s groups only.
        if plan.point(first).subject != S::NAME {
            continue;
        }
        for (k, index) in (first..(first + group).min(plan.total)).enumerate() {
            if done[(j * group) as usize + k] {
                continue;
            }
            if opts.cancel.load(Ordering::Relaxed) {
                return;
            }
            if tx.send(evaluate(plan, &plan.point(index), cache)).is_err() {
                return;
            }
        }
    }
}

/// Rows as they arrive: journaled (flushed every [`FLUSH_INTERVAL`]) and
/// kept. The first write error cancels the run and is returned.
fn collect(
    rx: &std::sync::mpsc::Receiver<Row>,
    journal: &mut Journal,
    rows: &mut Vec<Row>,
    opts: &RunOptions<'_>,
    progress: &mut dyn FnMut(u64, u64, u64),
    (resumed, size): (u64, u64),
) -> (u64, Option<SweepError>) {
    let (mut evaluated, mut io_error) = (0u64, None);
    let mut last_flush = Instant::now();
    loop {
        match rx.recv_timeout(POLL) {
            Ok(row) => {
                if io_error.is_none()
                    && let Err(e) = journal.append(&row)
                {
                    io_error = Some(e);
                    opts.cancel.store(true, Ordering::Relaxed);
                }
                rows.push(row);
                evaluated += 1;
            }
            Err(std::sync::mpsc::RecvTimeoutError::Timeout) => {}
            Err(std::sync::mpsc::RecvTimeoutError::Disconnected) => break,
        }
        if last_flush.elapsed() >= FLUSH_INTERVAL {
            if let Err(e) = journal.flush() {
                io_error.get_or_insert(e);
                opts.cancel.store(true, Ordering::Relaxed);
            }
            last_flush = Instant::now();
        }
        progress(resumed + evaluated, size, evaluated);
    }
    (evaluated, io_error)
}

/// What the workers and the collector share, run on the sweep's subject
/// ([`SweepPlan::subject`], named through the registry).
struct Shared<'a, 'o, 'p> {
    plan: &'a SweepPlan,
    opts: &'a RunOptions<'o>,
    done: &'a [bool],
    journal: &'a mut Journal,
    rows: &'a mut Vec<Row>,
    progress: &'p mut dyn FnMut(u64, u64, u64),
    resumed_of: (u64, u64),
}

impl ForSubject for Shared<'_, '_, '_> {
    /// Points evaluated, the first write error, the rest cache's (hits, misses).
    type Out = (u64, Option<SweepError>, (usize, usize));
    fn run<S: DrawnSubject + 'static>(self) -> Self::Out {
        let Self {
            plan,
            opts,
            done,
            journal,
            rows,
            progress,
            resumed_of,
        } = self;
        // each thread works through one group at a time: one robot per thread
        let cache = RestCache::<S>::for_subject(2 * opts.threads.max(1) + 2);
        let cursor = AtomicU64::new(0);
        let (tx, rx) = std::sync::mpsc::channel::<Row>();
        std::thread::scope(|s| {
            for _ in 0..opts.threads.max(1) {
                let tx = tx.clone();
                let (cursor, cache) = (&cursor, &cache);
                s.spawn(move || work(plan, opts, done, cursor, cache, &tx));
            }
            drop(tx);
            let (evaluated, error) = collect(&rx, journal, rows, opts, progress, resumed_of);
            (evaluated, error, (cache.hits(), cache.misses()))
        })
    }
}

/// Run `plan`'s shard: resume from the journal, evaluate the rest on
/// `threads` threads, append each row to the journal. `progress(done, of,
/// evaluated_now)` is called as rows arrive (and every 100 ms).
///
/// # Errors
/// A journal that cannot be read, written or belongs to another sweep.
pub fn run_sweep(
    plan: &SweepPlan,
    opts: &RunOptions<'_>,
    progress: &mut dyn FnMut(u64, u64, u64),
) -> Result<SweepOutcome, SweepError> {
    let size = plan.shard_size(opts.shard);
    std::fs::create_dir_all(opts.out_dir)
        .map_err(|e| SweepError::io(opts.out_dir, "cannot create", &e))?;
    let path = opts.out_dir.join(JOURNAL_FILE);
    let (mut rows, done, good_len) = resume(plan, opts, &path)?;
    let resumed = rows.len() as u64;
    let mut journal = Journal::open(&path, good_len, plan, opts.shard)?;
    let (mut evaluated, mut io_error, mut hits) = (0, None, (0, 0));
    progress(resumed, size, 0);
    // One pass per subject of the subject axis (one, without it), in its
    // order: each pass evaluates that subject's groups of the shard.
    for subject in plan.subjects() {
        if resumed + evaluated >= size || io_error.is_some() || opts.cancel.load(Ordering::Relaxed)
        {
            break;
        }
        let shared = Shared {
            plan,
            opts,
            done: &done,
            journal: &mut journal,
            rows: &mut rows,
            progress,
            resumed_of: (resumed + evaluated, size),
        };
        let (n, error, (h, m)) = with_subject(subject, shared);
        evaluated += n;
        io_error = error;
        hits = (hits.0 + h, hits.1 + m);
    }
    journal.flush()?;
    if let Some(e) = io_error {
        return Err(e);
    }
    rows.sort_by_key(|r| r.point);
    Ok(SweepOutcome {
        complete: rows.len() as u64 == size,
        rows,
        shard_size: size,
        resumed,
        evaluated,
        rest_hits: hits.0,
        rest_misses: hits.1,
    })
}
