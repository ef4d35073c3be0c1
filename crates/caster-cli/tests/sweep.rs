//! `caster sweep` as a user drives it: a real Ctrl-C stops it with exit 130
//! and the finished points kept, the same command resumes it to the result
//! of an uninterrupted run; shards merged with `caster sweep merge` write the
//! same files as one run; `caster sweep scene` prints a scene `caster run`
//! accepts; bad input exits 2 naming the file; off a terminal it prints no
//! progress.
#![expect(clippy::unwrap_used)] // tests unwrap: a panic is the failure report

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Engine points, 24 × 24 configurations × 4 incidences = 2 304 points in
/// 576 groups: 0.5 s with robots placed at rest (measured; 200 points took
/// 78 ms, measured), long enough to be interrupted after the journal's
/// first flush (at most 250 ms in).
const SLOW: &str = "description = \"interrupt me\"\ncompare = \"engine\"\n[sample]\nkind = \"grid\"\n[axes]\nphi1_deg = { from = 0, to = 345, steps = 24 }\nphi2_deg = { from = 0, to = 345, steps = 24 }\nincidence_deg = { values = [0, 15, 30, 45] }\n[wall]\nrestitution_mode = \"harness\"\n[engine]\ndt_s = 0.00025\nstabilization_iterations = 16\nwheel_friction = 1000.0\n";

/// A sweep's analytic error is evaluated at the nominal state, the scene's
/// at the state Rapier measures just before contact (steering angles and
/// twist after settling and the approach): they agree to the engine's
/// drift, well below a part in a thousand of an error of ~30 %; measured 0
/// at the point this test picks.
const NOMINAL_VS_MEASURED_STATE_ABS: f64 = 1e-3;

const ANALYTIC: &str = "description = \"small\"\ncompare = \"analytic\"\n[sample]\nkind = \"grid\"\n[axes]\nphi1_deg = { from = 0, to = 330, steps = 12 }\nphi2_deg = { from = 0, to = 330, steps = 12 }\nphi3_deg = { values = [0, 120, 240] }\nincidence_deg = { values = [0, 45] }\n";

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("caster-sweep-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn caster(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_caster"))
        .args(args)
        .output()
        .expect("run caster")
}

fn write_sweep(dir: &Path, name: &str, text: &str) -> String {
    let p = dir.join(format!("{name}.toml"));
    std::fs::write(&p, text).unwrap();
    p.display().to_string()
}

fn same_outputs(a: &Path, b: &Path) {
    let mut names = vec![
        PathBuf::from("points.csv"),
        PathBuf::from("summary.json"),
        PathBuf::from("sweep.toml"),
    ];
    for e in std::fs::read_dir(a.join("heatmaps")).unwrap() {
        names.push(Path::new("heatmaps").join(e.unwrap().file_name()));
    }
    assert!(names.len() > 3, "no heat maps in {}", a.display());
    for n in names {
        let (x, y) = (
            std::fs::read(a.join(&n)).unwrap(),
            std::fs::read(b.join(&n)).unwrap(),
        );
        assert!(
            x == y,
            "{} differs between {} and {}",
            n.display(),
            a.display(),
            b.display()
        );
    }
}

/// The slow sweep of [`SLOW`] in its own folder, and its command line.
struct SlowSweep {
    dir: PathBuf,
    sweep: String,
    out: PathBuf,
}

impl SlowSweep {
    fn new(name: &str) -> Self {
        let dir = tmp(name);
        let sweep = write_sweep(&dir, "slow", SLOW);
        let out = dir.join("out");
        Self { dir, sweep, out }
    }

    fn args(&self) -> Vec<String> {
        [
            "sweep",
            &self.sweep,
            "--out",
            &self.out.display().to_string(),
            "--threads",
            "2",
            "--no-rrd",
        ]
        .map(str::to_owned)
        .to_vec()
    }

    fn journal(&self) -> PathBuf {
        self.out.join("progress.csv")
    }

    /// Start it in the background and wait for `rows` finished points.
    fn start_and_wait(&self, rows: usize) -> std::process::Child {
        let child = Command::new(env!("CARGO_BIN_EXE_caster"))
            .args(self.args())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let start = Instant::now();
        while std::fs::read_to_string(self.journal()).map_or(0, |t| t.lines().count()) < 2 + rows {
            assert!(
                start.elapsed() < Duration::from_secs(60),
                "no points journaled"
            );
            std::thread::sleep(Duration::from_millis(5));
        }
        child
    }

    /// The same command again resumes `kept` points, prints no progress off
    /// a terminal, and writes what an uninterrupted run writes (into
    /// `dir/fresh`), byte for byte.
    fn resumes_to_the_uninterrupted_result(&self, kept: usize) {
        let args = self.args();
        let o = caster(&args.iter().map(String::as_str).collect::<Vec<_>>());
        let (stdout, stderr) = (
            String::from_utf8_lossy(&o.stdout),
            String::from_utf8_lossy(&o.stderr),
        );
        assert_eq!(o.status.code(), Some(0), "{stderr}");
        assert!(stdout.contains(&format!("{kept} resumed")), "{stdout}");
        assert!(stderr.is_empty(), "no progress off a terminal: {stderr}");
        let fresh = self.dir.join("fresh").display().to_string();
        let o = caster(&[
            "sweep",
            &self.sweep,
            "--out",
            &fresh,
            "--threads",
            "2",
            "--no-rrd",
        ]);
        assert_eq!(o.status.code(), Some(0));
        same_outputs(&self.out, Path::new(&fresh));
    }
}

#[test]
fn ctrl_c_keeps_finished_points_and_the_same_command_resumes() {
    let slow = SlowSweep::new("interrupt");
    let child = slow.start_and_wait(4);
    let kill = Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(kill.success());
    let o = child.wait_with_output().unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(130), "{stderr}");
    assert!(
        stderr.contains("interrupted") && stderr.contains("resume"),
        "{stderr}"
    );
    let kept = std::fs::read_to_string(slow.journal())
        .unwrap()
        .lines()
        .count()
        - 2;
    assert!((4..2304).contains(&kept), "{kept} points kept");
    slow.resumes_to_the_uninterrupted_result(kept);
}

/// A hard kill (SIGKILL: no handler runs, the buffer is lost) at any
/// moment, and a row cut in half as a kill during a write leaves it: the
/// same command resumes to the uninterrupted result, the half row dropped.
#[test]
fn a_hard_kill_mid_write_resumes_to_the_uninterrupted_result() {
    let slow = SlowSweep::new("sigkill");
    let mut child = slow.start_and_wait(4);
    child.kill().unwrap(); // SIGKILL on Unix
    let status = child.wait().unwrap();
    assert_eq!(
        std::os::unix::process::ExitStatusExt::signal(&status),
        Some(9)
    );
    // the last complete row again, cut in half with no line end
    let text = std::fs::read_to_string(slow.journal()).unwrap();
    let complete = &text[..=text.rfind('\n').unwrap()];
    let last = complete.trim_end().lines().last().unwrap();
    std::fs::write(
        slow.journal(),
        format!("{complete}{}", &last[..last.len() / 2]),
    )
    .unwrap();
    slow.resumes_to_the_uninterrupted_result(complete.lines().count() - 2);
}

/// A full disk, as the file-size limit makes one (`ulimit -f`, SIGXFSZ
/// ignored: a write past it fails with EFBIG after a short write, as
/// ENOSPC does): the sweep fails with exit 3 naming the journal, the
/// journal ends in a row cut short, and a run with room resumes to the
/// uninterrupted result without reading that row as data.
#[test]
fn a_write_error_mid_journal_fails_cleanly_and_resumes() {
    let slow = SlowSweep::new("diskfull");
    // 8 blocks of 512 bytes: the headers and a few rows
    let o = Command::new("sh")
        .args([
            "-c",
            "trap '' XFSZ; ulimit -f 8; exec \"$0\" \"$@\"",
            env!("CARGO_BIN_EXE_caster"),
        ])
        .args(slow.args())
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(3), "{stderr}");
    assert!(
        stderr.contains("progress.csv") && stderr.contains("cannot write the journal"),
        "{stderr}"
    );
    let journal = std::fs::read_to_string(slow.journal()).unwrap();
    assert_eq!(journal.len(), 8 * 512, "the journal fills the limit");
    assert!(!journal.ends_with('\n'), "the last row is cut short");
    let kept = journal.lines().count() - 3;
    assert!(kept >= 1, "{journal}");
    slow.resumes_to_the_uninterrupted_result(kept);
}

#[test]
fn merged_shards_write_what_one_run_writes_and_a_point_reruns_as_a_scene() {
    let dir = tmp("shards");
    let sweep = write_sweep(&dir, "small", ANALYTIC);
    let whole = dir.join("whole").display().to_string();
    let o = caster(&["sweep", &sweep, "--out", &whole]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(Path::new(&whole).join("sweep.rrd").is_file());
    let mut shard_dirs = Vec::new();
    for k in 1..=3 {
        let d = dir.join(format!("s{k}")).display().to_string();
        let o = caster(&[
            "sweep",
            &sweep,
            "--shard",
            &format!("{k}/3"),
            "--out",
            &d,
            "--no-rrd",
        ]);
        assert_eq!(
            o.status.code(),
            Some(0),
            "{}",
            String::from_utf8_lossy(&o.stderr)
        );
        shard_dirs.push(d);
    }
    let merged = dir.join("merged").display().to_string();
    let mut args = vec!["sweep", "merge", "--out", merged.as_str()];
    args.extend(shard_dirs.iter().rev().map(String::as_str));
    let o = caster(&args);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    same_outputs(Path::new(&whole), Path::new(&merged));
    let o = caster(&[
        "sweep",
        "merge",
        "--out",
        &merged,
        &shard_dirs[0],
        &shard_dirs[1],
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("3/3"));
    // A complete set of shards with an output folder that cannot be made is
    // an I/O failure (3), not bad input (2): here a file stands in its way.
    let blocker = dir.join("a-file");
    std::fs::write(&blocker, "").unwrap();
    let unwritable = blocker.join("merged").display().to_string();
    let mut args = vec!["sweep", "merge", "--out", unwritable.as_str()];
    args.extend(shard_dirs.iter().map(String::as_str));
    let o = caster(&args);
    assert_eq!(
        o.status.code(),
        Some(3),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    assert!(String::from_utf8_lossy(&o.stderr).contains("cannot create"));

    // the worst point of the summary re-runs as a scene
    let summary: serde_json::Value =
        serde_json::from_slice(&std::fs::read(Path::new(&whole).join("summary.json")).unwrap())
            .unwrap();
    let worst = &summary["metrics"][0]["worst"][0];
    let point = worst["point"].as_u64().unwrap();
    let o = caster(&["sweep", "scene", &sweep, "--point", &point.to_string()]);
    assert_eq!(o.status.code(), Some(0));
    let scene_text = String::from_utf8(o.stdout).unwrap();
    assert_eq!(scene_text, worst["scene_toml"].as_str().unwrap());
    let scene_file = dir.join("worst.toml");
    std::fs::write(&scene_file, &scene_text).unwrap();
    let report_file = dir.join("worst.json");
    let o = caster(&[
        "run",
        &scene_file.display().to_string(),
        "--json",
        &report_file.display().to_string(),
    ]);
    assert_eq!(
        o.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&o.stderr)
    );
    let report: serde_json::Value =
        serde_json::from_slice(&std::fs::read(&report_file).unwrap()).unwrap();
    // the scene's incomplete-model error is the sweep's, up to the engine's
    // pre-impact state (the scene evaluates the model at the measured state)
    let sweep_err = worst["value"].as_f64().unwrap();
    let scene_err = report["incomplete_rel_error"].as_f64().unwrap();
    assert!(
        (sweep_err - scene_err).abs() < NOMINAL_VS_MEASURED_STATE_ABS,
        "{sweep_err} vs {scene_err}"
    );
    let o = caster(&["sweep", "scene", &sweep, "--point", "99999"]);
    assert_eq!(o.status.code(), Some(2));
}

#[test]
fn bad_sweep_input_exits_2_naming_the_file() {
    let dir = tmp("bad");
    let sweep = write_sweep(
        &dir,
        "bad",
        "description = \"x\"\ncompare = \"analytic\"\n[sample]\nkind = \"grid\"\n[axes]\nspeed_m_per_s = { values = [0, 1] }\n",
    );
    let o = caster(&["sweep", &sweep]);
    assert_eq!(o.status.code(), Some(2));
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(
        e.contains("bad.toml:6:1") && e.contains("axes.speed_m_per_s") && e.contains("> 0"),
        "{e}"
    );
    let o = caster(&["sweep", &sweep, "--shard", "3/2"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("K/N"));
    let o = caster(&["sweep", "no-such-file.toml"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("no-such-file.toml"));
}

/// Every shipped sweep parses; one whose `subject` axis names a subject
/// that is not built or installed here (`engine-subjects.toml` names all
/// eight) is refused at that key for that reason only, and parses where
/// every subject is (CI runs it).
#[test]
fn every_shipped_sweep_parses() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes/sweeps");
    let files = caster_sweep::sweep_files(&dir).unwrap();
    assert!(files.len() >= 3);
    let everyone_here = caster_registry::subjects().len()
        == caster_registry::KNOWN_SUBJECTS.len() - caster_registry::NAMED_ONLY.len();
    for f in files {
        let Err(e) = caster_sweep::SweepPlan::from_file(&f) else {
            continue;
        };
        let why = e.to_string();
        let unavailable = why.contains("axes.subject: subject `")
            && (why.contains("is not built") || why.contains("is not available here"));
        assert!(unavailable && !everyone_here, "{}: {why}", f.display());
        eprintln!("refused here, for a subject this machine lacks: {why}");
    }
}
