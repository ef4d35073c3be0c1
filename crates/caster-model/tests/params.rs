//! Robot parameters: Table 1 by default, overridable from TOML, and every
//! invalid value refused with the field's name and allowed range.

use caster_model::{ParamsError, RobotParams};

#[test]
fn defaults_are_table1_with_documented_choices() {
    let p = RobotParams::default();
    assert_eq!(
        (p.l_m, p.r_m, p.d_m, p.a_m, p.b_m, p.h_m),
        (0.173, 0.025, 0.025, 0.05, 0.1, 0.045)
    );
    assert_eq!(
        (p.wheel_mass_kg, p.link_mass_kg, p.platform_mass_kg),
        (0.5, 0.05, 5.0)
    );
    assert_eq!(p.p_m, p.d_m / 2.0);
    // Eq. (47) with R = 0.1 m reproduces Section 5's 0.025 kg·m².
    assert!((p.platform_inertia_vertical_kg_m2() - 0.025).abs() < 1e-15);
    assert_eq!(p.wheel_inertia_spin_kg_m2(), 1.5625e-4);
    assert_eq!(p.wheel_inertia_vertical_kg_m2(), 0.7813e-4);
    assert_eq!(p.link_inertia_vertical_kg_m2(), 2.604e-6);
    assert!(p.validate().is_ok());
}

#[test]
fn toml_overrides_keep_other_defaults_and_round_trip() {
    let p = RobotParams::from_toml_str("d_m = 0.03\nwheel_mass_kg = 0.6\n", "<test>").unwrap();
    assert_eq!(p.d_m, 0.03);
    assert_eq!(p.wheel_mass_kg, 0.6);
    assert_eq!(p.l_m, RobotParams::default().l_m);
    let back = RobotParams::from_toml_str(&p.to_toml(), "<round trip>").unwrap();
    assert_eq!(back, p);
}

#[test]
fn unknown_keys_and_wrong_types_name_the_key_and_line() {
    let err =
        RobotParams::from_toml_str("l_m = 0.2\nwheel_radius = 0.03\n", "robot.toml").unwrap_err();
    let msg = err.to_string();
    assert!(matches!(err, ParamsError::Parse { .. }));
    assert!(
        msg.contains("robot.toml") && msg.contains("wheel_radius") && msg.contains("line 2"),
        "{msg}"
    );

    let err = RobotParams::from_toml_str("r_m = \"big\"\n", "robot.toml")
        .unwrap_err()
        .to_string();
    assert!(err.contains("r_m") || err.contains("line 1"), "{err}");
    assert!(
        err.contains("float") || err.contains("f64") || err.contains("string"),
        "{err}"
    );
}

#[test]
fn invalid_values_name_the_field_and_range() {
    for (text, field) in [
        ("d_m = 0.0", "d_m"),
        ("r_m = -0.01", "r_m"),
        ("l_m = 0.0", "l_m"),
        ("platform_mass_kg = 0.0", "platform_mass_kg"),
        ("p_m = 0.1", "p_m"),
        ("h_m = -1.0", "h_m"),
        (
            "link_inertia_kg_m2 = [1e-6, 0.0, 1e-6]",
            "link_inertia_kg_m2[1]",
        ),
        ("wheel_mass_kg = nan", "wheel_mass_kg"),
    ] {
        let err = RobotParams::from_toml_str(text, "<test>").unwrap_err();
        match &err {
            ParamsError::Invalid { field: f, .. } => assert_eq!(f, field, "{text}"),
            other => panic!("{text}: expected Invalid, got {other}"),
        }
        assert!(err.to_string().contains("expected"), "{err}");
    }
    let err = RobotParams::from_toml_str("d_m = 0.0", "<test>")
        .unwrap_err()
        .to_string();
    assert!(err.contains("singular"), "d = 0 should explain why: {err}");
}

#[test]
fn missing_file_is_an_io_error_naming_the_path() {
    let err =
        RobotParams::from_toml_file(std::path::Path::new("/nonexistent/robot.toml")).unwrap_err();
    assert!(matches!(err, ParamsError::Io { .. }));
    assert!(err.to_string().contains("/nonexistent/robot.toml"));
}
