//! One Avian world with the robot, the ground and two parked walls.
//!
//! The robot is seven rigid bodies (platform, three steering links, three
//! wheels) joined by Avian's XPBD revolute joints at the URDF's joint
//! frames: Avian has no reduced coordinates. Held level, the platform's
//! rotations about the world x and y axes are locked (`LockedAxes`), which
//! leaves it the held-level root's four motions.

use std::collections::{BTreeMap, HashMap};
use std::time::Duration;

use avian3d::dynamics::solver::schedule::{SolverSystems, SubstepSchedule, SubstepSolverSystems};
use avian3d::math::{Quaternion, Vector};
use avian3d::physics_transform::PhysicsTransformConfig;
use avian3d::prelude::*;
use bevy::ecs::schedule::ScheduleLabel;
use bevy::prelude::*;
use serde_json::Value;

use crate::impulses::{StepImpulses, add_restitution, add_substep};
use crate::options::Options;
use crate::protocol::{Refused, field, float, string_list};
use crate::urdf::{JointKind, Pose, Shape, Urdf, parse};

/// The schedule Avian runs in: run by hand, one step per run.
#[derive(ScheduleLabel, Clone, Debug, PartialEq, Eq, Hash)]
pub struct Step;

/// Friction combines by the minimum (Avian's `CoefficientCombine::Min`):
/// the ground and the bumper carry this, so the wheels' (the scene's) and
/// the wall's (the request's) coefficients are in force.
pub const OTHER_FRICTION: f64 = 1e9;
/// How long the robot is settled on its wheels before a scene (s), with
/// every joint and the platform's horizontal motion held, the clock kept.
pub const REST_SETTLE_S: f64 = 0.1;
/// The ground's and a wall's box, far wider than any scene.
const GROUND_SIZE_M: [f64; 3] = [100.0, 100.0, 1.0];
const WALL_THICKNESS_M: f64 = 1.0;
const WALL_WIDTH_M: f64 = 100.0;
/// Where a wall not placed waits: far below the ground, touching nothing.
const PARKED_Z_M: f64 = -1e3;
/// The most walls a `wall` request places.
pub const MAX_WALLS: usize = 2;

// Collision layers: the bumper touches only walls, the wheels only the ground.
const GROUND: u32 = 1;
const WALL: u32 = 2;
const WHEEL: u32 = 4;
const BUMPER: u32 = 8;

/// A body of the robot.
#[derive(Debug, Clone)]
pub struct Body {
    pub entity: Entity,
    /// Centre of mass in the link frame.
    pub com: Vector,
    pub mass_kg: f64,
    pub inertia_kg_m2: Vector,
}

/// A revolute joint of the robot, as the readings need it.
#[derive(Debug, Clone)]
pub struct Hinge {
    pub parent: String,
    pub child: String,
    /// The child frame in the parent frame at zero.
    pub origin: Pose,
    /// Unit axis in the child frame.
    pub axis: Vector,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Root {
    Free,
    HeldLevel,
}

pub struct World {
    pub app: App,
    pub dt: f64,
    /// `dt` in nanoseconds, as Avian's clock takes it.
    pub dt_ns: u64,
    /// Avian's own settings in force.
    pub options: Options,
    pub root: Root,
    pub time_s: f64,
    pub bodies: BTreeMap<String, Body>,
    /// Link names, every parent before its children.
    pub order: Vec<String>,
    pub hinges: BTreeMap<String, Hinge>,
    pub reported: Vec<String>,
    pub steer: Vec<String>,
    pub spin: Vec<String>,
    pub bumper: String,
    pub wheels: Vec<String>,
    pub ground: Entity,
    pub walls: Vec<Entity>,
    pub placed: usize,
    pub push: Option<(Vector, Vector)>,
    pub ground_friction: f64,
    pub joint_damping: f64,
}

fn layers(member: u32, filter: u32) -> CollisionLayers {
    CollisionLayers::new(LayerMask(member), LayerMask(filter))
}

fn friction(mu: f64) -> Friction {
    Friction::new(mu).with_combine_rule(CoefficientCombine::Min)
}

fn restitution(e: f64) -> Restitution {
    Restitution::new(e).with_combine_rule(CoefficientCombine::Multiply)
}

/// An Avian collider for a URDF shape at a pose in the body frame (Avian's
/// cylinder is along its y axis, URDF's along z).
fn collider(shapes: &[(Pose, Shape)]) -> Collider {
    let one = |(pose, shape): &(Pose, Shape)| -> (Pose, Collider) {
        match *shape {
            Shape::Sphere { radius } => (*pose, Collider::sphere(radius)),
            Shape::Cylinder { radius, length } => (
                Pose {
                    xyz: pose.xyz,
                    rot: pose.rot * Quaternion::from_rotation_x(std::f64::consts::FRAC_PI_2),
                },
                Collider::cylinder(radius, length),
            ),
            Shape::Box { size } => (*pose, Collider::cuboid(size.x, size.y, size.z)),
        }
    };
    // One shape at the body frame (after the cylinder's turn): no compound.
    if let [only] = shapes {
        let (pose, c) = one(only);
        if pose.xyz == Vector::ZERO && pose.rot == Quaternion::IDENTITY {
            return c;
        }
    }
    let parts: Vec<(Pose, Collider)> = shapes.iter().map(one).collect();
    Collider::compound(
        parts
            .into_iter()
            .map(|(p, c)| (Position(p.xyz), Rotation(p.rot), c))
            .collect(),
    )
}

fn new_app(gravity: f64, options: Options) -> App {
    let mut app = App::new();
    app.add_plugins(MinimalPlugins);
    app.init_schedule(Step);
    app.add_plugins(PhysicsPlugins::new(Step));
    app.insert_resource(Gravity(Vector::new(0.0, 0.0, -gravity)));
    app.insert_resource(SubstepCount(options.substeps));
    app.insert_resource(options.solver_config());
    app.insert_resource(PhysicsTransformConfig {
        propagate_before_physics: false,
        transform_to_position: false,
        ..default()
    });
    app.init_resource::<StepImpulses>();
    app.add_systems(
        SubstepSchedule,
        add_substep.after(SubstepSolverSystems::Relax),
    );
    app.add_systems(
        PhysicsSchedule,
        add_restitution
            .after(SolverSystems::Restitution)
            .before(SolverSystems::Finalize),
    );
    app.finish();
    app.cleanup();
    app
}

impl World {
    pub fn new(msg: &Value) -> Result<Self, Refused> {
        let dt = float(msg, "dt_s")?;
        let dt_ns = check_dt(dt)?;
        let options = Options::read(msg)?;
        let root = match field(msg, "root")?.as_str() {
            Some("free") => Root::Free,
            Some("held_level") => Root::HeldLevel,
            _ => return Err(Refused::new("root: expected `free` or `held_level`")),
        };
        let mut app = new_app(float(msg, "gravity_m_per_s2")?, options);
        let ground = app
            .world_mut()
            .spawn((
                RigidBody::Static,
                Position(Vector::new(0.0, 0.0, -0.5 * GROUND_SIZE_M[2])),
                Collider::cuboid(GROUND_SIZE_M[0], GROUND_SIZE_M[1], GROUND_SIZE_M[2]),
                layers(GROUND, WHEEL),
                friction(OTHER_FRICTION),
                restitution(0.0),
            ))
            .id();
        let walls = (0..MAX_WALLS)
            .map(|k| {
                app.world_mut()
                    .spawn((
                        RigidBody::Static,
                        Position(Vector::new(0.0, 0.0, PARKED_Z_M - 200.0 * k as f64)),
                        Collider::cuboid(WALL_THICKNESS_M, WALL_WIDTH_M, WALL_WIDTH_M),
                        layers(WALL, BUMPER),
                        friction(0.0),
                        restitution(0.0),
                    ))
                    .id()
            })
            .collect();
        let roles = field(msg, "roles")?;
        let mut world = World {
            app,
            dt,
            dt_ns,
            options,
            root,
            time_s: 0.0,
            bodies: BTreeMap::new(),
            order: Vec::new(),
            hinges: BTreeMap::new(),
            reported: string_list(msg, "bodies")?,
            steer: string_list(msg, "steering_joints")?,
            spin: string_list(msg, "wheel_joints")?,
            bumper: field(roles, "bumper")?
                .as_str()
                .ok_or_else(|| Refused::new("roles.bumper: expected a link name"))?
                .to_owned(),
            wheels: string_list(roles, "wheels")?,
            ground,
            walls,
            placed: 0,
            push: None,
            ground_friction: float(msg, "ground_friction")?,
            joint_damping: msg
                .get("joint_damping")
                .and_then(Value::as_f64)
                .unwrap_or(0.0),
        };
        let text = field(msg, "urdf")?
            .as_str()
            .ok_or_else(|| Refused::new("urdf: expected the URDF's text"))?;
        let urdf = parse(text).map_err(|e| Refused::new(&format!("the URDF: {e}")))?;
        world.spawn_robot(&urdf, field(msg, "pose")?)?;
        Ok(world)
    }

    /// Every link's pose at zero joint positions, the platform at `pose`;
    /// parents before children.
    fn zero_poses(&mut self, urdf: &Urdf, root: Pose) -> Result<HashMap<String, Pose>, Refused> {
        let mut poses = HashMap::from([("platform".to_owned(), root)]);
        self.order = vec!["platform".to_owned()];
        let mut left: Vec<_> = urdf.joints.iter().collect();
        while !left.is_empty() {
            let before = left.len();
            left.retain(|j| match poses.get(&j.parent).copied() {
                Some(parent) => {
                    poses.insert(j.child.clone(), parent.then(&j.origin));
                    self.order.push(j.child.clone());
                    false
                }
                None => true,
            });
            if left.len() == before {
                return Err(Refused::new(&format!(
                    "the URDF: joint `{}` hangs from `{}`, which is not reached from `platform`",
                    left[0].name, left[0].parent
                )));
            }
        }
        Ok(poses)
    }

    fn spawn_robot(&mut self, urdf: &Urdf, pose: &Value) -> Result<(), Refused> {
        let xyz = crate::protocol::vector(pose, "position_m")?;
        let heading = float(pose, "heading_rad")?;
        let root = Pose {
            xyz,
            rot: Quaternion::from_rotation_z(heading),
        };
        let poses = self.zero_poses(urdf, root)?;
        let mu = self.ground_friction;
        for link in &urdf.links {
            let Some(p) = poses.get(&link.name) else {
                return Err(Refused::new(&format!(
                    "the URDF: link `{}` is not on the robot's tree",
                    link.name
                )));
            };
            let is_wheel = self.wheels.contains(&link.name);
            let is_bumper = link.name == self.bumper;
            let mut e = self.app.world_mut().spawn((
                RigidBody::Dynamic,
                Position(p.xyz),
                Rotation(p.rot),
                Mass(link.mass_kg as f32),
                AngularInertia::new(link.inertia_kg_m2.as_vec3()),
                CenterOfMass(link.com.as_vec3()),
                (NoAutoMass, NoAutoAngularInertia, NoAutoCenterOfMass),
                SleepingDisabled,
                LinearDamping(0.0),
                AngularDamping(0.0),
            ));
            if !link.collisions.is_empty() {
                let (member, filter, mu) = if is_wheel {
                    (WHEEL, GROUND, mu)
                } else if is_bumper {
                    (BUMPER, WALL, OTHER_FRICTION)
                } else {
                    (0, 0, 0.0)
                };
                e.insert((
                    collider(&link.collisions),
                    ColliderDensity(0.0),
                    layers(member, filter),
                    friction(mu),
                    restitution(if is_bumper { 1.0 } else { 0.0 }),
                ));
            }
            if self.root == Root::HeldLevel && link.name == "platform" {
                e.insert(LockedAxes::new().lock_rotation_x().lock_rotation_y());
            }
            let entity = e.id();
            self.bodies.insert(
                link.name.clone(),
                Body {
                    entity,
                    com: link.com,
                    mass_kg: f64::from(link.mass_kg as f32),
                    inertia_kg_m2: link.inertia_kg_m2.as_vec3().as_dvec3(),
                },
            );
        }
        self.spawn_joints(urdf)
    }

    fn spawn_joints(&mut self, urdf: &Urdf) -> Result<(), Refused> {
        for j in &urdf.joints {
            let entity = |name: &str| -> Result<Entity, Refused> {
                self.bodies.get(name).map(|b| b.entity).ok_or_else(|| {
                    Refused::new(&format!(
                        "the URDF: joint `{}` names no link `{name}`",
                        j.name
                    ))
                })
            };
            let (parent, child) = (entity(&j.parent)?, entity(&j.child)?);
            let frame1 = JointFrame {
                anchor: JointAnchor::Local(j.origin.xyz),
                basis: JointBasis::Local(j.origin.rot),
            };
            match j.kind {
                JointKind::Revolute => {
                    let mut joint = RevoluteJoint::new(parent, child).with_hinge_axis(j.axis);
                    joint.frame1 = frame1;
                    self.app.world_mut().spawn((
                        joint,
                        JointDamping {
                            linear: 0.0,
                            angular: self.joint_damping,
                        },
                    ));
                    self.hinges.insert(
                        j.name.clone(),
                        Hinge {
                            parent: j.parent.clone(),
                            child: j.child.clone(),
                            origin: j.origin,
                            axis: j.axis,
                        },
                    );
                }
                JointKind::Fixed => {
                    let mut joint = FixedJoint::new(parent, child);
                    joint.frame1 = frame1;
                    self.app.world_mut().spawn(joint);
                }
                JointKind::Prismatic => {
                    return Err(Refused::new(&format!(
                        "the URDF: joint `{}` is prismatic: the robot's joints are revolute",
                        j.name
                    )));
                }
            }
        }
        for name in self.steer.iter().chain(&self.spin) {
            if !self.hinges.contains_key(name) {
                return Err(Refused::new(&format!(
                    "the URDF has no revolute joint `{name}`"
                )));
            }
        }
        for name in self
            .reported
            .iter()
            .chain(&self.wheels)
            .chain([&self.bumper])
        {
            if !self.bodies.contains_key(name) {
                return Err(Refused::new(&format!("the URDF has no link `{name}`")));
            }
        }
        Ok(())
    }

    /// One step of `dt`.
    pub fn advance(&mut self) {
        let world = self.app.world_mut();
        world.resource_mut::<StepImpulses>().points.clear();
        world
            .resource_mut::<Time>()
            .advance_by(Duration::from_nanos(self.dt_ns));
        world.run_schedule(Step);
    }

    pub fn set_dt(&mut self, dt: f64) -> Result<(), Refused> {
        self.dt_ns = check_dt(dt)?;
        self.dt = dt;
        Ok(())
    }

    /// Place the walls of the request, in order; the others parked.
    pub fn set_walls(&mut self, walls: &[Value]) -> Result<(), Refused> {
        if walls.len() > MAX_WALLS {
            return Err(Refused::new("walls: expected at most 2 walls"));
        }
        for (k, &entity) in self.walls.clone().iter().enumerate() {
            let Some(w) = walls.get(k) else {
                self.place_static(
                    entity,
                    Vector::new(0.0, 0.0, PARKED_Z_M - 200.0 * k as f64),
                    Quaternion::IDENTITY,
                );
                continue;
            };
            let n = crate::protocol::pair(w, "normal_in_world")?;
            let p = crate::protocol::pair(w, "point_m")?;
            let half = 0.5 * WALL_THICKNESS_M;
            let rot = Quaternion::from_rotation_z(n[1].atan2(n[0]));
            self.place_static(
                entity,
                Vector::new(p[0] - half * n[0], p[1] - half * n[1], 0.0),
                rot,
            );
            let mut e = self.app.world_mut().entity_mut(entity);
            e.insert((
                friction(float(w, "friction")?),
                restitution(float(w, "restitution")?),
            ));
        }
        self.placed = walls.len();
        Ok(())
    }

    fn place_static(&mut self, entity: Entity, xyz: Vector, rot: Quaternion) {
        let mut e = self.app.world_mut().entity_mut(entity);
        e.insert((Position(xyz), Rotation(rot)));
    }
}

/// A time step Avian can take exactly, in nanoseconds: positive, under a
/// second, whole nanoseconds (its clock is a `Duration`). Avian splits it
/// among the substeps in whole nanoseconds; the record says what a step
/// the substeps do not divide loses.
fn check_dt(dt: f64) -> Result<u64, Refused> {
    let ns = (dt * 1e9).round();
    if dt > 0.0 && dt < 1.0 && (dt * 1e9 - ns).abs() <= 1e-6 {
        return Ok(ns as u64);
    }
    Err(Refused::new(&format!(
        "dt_s {dt}: expected a positive time step under 1 s of whole nanoseconds (Avian's clock is a Duration)"
    )))
}
