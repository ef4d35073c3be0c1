//! The malformed-input corpus (`tests/malformed/`): every file is refused
//! through the command line, in process, with its documented exit code, at
//! its line and column, naming its key and what was expected; never a
//! panic, never a run. `cases.toml` lists each file's expectation, and a
//! file without a case (or a case without a file) fails the test.
#![expect(clippy::unwrap_used)] // tests unwrap: a panic is the failure report

use std::collections::BTreeSet;
use std::path::{Path, PathBuf};

use serde::Deserialize;

/// The floor: at least this many malformed files.
const MIN_CASES: usize = 40;

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Cases {
    case: Vec<Case>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Case {
    file: String,
    command: Command,
    exit: i32,
    at: String,
    key: String,
    expected: String,
}

#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(rename_all = "snake_case")]
enum Command {
    /// `caster run FILE`
    Run,
    /// `caster sweep scene FILE --point 0`
    Sweep,
}

fn corpus() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("malformed")
}

fn caster(args: &[&str]) -> (i32, String) {
    let o = caster_tests::caster(args);
    (o.code, o.stderr)
}

fn cases() -> Vec<Case> {
    let text = std::fs::read_to_string(corpus().join("cases.toml")).unwrap();
    toml::from_str::<Cases>(&text).unwrap().case
}

#[test]
fn every_malformed_file_is_refused_at_its_key_with_what_was_expected() {
    let cases = cases();
    assert!(cases.len() >= MIN_CASES, "only {} cases", cases.len());
    let mut wrong = Vec::new();
    for c in &cases {
        let path = corpus().join(&c.file);
        let path = path.to_str().unwrap();
        let (code, stderr) = match c.command {
            Command::Run => caster(&["run", path]),
            Command::Sweep => caster(&["sweep", "scene", path, "--point", "0"]),
        };
        let located = if c.at.is_empty() {
            format!("{path}: ")
        } else {
            format!("{path}:{}: ", c.at)
        };
        let line = stderr.lines().next().unwrap_or("");
        let ok = code == c.exit
            && line.starts_with("error: ")
            && line.contains(&located)
            && line.contains(&c.key)
            && line.contains(&c.expected);
        if !ok {
            wrong.push(format!(
                "{}: exit {code} (expected {}), message {line:?}; expected {located:?}, key {:?}, {:?}",
                c.file, c.exit, c.key, c.expected
            ));
        }
    }
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}

#[test]
fn every_file_of_the_corpus_has_a_case_and_every_case_a_file() {
    let listed: BTreeSet<String> = cases().into_iter().map(|c| c.file).collect();
    let mut on_disk = BTreeSet::new();
    for dir in ["scenes", "sweeps"] {
        for entry in std::fs::read_dir(corpus().join(dir)).unwrap() {
            let name = entry.unwrap().file_name().into_string().unwrap();
            on_disk.insert(format!("{dir}/{name}"));
        }
    }
    assert_eq!(listed, on_disk);
}
