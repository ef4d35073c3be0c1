//! The architecture's invariants that a test can see: the independent
//! Lagrangian model and the spatial impact model import nothing of the
//! paper's derivation, and the analytic crate depends on no physics engine
//! or viewer.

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

/// What the spatial model may import from the rest of its crate: data types
/// and the error type. Its mass matrix and Jacobians are its own (from
/// positions and axes), so that its held-level reduction to Eq. (62) is a
/// check, not an identity.
const ALLOWED_IN_SPATIAL: [&str; 5] = [
    "crate::error::{ModelError, SINGULAR_CONDITION_LIMIT}",
    "crate::error::ModelError",
    "crate::impulse::WallContact",
    "crate::kinematics::CHAINS",
    "crate::params::RobotParams",
];

#[test]
fn spatial_model_imports_no_paper_formula() {
    let dir = std::path::Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/src/spatial"));
    let sources = rust_sources(dir).unwrap();
    for path in &sources {
        let src = std::fs::read_to_string(path).unwrap();
        for line in src.lines().map(str::trim) {
            if let Some(path_used) = line.strip_prefix("use ").and_then(|l| l.strip_suffix(';'))
                && path_used.starts_with("crate::")
            {
                assert!(
                    ALLOWED_IN_SPATIAL.contains(&path_used),
                    "{} imports `{path_used}`",
                    path.display()
                );
            }
            for forbidden in [
                "crate::bodies",
                "crate::operational",
                "crate::kinematics::chain",
                "crate::noc",
                "crate::joint_space",
                "crate::formulation",
                "crate::lagrangian",
            ] {
                assert!(
                    !line.contains(forbidden) || line.starts_with("///") || line.starts_with("//!"),
                    "{} uses `{forbidden}`: {line}",
                    path.display()
                );
            }
        }
    }
    assert!(sources.len() >= 4, "the spatial model's files are found");
}

/// Every `.rs` file under `dir`, submodules' folders included, sorted.
fn rust_sources(dir: &std::path::Path) -> std::io::Result<Vec<std::path::PathBuf>> {
    let mut found = Vec::new();
    for entry in std::fs::read_dir(dir)? {
        let path = entry?.path();
        if path.is_dir() {
            found.extend(rust_sources(&path)?);
        } else if path.extension().is_some_and(|e| e == "rs") {
            found.push(path);
        }
    }
    found.sort();
    Ok(found)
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
