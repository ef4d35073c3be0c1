//! The architecture's invariants that a test can see: the independent
//! Lagrangian model imports nothing of the paper's derivation, and the
//! analytic crate depends on no physics engine or viewer.

/// What `lagrangian.rs` may import from its own crate: data types, the error
/// type and a generic linear-algebra helper — no paper formula.
const ALLOWED_IN_LAGRANGIAN: [&str; 5] = [
    "crate::error::{ModelError, SINGULAR_CONDITION_LIMIT}",
    "crate::impulse::{ImpulseResult, WallContact}",
    "crate::kinematics::{CHAINS, condition_number}",
    "crate::operational::WheelDynamics",
    "crate::params::RobotParams",
];

#[test]
fn lagrangian_model_imports_no_paper_formula() {
    let src =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/src/lagrangian.rs")).unwrap();
    for line in src.lines().map(str::trim) {
        if let Some(path) = line.strip_prefix("use ").and_then(|l| l.strip_suffix(';'))
            && path.starts_with("crate::")
        {
            assert!(
                ALLOWED_IN_LAGRANGIAN.contains(&path),
                "lagrangian.rs imports `{path}`"
            );
        }
        for forbidden in [
            "chain_jacobian",
            "kinematics::chain",
            "kinematics::actuator",
            "operational::operational",
            "operational::chain",
            "bodies::",
            "noc::",
            "joint_space::",
            "formulation::",
        ] {
            assert!(
                !line.contains(forbidden) || line.starts_with("///") || line.starts_with("//!"),
                "lagrangian.rs uses `{forbidden}`: {line}"
            );
        }
    }
}

#[test]
fn analytic_crate_depends_on_no_engine_or_viewer() {
    let manifest =
        std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/Cargo.toml")).unwrap();
    let deps = manifest
        .split("[dependencies]")
        .nth(1)
        .unwrap()
        .split("\n[")
        .next()
        .unwrap();
    for forbidden in ["rapier", "parry", "rerun", "glam"] {
        assert!(
            !deps.contains(forbidden),
            "caster-model depends on {forbidden}"
        );
    }
}
