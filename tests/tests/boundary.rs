//! The engine boundary as a dependency rule (`ARCHITECTURE.md`): the
//! harness runs a scene on any `Subject` and the boundary crate defines
//! it, so neither may depend on an engine, directly or through another
//! crate of the workspace. An engine is reached only through the registry
//! (`caster-registry`), above the harness. Dev-dependencies are not the
//! library's and are not counted (the harness's own tests and benches run
//! named subjects through the registry).

use std::collections::{BTreeMap, BTreeSet};

/// Crates that are, or link, an engine: Rapier in both builds and its
/// loaders, MuJoCo's bindings, and the workspace crates built on them
/// (each engine's adapter, the exporter that builds the robot in Rapier,
/// the registry that names them all).
const ENGINE_CRATES: [&str; 11] = [
    "rapier3d",
    "rapier3d-f64",
    "rapier3d-urdf",
    "rapier3d-mjcf",
    "mujoco-rs",
    "caster-sim",
    "caster-sim-f32",
    "caster-mujoco",
    "caster-process",
    "caster-export",
    "caster-registry",
];

/// The crates that must reach no engine.
const ENGINE_FREE: [&str; 2] = ["caster-harness", "caster-subject"];

/// Each workspace crate's name and its normal dependencies' names.
fn workspace_dependencies() -> BTreeMap<String, BTreeSet<String>> {
    let root = caster_tests::root();
    let mut out = BTreeMap::new();
    let dirs = std::fs::read_dir(root.join("crates")).expect("the crates folder");
    for dir in dirs.map(|d| d.expect("a crate folder").path()) {
        let Ok(text) = std::fs::read_to_string(dir.join("Cargo.toml")) else {
            continue;
        };
        let manifest: toml::Table = text.parse().expect("a Cargo.toml that parses");
        let name = manifest["package"]["name"]
            .as_str()
            .expect("a package name")
            .to_owned();
        out.insert(name, normal_dependencies(&manifest));
    }
    out
}

/// The `[dependencies]` of a manifest, by the name cargo resolves (the
/// `package` key of a renamed dependency).
fn normal_dependencies(manifest: &toml::Table) -> BTreeSet<String> {
    let Some(deps) = manifest.get("dependencies").and_then(|d| d.as_table()) else {
        return BTreeSet::new();
    };
    deps.iter()
        .map(|(key, spec)| {
            spec.get("package")
                .and_then(|p| p.as_str())
                .unwrap_or(key)
                .to_owned()
        })
        .collect()
}

/// Every crate `from` reaches through normal dependencies, with the path
/// that reaches it (for the failure message).
fn reached(graph: &BTreeMap<String, BTreeSet<String>>, from: &str) -> BTreeMap<String, String> {
    let mut seen: BTreeMap<String, String> = BTreeMap::new();
    let mut todo = vec![(from.to_owned(), from.to_owned())];
    while let Some((name, path)) = todo.pop() {
        for dep in graph.get(&name).into_iter().flatten() {
            if !seen.contains_key(dep) {
                let via = format!("{path} -> {dep}");
                seen.insert(dep.clone(), via.clone());
                todo.push((dep.clone(), via));
            }
        }
    }
    seen
}

/// The engine crates `from` reaches, each with its path.
fn engines_reached(graph: &BTreeMap<String, BTreeSet<String>>, from: &str) -> Vec<String> {
    reached(graph, from)
        .into_iter()
        .filter(|(dep, _)| ENGINE_CRATES.contains(&dep.as_str()))
        .map(|(_, path)| path)
        .collect()
}

#[test]
fn the_harness_and_the_boundary_depend_on_no_engine() {
    let graph = workspace_dependencies();
    for krate in ENGINE_FREE {
        assert!(graph.contains_key(krate), "{krate} is not in the workspace");
        let engines = engines_reached(&graph, krate);
        assert!(
            engines.is_empty(),
            "{krate} depends on an engine (it must depend on the boundary, caster-subject, alone):\n{}",
            engines.join("\n")
        );
    }
}

#[test]
fn every_engine_adapter_implements_the_boundary_and_the_registry_names_them() {
    let graph = workspace_dependencies();
    for adapter in [
        "caster-sim",
        "caster-sim-f32",
        "caster-mujoco",
        "caster-process",
    ] {
        assert!(
            graph[adapter].contains("caster-subject"),
            "{adapter} does not depend on the boundary crate"
        );
        assert!(
            !reached(&graph, adapter).contains_key("caster-harness"),
            "{adapter} depends on the harness (an adapter sits below it)"
        );
        assert!(
            graph["caster-registry"].contains(adapter),
            "the registry does not name {adapter}"
        );
    }
}

#[test]
fn the_rule_sees_an_engine_reached_through_another_crate() {
    // A harness that depended on the registry would reach Rapier through
    // it: the rule names the path.
    let mut graph = workspace_dependencies();
    graph
        .get_mut("caster-harness")
        .unwrap()
        .insert("caster-registry".to_owned());
    let engines = engines_reached(&graph, "caster-harness");
    assert!(
        engines
            .iter()
            .any(|p| p.starts_with("caster-harness -> caster-registry")
                && p.ends_with("rapier3d-f64")),
        "{engines:?}"
    );
}
