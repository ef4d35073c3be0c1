//! The three-caster robot written as a robot-description file: URDF for
//! ROS, Gazebo, Drake and Rapier's own loader (`rapier3d-urdf`), MJCF for
//! MuJoCo (and `rapier3d-mjcf`).
//!
//! Both files come from one [`RobotDescription`], built from
//! [`RobotParams`] and [`EngineSettings`] exactly as `caster-sim` builds the
//! robot in Rapier (`docs/simulation.md`): seven bodies (platform, three
//! steering links, three wheels), each body's frame, mass, centre of mass
//! and principal inertia, two revolute joints per chain, the wheels'
//! collision shapes and the bumper. The round-trip tests load the files
//! back with Rapier's loaders and check the body poses and mass properties
//! against the hand-built robot and the kinetic energy at placement against
//! `½uᵀ[I_uu]u` (`tests/round_trip.rs`); `docs/export.md` says what each file
//! holds and what it cannot.

use caster_model::RobotParams;
use caster_model::kinematics::CHAINS;
use caster_sim::{
    Bumper, EngineSettings, Outline, Placement, RootMode, SimError, SimRobot, WheelShape,
};

mod mjcf;
mod urdf;
mod xml;

pub use mjcf::to_mjcf;
pub use urdf::to_urdf;

/// The file formats `caster export` writes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Format {
    /// URDF (ROS's Unified Robot Description Format).
    Urdf,
    /// MJCF (MuJoCo's XML format), a whole scene: floor, robot, options.
    Mjcf,
}

impl Format {
    /// The file's text for a description.
    #[must_use]
    pub fn write(self, robot: &RobotDescription) -> String {
        match self {
            Self::Urdf => to_urdf(robot),
            Self::Mjcf => to_mjcf(robot),
        }
    }
}

/// What the robot is exported from: the same inputs `SimRobot::build` takes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExportSpec<'a> {
    /// The robot.
    pub params: &'a RobotParams,
    /// Wheel shape and friction, bumper clearance, root, gravity, time step.
    pub settings: &'a EngineSettings,
    /// Where the robot stands; its steering angles are the joints' zero.
    pub placement: &'a Placement,
    /// The bumper's centre in the body frame (m), as in `SimRobot::build`.
    pub bumper_centre_in_body_m: [f64; 2],
}

/// A body's mass properties in its own frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Inertial {
    /// Mass (kg).
    pub mass_kg: f64,
    /// Centre of mass in the body's frame (m).
    pub com_in_body_m: [f64; 3],
    /// Principal moments about the centre of mass along the body frame's
    /// axes (kg·m²): every body's tensor is diagonal in its own frame.
    pub principal_inertia_kg_m2: [f64; 3],
}

/// A collision shape.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shape {
    /// A ball (the bumper, or a ball wheel).
    Sphere {
        /// Radius (m).
        radius_m: f64,
    },
    /// A cylinder: a wheel, its axis along the body frame's y (the axle),
    /// or an edge of a rounded-triangle bumper, its axis along the edge.
    Cylinder {
        /// Radius (m).
        radius_m: f64,
        /// Length along the axis (m).
        length_m: f64,
        /// The axis: the body frame's y turned about z by this angle (rad;
        /// 0 for a wheel).
        axis_yaw_rad: f64,
    },
}

/// What a collision shape may touch: the simulated robot's collision
/// groups (`caster-sim`), written into MJCF's `contype`/`conaffinity`
/// (URDF has no filter: `docs/export.md`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    /// The bumper touches only walls.
    Bumper,
    /// A wheel touches only the ground.
    Wheel,
}

/// One collision shape of a body.
#[derive(Debug, Clone, PartialEq)]
pub struct Collision {
    /// Its name in the file: `bumper` (a ball bumper), `bumper_corner_k`
    /// and `bumper_edge_k` (a rounded triangle's parts), or the wheel's
    /// body name.
    pub name: String,
    /// What it may touch.
    pub role: Role,
    /// Its shape.
    pub shape: Shape,
    /// Its centre in the body's frame (m).
    pub centre_in_body_m: [f64; 3],
}

/// One body.
#[derive(Debug, Clone, PartialEq)]
pub struct Body {
    /// Its name in the file (`platform`, `link_1`, …, `wheel_3`).
    pub name: String,
    /// Mass properties.
    pub inertial: Inertial,
    /// Its collision shapes (links have none; the platform's are the
    /// bumper's parts; a wheel has one).
    pub collisions: Vec<Collision>,
}

/// One revolute joint: the child's frame sits at `origin_in_parent_m`,
/// turned by `yaw_in_parent_rad` about the parent's z, and turns about
/// `axis_in_child` (a unit vector, the same in the joint frame).
#[derive(Debug, Clone, PartialEq)]
pub struct Joint {
    /// Its name in the file (`steer_1`, `spin_1`, …).
    pub name: String,
    /// Index of the parent in [`RobotDescription::bodies`].
    pub parent: usize,
    /// Index of the child in [`RobotDescription::bodies`].
    pub child: usize,
    /// The child's frame origin in the parent's frame (m).
    pub origin_in_parent_m: [f64; 3],
    /// The child's frame turned about the parent's z (rad).
    pub yaw_in_parent_rad: f64,
    /// The joint axis in the child's frame; a positive joint rate is the
    /// paper's `φ̇_i` (steering) or `θ̇_i` (spin).
    pub axis_in_child: [f64; 3],
}

/// The robot as a tree of bodies and joints, everything a robot-description
/// file needs; body 0 is the platform, the root.
#[derive(Debug, Clone, PartialEq)]
pub struct RobotDescription {
    /// Platform, links 1–3, wheels 1–3, in that order.
    pub bodies: Vec<Body>,
    /// For each chain `i`: `steer_i` (platform → link) then `spin_i` (link → wheel).
    pub joints: Vec<Joint>,
    /// The platform frame in the world: `C` at the steering-joint height `r + h` (m).
    pub root_position_m: [f64; 3],
    /// The platform's heading `β` (rad).
    pub root_heading_rad: f64,
    /// Whether the root is free or held level (MJCF writes the hold as joints).
    pub root: RootMode,
    /// Wheel–ground friction coefficient.
    pub wheel_friction: f64,
    /// Gravity (m/s², downwards).
    pub gravity_m_per_s2: f64,
    /// The engine time step (s), written into MJCF's options.
    pub dt_s: f64,
    /// What the file was made from, for its header comment.
    pub made_from: String,
}

impl RobotDescription {
    /// Describe the robot `SimRobot::build` would build from `spec`.
    ///
    /// # Errors
    /// Invalid parameters or settings ([`SimError::Params`], [`SimError::Settings`]).
    pub fn new(spec: &ExportSpec<'_>, made_from: &str) -> Result<Self, SimError> {
        spec.params.validate()?;
        spec.settings.validate()?;
        let mut bodies = vec![platform(spec)?];
        bodies.extend((0..CHAINS).map(|i| link(spec.params, i)));
        bodies.extend((0..CHAINS).map(|i| wheel(spec.params, spec.settings, i)));
        let joints = (0..CHAINS)
            .flat_map(|i| chain_joints(spec.params, spec.placement.phi_rad[i], i))
            .collect();
        let [x, y] = spec.placement.position_m;
        Ok(Self {
            bodies,
            joints,
            root_position_m: [x, y, SimRobot::platform_height_m(spec.params)],
            root_heading_rad: spec.placement.heading_rad,
            root: spec.settings.root,
            wheel_friction: spec.settings.wheel_friction,
            gravity_m_per_s2: spec.settings.gravity_m_per_s2,
            dt_s: spec.settings.dt_s,
            made_from: made_from.to_owned(),
        })
    }

    /// The joints out of `body` (to its children), in file order.
    fn children(&self, body: usize) -> impl Iterator<Item = &Joint> {
        self.joints.iter().filter(move |j| j.parent == body)
    }
}

/// Body 0: the platform at `C`, its centre of mass on the vertical through
/// `C`, roll/pitch inertia the setting's or a disc's; the bumper's parts.
fn platform(spec: &ExportSpec<'_>) -> Result<Body, SimError> {
    let params = spec.params;
    let i_rp = spec
        .settings
        .platform_roll_pitch_inertia_kg_m2
        .unwrap_or_else(|| params.platform_inertia_roll_pitch_kg_m2());
    let bumper = Bumper::new(params, spec.settings, spec.bumper_centre_in_body_m)?;
    Ok(Body {
        name: "platform".to_owned(),
        inertial: Inertial {
            mass_kg: params.platform_mass_kg,
            com_in_body_m: [0.0, 0.0, params.platform_com_offset_m()],
            principal_inertia_kg_m2: [i_rp, i_rp, params.platform_inertia_vertical_kg_m2()],
        },
        collisions: bumper_parts(&bumper),
    })
}

/// The bumper as shapes every format has: the ball as one sphere; the
/// rounded triangle as a sphere at each corner and a cylinder along each
/// edge, which together have the rounded triangle's outline in every
/// horizontal direction (its outline is their union's), so a vertical wall
/// meets them where it meets the rounded triangle. A corner hit touches the
/// corner's sphere alone: an edge's cylinder ends in a disc whose rim stays
/// `ρ(1 − cos θ)` from the wall, `θ` the wall's angle from the edge's normal.
fn bumper_parts(bumper: &Bumper) -> Vec<Collision> {
    let [cx, cy, cz] = bumper.centre_in_body_m;
    let part = |name: String, shape, [x, y]: [f64; 2]| Collision {
        name,
        role: Role::Bumper,
        shape,
        centre_in_body_m: [cx + x, cy + y, cz],
    };
    match bumper.outline {
        Outline::Ball => vec![part(
            "bumper".to_owned(),
            Shape::Sphere {
                radius_m: bumper.radius_m,
            },
            [0.0, 0.0],
        )],
        Outline::RoundedTriangle {
            corners_m,
            corner_radius_m,
        } => {
            let corners = corners_m.iter().enumerate().map(|(k, &corner)| {
                let shape = Shape::Sphere {
                    radius_m: corner_radius_m,
                };
                part(format!("bumper_corner_{}", k + 1), shape, corner)
            });
            let edges = (0..CHAINS).map(|k| {
                let [ax, ay] = corners_m[k];
                let [bx, by] = corners_m[(k + 1) % CHAINS];
                let shape = Shape::Cylinder {
                    radius_m: corner_radius_m,
                    length_m: (bx - ax).hypot(by - ay),
                    axis_yaw_rad: (by - ay).atan2(bx - ax) - std::f64::consts::FRAC_PI_2,
                };
                let middle = [0.5 * (ax + bx), 0.5 * (ay + by)];
                part(format!("bumper_edge_{}", k + 1), shape, middle)
            });
            corners.chain(edges).collect()
        }
    }
}

/// Body `1 + i`: steering link `i`, its frame on the steering axis at the
/// platform's height, x along the link; centre of mass `d − p` along it and
/// `h/2` below.
fn link(params: &RobotParams, i: usize) -> Body {
    Body {
        name: format!("link_{}", i + 1),
        inertial: Inertial {
            mass_kg: params.link_mass_kg,
            com_in_body_m: [params.d_m - params.p_m, 0.0, -params.h_m / 2.0],
            principal_inertia_kg_m2: params.link_inertia_kg_m2,
        },
        collisions: Vec::new(),
    }
}

/// Body `4 + i`: wheel `i`, its frame at the wheel centre `O_i` with the
/// link's axes (y the axle).
fn wheel(params: &RobotParams, settings: &EngineSettings, i: usize) -> Body {
    let radius_m = params.r_m;
    let shape = match settings.wheel_shape {
        WheelShape::Ball => Shape::Sphere { radius_m },
        WheelShape::Cylinder => Shape::Cylinder {
            radius_m,
            length_m: SimRobot::wheel_width_m(params),
            axis_yaw_rad: 0.0,
        },
    };
    let name = format!("wheel_{}", i + 1);
    Body {
        name: name.clone(),
        inertial: Inertial {
            mass_kg: params.wheel_mass_kg,
            com_in_body_m: [0.0; 3],
            principal_inertia_kg_m2: params.wheel_inertia_kg_m2,
        },
        collisions: vec![Collision {
            name,
            role: Role::Wheel,
            shape,
            centre_in_body_m: [0.0; 3],
        }],
    }
}

/// Chain `i`'s two joints: steering about the vertical at `A_i` (axis −z, so
/// a positive rate increases `φ_i`: the link points along `(cos φ, −sin φ)`),
/// and spin about the axle at `O_i = A_i + d e − h z` (axis +y, rolling
/// forward along `e`).
fn chain_joints(params: &RobotParams, phi_rad: f64, i: usize) -> [Joint; 2] {
    let [ax, ay] = params.steering_axis_in_body(i);
    let (link, wheel) = (1 + i, 1 + CHAINS + i);
    [
        Joint {
            name: format!("steer_{}", i + 1),
            parent: 0,
            child: link,
            origin_in_parent_m: [ax, ay, 0.0],
            yaw_in_parent_rad: -phi_rad,
            axis_in_child: [0.0, 0.0, -1.0],
        },
        Joint {
            name: format!("spin_{}", i + 1),
            parent: link,
            child: wheel,
            origin_in_parent_m: [params.d_m, 0.0, -params.h_m],
            yaw_in_parent_rad: 0.0,
            axis_in_child: [0.0, 1.0, 0.0],
        },
    ]
}
