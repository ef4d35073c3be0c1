//! Deliberately broken subject adapters, for the tests of the subject
//! protocol's failure handling (`tests/tests/subject_protocol.rs`). The
//! first argument picks how it breaks; each writes a line to stderr first,
//! so the tests can check that the harness reports the child's stderr.
//!
//! - `crash`: answers the handshake, then exits with status 3 at the next request.
//! - `hang`: answers the handshake, then never answers again.
//! - `garbage`: answers the handshake with a line that is not JSON.
//! - `version`: answers the handshake with protocol version 99.
//! - `nan`: answers the handshake; every later reply carries a NaN.
//! - `slow`: answers every request after a delay of 2 s.
//! - `refuse`: answers the handshake; refuses every later request.
//! - `sdf`: asks in its handshake for a robot description the harness does
//!   not write (`descriptions: ["sdf"]`).

use std::io::{BufRead, Write};
use std::time::Duration;

fn main() {
    let mode = std::env::args().nth(1).unwrap_or_default();
    eprintln!("broken adapter, mode `{mode}`: started");
    let stdin = std::io::stdin();
    let mut out = std::io::stdout();
    for (k, line) in stdin.lock().lines().enumerate() {
        let Ok(line) = line else { return };
        let id = serde_json::from_str::<serde_json::Value>(&line)
            .ok()
            .and_then(|v| v.get("id").and_then(serde_json::Value::as_u64))
            .unwrap_or(0);
        let hello = format!(
            "{{\"id\":{id},\"ok\":true,\"protocol\":4,\"engine\":\"broken\",\"version\":\"0\",\"adapter\":\"caster-broken-adapter {mode}\",\"roots\":[\"free\",\"held_level\"],\"rest\":\"settled\"}}"
        );
        let reply = match (mode.as_str(), k) {
            ("garbage", _) => "this is not a protocol reply".to_owned(),
            ("version", _) => hello.replace("\"protocol\":4", "\"protocol\":99"),
            ("sdf", 0) => hello.replace("\"rest\":", "\"descriptions\":[\"sdf\"],\"rest\":"),
            (_, 0) => hello,
            ("crash", _) => {
                eprintln!("broken adapter: crashing on purpose");
                std::process::exit(3);
            }
            ("hang", _) => {
                eprintln!("broken adapter: hanging on purpose");
                loop {
                    std::thread::sleep(Duration::from_secs(3600));
                }
            }
            ("nan", _) => format!("{{\"id\":{id},\"ok\":true,\"readings\":{{\"time_s\":NaN}}}}"),
            ("slow", _) => {
                std::thread::sleep(Duration::from_secs(2));
                format!("{{\"id\":{id},\"ok\":true}}")
            }
            _ => format!("{{\"id\":{id},\"ok\":false,\"error\":\"refused on purpose\"}}"),
        };
        if writeln!(out, "{reply}").and_then(|()| out.flush()).is_err() {
            return;
        }
    }
}
