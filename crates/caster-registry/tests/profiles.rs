//! The settings profiles: the shipped files read, each space's declared
//! defaults are the engine's own, a profile sets engine settings and never
//! the scene's physics, and a bad settings file is refused at its key.

use std::path::Path;

use caster_registry::profiles::{OptionTarget, Space, profiled_subjects, target_of};
use caster_registry::{
    EngineOptions, OptionValue, Profile, ProfileRecord, Profiles, Scene, configure, configure_with,
    load_scenes,
};
use caster_subject::{EngineSettings, MujocoSettings, Subject};

fn scenes_dir() -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scenes")
}

fn a_scene() -> Scene {
    let scenes = load_scenes(&scenes_dir()).expect("the shipped scenes read");
    scenes
        .into_iter()
        .find(|(id, _)| id == "fig08-headon-plastic")
        .expect("a shipped scene")
        .1
}

#[test]
fn every_measured_subject_has_a_space_and_a_best_file_and_they_read() {
    let profiles = Profiles::shipped().unwrap();
    let names: Vec<&str> = profiles.subjects.iter().map(|s| s.subject).collect();
    assert_eq!(names, profiled_subjects());
    assert!(!names.contains(&caster_registry::RapierMultibody::NAME));
    for s in &profiles.subjects {
        assert!(!s.space.options.is_empty(), "{}: an empty space", s.subject);
        for (name, _) in s.best.options.iter() {
            assert!(s.space.option(name).is_some(), "{}: {name}", s.subject);
        }
    }
}

/// Each option of a Rapier space set to its declared default builds the
/// world Rapier's own defaults build: the declared defaults are Rapier's.
#[test]
fn a_rapier_space_declares_rapiers_own_defaults() {
    let profiles = Profiles::shipped().unwrap();
    let scene = a_scene();
    for subject in profiled_subjects() {
        if target_of(subject) != Some(OptionTarget::RapierSolver) {
            continue;
        }
        let plain = configure(&scene, subject, Profile::Defaults, profiles).unwrap();
        let space = &profiles.of(subject).unwrap().space;
        for (name, _, default) in space.options.iter().flat_map(|o| o.parts(None)) {
            let options = EngineOptions::none().with(&name, default.unwrap());
            let record = ProfileRecord {
                profile: Profile::Custom,
                options,
            };
            let set = configure_with(&scene, subject, record).unwrap();
            assert_eq!(
                world_record(&set.engine),
                world_record(&plain.engine),
                "{subject}: {name} at its declared default"
            );
        }
    }
}

/// What Rapier runs with, built from `settings` (the multibody's record
/// without the project's own settings, which name each field as given).
fn world_record(settings: &EngineSettings) -> serde_json::Value {
    let robot = caster_sim::SimRobot::build(
        &caster_model::RobotParams::default(),
        settings,
        &caster_sim::Placement {
            position_m: [0.0, 0.0],
            heading_rad: 0.0,
            phi_rad: [0.0; 3],
        },
        [0.0, 0.0],
        caster_sim::Joints::Impulse,
    )
    .expect("the robot builds");
    let mut v = serde_json::to_value(robot.engine_record()).expect("a record serializes");
    if let Some(fields) = v.as_object_mut() {
        fields.remove("settings");
    }
    v
}

#[test]
fn rapiers_defaults_profile_resets_what_the_scene_states_for_the_judged_subject() {
    let profiles = Profiles::shipped().unwrap();
    let scene = a_scene();
    assert_eq!(scene.engine.stabilization_iterations, 16);
    let s = configure(&scene, "rapier-impulse-joints", Profile::Defaults, profiles).unwrap();
    assert_eq!(s.engine.stabilization_iterations, 1);
    assert_eq!(s.engine.substeps, 4);
    // The scene's physics stays.
    assert_eq!(s.engine.dt_s, scene.engine.dt_s);
    assert_eq!(s.engine.wheel_friction, scene.engine.wheel_friction);
    assert_eq!(s.engine.root, scene.engine.root);
    assert_eq!(s.profile.profile, Profile::Defaults);
}

#[test]
fn the_mujoco_space_declares_the_defaults_its_profile_runs() {
    let profiles = Profiles::shipped().unwrap();
    let space = &profiles.of(caster_registry::MUJOCO_NAME).unwrap().space;
    let defaults = serde_json::to_value(MujocoSettings::mujoco_defaults()).unwrap();
    for (name, _, default) in space.options.iter().flat_map(|o| o.parts(None)) {
        let declared = serde_json::to_value(default.as_ref().unwrap()).unwrap();
        let field = &defaults[&name];
        assert_eq!(
            field
                .as_f64()
                .map(serde_json::Value::from)
                .unwrap_or(field.clone()),
            declared
                .as_f64()
                .map(serde_json::Value::from)
                .unwrap_or(declared.clone()),
            "mujoco: {name}"
        );
    }
}

#[test]
fn a_profile_cannot_set_the_scenes_physics() {
    let scene = a_scene();
    for (subject, name) in [
        ("rapier-impulse-joints", "wheel_friction"),
        ("rapier-urdf-f32", "dt_s"),
        (caster_registry::MUJOCO_NAME, "elliptic"),
    ] {
        let record = ProfileRecord {
            profile: Profile::Custom,
            options: EngineOptions::none().with(name, OptionValue::Float(1.0)),
        };
        let e = configure_with(&scene, subject, record)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains(name) && e.contains("not one of the engine settings"),
            "{subject}: {e}"
        );
    }
}

#[test]
fn a_value_the_engine_table_refuses_is_an_error_naming_the_option() {
    let scene = a_scene();
    let record = ProfileRecord {
        profile: Profile::Custom,
        options: EngineOptions::none().with("substeps", OptionValue::Int(0)),
    };
    let e = configure_with(&scene, "rapier-impulse-joints", record)
        .unwrap_err()
        .to_string();
    assert!(e.contains("substeps"), "{e}");
}

#[test]
fn the_judged_subject_has_no_profile() {
    let profiles = Profiles::shipped().unwrap();
    let e = configure(
        &a_scene(),
        caster_registry::RapierMultibody::NAME,
        Profile::Best,
        profiles,
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("no `best` profile"), "{e}");
    // As stated, every subject runs the scene unchanged.
    let same = configure(&a_scene(), "bullet", Profile::AsStated, profiles).unwrap();
    assert_eq!(same, a_scene());
}

/// A settings file that cannot be used is refused at its key, with the
/// file, line and what was expected.
#[test]
fn a_bad_space_is_refused_at_its_key() {
    let dir = std::env::temp_dir().join(format!("caster-space-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let cases = [
        (
            "subject = \"bullet\"\n[[option]]\nname = \"x\"\nengine = \"y\"\nvalues = [1]\n",
            "rapier-impulse-joints",
            "expected \"rapier-impulse-joints\"",
        ),
        (
            "subject = \"rapier-impulse-joints\"\n[[option]]\nname = \"wheel_friction\"\nengine = \"y\"\nvalues = [1]\n",
            "rapier-impulse-joints",
            "not one of the engine settings",
        ),
        (
            "subject = \"bullet\"\n[[option]]\nname = \"x\"\nengine = \"y\"\nvalues = []\n",
            "bullet",
            "values to try",
        ),
        (
            "subject = \"bullet\"\nrounds = 0\n[[option]]\nname = \"x\"\nengine = \"y\"\nvalues = [1]\n",
            "bullet",
            "rounds = 0",
        ),
        (
            "subject = \"bullet\"\n[[option]]\nname = \"x\"\nvalues = [1]\n",
            "bullet",
            "engine",
        ),
    ];
    for (k, (text, subject, expected)) in cases.iter().enumerate() {
        let path = dir.join(format!("{k}.space.toml"));
        std::fs::write(&path, text).unwrap();
        let e = Space::load(&path, subject).unwrap_err().to_string();
        assert!(
            e.contains(&path.display().to_string()) && e.contains(expected),
            "case {k}: {e}"
        );
        assert!(e.contains(':'), "case {k} has no line: {e}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// A scene's `[mujoco]` table would be an engine setting in a scene file:
/// MuJoCo's settings are its profile's, and such a scene is refused for it
/// by name (never run with the table silently ignored).
#[test]
fn a_scenes_mujoco_table_is_refused_for_the_mujoco_subject() {
    let profiles = Profiles::shipped().unwrap();
    let mut scene = a_scene();
    scene.mujoco.impratio = 10.0;
    let e = configure(
        &scene,
        caster_registry::MUJOCO_NAME,
        Profile::Best,
        profiles,
    )
    .unwrap_err()
    .to_string();
    assert!(
        e.contains("[mujoco]") && e.contains("remove the scene's [mujoco] table"),
        "{e}"
    );
    // The other subjects never read it.
    assert!(configure(&scene, "bullet", Profile::Best, profiles).is_ok());
}
