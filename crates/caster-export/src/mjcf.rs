//! MJCF: a whole MuJoCo scene, the floor, the robot as nested bodies
//! (platform ⊃ link ⊃ wheel) and the options (time step, gravity). Every
//! body has an explicit `<inertial>` (geoms add no mass); the collision
//! filter is the simulated robot's, in `contype`/`conaffinity` bits:
//! ground 1, wheels 2, bumper 4, walls 8 (a wall the user adds takes
//! `contype="8" conaffinity="4"`).

use std::fmt::Write as _;

use caster_sim::RootMode;

use crate::xml::{checked_name, comment, num, vec3};
use crate::{Body, Collision, RobotDescription, Role, Shape};

/// `contype`/`conaffinity` of the ground: it touches the wheels only.
const GROUND_BITS: (u32, u32) = (1, 2);

/// The robot and its floor as an MJCF document.
#[must_use]
pub fn to_mjcf(robot: &RobotDescription) -> String {
    let mut out = String::from("<mujoco model=\"caster\">\n");
    comment(&mut out, "  ", &header(robot));
    out.push_str("  <compiler angle=\"radian\" eulerseq=\"xyz\"/>\n");
    let _ = writeln!(
        out,
        "  <option timestep=\"{}\" gravity=\"0 0 {}\"/>",
        num(robot.dt_s),
        num(-robot.gravity_m_per_s2)
    );
    out.push_str("  <worldbody>\n");
    let _ = writeln!(
        out,
        "    <geom name=\"ground\" type=\"plane\" size=\"0 0 1\" contype=\"{}\" conaffinity=\"{}\" friction=\"{}\"/>",
        GROUND_BITS.0,
        GROUND_BITS.1,
        friction(robot.wheel_friction)
    );
    write_body(&mut out, robot, 0, 2);
    out.push_str("  </worldbody>\n</mujoco>\n");
    out
}

fn header(robot: &RobotDescription) -> String {
    format!(
        "The three-caster robot of Chung, Yi, Kim and Lee, written by caster-validate from {}.\n\
         Joint zero is the exported steering configuration; positive rates are the paper's phi_dot and theta_dot.\n\
         Contacts keep MuJoCo's default solref/solimp: MuJoCo has no restitution coefficient (docs/export.md).",
        robot.made_from
    )
}

/// Sliding friction `μ`, and no torsional or rolling friction (the
/// simulated wheels have none).
fn friction(mu: f64) -> String {
    format!("{} 0 0", num(mu))
}

/// Body `index` and, nested inside it, its children.
fn write_body(out: &mut String, robot: &RobotDescription, index: usize, depth: usize) {
    let pad = "  ".repeat(depth);
    let body = &robot.bodies[index];
    let (pos, yaw) = match robot.joints.iter().find(|j| j.child == index) {
        Some(j) => (j.origin_in_parent_m, j.yaw_in_parent_rad),
        None => (robot.root_position_m, robot.root_heading_rad),
    };
    let _ = writeln!(
        out,
        "{pad}<body name=\"{}\" pos=\"{}\" euler=\"0 0 {}\">",
        checked_name(&body.name),
        vec3(pos),
        num(yaw)
    );
    write_joints(out, robot, index, &pad);
    write_inertial(out, body, &pad);
    for collision in &body.collisions {
        write_geom(out, collision, robot.wheel_friction, &pad);
    }
    let children: Vec<usize> = robot.children(index).map(|j| j.child).collect();
    for child in children {
        write_body(out, robot, child, depth + 1);
    }
    let _ = writeln!(out, "{pad}</body>");
}

/// The joint that makes `index` move: a free joint for the root (or, held
/// level, slides along world x, y, z and a hinge about z), else its revolute.
fn write_joints(out: &mut String, robot: &RobotDescription, index: usize, pad: &str) {
    if let Some(j) = robot.joints.iter().find(|j| j.child == index) {
        let _ = writeln!(
            out,
            "{pad}  <joint name=\"{}\" type=\"hinge\" axis=\"{}\"/>",
            checked_name(&j.name),
            vec3(j.axis_in_child)
        );
        return;
    }
    match robot.root {
        RootMode::Free => {
            let _ = writeln!(out, "{pad}  <freejoint name=\"root\"/>");
        }
        RootMode::HeldLevel => {
            // Joint axes are in the body's frame, which the file turns by
            // the heading: world x and y are these (the slides come before
            // the hinge, so they do not turn with it).
            let (s, c) = robot.root_heading_rad.sin_cos();
            for (name, kind, axis) in [
                ("root_x", "slide", [c, 0.0 - s, 0.0]),
                ("root_y", "slide", [s, c, 0.0]),
                ("root_z", "slide", [0.0, 0.0, 1.0]),
                ("root_yaw", "hinge", [0.0, 0.0, 1.0]),
            ] {
                let _ = writeln!(
                    out,
                    "{pad}  <joint name=\"{name}\" type=\"{kind}\" axis=\"{}\"/>",
                    vec3(axis)
                );
            }
        }
    }
}

fn write_inertial(out: &mut String, body: &Body, pad: &str) {
    let i = &body.inertial;
    let _ = writeln!(
        out,
        "{pad}  <inertial pos=\"{}\" mass=\"{}\" diaginertia=\"{}\"/>",
        vec3(i.com_in_body_m),
        num(i.mass_kg),
        vec3(i.principal_inertia_kg_m2)
    );
}

fn write_geom(out: &mut String, c: &Collision, mu: f64, pad: &str) {
    // MJCF's cylinder runs along its frame's z (size: radius, half-length):
    // turned onto y, then about z by the axis's yaw. MJCF's default euler
    // sequence is intrinsic x-y-z, Rx(a)·Ry(b)·Rz(c), which takes z to
    // (sin b, −sin a cos b, cos a cos b): with a = π/2, b = yaw, the axle y
    // turned by yaw (reversed, which a cylinder does not mind).
    let name = &c.name;
    let (shape, euler) = match c.shape {
        Shape::Sphere { radius_m } => (
            format!("type=\"sphere\" size=\"{}\"", num(radius_m)),
            "0 0 0".to_owned(),
        ),
        Shape::Cylinder {
            radius_m,
            length_m,
            axis_yaw_rad,
        } => (
            format!(
                "type=\"cylinder\" size=\"{} {}\"",
                num(radius_m),
                num(0.5 * length_m)
            ),
            format!("1.5707963267948966 {} 0", num(axis_yaw_rad)),
        ),
    };
    let ((contype, conaffinity), mu) = match c.role {
        Role::Bumper => ((4, 8), 0.0),
        Role::Wheel => ((GROUND_BITS.1, GROUND_BITS.0), mu),
    };
    let _ = writeln!(
        out,
        "{pad}  <geom name=\"{}\" {shape} pos=\"{}\" euler=\"{euler}\" contype=\"{contype}\" conaffinity=\"{conaffinity}\" friction=\"{}\"/>",
        checked_name(name),
        vec3(c.centre_in_body_m),
        friction(mu)
    );
}
