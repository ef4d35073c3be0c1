//! Scene files: one TOML file per wall-collision scene, its stem the scene
//! id. A scene states the setup and the tolerances it is judged by; it never
//! holds expected numbers (those are computed). Format: `docs/scenes.md`.

use std::path::Path;

use caster_model::RobotParams;
use caster_sim::EngineSettings;
use serde::{Deserialize, Deserializer, Serialize};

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
}

/// Deserialize a finite number.
///
/// # Errors
/// The deserializer's, or a value out of range.
pub fn finite<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    let v = f64::deserialize(d)?;
    if v.is_finite() {
        Ok(v)
    } else {
        Err(serde::de::Error::custom(format!(
            "expected a finite number, got {v}"
        )))
    }
}

/// Deserialize a number > 0.
///
/// # Errors
/// The deserializer's, or a value out of range.
pub fn positive<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    let v = f64::deserialize(d)?;
    if v.is_finite() && v > 0.0 {
        Ok(v)
    } else {
        Err(serde::de::Error::custom(format!(
            "expected a number > 0, got {v}"
        )))
    }
}

/// Deserialize a number in [0, 1].
///
/// # Errors
/// The deserializer's, or a value out of range.
pub fn unit_interval<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    let v = f64::deserialize(d)?;
    if (0.0..=1.0).contains(&v) {
        Ok(v)
    } else {
        Err(serde::de::Error::custom(format!(
            "expected a number in [0, 1], got {v}"
        )))
    }
}

/// Deserialize a finite number >= 0.
///
/// # Errors
/// The deserializer's, or a value out of range.
pub fn nonnegative<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    let v = f64::deserialize(d)?;
    if v.is_finite() && v >= 0.0 {
        Ok(v)
    } else {
        Err(serde::de::Error::custom(format!(
            "expected a number >= 0, got {v}"
        )))
    }
}

/// Deserialize an incidence angle in (-80, 80) degrees.
///
/// # Errors
/// The deserializer's, or a value out of range.
pub fn incidence<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    let v = f64::deserialize(d)?;
    if v.is_finite() && v.abs() < 80.0 {
        Ok(v)
    } else {
        Err(serde::de::Error::custom(format!(
            "expected an incidence angle in (-80, 80) degrees (0 = head-on; grazing impacts are not scenes), got {v}"
        )))
    }
}

/// Deserialize three finite numbers.
///
/// # Errors
/// The deserializer's, or a value out of range.
pub fn finite3<'de, D: Deserializer<'de>>(d: D) -> Result<[f64; 3], D::Error> {
    let v = <[f64; 3]>::deserialize(d)?;
    if v.iter().all(|x| x.is_finite()) {
        Ok(v)
    } else {
        Err(serde::de::Error::custom(format!(
            "expected three finite numbers, got {v:?}"
        )))
    }
}

/// Deserialize two finite numbers.
///
/// # Errors
/// The deserializer's, or a value out of range.
pub fn finite2<'de, D: Deserializer<'de>>(d: D) -> Result<[f64; 2], D::Error> {
    let v = <[f64; 2]>::deserialize(d)?;
    if v.iter().all(|x| x.is_finite()) {
        Ok(v)
    } else {
        Err(serde::de::Error::custom(format!(
            "expected two finite numbers, got {v:?}"
        )))
    }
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

fn default_restitution() -> f64 {
    0.8
}

fn default_gap_steps() -> f64 {
    0.25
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

/// Time limits.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct RunLimits {
    /// Time the robot rests on the ground before it is set rolling (s).
    #[serde(deserialize_with = "nonnegative")]
    pub settle_s: f64,
    /// Time step while settling (s): settling only brings the robot to rest
    /// on its wheels, so it need not use the scene's (finer) impact step.
    #[serde(deserialize_with = "positive")]
    pub settle_dt_s: f64,
    /// Simulated time allowed from setting it rolling to the end of the impact (s).
    #[serde(deserialize_with = "positive")]
    pub time_limit_s: f64,
}

impl Default for RunLimits {
    /// 0.3 s settles the soft ground contact (the prototype's value); 0.2 s
    /// is ample for an impact that starts within one step.
    fn default() -> Self {
        Self {
            settle_s: 0.3,
            settle_dt_s: 1e-3,
            time_limit_s: 0.2,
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
    /// Tolerances.
    #[serde(default)]
    pub tolerances: Tolerances,
    /// Time limits.
    #[serde(default)]
    pub run: RunLimits,
}

/// A scene file that cannot be used, with where and why.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{path}:{line}:{column}: {message}")]
pub struct SceneError {
    /// The file.
    pub path: String,
    /// 1-based line (1 if unknown).
    pub line: usize,
    /// 1-based column (1 if unknown).
    pub column: usize,
    /// What is wrong: the key and what was expected.
    pub message: String,
}

/// 1-based (line, column) of a byte offset.
fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let column = before
        .rfind('\n')
        .map_or(before.len(), |nl| before.len() - nl - 1)
        + 1;
    (line, column)
}

/// The dotted key (`table.key`) assigned on a 1-based line, if the line is an assignment.
fn key_at_line(text: &str, line: usize) -> Option<String> {
    let mut table = String::new();
    for (n, raw) in text.lines().enumerate() {
        let l = raw.trim();
        if let Some(name) = l.strip_prefix('[').and_then(|x| x.strip_suffix(']')) {
            table = name.trim().to_owned();
        }
        if n + 1 == line {
            let (key, _) = l.split_once('=')?;
            let key = key.trim();
            return Some(if table.is_empty() {
                key.to_owned()
            } else {
                format!("{table}.{key}")
            });
        }
    }
    None
}

/// Where `key` is set inside `[table]` (or at top level for `table = ""`).
fn locate_key(text: &str, table: &str, key: &str) -> (usize, usize) {
    let mut current = String::new();
    for (n, raw) in text.lines().enumerate() {
        let line = raw.trim();
        if let Some(name) = line.strip_prefix('[').and_then(|l| l.strip_suffix(']')) {
            current = name.trim().to_owned();
            continue;
        }
        let bare = key.split('[').next().unwrap_or(key);
        if current == table && line.split('=').next().is_some_and(|k| k.trim() == bare) {
            let column = raw.len() - raw.trim_start().len() + 1;
            return (n + 1, column);
        }
    }
    // Not set in the file: the value is a default; point at the table header.
    text.lines()
        .position(|l| l.trim() == format!("[{table}]"))
        .map_or((1, 1), |n| (n + 1, 1))
}

/// Parse TOML into `T`, locating any error at the file, line, column and key.
///
/// # Errors
/// [`SceneError`] at the offending place.
pub fn parse_located<T: serde::de::DeserializeOwned>(
    text: &str,
    origin: &str,
) -> Result<T, SceneError> {
    toml::from_str(text).map_err(|e| {
        let (line, column) = e.span().map_or((1, 1), |s| line_col(text, s.start));
        let message = e.message().trim().to_owned();
        let message = match key_at_line(text, line) {
            Some(key) if !message.contains(&key) => format!("`{key}`: {message}"),
            _ => message,
        };
        SceneError {
            path: origin.to_owned(),
            line,
            column,
            message,
        }
    })
}

/// A [`SceneError`] at the place `key` of `[table]` is set (or its table header).
#[must_use]
pub fn error_at(
    text: &str,
    origin: &str,
    table: &str,
    key: &str,
    message: String,
) -> SceneError {
    let (line, column) = locate_key(text, table, key);
    SceneError {
        path: origin.to_owned(),
        line,
        column,
        message,
    }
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
        Ok(scene)
    }

    /// Read a scene file.
    ///
    /// # Errors
    /// [`SceneError`] if it cannot be read or used.
    pub fn from_file(path: &Path) -> Result<Self, SceneError> {
        let text = std::fs::read_to_string(path).map_err(|e| SceneError {
            path: path.display().to_string(),
            line: 1,
            column: 1,
            message: format!("cannot read: {e}"),
        })?;
        Self::from_toml_str(&text, &path.display().to_string())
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
    let entries = std::fs::read_dir(dir).map_err(|e| SceneError {
        path: dir.display().to_string(),
        line: 1,
        column: 1,
        message: format!("cannot read the scene folder: {e}"),
    })?;
    let mut files: Vec<_> = entries
        .filter_map(Result::ok)
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == "toml") && p.is_file())
        .collect();
    files.sort();
    Ok(files)
}
