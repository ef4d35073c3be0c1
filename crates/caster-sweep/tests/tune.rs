//! `caster tune`'s search on a small space: it starts from the engine's
//! defaults, scores only the tuning half, never does worse than the
//! defaults there, and reports the held-out half it never saw.

use std::path::Path;

use caster_registry::profiles::{Space, SpaceOption};
use caster_registry::{OptionValue, load_scenes};
use caster_sweep::tune::{split, tune};

fn scenes() -> Vec<(String, caster_registry::Scene)> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes");
    let keep = [
        "fig08-headon-plastic",
        "fig08-headon-harness",
        "fig09-headon-plastic",
        "fig10-headon-plastic",
        "fig11-headon-plastic",
    ];
    load_scenes(&dir)
        .expect("the shipped scenes read")
        .into_iter()
        .filter(|(id, _)| keep.contains(&id.as_str()))
        .collect()
}

#[test]
fn the_search_scores_the_tuning_half_only_and_never_keeps_worse_than_the_defaults() {
    let scenes = scenes();
    let (tune_half, held_out) = split(&scenes);
    // fig08-headon's two bounces stay together.
    let tune_ids: Vec<&str> = tune_half.iter().map(|(id, _)| id.as_str()).collect();
    assert_eq!(
        tune_ids.contains(&"fig08-headon-plastic"),
        tune_ids.contains(&"fig08-headon-harness")
    );
    assert_eq!(tune_half.len() + held_out.len(), scenes.len());
    assert!(!held_out.is_empty());
    let space = Space {
        subject: "rapier-urdf-f32".to_owned(),
        rounds: 1,
        options: vec![SpaceOption {
            name: "stabilization_iterations".to_owned(),
            engine: "IntegrationParameters::num_internal_stabilization_iterations".to_owned(),
            default: Some(OptionValue::Int(1)),
            values: vec![OptionValue::Int(16)],
            sets: Vec::new(),
        }],
    };
    let mut heard = 0;
    let t = tune(&scenes, "rapier-urdf-f32", &space, 2, &mut |_| heard += 1).unwrap();
    assert_eq!(heard, t.trials.len());
    assert!(t.trials[0].changes.is_empty() && t.trials[0].options.is_empty());
    // Every trial ran the tuning half, never the held-out one.
    assert!(t.trials.iter().all(|tr| tr.score.scenes == tune_half.len()));
    assert_eq!(t.chosen.1.scenes, held_out.len());
    assert_eq!(t.defaults.1.scenes, held_out.len());
    // The choice is the best trial, and no worse than the defaults.
    assert!(!t.defaults.0.beats(&t.chosen.0));
    let kept = t.trials.iter().rev().find(|tr| tr.kept).unwrap();
    assert_eq!(kept.options, t.best);
    let record = t.record();
    assert_eq!(record.evaluations, t.trials.len());
    assert_eq!(record.tune_scenes + record.held_out_scenes, scenes.len());
}

#[test]
fn an_option_the_subjects_engine_refuses_ends_the_search_with_its_name() {
    let space = Space {
        subject: "rapier-urdf-f32".to_owned(),
        rounds: 1,
        options: vec![SpaceOption {
            name: "substeps".to_owned(),
            engine: "IntegrationParameters::num_solver_iterations".to_owned(),
            default: Some(OptionValue::Int(4)),
            values: vec![OptionValue::Int(0)],
            sets: Vec::new(),
        }],
    };
    let e = tune(&scenes(), "rapier-urdf-f32", &space, 2, &mut |_| {}).unwrap_err();
    assert!(e.contains("substeps"), "{e}");
}
