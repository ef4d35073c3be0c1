//! The real `caster` process: exit codes reach the shell and output goes to
//! the right stream.

use std::process::Command;

fn caster(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_caster"))
        .args(args)
        .output()
        .expect("run caster")
}

#[test]
fn success_prints_json_on_stdout_and_exits_0() {
    let o = caster(&["model", "inertia", "--phi-deg", "45,45,45", "--json"]);
    assert_eq!(o.status.code(), Some(0));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).expect("JSON");
    assert!(v["inertia"][2][2].as_f64().unwrap() > 0.025);
    assert!(o.stderr.is_empty());
}

#[test]
fn usage_errors_exit_2_on_stderr() {
    let o = caster(&["model", "rates", "--phi-deg", "0,0,0", "--twist", "1,2"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("expected 3"));
    assert!(o.stdout.is_empty());
}

#[test]
fn refusals_exit_1() {
    let o = caster(&[
        "model",
        "impulse",
        "--phi-deg",
        "0,0,0",
        "--twist",
        "0,0,0",
        "--normal",
        "1,0",
        "--contact",
        "0,0",
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&o.stderr).contains("no impact"));
}

#[test]
fn help_exits_0() {
    let o = caster(&["--help"]);
    assert_eq!(o.status.code(), Some(0));
    assert!(String::from_utf8_lossy(&o.stdout).contains("model"));
}
