//! Scene files: one TOML file per wall-collision scene, its stem the scene
//! id. A scene states the setup and the tolerances it is judged by; it never
//! holds expected numbers (those are computed). Format: `docs/scenes.md`.

pub mod budget;
pub mod corner;
mod limits;
mod located;
pub mod repeat;
mod second_wall;
mod values;

use std::path::Path;

use caster_model::RobotParams;
use caster_model::planar::rotate;
use caster_subject::EngineSettings;
use caster_subject::MujocoSettings;
use caster_subject::ProfileRecord;
use caster_subject::bumper::{Bumper, TouchError, WallTouch};
use serde::{Deserialize, Serialize};

pub use corner::Corner;
pub use limits::{DEFAULT_SETTLE_DT_S, DEFAULT_SETTLE_S, RunLimits, Start};
pub use located::{SceneError, error_at, parse_located};
pub use repeat::Repeat;
pub use values::{
    finite, finite2, finite3, incidence, nonnegative, optional_nonnegative, optional_positive,
    positive, unit_interval,
};

/// How the bounce (restitution) is produced in the simulation.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RestitutionMode {
    /// Rapier's own restitution on wall and bumper: the engine under test.
    Engine,
    /// Restitution 0 in the engine; when compression ends the harness applies
    /// the restitution impulse `e·J_c` at the contact along the normal.
    Harness,
    /// `e = 0`: a plastic impact needs no restitution mechanism.
    Plastic,
}

impl RestitutionMode {
    /// The name used in files and reports.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Engine => "engine",
            Self::Harness => "harness",
            Self::Plastic => "plastic",
        }
    }

    /// Said plainly in every report: who produces the bounce.
    #[must_use]
    pub fn bounce_applied_by(self) -> &'static str {
        match self {
            Self::Engine => "the engine (Rapier's restitution)",
            Self::Harness => "the harness (an impulse e·J_c applied after compression)",
            Self::Plastic => "nobody (e = 0)",
        }
    }
}

impl std::fmt::Display for RestitutionMode {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// The direction of travel of `C` in the body frame (a unit vector) at
/// `direction_deg` from `x`.
#[must_use]
pub fn travel_in_body(direction_deg: f64) -> [f64; 2] {
    let dir = direction_deg.to_radians();
    [dir.cos(), dir.sin()]
}

/// The wall normal in the body frame, from the wall into the robot:
/// against the travel, turned by the incidence (counter-clockwise).
#[must_use]
pub fn normal_in_body(direction_deg: f64, incidence_deg: f64) -> [f64; 2] {
    let travel = travel_in_body(direction_deg);
    rotate(incidence_deg.to_radians(), [-travel[0], -travel[1]])
}

/// Where a wall of inward normal `normal_in_body` first touches the bumper
/// a robot built from `robot` and `engine` carries at `bumper_offset_m`:
/// parry's contact query against the wall's half-space
/// ([`caster_subject::Bumper::wall_touch`]), the same bumper every subject builds.
///
/// # Errors
/// The bumper's shape cannot be built, or the wall would meet a whole edge.
pub fn wall_touch(
    robot: &RobotParams,
    engine: &EngineSettings,
    bumper_offset_m: [f64; 2],
    normal_in_body: [f64; 2],
) -> Result<WallTouch, BumperError> {
    let bumper = Bumper::new(robot, engine, bumper_offset_m)?;
    Ok(bumper.wall_touch(normal_in_body)?)
}

/// Why a scene's bumper has no single contact with its wall.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BumperError {
    /// The bumper's setting does not fit the robot.
    #[error("engine.{} = {}: expected {}", .0.field, .0.value, .0.expected)]
    Shape(#[from] caster_subject::SettingsError),
    /// The wall would meet an edge, or parry found no contact.
    #[error(transparent)]
    Touch(#[from] TouchError),
}

/// The robot's state as it approaches the wall.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Approach {
    /// Steering angles `(φ1, φ2, φ3)` at the moment it is set rolling (degrees).
    #[serde(deserialize_with = "finite3")]
    pub phi_deg: [f64; 3],
    /// Speed of the platform centre `C` (m/s).
    #[serde(deserialize_with = "positive")]
    pub speed_m_per_s: f64,
    /// Direction of travel of `C` in the body frame (degrees from `x`).
    #[serde(default, deserialize_with = "finite")]
    pub direction_deg: f64,
}

/// The wall and the contact.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Wall {
    /// Angle between the direction of travel and the wall's inward normal
    /// reversed (0 = head-on), degrees, positive counter-clockwise.
    #[serde(default, deserialize_with = "incidence")]
    pub incidence_deg: f64,
    /// Coefficient of restitution `e` (default 0.8).
    #[serde(default = "default_restitution", deserialize_with = "unit_interval")]
    pub restitution: f64,
    /// How the bounce is produced: `engine` or `harness` (required when
    /// `e > 0`; must be absent or `plastic` when `e = 0`).
    #[serde(default)]
    pub restitution_mode: Option<RestitutionMode>,
    /// Wall friction coefficient (the paper's wall is frictionless, Eq. 61).
    #[serde(default, deserialize_with = "nonnegative")]
    pub friction: f64,
    /// Offset of the bumper's centre from `C`, body frame (m). Non-zero puts
    /// the contact off the line of travel through `C`: the impact also spins.
    #[serde(default, deserialize_with = "finite2")]
    pub bumper_offset_m: [f64; 2],
    /// Initial gap between bumper and wall, in steps of travel at the
    /// approach's normal speed (default 0.25: the contact starts early in a
    /// step; one that starts at a step's very end lets the engine's
    /// restitution pass do the whole bounce).
    #[serde(default = "default_gap_steps", deserialize_with = "positive")]
    pub gap_steps: f64,
}

/// The coefficient of restitution when a scene or sweep leaves it out.
pub const DEFAULT_RESTITUTION: f64 = 0.8;
/// The initial gap, in steps of travel, when a scene or sweep leaves it out.
pub const DEFAULT_GAP_STEPS: f64 = 0.25;

fn default_restitution() -> f64 {
    DEFAULT_RESTITUTION
}

/// [`DEFAULT_GAP_STEPS`], for `#[serde(default = …)]`.
#[must_use]
pub fn default_gap_steps() -> f64 {
    DEFAULT_GAP_STEPS
}

/// What a scene is judged by. Every bound is relative unless its name says
/// otherwise; defaults in [`Tolerances::default`] with their reasons.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct Tolerances {
    /// `|J_sim − J_ref| / J_ref`: the reference is the exact model (plastic,
    /// harness) or the two-mass explanation (engine).
    #[serde(deserialize_with = "positive")]
    pub impulse_rel: f64,
    /// `|(Δv_x, Δv_y, Δω·R_b)| / |v_C⁻|` against the exact model's post-impact
    /// twist (plastic and harness modes; `R_b` the bumper radius).
    #[serde(deserialize_with = "positive")]
    pub twist_rel: f64,
    /// `|e_eff − e|` (harness mode only).
    #[serde(deserialize_with = "positive")]
    pub restitution_abs: f64,
    /// `|J_momentum − J_contacts| / J_contacts`: the impulse implied by the
    /// measured twist change through the exact inertia against the summed
    /// contact impulses.
    #[serde(deserialize_with = "positive")]
    pub momentum_rel: f64,
}

impl Default for Tolerances {
    /// The targets: impulse within 0.5 % worst case (median 0.1 % is
    /// judged over all scenes by `validate`), post-impact twist within 1 %,
    /// effective restitution within 0.005 of e; the momentum balance within
    /// 1 % (it divides by the exact inertia at the pre-impact configuration,
    /// which the casters leave while the contact lasts).
    fn default() -> Self {
        Self {
            impulse_rel: 5e-3,
            twist_rel: 1e-2,
            restitution_abs: 5e-3,
            momentum_rel: 1e-2,
        }
    }
}

/// One scene.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    /// What the scene is about, for people.
    pub description: String,
    /// Robot parameters; keys left out keep Table 1's.
    #[serde(default)]
    pub robot: RobotParams,
    /// The approach.
    pub approach: Approach,
    /// The wall.
    pub wall: Wall,
    /// Engine settings; keys left out keep the defaults of `docs/simulation.md`.
    #[serde(default)]
    pub engine: EngineSettings,
    /// MuJoCo's own contact and solver settings (the `mujoco` subject
    /// only); keys left out keep `MujocoSettings::default`.
    #[serde(default, skip_serializing_if = "MujocoSettings::is_default")]
    pub mujoco: MujocoSettings,
    /// Tolerances.
    #[serde(default)]
    pub tolerances: Tolerances,
    /// Time limits.
    #[serde(default)]
    pub run: RunLimits,
    /// A second wall, parallel, behind the robot: repeated impacts.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub repeat: Option<Repeat>,
    /// A second wall meeting the first at a corner: two contacts at once
    /// or nearly.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub corner: Option<Corner>,
    /// The settings profile the run uses and the engine options it sets
    /// (never read from a scene file: the registry sets it for a measured
    /// subject's profile; a scene file runs as stated). Carried into the
    /// report; its options go to a child-process adapter's `build`.
    #[serde(skip)]
    pub profile: ProfileRecord,
}

/// The `[robot]` and `[engine]` tables checked by their own types, an error
/// located at the offending key (shared by scene and sweep files).
///
/// # Errors
/// [`SceneError`] at the offending key.
pub fn check_robot_and_engine(
    text: &str,
    origin: &str,
    robot: &RobotParams,
    engine: &EngineSettings,
) -> Result<(), SceneError> {
    if let Err(caster_model::ParamsError::Invalid {
        field,
        value,
        expected,
    }) = robot.validate()
    {
        return Err(error_at(
            text,
            origin,
            "robot",
            &field,
            format!("robot.{field} = {value}: expected {expected}"),
        ));
    }
    if let Err(e) = engine.validate() {
        return Err(error_at(
            text,
            origin,
            "engine",
            e.field,
            format!("engine.{} = {}: expected {}", e.field, e.value, e.expected),
        ));
    }
    Ok(())
}

impl Scene {
    /// Parse and check a scene; `origin` names it in errors.
    ///
    /// # Errors
    /// [`SceneError`] with the file, line, column, key and what was expected.
    pub fn from_toml_str(text: &str, origin: &str) -> Result<Self, SceneError> {
        let scene: Self = parse_located(text, origin)?;
        let at =
            |table: &str, key: &str, message: String| error_at(text, origin, table, key, message);
        check_robot_and_engine(text, origin, &scene.robot, &scene.engine)?;
        if let Err(e) = scene.mujoco.validate() {
            return Err(at(
                "mujoco",
                e.field,
                format!("mujoco.{} = {}: expected {}", e.field, e.value, e.expected),
            ));
        }
        scene.run.check(&scene.engine, text, origin)?;
        let e = scene.wall.restitution;
        match (e > 0.0, scene.wall.restitution_mode) {
            (true, None) => {
                return Err(at(
                    "wall",
                    "restitution",
                    format!(
                        "wall.restitution = {e} > 0 needs wall.restitution_mode = \"engine\" (Rapier's own bounce) or \"harness\" (the bounce applied by the harness)"
                    ),
                ));
            }
            (true, Some(RestitutionMode::Plastic)) => {
                return Err(at(
                    "wall",
                    "restitution_mode",
                    format!(
                        "wall.restitution_mode = \"plastic\" needs wall.restitution = 0, got {e}"
                    ),
                ));
            }
            (false, Some(m)) if m != RestitutionMode::Plastic => {
                return Err(at(
                    "wall",
                    "restitution_mode",
                    format!(
                        "wall.restitution = 0 is a plastic impact: leave wall.restitution_mode out (or \"plastic\"), got \"{}\"",
                        m.name()
                    ),
                ));
            }
            _ => {}
        }
        scene.check_bumper(text, origin)?;
        scene.check_repeat(text, origin)?;
        scene.check_corner(text, origin)?;
        Ok(scene)
    }

    /// A corner's second wall normal (from the wall into the robot), body frame.
    #[must_use]
    pub fn second_normal_in_body(&self, corner: Corner) -> [f64; 2] {
        rotate(corner.angle_deg.to_radians(), self.normal_in_body())
    }

    /// Impacts the scene judges: one, or `repeat.impacts`.
    #[must_use]
    pub fn impacts(&self) -> usize {
        self.repeat.map_or(1, |r| r.impacts)
    }

    /// The bumper fits the robot and meets the wall at one point.
    fn check_bumper(&self, text: &str, origin: &str) -> Result<(), SceneError> {
        match wall_touch(
            &self.robot,
            &self.engine,
            self.wall.bumper_offset_m,
            self.normal_in_body(),
        ) {
            Ok(_) => Ok(()),
            Err(BumperError::Shape(e)) => Err(error_at(
                text,
                origin,
                "engine",
                e.field,
                BumperError::Shape(e.clone()).to_string(),
            )),
            Err(BumperError::Touch(why)) => Err(error_at(
                text,
                origin,
                "wall",
                "incidence_deg",
                format!(
                    "wall.incidence_deg = {} with approach.direction_deg = {}: {why}; expected a direction of travel and incidence that meet a corner",
                    self.wall.incidence_deg, self.approach.direction_deg
                ),
            )),
        }
    }

    /// Read a scene file.
    ///
    /// # Errors
    /// [`SceneError`] if it cannot be read or used.
    pub fn from_file(path: &Path) -> Result<Self, SceneError> {
        let text = std::fs::read_to_string(path).map_err(|e| SceneError::read(path, false, &e))?;
        Self::from_toml_str(&text, &path.display().to_string())
    }

    /// The direction of travel of `C`, body frame.
    #[must_use]
    pub fn travel_in_body(&self) -> [f64; 2] {
        travel_in_body(self.approach.direction_deg)
    }

    /// The wall normal (from the wall into the robot), body frame.
    #[must_use]
    pub fn normal_in_body(&self) -> [f64; 2] {
        normal_in_body(self.approach.direction_deg, self.wall.incidence_deg)
    }

    /// The twist the robot is set rolling with: the approach speed along
    /// the direction of travel, no spin.
    #[must_use]
    pub fn twist_in_body(&self) -> [f64; 3] {
        let travel = self.travel_in_body();
        let speed = self.approach.speed_m_per_s;
        [speed * travel[0], speed * travel[1], 0.0]
    }

    /// The restitution mode in force.
    #[must_use]
    pub fn mode(&self) -> RestitutionMode {
        if self.wall.restitution == 0.0 {
            RestitutionMode::Plastic
        } else {
            self.wall
                .restitution_mode
                .unwrap_or(RestitutionMode::Harness)
        }
    }
}

/// Every `*.toml` scene directly in `dir`, sorted by file name (the scene id).
///
/// # Errors
/// [`SceneError`] if the folder cannot be read.
pub fn scene_files(dir: &Path) -> Result<Vec<std::path::PathBuf>, SceneError> {
    let entries = std::fs::read_dir(dir).map_err(|e| SceneError::read(dir, true, &e))?;
    let mut files: Vec<_> = entries
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml") && p.is_file())
        .collect();
    files.sort();
    Ok(files)
}
