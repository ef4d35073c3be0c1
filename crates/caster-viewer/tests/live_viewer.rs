//! Streaming to a live viewer: a scene sent to a real `rerun --serve-grpc`
//! process (the `rerun` of PyPI's `rerun-sdk==0.36.3`) arrives whole, under
//! its recording name: the server's saved stream holds the same entities
//! and the same wall-impulse series as the scene's `.rrd` file.
//!
//! Needs `rerun` on PATH. Without it the test says so and passes, so that
//! `cargo test --workspace` works with only the Rust toolchain; `.ci/run`
//! installs rerun and sets `CASTER_REQUIRE_RERUN=1`, which makes its
//! absence a failure.
#![expect(clippy::unwrap_used)] // tests unwrap: a panic is the failure report

use std::collections::BTreeSet;
use std::net::{Ipv4Addr, TcpListener, TcpStream};
use std::os::unix::process::CommandExt;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

use caster_registry::Scene;
use caster_viewer::{Sink, record_scene};
use rerun::log::Chunk;

mod common;
use common::{chunks, decode, recording_names, scalars};

const SCENE: &str = "description = \"live viewer test\"\n[approach]\nphi_deg = [45, 45, 45]\nspeed_m_per_s = 1.0\n[wall]\nincidence_deg = 30.0\nrestitution = 0.8\nrestitution_mode = \"harness\"\n[engine]\ndt_s = 0.00025\nstabilization_iterations = 16\nwheel_friction = 1000.0\n";

/// The recording's name (the scene id): what the viewer lists it as.
const NAME: &str = "live-viewer-scene";

/// A server that has not started listening by then will not (it starts in
/// about a second on the reference machine).
const SERVER_START_LIMIT: Duration = Duration::from_secs(60);

/// A server that has not saved its file and exited this long after Ctrl-C
/// will not (it takes well under a second): the test then kills it and
/// fails, instead of waiting for ever.
const SERVER_EXIT_LIMIT: Duration = Duration::from_secs(30);

/// `rerun` with Ctrl-C restored: a process started in the background by a
/// non-interactive shell (a CI job) inherits SIGINT ignored, and so would
/// the server, which then never stops. Python can reset it before it execs
/// rerun (a shell cannot: POSIX shells keep a signal ignored on entry).
const RERUN_WITH_CTRL_C: &str = "import os, signal, sys; signal.signal(signal.SIGINT, signal.SIG_DFL); os.execvp('rerun', ['rerun'] + sys.argv[1:])";

/// Ctrl-C to the server's whole process group (PyPI's `rerun` is a Python
/// launcher that ignores SIGINT and runs the real server as its child),
/// then wait for it to save and exit, at most [`SERVER_EXIT_LIMIT`].
fn stop(server: &mut Child) {
    let group = format!("-{}", server.id());
    let int = Command::new("kill")
        .args(["-INT", "--", &group])
        .status()
        .unwrap();
    assert!(int.success());
    let start = Instant::now();
    while server.try_wait().unwrap().is_none() {
        if start.elapsed() > SERVER_EXIT_LIMIT {
            let _ = Command::new("kill").args(["-KILL", "--", &group]).status();
            let _ = server.wait();
            panic!("rerun did not exit within {SERVER_EXIT_LIMIT:?} of Ctrl-C");
        }
        std::thread::sleep(Duration::from_millis(50));
    }
}

fn rerun_on_path() -> bool {
    Command::new("rerun")
        .arg("--version")
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .is_ok_and(|s| s.success())
}

fn free_port() -> u16 {
    let l = TcpListener::bind((Ipv4Addr::LOCALHOST, 0)).unwrap();
    l.local_addr().unwrap().port()
}

fn paths(chunks: &[Chunk]) -> BTreeSet<String> {
    chunks.iter().map(|c| c.entity_path().to_string()).collect()
}

fn wall_impulses(chunks: &[Chunk]) -> Vec<f64> {
    let mut v = scalars(chunks, "plots/wall_impulse/step");
    v.sort_by(f64::total_cmp);
    v
}

#[test]
fn a_scene_streamed_to_a_real_rerun_server_arrives_whole_under_its_name() {
    if !rerun_on_path() {
        assert!(
            std::env::var_os("CASTER_REQUIRE_RERUN").is_none(),
            "CASTER_REQUIRE_RERUN is set but there is no `rerun` on PATH"
        );
        eprintln!("skipped: no `rerun` on PATH (pip install rerun-sdk==0.36.3)");
        return;
    }
    let dir = std::env::temp_dir().join(format!("caster-live-viewer-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let (streamed, file) = (dir.join("streamed.rrd"), dir.join("file.rrd"));
    let port = free_port();
    let mut server = Command::new("python3")
        .args(["-c", RERUN_WITH_CTRL_C])
        .args(["--serve-grpc", "--port", &port.to_string(), "--save"])
        .arg(&streamed)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .process_group(0)
        .spawn()
        .unwrap();
    let start = Instant::now();
    while TcpStream::connect((Ipv4Addr::LOCALHOST, port)).is_err() {
        assert!(
            start.elapsed() < SERVER_START_LIMIT,
            "rerun never listened on {port}"
        );
        std::thread::sleep(Duration::from_millis(50));
    }

    let scene = Scene::from_toml_str(SCENE, "live.toml").unwrap();
    let url = format!("rerun+http://127.0.0.1:{port}/proxy");
    let (report, sent) = record_scene(NAME, &scene, &Sink::Connect(Some(url)), 0.0);
    sent.unwrap();
    let (same, written) = record_scene(NAME, &scene, &Sink::File(file.clone()), 0.0);
    written.unwrap();
    assert_eq!(report.impulse_rel_error, same.impulse_rel_error);

    // Ctrl-C: the server finishes the file it saves and exits
    stop(&mut server);

    let (got, want) = (decode(&streamed), decode(&file));
    let (got_chunks, want_chunks) = (chunks(&got), chunks(&want));
    assert_eq!(paths(&got_chunks), paths(&want_chunks));
    let impulses = wall_impulses(&got_chunks);
    assert!(!impulses.is_empty() && impulses.iter().any(|&j| j > 0.0));
    assert_eq!(impulses, wall_impulses(&want_chunks));
    assert_eq!(recording_names(&got_chunks), [NAME], "the recording's name");
    std::fs::remove_dir_all(&dir).unwrap();
}
