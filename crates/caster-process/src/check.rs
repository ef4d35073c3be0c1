//! The conformance suite every adapter must pass (`caster subject check`):
//! the handshake, a robot at rest that stays at rest, the kinetic energy of
//! a set twist against the model's, a plastic wall hit of one free body
//! against `m·v`, and determinism. Each check states its physics and its
//! tolerance; a failed check says what was measured.

use caster_model::operational::operational_inertia;
use caster_model::{RobotParams, WheelDynamics};
use caster_sim::{CombineRule, EngineSettings, Placement, RootMode, SimError, WallMaterial};
use caster_subject::EngineOptions;
use nalgebra::Vector3;

use crate::child::{AdapterCommand, Connection};
use crate::error::ProcessError;
use crate::robot::ProcessRobot;
use crate::wire::{BuildRequest, Precision, Readings, Request, Roles, RootPose, WallRequest};

/// Largest speed a material point of the robot at rest may reach in
/// [`REST_HOLD_S`] (m/s): the platform's velocity, its rotation at the
/// wheelbase `l`, each steering rate at the caster offset `d` and each
/// wheel's spin at its radius `r`. A rigid contact holds the robot exactly;
/// a contact whose position correction pushes the wheels out of the ground
/// moves them by far less than this.
pub const REST_SPEED_TOL: f64 = 1e-3;
/// How long the robot at rest is watched (s).
pub const REST_HOLD_S: f64 = 0.2;
/// Relative gap allowed between the engine's kinetic energy at a set twist
/// and `½ uᵀ [I_uu] u`: both sum the same seven bodies' masses and
/// inertias, exported to the adapter's file to 17 significant digits, so
/// only rounding and the engine's own tilt at rest separate them.
pub const ENERGY_REL_TOL: f64 = 1e-4;
/// How far the twist read back after setting it may be from the one set
/// (m/s, rad/s): setting and reading are exact conversions through the
/// platform's rotation, so only rounding separates them; a held-level
/// hold's 1e-6 kg links give 5e-10 (measured on Bullet).
pub const TWIST_READBACK_TOL: f64 = 1e-9;
/// The same for an engine that keeps its state in float32 (its handshake's
/// `precision`): a rate of about 1 rounds to 6e-8 and the conversions
/// through the platform's rotation add a few roundings more (Newton
/// Steel: 1.2e-8 measured).
pub const TWIST_READBACK_TOL_F32: f64 = 1e-6;
/// Relative gap allowed between a plastic frictionless wall hit's impulse
/// on one free body and `m·v`: rigid contact gives it exactly in one step;
/// position correction after the hit and soft contact add a little.
pub const PLASTIC_REL_TOL: f64 = 0.01;

/// The outcome of one check.
#[derive(Debug, Clone, PartialEq)]
pub struct Check {
    /// Its name (`handshake`, `rest-stays-at-rest`, …).
    pub name: &'static str,
    /// Whether it passed.
    pub passed: bool,
    /// What was measured, or why it failed.
    pub detail: String,
}

impl Check {
    fn of(name: &'static str, result: Result<String, String>) -> Self {
        match result {
            Ok(detail) => Self {
                name,
                passed: true,
                detail,
            },
            Err(detail) => Self {
                name,
                passed: false,
                detail,
            },
        }
    }
}

/// Run every check on the adapter `command`, in order, every build with
/// the engine `options` (a subject's settings profile; none: the engine's
/// defaults); after a failed handshake the others are reported as not run.
#[must_use]
pub fn check_adapter(command: &AdapterCommand, options: &EngineOptions) -> Vec<Check> {
    let hello = Connection::start(command).map(|c| {
        let h = c.hello().clone();
        c.close();
        h
    });
    let first = Check::of(
        "handshake",
        hello
            .as_ref()
            .map(|h| {
                format!(
                    "protocol {}, {} {} ({}), roots {:?}, rest {}",
                    h.protocol, h.engine, h.version, h.adapter, h.roots, h.rest
                )
            })
            .map_err(ToString::to_string),
    );
    let Ok(hello) = hello else {
        let skipped = [
            "rest-stays-at-rest",
            "twist-energy",
            "plastic-hit-one-body",
            "deterministic",
        ];
        let mut out = vec![first];
        out.extend(
            skipped.map(|name| Check::of(name, Err("not run: the handshake failed".to_owned()))),
        );
        return out;
    };
    let mut out = vec![first];
    for root in [RootMode::Free, RootMode::HeldLevel] {
        if !hello.roots.contains(&root) {
            continue;
        }
        out.push(Check::of(
            "rest-stays-at-rest",
            rest_stays(command, root, options),
        ));
        out.push(Check::of(
            "twist-energy",
            twist_energy(command, root, options),
        ));
    }
    out.push(Check::of(
        "plastic-hit-one-body",
        plastic_hit(command, options),
    ));
    out.push(Check::of("deterministic", deterministic(command, options)));
    out
}

/// The robot of the checks: Table 1, steered off the axes, rolling on
/// a ball-wheel robot's default settings.
fn robot(
    command: &AdapterCommand,
    root: RootMode,
    options: &EngineOptions,
) -> Result<ProcessRobot, SimError> {
    let params = RobotParams::default();
    let settings = EngineSettings {
        root,
        ..EngineSettings::default()
    };
    let placement = Placement {
        position_m: [0.0, 0.0],
        heading_rad: 0.3,
        phi_rad: [0.4, -0.7, 1.9],
    };
    let mut r = ProcessRobot::build(&params, &settings, &placement, [0.0, 0.0], options, command)?;
    r.place_at_rest()?;
    Ok(r)
}

/// The 12 velocities' names, for messages.
const VELOCITY_NAMES: [&str; 12] = [
    "v_x", "v_y", "v_z", "ω_x", "ω_y", "ω_z", "φ̇_1", "φ̇_2", "φ̇_3", "θ̇_1", "θ̇_2", "θ̇_3",
];

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}

/// At rest, gravity on, no wall: every velocity stays below
/// [`REST_SPEED_TOL`] for [`REST_HOLD_S`].
fn rest_stays(
    command: &AdapterCommand,
    root: RootMode,
    options: &EngineOptions,
) -> Result<String, String> {
    let mut r = robot(command, root, options).map_err(|e| e.to_string())?;
    let steps = caster_sim::steps::steps_in(REST_HOLD_S, r.settings().dt_s);
    let p = *r.params();
    let lever = |k: usize| match k {
        0..3 => 1.0,
        3..6 => p.l_m,
        6..9 => p.d_m,
        _ => p.r_m,
    };
    let (mut worst, mut which, mut when) = (0.0_f64, 0, 0.0);
    for _ in 0..steps {
        r.step().map_err(|e| e.to_string())?;
        for (k, v) in r.spatial_velocity().iter().enumerate() {
            let v = v * lever(k);
            if v.abs() > worst {
                (worst, which, when) = (v.abs(), k, r.time_s());
            }
        }
    }
    let what = format!(
        "{root:?} root: largest point speed {worst:.3e} m/s (from {}, at t = {when:.3} s) over {REST_HOLD_S} s (at most {REST_SPEED_TOL:e})",
        VELOCITY_NAMES[which]
    );
    if worst <= REST_SPEED_TOL {
        Ok(what)
    } else {
        Err(what)
    }
}

/// The engine's kinetic energy at a set twist equals `½ uᵀ [I_uu] u`
/// (Eq. 45), and the twist reads back as set.
fn twist_energy(
    command: &AdapterCommand,
    root: RootMode,
    options: &EngineOptions,
) -> Result<String, String> {
    let mut r = robot(command, root, options).map_err(|e| e.to_string())?;
    let u = [0.4, -0.25, 0.8];
    r.set_twist(&u);
    let params = *r.params();
    let i_uu = operational_inertia(&params, &r.phi_rad(), WheelDynamics::Included);
    let uv = Vector3::from(u);
    let model = 0.5 * uv.dot(&(i_uu * uv));
    let engine = r.kinetic_energy_j();
    let rel = (engine - model).abs() / model;
    let read = r.state().twist_in_body;
    let twist_gap = max_abs(&[read[0] - u[0], read[1] - u[1], read[2] - u[2]]);
    let readback_tol = match r.hello().precision {
        Precision::Float64 => TWIST_READBACK_TOL,
        Precision::Float32 => TWIST_READBACK_TOL_F32,
    };
    let what = format!(
        "{root:?} root: engine {engine:.9} J, model {model:.9} J, relative gap {rel:.2e} (at most {ENERGY_REL_TOL:e}); twist read back within {twist_gap:.1e} (at most {readback_tol:e})"
    );
    if rel <= ENERGY_REL_TOL && twist_gap <= readback_tol {
        Ok(what)
    } else {
        Err(what)
    }
}

/// One free ball of mass `m`, no gravity, at speed `v` into a plastic
/// frictionless wall, a second wall behind it: the hit wall's impulse
/// summed over the hit is `m·v`, reported second as the list of walls says,
/// and the wall behind reports none.
fn plastic_hit(command: &AdapterCommand, options: &EngineOptions) -> Result<String, String> {
    const MASS_KG: f64 = 2.0;
    const RADIUS_M: f64 = 0.1;
    const SPEED_M_PER_S: f64 = 1.5;
    const DT_S: f64 = 1e-3;
    let text = |e: ProcessError| e.to_string();
    let mut c = Connection::start(command).map_err(text)?;
    let i = 0.4 * MASS_KG * RADIUS_M * RADIUS_M;
    let urdf = format!(
        "<?xml version=\"1.0\"?>\n<robot name=\"caster\">\n  <link name=\"platform\">\n    <inertial>\n      <origin xyz=\"0 0 0\" rpy=\"0 0 0\"/>\n      <mass value=\"{MASS_KG}\"/>\n      <inertia ixx=\"{i}\" ixy=\"0\" ixz=\"0\" iyy=\"{i}\" iyz=\"0\" izz=\"{i}\"/>\n    </inertial>\n    <collision name=\"bumper\">\n      <origin xyz=\"0 0 0\" rpy=\"0 0 0\"/>\n      <geometry><sphere radius=\"{RADIUS_M}\"/></geometry>\n    </collision>\n  </link>\n</robot>\n"
    );
    // The same ball in MJCF, for an adapter that reads it: its ground far
    // below and never touched (no gravity), the bumper's collision bits the
    // exported robot's.
    let mjcf = c.hello().descriptions.iter().any(|d| d == "mjcf").then(|| format!(
        "<mujoco model=\"caster\">\n  <option timestep=\"{DT_S}\" gravity=\"0 0 0\"/>\n  <worldbody>\n    <geom name=\"ground\" type=\"plane\" size=\"0 0 1\" contype=\"1\" conaffinity=\"2\"/>\n    <body name=\"platform\" pos=\"0 0 1\">\n      <freejoint name=\"root\"/>\n      <inertial pos=\"0 0 0\" mass=\"{MASS_KG}\" diaginertia=\"{i} {i} {i}\"/>\n      <geom name=\"bumper\" type=\"sphere\" size=\"{RADIUS_M}\" contype=\"4\" conaffinity=\"8\" friction=\"0 0 0\"/>\n    </body>\n  </worldbody>\n</mujoco>\n"
    ));
    let build = Request::Build(Box::new(BuildRequest {
        urdf,
        mjcf,
        root: RootMode::Free,
        pose: RootPose {
            position_m: [0.0, 0.0, 1.0],
            heading_rad: 0.0,
        },
        dt_s: DT_S,
        gravity_m_per_s2: 0.0,
        ground_friction: 0.0,
        joint_damping: 0.0,
        roles: Roles {
            bumper: "platform".to_owned(),
            wheels: Vec::new(),
        },
        bodies: vec!["platform".to_owned()],
        steering_joints: Vec::new(),
        wheel_joints: Vec::new(),
        options: options.clone(),
    }));
    let mut send = |r: &Request| c.request(r, c.timeout_for(r)).map_err(text);
    send(&build)?;
    // Two walls: one behind the ball it never reaches, then the one it
    // hits, so the impulse must come back second (`walls[1]`).
    let wall = |x: f64, nx: f64| WallRequest {
        point_m: [x, 0.0],
        normal_in_world: [nx, 0.0],
        restitution: 0.0,
        friction: 0.0,
    };
    send(&Request::Wall {
        walls: vec![wall(-1.0, 1.0), wall(RADIUS_M + 0.02, -1.0)],
    })?;
    send(&Request::SetVelocity {
        nu: vec![SPEED_M_PER_S, 0.0, 0.0, 0.0, 0.0, 0.0],
    })?;
    let (mut total, mut behind, mut vector) = (0.0, 0.0, [0.0; 3]);
    for _ in 0..100 {
        let reply = send(&Request::Step { n: 1 })?;
        let readings: Readings = crate::packed::readings_of(&reply, "step", 1, 0)
            .map_err(text)?
            .ok_or_else(|| "a `step` reply without readings".to_owned())?;
        let normal = |k: usize| readings.walls.get(k).map_or(f64::NAN, |w| w.normal_n_s);
        total += normal(1);
        behind += normal(0);
        let on_ball = readings
            .walls
            .get(1)
            .map_or([f64::NAN; 3], |w| w.normal_on_first_in_world);
        for (v, x) in vector.iter_mut().zip(on_ball) {
            *v += x;
        }
    }
    c.close();
    let expected = MASS_KG * SPEED_M_PER_S;
    let rel = (total - expected).abs() / expected;
    // The same impulse as a vector on the ball: along the wall's inward
    // normal, −x (an adapter whose engine reads contact directions wrong,
    // as MuJoCo 2.3.7's bindings under NumPy 2 did, gives the size right
    // and the vector wrong).
    let off = (vector[0] + total).hypot(vector[1].hypot(vector[2])) / expected;
    let what = format!(
        "wall impulse {total:.6} N·s against m·v = {expected} N·s, relative gap {rel:.2e} (at most {PLASTIC_REL_TOL}); as a vector on the ball {off:.1e} of it off the wall's normal"
    );
    if behind != 0.0 {
        Err(format!(
            "the wall behind the ball, never touched, reported {behind:.6} N·s (the impulse must come back in the order of the `wall` request's list)"
        ))
    } else if off.is_nan() || off > PLASTIC_REL_TOL {
        Err(format!(
            "{what}: the normal impulse's vector `normal_on_first_in_world` must be the impulse along the wall's normal onto the ball (at most {PLASTIC_REL_TOL} off)"
        ))
    } else if rel <= PLASTIC_REL_TOL {
        Ok(what)
    } else {
        Err(what)
    }
}

/// Two identical runs (build, rest, twist, a bouncing wall hit, 300 steps)
/// give identical readings, bit for bit.
fn deterministic(command: &AdapterCommand, options: &EngineOptions) -> Result<String, String> {
    let run = || -> Result<(Readings, f64), String> {
        let mut r = robot(command, RootMode::Free, options).map_err(|e| e.to_string())?;
        r.set_bumper_restitution(0.8, CombineRule::Max);
        r.add_wall(
            [0.2, 0.0],
            [-1.0, 0.0],
            &WallMaterial {
                restitution: 0.8,
                restitution_combine: CombineRule::Max,
                friction: 0.0,
                friction_combine: CombineRule::Max,
            },
        );
        r.set_twist(&[0.6, 0.0, 0.0]);
        let mut wall_n_s = 0.0;
        for _ in 0..300 {
            r.step().map_err(|e| e.to_string())?;
            wall_n_s += r.wall_impulse(0).normal_n_s;
        }
        Ok((r.readings().clone(), wall_n_s))
    };
    let ((a, hit), (b, _)) = (run()?, run()?);
    let text = |r: &Readings| serde_json::to_string(r).unwrap_or_default();
    if hit <= 0.0 {
        Err("the robot never reached the wall in 300 steps: nothing was compared".to_owned())
    } else if text(&a) == text(&b) {
        Ok(format!(
            "identical after 300 steps, a wall hit of {hit:.6} N·s included"
        ))
    } else {
        Err("two identical runs gave different readings after 300 steps".to_owned())
    }
}
