//! URDF: the platform is the root link (a floating base), each chain two
//! `continuous` joints. Links' frames are those of [`RobotDescription`];
//! inertias are written about each centre of mass in the link's axes, as
//! the URDF specification reads `<inertial>`.

use std::fmt::Write as _;

use crate::xml::{checked_name, comment, num, vec3};
use crate::{Body, Collision, Joint, RobotDescription, Shape};

/// The robot as a URDF document.
#[must_use]
pub fn to_urdf(robot: &RobotDescription) -> String {
    let mut out = String::from("<?xml version=\"1.0\"?>\n");
    comment(&mut out, "", &header(robot));
    out.push_str("<robot name=\"caster\">\n");
    for body in &robot.bodies {
        write_link(&mut out, body);
    }
    for joint in &robot.joints {
        write_joint(&mut out, robot, joint);
    }
    out.push_str("</robot>\n");
    out
}

fn header(robot: &RobotDescription) -> String {
    format!(
        "The three-caster robot of Chung, Yi, Kim and Lee, written by caster-validate from {}.\n\
         Root link `platform` (a floating base): its frame at the platform centre C, at the\n\
         steering-joint height; place it at {} (m), heading {} rad.\n\
         Joint zero is the exported steering configuration; positive rates are the paper's phi_dot and theta_dot.\n\
         Not expressible in URDF (docs/export.md): the wheel friction ({}), and that the bumper\n\
         touches only walls and the wheels only the ground: a loader must filter those contacts.",
        robot.made_from,
        vec3(robot.root_position_m),
        num(robot.root_heading_rad),
        num(robot.wheel_friction),
    )
}

fn write_link(out: &mut String, body: &Body) {
    let i = &body.inertial;
    let [ixx, iyy, izz] = i.principal_inertia_kg_m2;
    let _ = writeln!(out, "  <link name=\"{}\">", checked_name(&body.name));
    out.push_str("    <inertial>\n");
    let _ = writeln!(
        out,
        "      <origin xyz=\"{}\" rpy=\"0 0 0\"/>",
        vec3(i.com_in_body_m)
    );
    let _ = writeln!(out, "      <mass value=\"{}\"/>", num(i.mass_kg));
    let _ = writeln!(
        out,
        "      <inertia ixx=\"{}\" ixy=\"0\" ixz=\"0\" iyy=\"{}\" iyz=\"0\" izz=\"{}\"/>",
        num(ixx),
        num(iyy),
        num(izz)
    );
    out.push_str("    </inertial>\n");
    for collision in &body.collisions {
        write_collision(out, collision);
    }
    out.push_str("  </link>\n");
}

fn write_collision(out: &mut String, c: &Collision) {
    // URDF's cylinder runs along its frame's z: turned onto y (roll π/2),
    // then about z by the axis's yaw (rpy is fixed-axis: Rz(yaw)·Rx(π/2)).
    let (geometry, rpy) = match c.shape {
        Shape::Sphere { radius_m } => (
            format!("<sphere radius=\"{}\"/>", num(radius_m)),
            "0 0 0".to_owned(),
        ),
        Shape::Cylinder {
            radius_m,
            length_m,
            axis_yaw_rad,
        } => (
            format!(
                "<cylinder radius=\"{}\" length=\"{}\"/>",
                num(radius_m),
                num(length_m)
            ),
            format!("1.5707963267948966 0 {}", num(axis_yaw_rad)),
        ),
    };
    let _ = writeln!(out, "    <collision name=\"{}\">", checked_name(&c.name));
    let _ = writeln!(
        out,
        "      <origin xyz=\"{}\" rpy=\"{rpy}\"/>",
        vec3(c.centre_in_body_m)
    );
    let _ = writeln!(out, "      <geometry>{geometry}</geometry>");
    out.push_str("    </collision>\n");
}

fn write_joint(out: &mut String, robot: &RobotDescription, joint: &Joint) {
    let _ = writeln!(
        out,
        "  <joint name=\"{}\" type=\"continuous\">",
        checked_name(&joint.name)
    );
    let _ = writeln!(
        out,
        "    <parent link=\"{}\"/>",
        robot.bodies[joint.parent].name
    );
    let _ = writeln!(
        out,
        "    <child link=\"{}\"/>",
        robot.bodies[joint.child].name
    );
    let _ = writeln!(
        out,
        "    <origin xyz=\"{}\" rpy=\"0 0 {}\"/>",
        vec3(joint.origin_in_parent_m),
        num(joint.yaw_in_parent_rad)
    );
    let _ = writeln!(out, "    <axis xyz=\"{}\"/>", vec3(joint.axis_in_child));
    out.push_str("  </joint>\n");
}
