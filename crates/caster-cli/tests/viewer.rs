//! When the viewer is not there: `--spawn` with no `rerun` on PATH,
//! `--connect` where nothing listens, and `--connect` to something that
//! accepts the connection and never answers. Each says so clearly and exits
//! 3, and the scene itself still runs and its report is written; none hangs.
#![expect(clippy::unwrap_used)] // tests unwrap: a panic is the failure report

use std::net::{Ipv4Addr, TcpListener};
use std::path::PathBuf;
use std::process::Command;

const SCENE: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/../../scenes/fig08-headon-plastic.toml"
);

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("caster-viewer-cli-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// `caster run SCENE --json DIR/report.json` with `extra` arguments: exit
/// code, stderr, and the report written (parsed).
fn run(
    dir: &std::path::Path,
    extra: &[&str],
    path: Option<&std::path::Path>,
) -> (i32, String, serde_json::Value) {
    let json = dir.join("report.json");
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_caster"));
    cmd.args(["run", SCENE, "--json"]).arg(&json).args(extra);
    if let Some(p) = path {
        cmd.env("PATH", p);
    }
    let o = cmd.output().unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr).into_owned();
    let text =
        std::fs::read_to_string(&json).unwrap_or_else(|e| panic!("no report ({e}): {stderr}"));
    (
        o.status.code().unwrap(),
        stderr,
        serde_json::from_str(&text).unwrap(),
    )
}

#[test]
fn spawn_without_rerun_on_path_says_so_and_still_reports() {
    let dir = tmp("spawn");
    let empty = dir.join("bin");
    std::fs::create_dir_all(&empty).unwrap();
    let (code, stderr, report) = run(&dir, &["--spawn"], Some(&empty));
    assert_eq!(code, 3, "{stderr}");
    assert!(
        stderr.contains("no `rerun` on PATH") && stderr.contains("the scene ran: pass"),
        "{stderr}"
    );
    assert_eq!(stderr.lines().count(), 1, "one clear line: {stderr}");
    assert_eq!(report["passed"], true);
}

#[test]
fn connect_where_no_viewer_listens_says_so_and_still_reports() {
    let dir = tmp("connect");
    // a port that was free a moment ago: nothing listens there
    let port = TcpListener::bind((Ipv4Addr::LOCALHOST, 0))
        .unwrap()
        .local_addr()
        .unwrap()
        .port();
    let url = format!("rerun+http://127.0.0.1:{port}/proxy");
    let (code, stderr, report) = run(&dir, &["--connect", &url], None);
    assert_eq!(code, 3, "{stderr}");
    assert!(
        stderr.contains(&format!("no Rerun viewer listens at {url}")),
        "{stderr}"
    );
    assert_eq!(report["passed"], true);
}

/// A listener that accepts and never speaks: rerun's stream stalls, and
/// its own shutdown would wait for ever. The recording is given up after
/// `caster_viewer::FLUSH_TIMEOUT` (10 s) and the command still ends.
#[test]
fn connect_to_a_silent_peer_gives_up_the_recording_and_ends() {
    let dir = tmp("silent");
    let listener = TcpListener::bind((Ipv4Addr::LOCALHOST, 0)).unwrap();
    let port = listener.local_addr().unwrap().port();
    std::thread::spawn(move || {
        let mut held = Vec::new();
        for s in listener.incoming() {
            held.push(s); // keep every connection open, read nothing
        }
    });
    let url = format!("rerun+http://127.0.0.1:{port}/proxy");
    let (code, stderr, report) = run(&dir, &["--connect", &url], None);
    assert_eq!(code, 3, "{stderr}");
    assert!(stderr.contains("did not take the recording"), "{stderr}");
    assert_eq!(report["passed"], true);
}

/// `caster validate --rrd` writes one recording per scene, subject and
/// profile: a measured subject's best and defaults never share a file.
#[test]
fn validate_records_each_profile_of_a_measured_subject_to_its_own_file() {
    let dir = tmp("validate-rrd");
    let scenes = dir.join("scenes");
    std::fs::create_dir_all(&scenes).unwrap();
    std::fs::copy(SCENE, scenes.join("fig08-headon-plastic.toml")).unwrap();
    let out = dir.join("out");
    let o = Command::new(env!("CARGO_BIN_EXE_caster"))
        .args(["validate"])
        .arg(&scenes)
        .args(["--subject", "rapier-urdf-f32", "--rrd", "--out"])
        .arg(&out)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for name in [
        "fig08-headon-plastic@rapier-urdf-f32.rrd",
        "fig08-headon-plastic@rapier-urdf-f32+defaults.rrd",
    ] {
        let len = std::fs::metadata(out.join(name))
            .map(|m| m.len())
            .unwrap_or(0);
        assert!(len > 0, "{name} is missing or empty");
    }
}
