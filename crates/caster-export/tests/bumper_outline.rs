//! A rounded-triangle bumper survives export: loaded back with Rapier's own
//! f32 loaders, the platform's spheres and cylinders reach, in every
//! horizontal direction, as far as `caster-sim`'s rounded triangle (parry's
//! `RoundShape<Triangle>`, f64) does; and where a corner meets a wall, only
//! that corner's sphere touches it, so a corner impact is one contact in
//! every engine, as in the model.
#![expect(clippy::unwrap_used)] // tests unwrap: a panic is the failure report

use std::path::Path;

use caster_export::{ExportSpec, Format, RobotDescription};
use caster_model::RobotParams;
use caster_sim::{Bumper, BumperShape, EngineSettings, Placement};
use rapier3d::prelude::*;

/// Reach (m): f32 poses and radii of lengths below 1 m round near 1e-7;
/// a wrong axis, sign or offset is a centimetre.
const REACH_TOL_M: f64 = 2e-6;
/// At a corner hit the nearest other part stays `ρ(1 − cos θ)` from the
/// wall, `θ ≥ 15°` here: over a millimetre for `ρ = 3 cm`. Anything closer
/// than this would be a second contact.
const SECOND_CONTACT_GAP_M: f64 = 5e-4;

const SHAPE: BumperShape = BumperShape::RoundedTriangle {
    corner_radius_m: 0.03,
    first_corner_deg: 90.0,
};

fn settings() -> EngineSettings {
    EngineSettings {
        bumper: SHAPE,
        ..EngineSettings::default()
    }
}

const PLACEMENT: Placement = Placement {
    position_m: [0.0, 0.0],
    heading_rad: 0.0,
    phi_rad: [0.3, 1.2, -0.7],
};

fn export(format: Format, offset: [f64; 2]) -> String {
    let params = RobotParams::default();
    let spec = ExportSpec {
        params: &params,
        settings: &settings(),
        placement: &PLACEMENT,
        bumper_centre_in_body_m: offset,
    };
    format.write(&RobotDescription::new(&spec, "the bumper-outline test").unwrap())
}

/// The platform's colliders, loaded, and the platform's height.
fn platform_colliders(format: Format, text: &str) -> (ColliderSet, Vec<ColliderHandle>, f64) {
    let (mut bodies, mut colliders) = (RigidBodySet::new(), ColliderSet::new());
    let mut multibodies = MultibodyJointSet::new();
    let platform = match format {
        Format::Urdf => {
            let z = RobotParams::default().platform_height_m() as f32;
            let options = rapier3d_urdf::UrdfLoaderOptions {
                shift: Pose::from_translation(Vector::new(0.0, 0.0, z)),
                ..Default::default()
            };
            let (robot, _) =
                rapier3d_urdf::UrdfRobot::from_str(text, options, Path::new(".")).unwrap();
            let handles = robot.insert_using_multibody_joints(
                &mut bodies,
                &mut colliders,
                &mut multibodies,
                rapier3d_urdf::UrdfMultibodyOptions::DISABLE_SELF_CONTACTS,
            );
            handles.links[0].body
        }
        Format::Mjcf => {
            let options = rapier3d_mjcf::MjcfLoaderOptions::default();
            let (robot, _) = rapier3d_mjcf::MjcfRobot::from_str(text, options, ".").unwrap();
            let k = robot
                .bodies
                .iter()
                .position(|b| b.name.as_deref() == Some("platform"))
                .unwrap();
            let mut impulse = ImpulseJointSet::new();
            let handles = robot.insert_using_multibody_joints(
                &mut bodies,
                &mut colliders,
                &mut multibodies,
                &mut impulse,
                rapier3d_mjcf::MjcfMultibodyOptions::DISABLE_SELF_CONTACTS,
            );
            handles.bodies[k].as_ref().unwrap().body
        }
    };
    let parts = bodies[platform].colliders().to_vec();
    let z = f64::from(bodies[platform].translation().z);
    (colliders, parts, z)
}

/// Each part's reach along the horizontal `dir` from the bumper's centre.
fn reaches(
    colliders: &ColliderSet,
    parts: &[ColliderHandle],
    centre: [f64; 2],
    dir: [f64; 2],
) -> Vec<f64> {
    let d = Vector::new(dir[0] as f32, dir[1] as f32, 0.0);
    parts
        .iter()
        .map(|h| {
            let c = &colliders[*h];
            let p = c
                .shape()
                .as_support_map()
                .unwrap()
                .support_point_toward(c.position(), d);
            (f64::from(p.x) - centre[0]) * dir[0] + (f64::from(p.y) - centre[1]) * dir[1]
        })
        .collect()
}

fn check(format: Format, offset: [f64; 2]) {
    let text = export(format, offset);
    let (colliders, parts, _) = platform_colliders(format, &text);
    let names: Vec<&str> = ["bumper_corner_", "bumper_edge_"].to_vec();
    for name in names {
        assert_eq!(
            text.matches(name).count(),
            3,
            "{format:?}: three {name}k parts"
        );
    }
    assert_eq!(parts.len(), 6, "{format:?}: three corners and three edges");
    let bumper = Bumper::new(&RobotParams::default(), &settings(), offset).unwrap();
    for k in 0..72 {
        let a = (5.0 * f64::from(k) + 2.5).to_radians();
        let dir = [a.cos(), a.sin()];
        let normal = [-dir[0], -dir[1]];
        let Some(margin) = bumper.edge_margin_deg(normal) else {
            panic!("a triangle has edges");
        };
        let mut r = reaches(&colliders, &parts, offset, dir);
        r.sort_by(f64::total_cmp);
        let expected = match bumper.wall_touch(normal) {
            Ok(t) => t.reach_m,
            Err(_) => continue,
        };
        let farthest = r[r.len() - 1];
        assert!(
            (farthest - expected).abs() < REACH_TOL_M,
            "{format:?} at {:.1}°: the parts reach {farthest} m, the rounded triangle {expected} m",
            a.to_degrees()
        );
        if margin >= 15.0 {
            let second = r[r.len() - 2];
            assert!(
                farthest - second > SECOND_CONTACT_GAP_M,
                "{format:?} at {:.1}°: a second part within {} m of the wall",
                a.to_degrees(),
                farthest - second
            );
        }
    }
}

#[test]
fn the_urdf_bumper_has_the_rounded_triangles_outline() {
    check(Format::Urdf, [0.0, 0.0]);
    check(Format::Urdf, [0.04, -0.02]);
}

#[test]
fn the_mjcf_bumper_has_the_rounded_triangles_outline() {
    check(Format::Mjcf, [0.0, 0.0]);
    check(Format::Mjcf, [0.04, -0.02]);
}
