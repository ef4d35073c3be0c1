//! The robot in MuJoCo: compiled from the exported MJCF, with a wall geom
//! parked out of reach until the scene places it.
//!
//! The model is compiled once. A change MuJoCo keeps in the model (the
//! time step, the wall's pose, the contacts' `solref`) is made on a copy of
//! that compiled model, and the state (positions, velocities, warm start)
//! is carried over to new data: no `unsafe`, and the copy continues
//! exactly as the original would.
//!
//! Stepping is MuJoCo's split step: `mj_step2` (forces, constraint solve,
//! integration) then `mj_step1` (positions and velocities of the new state:
//! kinematics, mass matrix, contacts found). So everything read between
//! steps is of the current state, and each step's contact forces are read
//! between the two halves, when they are that step's.

use caster_export::{ExportSpec, RobotDescription};
use caster_model::RobotParams;
use caster_model::kinematics::CHAINS;
use caster_sim::{CombineRule, EngineSettings, PairImpulse, Placement, RootMode, SimError};
use caster_subject::MAX_WALLS;
use mujoco_rs::prelude::*;

use crate::{MujocoSettings, WallContact};

mod drive;
mod probe;
mod read;

pub use probe::head_on_bounce;

/// How long the loaded robot is stepped at rest before a scene (s), without
/// advancing the clock: it is built touching the ground, and MuJoCo's soft
/// contacts carry the weight only once sunk (as `caster-sim-f32`'s settle).
pub const MUJOCO_REST_SETTLE_S: f64 = 1.0;

/// Where the wall geom waits until [`MujocoRobot::add_wall`]: far below the
/// ground, out of the bumper's reach. (Its collision bits are the placed
/// wall's from the start: MuJoCo's compiler folds each body's geom bits
/// into `body_contype`, which its broad phase filters on first.)
const PARKED_WALL_Z_M: f64 = -100.0;
/// The parked wall's orientation: a quarter turn about z, never the world
/// body's. MuJoCo's compiler marks a geom whose orientation equals its
/// body's (`geom_sameframe`) and its kinematics then ignores `geom_quat`:
/// a wall compiled unrotated would stay unrotated when placed (measured:
/// every oblique wall hit head-on).
const PARKED_WALL_QUAT: &str = "quat=\"0.7071067811865476 0 0 0.7071067811865476\"";
/// The wall's half-sizes (m): thickness, width, height (as `caster-sim`'s).
const WALL_HALF_SIZE_M: [f64; 3] = [0.5, 50.0, 1.0];
/// `contype`/`conaffinity` of the wall (the bumper's are 4/8).
const WALL_BITS: (i32, i32) = (8, 4);

/// Model ids the subject reads, looked up by the exported names.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Ids {
    platform: usize,
    links: [usize; CHAINS],
    wheels: [usize; CHAINS],
    wheel_geoms: [usize; CHAINS],
    ground_geom: usize,
    /// The parked wall geoms, one per wall a scene can add (`wall`, `wall_2`).
    wall_geoms: [usize; MAX_WALLS],
    /// First platform DoF: `[ẋ, ẏ, ż, ψ̇]` held level, `[v_C (world); ω (body)]` free.
    platform_dof: usize,
    steer_dof: [usize; CHAINS],
    spin_dof: [usize; CHAINS],
    steer_qpos: [usize; CHAINS],
}

/// The wall, once placed.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Wall {
    centre_m: [f64; 3],
    /// Rotation about z (rad) that turns the box's x onto the inward normal.
    yaw_rad: f64,
    friction: f64,
    restitution: f64,
    restitution_combine: CombineRule,
}

/// This step's contact impulses, read between the two halves of the step.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
struct StepImpulses {
    walls: [PairImpulse; MAX_WALLS],
    wheels: [PairImpulse; CHAINS],
}

/// The robot compiled by MuJoCo from its exported MJCF.
#[derive(Debug, Clone)]
pub struct MujocoRobot {
    /// The model as compiled from the file, before any scene change.
    compiled: Box<MjModel>,
    data: MjData<Box<MjModel>>,
    params: RobotParams,
    settings: EngineSettings,
    mujoco: MujocoSettings,
    ids: Ids,
    /// The bumper's geoms (one ball, or a rounded triangle's six parts).
    bumper_geoms: Vec<usize>,
    /// The walls placed, in the order added.
    walls: Vec<Wall>,
    bumper_restitution: f64,
    bumper_combine: CombineRule,
    bumper_radius_m: f64,
    phi0_rad: [f64; CHAINS],
    time_s: f64,
    push_pending: bool,
    last: StepImpulses,
    mjcf: String,
}

impl MujocoRobot {
    /// Export the robot `caster-sim` would build from these inputs as MJCF,
    /// add the parked wall, compile it with MuJoCo at `placement`, and set
    /// the contacts and options of `mujoco`.
    ///
    /// # Errors
    /// Invalid parameters or settings, or a file MuJoCo refuses
    /// ([`SimError::Load`] with MuJoCo's message).
    pub fn build(
        params: &RobotParams,
        settings: &EngineSettings,
        placement: &Placement,
        bumper_centre_in_body_m: [f64; 2],
        mujoco: &MujocoSettings,
    ) -> Result<Self, SimError> {
        let spec = ExportSpec {
            params,
            settings,
            placement,
            bumper_centre_in_body_m,
        };
        let description = RobotDescription::new(&spec, "the mujoco subject")?;
        let mjcf = with_parked_wall(&caster_export::to_mjcf(&description))?;
        let compiled = Box::new(
            MjModel::from_xml_string(&mjcf).map_err(|e| SimError::Load(format!("MuJoCo: {e}")))?,
        );
        let bumper_parts: Vec<&str> = description.bodies[0]
            .collisions
            .iter()
            .map(|c| c.name.as_str())
            .collect();
        let ids = Ids::find(&compiled, settings.root)?;
        let bumper_geoms = bumper_parts
            .iter()
            .map(|n| {
                compiled
                    .name_to_id(MjtObjBase::mjOBJ_GEOM, n)
                    .ok_or_else(|| SimError::Load(format!("the exported MJCF has no {n}")))
            })
            .collect::<Result<_, _>>()?;
        let data = MjData::new(compiled.clone());
        let mut robot = Self {
            compiled,
            data,
            params: *params,
            settings: *settings,
            mujoco: *mujoco,
            ids,
            bumper_geoms,
            walls: Vec::new(),
            bumper_restitution: 0.0,
            bumper_combine: CombineRule::Max,
            bumper_radius_m: caster_sim::SimRobot::bumper_radius(
                params,
                settings,
                bumper_centre_in_body_m,
            ),
            phi0_rad: placement.phi_rad,
            time_s: 0.0,
            push_pending: false,
            last: StepImpulses::default(),
            mjcf,
        };
        robot.reconfigure()?;
        Ok(robot)
    }

    /// The MJCF text the robot was compiled from (the export plus the
    /// parked wall).
    #[must_use]
    pub fn mjcf(&self) -> &str {
        &self.mjcf
    }

    /// The robot parameters it was built from.
    #[must_use]
    pub fn params(&self) -> &RobotParams {
        &self.params
    }

    /// The engine settings in force (those MuJoCo shares with Rapier).
    #[must_use]
    pub fn settings(&self) -> &EngineSettings {
        &self.settings
    }

    /// MuJoCo's own settings in force.
    #[must_use]
    pub fn mujoco_settings(&self) -> &MujocoSettings {
        &self.mujoco
    }

    /// Bumper radius (m).
    #[must_use]
    pub fn bumper_radius_m(&self) -> f64 {
        self.bumper_radius_m
    }

    /// Simulated time (s).
    #[must_use]
    pub fn time_s(&self) -> f64 {
        self.time_s
    }

    /// The wall contact the scene's restitution asks for.
    fn wall_contact(&self) -> WallContact {
        // Every wall of a scene has the same material: the first one's.
        let first = self.walls.first();
        let wall = first.map_or(0.0, |w| w.restitution);
        let rule = first.map_or(self.bumper_combine, |w| w.restitution_combine);
        let e = rule.combine(self.bumper_restitution, wall);
        if e > 0.0 {
            WallContact::Bounce { restitution: e }
        } else {
            WallContact::Plastic
        }
    }

    /// A copy of the compiled model with this robot's options, contacts and
    /// wall; new data from it with the current state; the state's
    /// kinematics computed.
    fn reconfigure(&mut self) -> Result<(), SimError> {
        let mut model = self.compiled.clone();
        self.configure(&mut model);
        let mut data = MjData::new(model);
        data.copy_state_from_data(&self.data, MjtState::mjSTATE_INTEGRATION as u32)
            .map_err(|e| SimError::Load(format!("MuJoCo state copy: {e}")))?;
        data.step1();
        self.data = data;
        Ok(())
    }

    /// Options and per-geom contact parameters (all safe to change in a
    /// compiled model: no sizes change).
    fn configure(&self, model: &mut MjModel) {
        let dt = self.settings.dt_s;
        let m = self.mujoco;
        {
            let opt = model.opt_mut();
            opt.timestep = dt;
            opt.gravity = [0.0, 0.0, -self.settings.gravity_m_per_s2];
            opt.cone = if m.elliptic_cone {
                MjtCone::mjCONE_ELLIPTIC as i32
            } else {
                MjtCone::mjCONE_PYRAMIDAL as i32
            };
            opt.impratio = m.impratio;
            // The wall is moved at run time (`geom_pos`), but MuJoCo's
            // midphase prunes the world body's pairs (its ground and wall
            // are two geoms) with bounding boxes compiled where the wall was
            // parked: it never met the rounded-triangle bumper
            // (`docs/upstream/mujoco-moved-geom-midphase.md`). The midphase
            // only prunes, so turning it off changes which pairs are tested,
            // never a contact.
            opt.disableflags |= MjtDisableBit::mjDSBL_MIDPHASE as i32;
            opt.noslip_iterations = i32::try_from(m.noslip_iterations).unwrap_or(i32::MAX);
        }
        let damping = self.settings.joint_damping;
        for j in self.ids.steer_dof.iter().chain(&self.ids.spin_dof) {
            model.dof_damping_mut()[*j] = damping;
        }
        let solref = crate::wall_solref(self.wall_contact(), m.wall_timeconst_at(dt));
        for &g in self.bumper_geoms.iter().chain(&self.ids.wall_geoms) {
            model.geom_solref_mut()[g] = solref;
            model.geom_solimp_mut()[g] = m.wall_solimp;
        }
        for g in self.ids.wheel_geoms.iter().chain([&self.ids.ground_geom]) {
            model.geom_solref_mut()[*g] = m.ground_solref;
            model.geom_solimp_mut()[*g] = m.ground_solimp;
        }
        for (w, &g) in self.walls.iter().zip(&self.ids.wall_geoms) {
            model.geom_pos_mut()[g] = w.centre_m;
            let (s, c) = (0.5 * w.yaw_rad).sin_cos();
            model.geom_quat_mut()[g] = [c, 0.0, 0.0, s];
            model.geom_friction_mut()[g] = [w.friction, 0.0, 0.0];
        }
    }
}

impl Ids {
    /// Look up every body, geom and joint the subject reads by its name in
    /// the exported file.
    fn find(model: &MjModel, root: RootMode) -> Result<Self, SimError> {
        let id = |kind: MjtObjBase, name: &str| -> Result<usize, SimError> {
            model
                .name_to_id(kind, name)
                .ok_or_else(|| SimError::Load(format!("the exported MJCF has no {name}")))
        };
        let body = |n: &str| id(MjtObjBase::mjOBJ_BODY, n);
        let geom = |n: &str| id(MjtObjBase::mjOBJ_GEOM, n);
        let joint = |n: &str| id(MjtObjBase::mjOBJ_JOINT, n);
        let address = |a: i32, n: &str| {
            usize::try_from(a)
                .map_err(|_| SimError::Load(format!("MuJoCo gave joint {n} no address ({a})")))
        };
        let dof = |n: &str| address(model.jnt_dofadr()[joint(n)?], n);
        let qpos = |n: &str| address(model.jnt_qposadr()[joint(n)?], n);
        let each = |f: &dyn Fn(&str) -> Result<usize, SimError>, prefix: &str| {
            Ok::<_, SimError>([
                f(&format!("{prefix}_1"))?,
                f(&format!("{prefix}_2"))?,
                f(&format!("{prefix}_3"))?,
            ])
        };
        let root_joint = match root {
            RootMode::Free => "root",
            RootMode::HeldLevel => "root_x",
        };
        Ok(Self {
            platform: body("platform")?,
            links: each(&body, "link")?,
            wheels: each(&body, "wheel")?,

            wheel_geoms: each(&geom, "wheel")?,
            ground_geom: geom("ground")?,
            wall_geoms: [geom("wall")?, geom("wall_2")?],
            platform_dof: dof(root_joint)?,
            steer_dof: each(&dof, "steer")?,
            spin_dof: each(&dof, "spin")?,
            steer_qpos: each(&qpos, "steer")?,
        })
    }
}

/// The exported MJCF with the wall geoms ([`MAX_WALLS`] of them: `wall`,
/// `wall_2`) added to the world body, parked out of reach.
fn with_parked_wall(mjcf: &str) -> Result<String, SimError> {
    let close = "  </worldbody>\n";
    if mjcf.matches(close).count() != 1 {
        return Err(SimError::Load(
            "the exported MJCF has no single </worldbody> to add the wall before".to_owned(),
        ));
    }
    let [hx, hy, hz] = WALL_HALF_SIZE_M;
    let (contype, conaffinity) = WALL_BITS;
    let wall: String = (0..MAX_WALLS)
        .map(|k| {
            let name = if k == 0 { "wall".to_owned() } else { format!("wall_{}", k + 1) };
            format!(
                "    <geom name=\"{name}\" type=\"box\" size=\"{hx} {hy} {hz}\" pos=\"0 0 {PARKED_WALL_Z_M}\" {PARKED_WALL_QUAT} contype=\"{contype}\" conaffinity=\"{conaffinity}\"/>\n"
            )
        })
        .collect();
    Ok(mjcf.replacen(close, &format!("{wall}{close}"), 1))
}
