//! The part of URDF the harness's robot uses (`caster export urdf`): links
//! with an inertial and collisions (sphere, cylinder, box), and joints
//! (continuous, revolute, prismatic, fixed) with an origin and an axis.
//! Anything else in the file is refused by name, never guessed.

use avian3d::math::{Quaternion, Vector};

/// A pose: translation, then rotation (URDF `origin`).
#[derive(Debug, Clone, Copy)]
pub struct Pose {
    pub xyz: Vector,
    pub rot: Quaternion,
}

impl Pose {
    pub const IDENTITY: Self = Self {
        xyz: Vector::ZERO,
        rot: Quaternion::IDENTITY,
    };

    /// `self ∘ other`: `other` expressed in `self`'s parent.
    pub fn then(&self, other: &Pose) -> Pose {
        Pose {
            xyz: self.xyz + self.rot * other.xyz,
            rot: (self.rot * other.rot).normalize(),
        }
    }
}

/// A collision shape, in URDF's terms (a cylinder's axis is its frame's z).
#[derive(Debug, Clone, Copy)]
pub enum Shape {
    Sphere { radius: f64 },
    Cylinder { radius: f64, length: f64 },
    Box { size: Vector },
}

#[derive(Debug, Clone)]
pub struct Link {
    pub name: String,
    pub mass_kg: f64,
    /// Centre of mass in the link frame.
    pub com: Vector,
    /// Principal moments (the inertia is diagonal in the link frame).
    pub inertia_kg_m2: Vector,
    pub collisions: Vec<(Pose, Shape)>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointKind {
    Revolute,
    Prismatic,
    Fixed,
}

#[derive(Debug, Clone)]
pub struct Joint {
    pub name: String,
    pub kind: JointKind,
    pub parent: String,
    pub child: String,
    /// The child frame in the parent frame at zero.
    pub origin: Pose,
    /// Unit axis in the child (joint) frame.
    pub axis: Vector,
}

#[derive(Debug, Clone)]
pub struct Urdf {
    pub links: Vec<Link>,
    pub joints: Vec<Joint>,
}

fn numbers(text: &str, n: usize, what: &str) -> Result<Vec<f64>, String> {
    let v: Result<Vec<f64>, _> = text.split_whitespace().map(str::parse::<f64>).collect();
    match v {
        Ok(v) if v.len() == n && v.iter().all(|x| x.is_finite()) => Ok(v),
        _ => Err(format!(
            "{what}: expected {n} finite numbers, found `{text}`"
        )),
    }
}

fn attr<'a>(node: roxmltree::Node<'a, 'a>, name: &str, what: &str) -> Result<&'a str, String> {
    node.attribute(name)
        .ok_or_else(|| format!("{what}: no `{name}` attribute"))
}

fn number(node: roxmltree::Node, name: &str, what: &str) -> Result<f64, String> {
    Ok(numbers(attr(node, name, what)?, 1, &format!("{what} `{name}`"))?[0])
}

fn child<'a>(node: roxmltree::Node<'a, 'a>, tag: &str) -> Option<roxmltree::Node<'a, 'a>> {
    node.children().find(|c| c.has_tag_name(tag))
}

/// URDF's roll-pitch-yaw: R = Rz(yaw) Ry(pitch) Rx(roll).
fn pose(node: Option<roxmltree::Node>, what: &str) -> Result<Pose, String> {
    let Some(node) = node else {
        return Ok(Pose::IDENTITY);
    };
    let xyz = numbers(
        node.attribute("xyz").unwrap_or("0 0 0"),
        3,
        &format!("{what} xyz"),
    )?;
    let rpy = numbers(
        node.attribute("rpy").unwrap_or("0 0 0"),
        3,
        &format!("{what} rpy"),
    )?;
    let rot = Quaternion::from_rotation_z(rpy[2])
        * Quaternion::from_rotation_y(rpy[1])
        * Quaternion::from_rotation_x(rpy[0]);
    Ok(Pose {
        xyz: Vector::new(xyz[0], xyz[1], xyz[2]),
        rot: rot.normalize(),
    })
}

fn shape(geometry: roxmltree::Node, what: &str) -> Result<Shape, String> {
    let g = geometry
        .children()
        .find(roxmltree::Node::is_element)
        .ok_or_else(|| format!("{what}: an empty <geometry>"))?;
    match g.tag_name().name() {
        "sphere" => Ok(Shape::Sphere {
            radius: number(g, "radius", what)?,
        }),
        "cylinder" => Ok(Shape::Cylinder {
            radius: number(g, "radius", what)?,
            length: number(g, "length", what)?,
        }),
        "box" => {
            let s = numbers(attr(g, "size", what)?, 3, &format!("{what} box size"))?;
            Ok(Shape::Box {
                size: Vector::new(s[0], s[1], s[2]),
            })
        }
        other => Err(format!(
            "{what}: geometry <{other}>: expected a sphere, cylinder or box"
        )),
    }
}

fn link(node: roxmltree::Node) -> Result<Link, String> {
    let name = attr(node, "name", "<link>")?.to_owned();
    let what = format!("link `{name}`");
    let (mut mass_kg, mut com, mut inertia) = (0.0, Vector::ZERO, Vector::ZERO);
    if let Some(inertial) = child(node, "inertial") {
        let origin = pose(child(inertial, "origin"), &what)?;
        if origin.rot.abs_diff_eq(Quaternion::IDENTITY, 1e-15) {
            com = origin.xyz;
        } else {
            return Err(format!(
                "{what}: a rotated <inertial> origin is not supported"
            ));
        }
        mass_kg = number(
            child(inertial, "mass").ok_or(format!("{what}: no <mass>"))?,
            "value",
            &what,
        )?;
        let i = child(inertial, "inertia").ok_or(format!("{what}: no <inertia>"))?;
        for off in ["ixy", "ixz", "iyz"] {
            if number(i, off, &what)? != 0.0 {
                return Err(format!(
                    "{what}: `{off}` is not zero (a diagonal inertia is expected)"
                ));
            }
        }
        inertia = Vector::new(
            number(i, "ixx", &what)?,
            number(i, "iyy", &what)?,
            number(i, "izz", &what)?,
        );
    }
    let mut collisions = Vec::new();
    for c in node.children().filter(|c| c.has_tag_name("collision")) {
        let geometry =
            child(c, "geometry").ok_or(format!("{what}: a <collision> without <geometry>"))?;
        collisions.push((pose(child(c, "origin"), &what)?, shape(geometry, &what)?));
    }
    Ok(Link {
        name,
        mass_kg,
        com,
        inertia_kg_m2: inertia,
        collisions,
    })
}

fn joint(node: roxmltree::Node) -> Result<Joint, String> {
    let name = attr(node, "name", "<joint>")?.to_owned();
    let what = format!("joint `{name}`");
    let kind = match attr(node, "type", &what)? {
        "continuous" | "revolute" => JointKind::Revolute,
        "prismatic" => JointKind::Prismatic,
        "fixed" => JointKind::Fixed,
        other => {
            return Err(format!(
                "{what}: type `{other}`: expected continuous, revolute, prismatic or fixed"
            ));
        }
    };
    let link_of = |tag: &str| -> Result<String, String> {
        let n = child(node, tag).ok_or(format!("{what}: no <{tag}>"))?;
        Ok(attr(n, "link", &what)?.to_owned())
    };
    let axis = match child(node, "axis") {
        Some(a) => {
            let v = numbers(attr(a, "xyz", &what)?, 3, &format!("{what} axis"))?;
            Vector::new(v[0], v[1], v[2])
        }
        None => Vector::X,
    };
    if kind != JointKind::Fixed && axis.length() == 0.0 {
        return Err(format!("{what}: a zero axis"));
    }
    Ok(Joint {
        kind,
        parent: link_of("parent")?,
        child: link_of("child")?,
        origin: pose(child(node, "origin"), &what)?,
        axis: axis.normalize_or_zero(),
        name,
    })
}

/// Parse the URDF text.
pub fn parse(text: &str) -> Result<Urdf, String> {
    let doc = roxmltree::Document::parse(text).map_err(|e| format!("the URDF is not XML: {e}"))?;
    let robot = doc.root_element();
    if !robot.has_tag_name("robot") {
        return Err("the URDF's root element is not <robot>".to_owned());
    }
    let mut links = Vec::new();
    let mut joints = Vec::new();
    for node in robot.children().filter(roxmltree::Node::is_element) {
        match node.tag_name().name() {
            "link" => links.push(link(node)?),
            "joint" => joints.push(joint(node)?),
            _ => {}
        }
    }
    Ok(Urdf { links, joints })
}
