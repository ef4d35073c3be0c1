//! The workspace's layout rules that a test can see (`ARCHITECTURE.md`):
//! no library file too long to read at once, and no circle of imports
//! between the files of one crate (a circle means two files that cannot be
//! understood, tested or moved one without the other).

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// The longest library source file allowed (lines). The house style asks
/// for functions short enough to read at once; a file past 500 lines has,
/// every time so far, held two jobs that were worth two files.
const MAX_LIBRARY_FILE_LINES: usize = 500;

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    let mut entries: Vec<PathBuf> = entries.filter_map(|e| e.ok().map(|e| e.path())).collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|e| e == "rs") {
            out.push(p);
        }
    }
}

/// Every crate's `src` folder.
fn crate_sources() -> Vec<PathBuf> {
    let mut dirs: Vec<PathBuf> = std::fs::read_dir(caster_tests::root().join("crates"))
        .into_iter()
        .flatten()
        .filter_map(|e| e.ok().map(|e| e.path().join("src")))
        .filter(|p| p.is_dir())
        .collect();
    dirs.push(caster_tests::root().join("tests/src"));
    dirs.sort();
    dirs
}

#[test]
fn no_library_file_is_longer_than_one_can_read_at_once() {
    let mut long = Vec::new();
    for src in crate_sources() {
        let mut files = Vec::new();
        rust_files(&src, &mut files);
        for f in files {
            if f.components().any(|c| c.as_os_str() == "bin") {
                continue;
            }
            let n = std::fs::read_to_string(&f).unwrap().lines().count();
            if n > MAX_LIBRARY_FILE_LINES {
                long.push(format!("{} ({n} lines)", f.display()));
            }
        }
    }
    assert!(
        long.is_empty(),
        "library files over {MAX_LIBRARY_FILE_LINES} lines:\n{}",
        long.join("\n")
    );
}

/// The top-level module a file of `src` belongs to (`scene/bumper.rs` is
/// `scene`; `lib.rs` is the crate root, `""`).
fn top_module(src: &Path, file: &Path) -> String {
    let first = file
        .strip_prefix(src)
        .ok()
        .and_then(|rel| rel.components().next())
        .map(|c| c.as_os_str().to_string_lossy().into_owned())
        .unwrap_or_default();
    let name = first.trim_end_matches(".rs").to_owned();
    if name == "lib" || name == "main" {
        String::new()
    } else {
        name
    }
}

/// The names the crate root re-exports, to the module they come from
/// (`pub use registry::{subjects, …}` makes `crate::subjects` a use of
/// `registry`).
fn root_reexports(lib: &str, modules: &BTreeSet<String>) -> BTreeMap<String, String> {
    let mut out = BTreeMap::new();
    let text = lib.replace('\n', " ");
    for part in text.split("pub use ").skip(1) {
        let Some((module, rest)) = part.split_once("::") else {
            continue;
        };
        let module = module.trim();
        if !modules.contains(module) {
            continue;
        }
        let names = if let Some(inner) = rest.strip_prefix('{') {
            inner.split('}').next().unwrap_or("")
        } else {
            rest.split(';').next().unwrap_or("")
        };
        for n in names.split(',') {
            let n = n.trim().rsplit(" as ").next().unwrap_or("").trim();
            if !n.is_empty() {
                out.insert(n.to_owned(), module.to_owned());
            }
        }
    }
    out
}

/// The modules a file names through `crate::`.
fn uses(
    text: &str,
    modules: &BTreeSet<String>,
    reexports: &BTreeMap<String, String>,
) -> BTreeSet<String> {
    let mut out = BTreeSet::new();
    for part in text.split("crate::").skip(1) {
        let name: String = part
            .chars()
            .take_while(|c| c.is_alphanumeric() || *c == '_')
            .collect();
        if modules.contains(&name) {
            out.insert(name);
        } else if let Some(m) = reexports.get(&name) {
            out.insert(m.clone());
        } else if let Some(inner) = part.strip_prefix('{') {
            let inner = inner.split('}').next().unwrap_or("");
            for n in inner.split(',') {
                let n: String = n
                    .trim()
                    .chars()
                    .take_while(|c| c.is_alphanumeric() || *c == '_')
                    .collect();
                if modules.contains(&n) {
                    out.insert(n);
                } else if let Some(m) = reexports.get(&n) {
                    out.insert(m.clone());
                }
            }
        }
    }
    out
}

/// The file without its comment lines (a doc link is not an import).
fn code_only(text: &str) -> String {
    text.lines()
        .filter(|l| !l.trim_start().starts_with("//"))
        .collect::<Vec<_>>()
        .join("\n")
}

/// A circle in `graph`, if there is one.
fn find_cycle(graph: &BTreeMap<String, BTreeSet<String>>) -> Option<Vec<String>> {
    fn visit(
        n: &str,
        graph: &BTreeMap<String, BTreeSet<String>>,
        path: &mut Vec<String>,
        done: &mut BTreeSet<String>,
    ) -> Option<Vec<String>> {
        if let Some(k) = path.iter().position(|p| p == n) {
            let mut c = path[k..].to_vec();
            c.push(n.to_owned());
            return Some(c);
        }
        if done.contains(n) {
            return None;
        }
        path.push(n.to_owned());
        for m in graph.get(n).into_iter().flatten() {
            if let Some(c) = visit(m, graph, path, done) {
                return Some(c);
            }
        }
        path.pop();
        done.insert(n.to_owned());
        None
    }
    let mut done = BTreeSet::new();
    for n in graph.keys() {
        if let Some(c) = visit(n, graph, &mut Vec::new(), &mut done) {
            return Some(c);
        }
    }
    None
}

#[test]
fn no_two_files_of_a_crate_import_each_other() {
    let mut circles = Vec::new();
    for src in crate_sources() {
        let mut files = Vec::new();
        rust_files(&src, &mut files);
        let modules: BTreeSet<String> = files
            .iter()
            .map(|f| top_module(&src, f))
            .filter(|m| !m.is_empty() && m != "bin")
            .collect();
        let lib = std::fs::read_to_string(src.join("lib.rs")).unwrap_or_default();
        let reexports = root_reexports(&lib, &modules);
        let mut graph: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
        for f in &files {
            let from = top_module(&src, f);
            if from.is_empty() || from == "bin" {
                continue;
            }
            let text = code_only(&std::fs::read_to_string(f).unwrap());
            let to = uses(&text, &modules, &reexports);
            graph
                .entry(from.clone())
                .or_default()
                .extend(to.into_iter().filter(|m| *m != from));
        }
        if let Some(c) = find_cycle(&graph) {
            circles.push(format!("{}: {}", src.display(), c.join(" → ")));
        }
    }
    assert!(
        circles.is_empty(),
        "circles of imports:\n{}",
        circles.join("\n")
    );
}

#[test]
fn the_cycle_finder_finds_a_circle_and_nothing_else() {
    let g = |edges: &[(&str, &str)]| {
        let mut m: BTreeMap<String, BTreeSet<String>> = BTreeMap::new();
        for (a, b) in edges {
            m.entry((*a).to_owned())
                .or_default()
                .insert((*b).to_owned());
        }
        m
    };
    assert!(find_cycle(&g(&[("a", "b"), ("b", "c")])).is_none());
    assert_eq!(
        find_cycle(&g(&[("a", "b"), ("b", "c"), ("c", "a")])),
        Some(vec![
            "a".to_owned(),
            "b".to_owned(),
            "c".to_owned(),
            "a".to_owned()
        ])
    );
    let modules: BTreeSet<String> = ["registry", "engine"]
        .iter()
        .map(|s| (*s).to_owned())
        .collect();
    let re = root_reexports(
        "pub use registry::{\n    subjects, with_subject,\n};\n",
        &modules,
    );
    let used = uses(
        "let x = crate::subjects(); use crate::{engine::Subject};",
        &modules,
        &re,
    );
    assert_eq!(used, modules);
}
