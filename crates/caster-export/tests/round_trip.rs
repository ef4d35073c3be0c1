//! The exported files hold the simulated robot: loaded back with Rapier's
//! own loaders (`rapier3d-urdf`, `rapier3d-mjcf`, both f32-only), every
//! body stands where `caster-sim`'s hand-built f64 robot has it, with its
//! mass and inertia tensor, and with the wheels rolling the engine's kinetic
//! energy is the model's `½uᵀ[I_uu]u` and no wheel slips: the placement
//! identity, now through a file and a loader and in single precision.
#![expect(clippy::unwrap_used)] // tests unwrap: a panic is the failure report

use std::path::Path;

use caster_export::{ExportSpec, Format, RobotDescription};
use caster_model::kinematics::{CHAINS, chain_rates};
use caster_model::{RobotParams, WheelDynamics, operational::operational_inertia};
use caster_sim::{EngineSettings, Placement, RootMode, SimRobot, WheelShape};
use nalgebra::{Matrix3, Vector3};
use proptest::prelude::*;
use rapier3d::prelude::*;

/// Body positions (m) and orientations (rad): f32 carries 7 digits, and a
/// body's pose is a product of two or three f32 transforms of lengths below
/// 1 m, so rounding is near 1e-7; a wrong frame, sign or offset is 1e-2.
const POSE_TOL: f64 = 2e-6;
/// Mass and inertia, relative: each is one f64 → f32 rounding (6e-8), and a
/// rotation of the tensor to the world in f32.
const MASS_REL_TOL: f64 = 1e-6;
/// Kinetic energy at placement, relative: sums of products of f32 numbers
/// of order 100 rad/s × 0.025 m, each good to 1e-7; a wrong inertia, axis
/// or sign is order one. (The f64 robot meets 1e-9: `caster-sim`.)
const KE_REL_TOL: f64 = 2e-5;
/// Contact-point slip (m/s): f32 rounding of wheel speeds of 1 m/s.
const SLIP_TOL: f64 = 2e-5;

/// The seven bodies of a loaded robot: platform, links, wheels.
struct Loaded {
    bodies: RigidBodySet,
    multibodies: MultibodyJointSet,
    handles: [RigidBodyHandle; 7],
}

fn spec_parts(root: RootMode, shape: WheelShape) -> (RobotParams, EngineSettings) {
    let settings = EngineSettings {
        root,
        wheel_shape: shape,
        ..EngineSettings::default()
    };
    (RobotParams::default(), settings)
}

fn export(format: Format, settings: &EngineSettings, placement: &Placement) -> String {
    let params = RobotParams::default();
    let spec = ExportSpec {
        params: &params,
        settings,
        placement,
        bumper_centre_in_body_m: [0.0, 0.0],
    };
    format.write(&RobotDescription::new(&spec, "the round-trip test").unwrap())
}

fn v3f(v: [f64; 3]) -> Vector {
    Vector::new(v[0] as f32, v[1] as f32, v[2] as f32)
}

/// Where the loaded URDF bodies' inertia tensors come from.
#[derive(Clone, Copy, PartialEq)]
enum Tensors {
    /// As `rapier3d-urdf` set them.
    AsLoaded,
    /// Re-set from the parsed file's `<inertial>` principal moments: the
    /// loader's decomposition permutes small tensors' axes
    /// (`docs/upstream/parry-small-inertia-eigenvectors.md`).
    FromFile,
}

fn load_urdf(text: &str, placement: &Placement, z: f64) -> Loaded {
    load_urdf_with(text, placement, z, Tensors::FromFile)
}

fn load_urdf_with(text: &str, placement: &Placement, z: f64, tensors: Tensors) -> Loaded {
    let [x, y] = placement.position_m;
    let options = rapier3d_urdf::UrdfLoaderOptions {
        shift: Pose::from_parts(
            v3f([x, y, z]),
            Rotation::from_rotation_z(placement.heading_rad as f32),
        ),
        ..Default::default()
    };
    let (robot, file) = rapier3d_urdf::UrdfRobot::from_str(text, options, Path::new(".")).unwrap();
    let (mut bodies, mut colliders) = (RigidBodySet::new(), ColliderSet::new());
    let mut multibodies = MultibodyJointSet::new();
    let handles = robot.insert_using_multibody_joints(
        &mut bodies,
        &mut colliders,
        &mut multibodies,
        rapier3d_urdf::UrdfMultibodyOptions::DISABLE_SELF_CONTACTS,
    );
    if tensors == Tensors::FromFile {
        for (link, handle) in file.links.iter().zip(&handles.links) {
            let i = &link.inertial;
            let [x, y, z] = i.origin.xyz.0;
            let principal = v3f([i.inertia.ixx, i.inertia.iyy, i.inertia.izz]);
            let mp = MassProperties::new(v3f([x, y, z]), i.mass.value as f32, principal);
            bodies[handle.body].set_additional_mass_properties(mp, false);
        }
    }
    assert!(
        handles.joints.iter().all(|j| j.joint.is_some()),
        "a joint was refused"
    );
    let body = |k: usize| handles.links[k].body;
    finish(
        Loaded {
            bodies,
            multibodies,
            handles: std::array::from_fn(body),
        },
        &colliders,
    )
}

fn load_mjcf(text: &str) -> Loaded {
    let options = rapier3d_mjcf::MjcfLoaderOptions::default();
    let (robot, _) = rapier3d_mjcf::MjcfRobot::from_str(text, options, ".").unwrap();
    let names: Vec<Option<String>> = robot.bodies.iter().map(|b| b.name.clone()).collect();
    let joint_names: Vec<Option<String>> = robot.joints.iter().map(|j| j.name.clone()).collect();
    let (mut bodies, mut colliders) = (RigidBodySet::new(), ColliderSet::new());
    let (mut multibodies, mut impulse) = (MultibodyJointSet::new(), ImpulseJointSet::new());
    let handles = robot.insert_using_multibody_joints(
        &mut bodies,
        &mut colliders,
        &mut multibodies,
        &mut impulse,
        rapier3d_mjcf::MjcfMultibodyOptions::DISABLE_SELF_CONTACTS,
    );
    let body = |name: &str| {
        let k = names
            .iter()
            .position(|n| n.as_deref() == Some(name))
            .unwrap();
        handles.bodies[k].as_ref().unwrap().body
    };
    for i in 1..=CHAINS {
        for name in [format!("steer_{i}"), format!("spin_{i}")] {
            let k = joint_names
                .iter()
                .position(|n| n.as_deref() == Some(&name))
                .unwrap();
            assert!(handles.joints[k].joint.is_some(), "{name} was refused");
        }
    }
    let order = [
        "platform", "link_1", "link_2", "link_3", "wheel_1", "wheel_2", "wheel_3",
    ];
    finish(
        Loaded {
            bodies,
            multibodies,
            handles: order.map(body),
        },
        &colliders,
    )
}

/// Mass properties from the loader's `additional_mass_properties`, and the
/// multibody's kinematics brought up to date, as `caster-sim` does at build.
fn finish(mut loaded: Loaded, colliders: &ColliderSet) -> Loaded {
    for h in loaded.handles {
        loaded.bodies[h].recompute_mass_properties_from_colliders(colliders);
    }
    let link = *loaded
        .multibodies
        .rigid_body_link(loaded.handles[0])
        .unwrap();
    let mb = loaded
        .multibodies
        .get_multibody_mut(link.multibody)
        .unwrap();
    mb.forward_kinematics(&loaded.bodies, true);
    mb.update_rigid_bodies(&mut loaded.bodies, true);
    loaded
}

fn pose64(p: &Pose) -> ([f64; 3], [f64; 4]) {
    let t = p.translation;
    let r = p.rotation;
    (
        [t.x.into(), t.y.into(), t.z.into()],
        [r.w.into(), r.x.into(), r.y.into(), r.z.into()],
    )
}

/// Every body's centre of mass, orientation, mass and world inertia tensor
/// against the hand-built f64 robot at the same placement.
fn check_bodies(
    loaded: &Loaded,
    params: &RobotParams,
    settings: &EngineSettings,
    placement: &Placement,
) -> Result<(), TestCaseError> {
    let robot = SimRobot::new(params, settings, placement).unwrap();
    let (platform, links, wheels) = robot.body_poses();
    let com_offset = [0.0, 0.0, params.platform_com_offset_m()];
    let i_rp = params.platform_inertia_roll_pitch_kg_m2();
    let expected: Vec<(caster_sim::Pose, [f64; 3], f64, [f64; 3])> = std::iter::once((
        platform,
        com_offset,
        params.platform_mass_kg,
        [i_rp, i_rp, params.platform_inertia_vertical_kg_m2()],
    ))
    .chain(
        links
            .iter()
            .map(|p| (*p, [0.0; 3], params.link_mass_kg, params.link_inertia_kg_m2)),
    )
    .chain(wheels.iter().map(|p| {
        (
            *p,
            [0.0; 3],
            params.wheel_mass_kg,
            params.wheel_inertia_kg_m2,
        )
    }))
    .collect();
    for (k, (pose, com, mass, inertia)) in expected.iter().enumerate() {
        let rb = &loaded.bodies[loaded.handles[k]];
        let c = pose.translation + pose.rotation * rapier3d_f64::math::Vector::from(*com);
        let got_c = rb.center_of_mass();
        for (a, b) in [(got_c.x, c.x), (got_c.y, c.y), (got_c.z, c.z)] {
            prop_assert!(
                (f64::from(a) - b).abs() < POSE_TOL,
                "body {k}: centre of mass {got_c:?} vs {c:?}"
            );
        }
        // Orientation: the loaded body frame turns the world into the body's
        // axes as the hand-built one (link and wheel frames share axes).
        let (_, q32) = pose64(rb.position());
        let q64 = pose.rotation;
        let angle = rotation_between([q64.w, q64.x, q64.y, q64.z], q32);
        prop_assert!(angle < POSE_TOL, "body {k}: orientation off by {angle} rad");
        prop_assert!(
            (f64::from(rb.mass()) - mass).abs() <= MASS_REL_TOL * mass,
            "body {k}: mass {} vs {mass}",
            rb.mass()
        );
        let world = world_inertia(rb);
        let r = rotation_matrix(q64.w, [q64.x, q64.y, q64.z]);
        let want = r * Matrix3::from_diagonal(&Vector3::from(*inertia)) * r.transpose();
        let scale = inertia.iter().copied().fold(0.0, f64::max);
        prop_assert!(
            (world - want).abs().max() <= MASS_REL_TOL * scale,
            "body {k}: inertia\n{world}\nvs\n{want}"
        );
    }
    Ok(())
}

/// The angle of the rotation from `a` to `b` (unit quaternions, w first),
/// well conditioned near zero: `2·atan2(|v|, |w|)` of `a⁻¹b`.
fn rotation_between(a: [f64; 4], b: [f64; 4]) -> f64 {
    let q = |x: [f64; 4]| nalgebra::Quaternion::new(x[0], x[1], x[2], x[3]);
    let rel = q(a).conjugate() * q(b);
    2.0 * rel.imag().norm().atan2(rel.w.abs())
}

fn rotation_matrix(w: f64, [x, y, z]: [f64; 3]) -> Matrix3<f64> {
    nalgebra::UnitQuaternion::from_quaternion(nalgebra::Quaternion::new(w, x, y, z))
        .to_rotation_matrix()
        .into_inner()
}

/// The loaded body's inertia tensor about its centre of mass in world axes.
fn world_inertia(rb: &RigidBody) -> Matrix3<f64> {
    let mp = &rb.mass_properties().local_mprops;
    let frame = rb.position().rotation * mp.principal_inertia_local_frame;
    let r = rotation_matrix(
        frame.w.into(),
        [frame.x.into(), frame.y.into(), frame.z.into()],
    );
    let i = mp.principal_inertia();
    r * Matrix3::from_diagonal(&Vector3::new(i.x.into(), i.y.into(), i.z.into())) * r.transpose()
}

/// Set the loaded robot rolling with body twist `u`: chain rates from
/// Eqs. 13–15, root velocity at its centre of mass, as `caster-sim` does.
fn set_twist(loaded: &mut Loaded, params: &RobotParams, phi: &[f64; 3], heading: f64, u: [f64; 3]) {
    let rates = chain_rates(params, phi, &Vector3::from(u));
    let (s, c) = heading.sin_cos();
    let platform = loaded.handles[0];
    let com = loaded.bodies[platform].center_of_mass() - loaded.bodies[platform].translation();
    let shift = Vector::new(0.0, 0.0, u[2] as f32).cross(com);
    let dof = |mbs: &MultibodyJointSet, h: RigidBodyHandle| {
        let link = mbs.rigid_body_link(h).unwrap();
        mbs.get_multibody(link.multibody)
            .unwrap()
            .link(link.id)
            .unwrap()
            .assembly_id()
    };
    let root = dof(&loaded.multibodies, platform);
    let steer = loaded.handles[1..4]
        .iter()
        .map(|h| dof(&loaded.multibodies, *h))
        .collect::<Vec<_>>();
    let spin = loaded.handles[4..7]
        .iter()
        .map(|h| dof(&loaded.multibodies, *h))
        .collect::<Vec<_>>();
    let link = *loaded.multibodies.rigid_body_link(platform).unwrap();
    let mb = loaded
        .multibodies
        .get_multibody_mut(link.multibody)
        .unwrap();
    let mut gv = mb.generalized_velocity_mut();
    gv.fill(0.0);
    gv[root] = (c * u[0] - s * u[1]) as f32 + shift.x;
    gv[root + 1] = (s * u[0] + c * u[1]) as f32 + shift.y;
    gv[root + 5] = u[2] as f32;
    for i in 0..CHAINS {
        gv[steer[i]] = rates[i][2] as f32;
        gv[spin[i]] = rates[i][1] as f32;
    }
    mb.forward_kinematics(&loaded.bodies, true);
}

/// A body's velocity (at its centre of mass) and angular velocity from the
/// multibody's Jacobian and generalized velocities.
fn body_velocity(loaded: &Loaded, h: RigidBodyHandle) -> (Vector3<f64>, Vector3<f64>) {
    let link = loaded.multibodies.rigid_body_link(h).unwrap();
    let mb = loaded.multibodies.get_multibody(link.multibody).unwrap();
    let v = mb.body_jacobian(link.id) * mb.generalized_velocity();
    let f = |k: usize| f64::from(v[k]);
    (
        Vector3::new(f(0), f(1), f(2)),
        Vector3::new(f(3), f(4), f(5)),
    )
}

fn kinetic_energy_j(loaded: &Loaded) -> f64 {
    loaded
        .handles
        .iter()
        .map(|&h| {
            let (v, w) = body_velocity(loaded, h);
            let rb = &loaded.bodies[h];
            0.5 * f64::from(rb.mass()) * v.norm_squared() + 0.5 * w.dot(&(world_inertia(rb) * w))
        })
        .sum()
}

fn check_rolling(
    loaded: &mut Loaded,
    params: &RobotParams,
    placement: &Placement,
    u: [f64; 3],
) -> Result<(), TestCaseError> {
    set_twist(loaded, params, &placement.phi_rad, placement.heading_rad, u);
    let expected = 0.5
        * Vector3::from(u).dot(
            &(operational_inertia(params, &placement.phi_rad, WheelDynamics::Included)
                * Vector3::from(u)),
        );
    let got = kinetic_energy_j(loaded);
    prop_assert!(
        (got - expected).abs() <= KE_REL_TOL * expected.max(1e-9),
        "kinetic energy {got} J vs ½uᵀIu = {expected} J"
    );
    for &h in &loaded.handles[4..7] {
        let (v, w) = body_velocity(loaded, h);
        let at_contact = v + w.cross(&Vector3::new(0.0, 0.0, -params.r_m));
        prop_assert!(at_contact.xy().norm() < SLIP_TOL, "slip {at_contact}");
    }
    Ok(())
}

/// The loader's own tensors: right for the platform and the wheels, the
/// steering link's principal axes permuted (its moments, 2.6e-6 to
/// 1.1e-5 kg·m², are below parry's threshold). If this fails, the loader
/// keeps them now: drop `caster_sim_f32::Inertia::FromFile` and `Tensors`.
#[test]
fn rapier3d_urdf_permutes_the_links_principal_axes() {
    let (params, settings) = spec_parts(RootMode::Free, WheelShape::Ball);
    let placement = Placement {
        position_m: [0.0, 0.0],
        heading_rad: 0.0,
        phi_rad: [0.0; 3],
    };
    let text = export(Format::Urdf, &settings, &placement);
    let loaded = load_urdf_with(
        &text,
        &placement,
        params.platform_height_m(),
        Tensors::AsLoaded,
    );
    let diag = |k: usize| {
        let w = world_inertia(&loaded.bodies[loaded.handles[k]]);
        [w[(0, 0)], w[(1, 1)], w[(2, 2)]]
    };
    let close =
        |a: [f64; 3], b: [f64; 3]| (0..3).all(|k| (a[k] - b[k]).abs() <= MASS_REL_TOL * b[k]);
    assert!(
        close(diag(4), params.wheel_inertia_kg_m2),
        "wheel: {:?}",
        diag(4)
    );
    let [along, across, vertical] = params.link_inertia_kg_m2;
    assert!(
        close(diag(1), [vertical, along, across]),
        "link: {:?}, Table 1's {:?}",
        diag(1),
        params.link_inertia_kg_m2
    );
}

fn angles() -> impl Strategy<Value = [f64; 3]> {
    let a = -std::f64::consts::PI..std::f64::consts::PI;
    (a.clone(), a.clone(), a).prop_map(|(x, y, z)| [x, y, z])
}

fn twists() -> impl Strategy<Value = [f64; 3]> {
    (-2.0..2.0, -2.0..2.0, -5.0..5.0).prop_map(|(x, y, w)| [x, y, w])
}

fn shapes() -> impl Strategy<Value = WheelShape> {
    prop_oneof![Just(WheelShape::Ball), Just(WheelShape::Cylinder)]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    #[test]
    fn urdf_loads_as_the_simulated_robot(phi in angles(), u in twists(), heading in -3.0..3.0f64, shape in shapes()) {
        let (params, settings) = spec_parts(RootMode::Free, shape);
        let placement = Placement { position_m: [0.3, -0.2], heading_rad: heading, phi_rad: phi };
        let text = export(Format::Urdf, &settings, &placement);
        let mut loaded = load_urdf(&text, &placement, params.platform_height_m());
        check_bodies(&loaded, &params, &settings, &placement)?;
        check_rolling(&mut loaded, &params, &placement, u)?;
    }

    #[test]
    fn mjcf_loads_as_the_simulated_robot(phi in angles(), u in twists(), heading in -3.0..3.0f64, shape in shapes()) {
        let (params, settings) = spec_parts(RootMode::Free, shape);
        let placement = Placement { position_m: [0.3, -0.2], heading_rad: heading, phi_rad: phi };
        let text = export(Format::Mjcf, &settings, &placement);
        let mut loaded = load_mjcf(&text);
        check_bodies(&loaded, &params, &settings, &placement)?;
        check_rolling(&mut loaded, &params, &placement, u)?;
    }
}
