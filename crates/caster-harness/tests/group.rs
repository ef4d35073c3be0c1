//! A scene's group read from its report and from the report's JSON (as
//! `report.json` has it, as the report site reads it) is the same, on
//! each root and bounce: one rule, read both ways.

use caster_harness::group::Group;
use caster_registry::{Scene, run_scene};

fn scene(id: &str) -> Scene {
    let path = format!("{}/../../scenes/{id}.toml", env!("CARGO_MANIFEST_DIR"));
    Scene::from_file(std::path::Path::new(&path)).expect("a shipped scene")
}

#[test]
fn the_group_of_a_report_and_of_its_json_agree() {
    for (id, expected) in [
        ("fig08-headon-plastic", Group::HeldExact),
        ("fig11-headon-engine", Group::HeldEngine),
        ("freeroot-fig08-headon-harness", Group::FreeExact),
    ] {
        let report = run_scene(id, &scene(id));
        let json = serde_json::to_value(&report).expect("a report serializes");
        let held = Group::held_of_json(&json).expect("a root");
        assert_eq!(Group::of(&report), expected, "{id}");
        assert_eq!(Group::of_json(&json, held), Ok(expected), "{id}");
    }
}
