//! Engine settings that change the simulated physics. Every one is explicit,
//! has a default chosen by measurement (see `docs/simulation.md`), and is
//! recorded next to any result it produced.

use serde::{Deserialize, Serialize};

/// How the platform is attached to the world.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RootMode {
    /// A collider-less fixed anchor is the multibody root and the platform
    /// hangs on a joint that locks roll and pitch (x, y, z and yaw free): the
    /// planar motion the analytic model assumes.
    HeldLevel,
    /// The platform is a free 6-DoF root: it may pitch and lift a wheel.
    Free,
}

/// How the seven bodies are joined: the engine formulation under test.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Joints {
    /// One reduced-coordinate multibody (Featherstone): the joints hold
    /// exactly, the solver sees the chain's generalized mass.
    Multibody,
    /// Seven free rigid bodies held together by Rapier's impulse joints
    /// (maximal coordinates, each joint a stiff soft constraint solved with
    /// the contacts): what most Bevy and game users build.
    Impulse,
}

impl Joints {
    /// Its name in records (`multibody`, `impulse`).
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Self::Multibody => "multibody",
            Self::Impulse => "impulse",
        }
    }
}

/// Which subjects (engine formulations under test) a scene runs on: the
/// `[engine] subject` key. The harness implements each subject; this is
/// only the choice, kept with the engine settings because it is read from
/// the scene's `[engine]` table.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SubjectChoice {
    /// Every subject that is built (the default).
    #[default]
    All,
    /// Only the Rapier multibody.
    RapierMultibody,
    /// Only the Rapier impulse-joint robot.
    RapierImpulseJoints,
    /// Only the robot loaded from its URDF into Rapier's f32 build.
    RapierUrdfF32,
    /// Only the robot compiled from its MJCF by MuJoCo (built with the
    /// cargo feature `mujoco`).
    Mujoco,
    /// Only the robot loaded from its URDF by PyBullet, a child-process
    /// subject (available after `scripts/install-pybullet.sh`).
    Bullet,
    /// Only the robot loaded from its URDF by DART (dartpy), a
    /// child-process subject (available after `scripts/install-dart.sh`).
    Dart,
    /// Only the robot loaded from its URDF by Drake (pydrake), a
    /// child-process subject (available after `scripts/install-drake.sh`).
    Drake,
    /// Only the robot as seven bodies and XPBD joints in Avian, a
    /// child-process subject (available after `scripts/install-avian.sh`).
    Avian,
}

impl SubjectChoice {
    /// Whether the subject called `name` runs.
    #[must_use]
    pub fn includes(self, name: &str) -> bool {
        self.name().is_none_or(|chosen| chosen == name)
    }

    /// The one subject chosen, by name (`None` for every subject).
    #[must_use]
    pub fn name(self) -> Option<&'static str> {
        match self {
            Self::All => None,
            Self::RapierMultibody => Some("rapier-multibody"),
            Self::RapierImpulseJoints => Some("rapier-impulse-joints"),
            Self::RapierUrdfF32 => Some("rapier-urdf-f32"),
            Self::Mujoco => Some("mujoco"),
            Self::Bullet => Some("bullet"),
            Self::Dart => Some("dart"),
            Self::Drake => Some("drake"),
            Self::Avian => Some("avian"),
        }
    }

    /// The default choice (for `skip_serializing_if`).
    #[must_use]
    pub fn is_all(&self) -> bool {
        *self == Self::All
    }
}

/// The wheels' collision shape.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum WheelShape {
    /// A ball of radius `r`: one contact point exactly below the wheel centre.
    Ball,
    /// A cylinder of radius `r` about the axle (the real shape).
    Cylinder,
}

/// The bumper's outline seen from above: the `[engine] bumper` key. Either
/// shape touches only walls, at the bumper height, and contains the ball of
/// `caster-sim`'s `SimRobot::bumper_radius` (so no wheel or link reaches a wall
/// first); `docs/engines.md`, "The bumper".
#[derive(Debug, Clone, Copy, PartialEq, Default, Serialize, Deserialize)]
#[serde(tag = "shape", rename_all = "kebab-case", deny_unknown_fields)]
pub enum BumperShape {
    /// A ball (the default): every wall contact is one point on the ball,
    /// along the wall normal from its centre.
    #[default]
    Ball,
    /// An equilateral triangle with rounded corners (a flat triangle swept
    /// by a ball of `corner_radius_m`, parry's `RoundShape<Triangle>`), as
    /// on many three-caster bases. Its inscribed circle is the ball
    /// bumper's, so its corners reach further: a wall met by a corner gets
    /// one contact point off the line of travel, and the impact spins the robot.
    #[serde(rename_all = "snake_case")]
    RoundedTriangle {
        /// The corners' radius (m), in `(0, the ball bumper's radius)`.
        corner_radius_m: f64,
        /// Direction of the first corner from the bumper's centre, body
        /// frame, degrees from `x` (default 90: towards `+y`).
        #[serde(default = "default_first_corner_deg")]
        first_corner_deg: f64,
    },
}

fn default_first_corner_deg() -> f64 {
    90.0
}

impl BumperShape {
    /// The default shape (for `skip_serializing_if`: records of ball-bumper
    /// runs stay as they were before the shape was a setting).
    #[must_use]
    pub fn is_ball(&self) -> bool {
        *self == Self::Ball
    }
}

/// How two colliders' coefficients combine (Rapier's `CoefficientCombineRule`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum CombineRule {
    /// Mean of the two.
    Average,
    /// The smaller.
    Min,
    /// The product.
    Multiply,
    /// The larger.
    Max,
}

impl CombineRule {
    /// The coefficient of two colliders that carry `a` and `b`, as Rapier
    /// combines them (for an engine that does not combine by Rapier's
    /// rules, such as MuJoCo, to be given the same coefficient).
    #[must_use]
    pub fn combine(self, a: f64, b: f64) -> f64 {
        match self {
            Self::Average => 0.5 * (a + b),
            Self::Min => a.min(b),
            Self::Multiply => a * b,
            Self::Max => a.max(b),
        }
    }

    /// The coefficient of two colliders that both carry `x`.
    #[must_use]
    pub fn of_equal(self, x: f64) -> f64 {
        self.combine(x, x)
    }
}

/// Everything about the engine and the simulated robot that is not in
/// [`caster_model::RobotParams`].
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct EngineSettings {
    /// Time step (s).
    pub dt_s: f64,
    /// Solver substeps per step (Rapier's `num_solver_iterations`).
    pub substeps: usize,
    /// Stabilization iterations per substep (friction is solved there).
    pub stabilization_iterations: usize,
    /// Gauss–Seidel iterations per substep.
    pub pgs_iterations: usize,
    /// Gravity along −z (m/s²).
    pub gravity_m_per_s2: f64,
    /// Friction coefficient of wheels and ground.
    pub wheel_friction: f64,
    /// How wheel and ground friction combine.
    pub friction_combine: CombineRule,
    /// Root held level or free.
    pub root: RootMode,
    /// Wheel collision shape.
    pub wheel_shape: WheelShape,
    /// Damping of every multibody DoF (Rapier's default is 0.1 on angular DoFs).
    pub joint_damping: f64,
    /// Rapier's contact recycling (may freeze contact points for small motions).
    pub contact_recycling: bool,
    /// Clearance added to the bumper beyond the farthest wheel reach (m).
    pub bumper_clearance_m: f64,
    /// The bumper's outline (left out of records while it is the ball).
    #[serde(skip_serializing_if = "BumperShape::is_ball")]
    pub bumper: BumperShape,
    /// Platform roll and pitch inertia (kg·m²), used only with a free root.
    /// `None`: a thin disc of radius `R`, `¼ m_pl R²`.
    pub platform_roll_pitch_inertia_kg_m2: Option<f64>,
    /// Which subjects the scene runs on (not a physics setting: left out of
    /// records when it is the default, every subject).
    #[serde(skip_serializing_if = "SubjectChoice::is_all")]
    pub subject: SubjectChoice,
    /// `static_contact_softness.natural_frequency` (Hz) of every contact
    /// with a fixed body (the ground, the walls: all of this robot's);
    /// `None` is Rapier's 60. This and the fields below are Rapier's solver
    /// settings a scene leaves at Rapier's defaults (each `None`, left out
    /// of records): what the Rapier subjects' settings profiles set, never
    /// the scene's physics.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub static_contact_frequency_hz: Option<f64>,
    /// `static_contact_softness.damping_ratio`; `None` is Rapier's 10.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub static_contact_damping_ratio: Option<f64>,
    /// `warmstart_coefficient` in `[0, 1]`; `None` is Rapier's 1.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub warmstart_coefficient: Option<f64>,
    /// `friction_model`; `None` is Rapier's `simplified`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub friction_model: Option<FrictionModel>,
    /// The impulse joints' `softness.natural_frequency` (Hz); `None` is
    /// Rapier's 1e6. Read only by the impulse-joint robot.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub joint_frequency_hz: Option<f64>,
    /// The impulse joints' `softness.damping_ratio`; `None` is Rapier's 1.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub joint_damping_ratio: Option<f64>,
    /// `normalized_allowed_linear_error` (m per length unit, 1 m here);
    /// `None` is Rapier's 0.005.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub allowed_linear_error: Option<f64>,
    /// `normalized_max_corrective_velocity` (m/s per length unit); `None`
    /// is Rapier's 3.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_corrective_velocity: Option<f64>,
    /// `normalized_prediction_distance` (m per length unit); `None` is
    /// Rapier's 0.02.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub prediction_distance: Option<f64>,
}

/// Rapier's friction model (`IntegrationParameters::friction_model`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum FrictionModel {
    /// One Coulomb constraint per group of four contacts and a twist
    /// constraint (Rapier's default).
    Simplified,
    /// One Coulomb constraint per contact point.
    Coulomb,
}

impl EngineSettings {
    /// These settings with every optional Rapier solver setting unset
    /// (each then at Rapier's default).
    #[must_use]
    pub fn with_rapier_options_unset(self) -> Self {
        Self {
            static_contact_frequency_hz: None,
            static_contact_damping_ratio: None,
            warmstart_coefficient: None,
            friction_model: None,
            joint_frequency_hz: None,
            joint_damping_ratio: None,
            allowed_linear_error: None,
            max_corrective_velocity: None,
            prediction_distance: None,
            ..self
        }
    }

    /// The first of Rapier's optional solver settings out of range.
    fn check_rapier_solver(&self) -> Result<(), SettingsError> {
        let positive = [
            (
                "static_contact_frequency_hz",
                self.static_contact_frequency_hz,
            ),
            (
                "static_contact_damping_ratio",
                self.static_contact_damping_ratio,
            ),
            ("joint_frequency_hz", self.joint_frequency_hz),
            ("joint_damping_ratio", self.joint_damping_ratio),
            ("allowed_linear_error", self.allowed_linear_error),
            ("max_corrective_velocity", self.max_corrective_velocity),
            ("prediction_distance", self.prediction_distance),
        ];
        for (field, value) in positive {
            if let Some(x) = value
                && !(x.is_finite() && x > 0.0)
            {
                return Err(SettingsError {
                    field,
                    value: x.to_string(),
                    expected: "a number > 0",
                });
            }
        }
        if let Some(w) = self.warmstart_coefficient
            && !(0.0..=1.0).contains(&w)
        {
            return Err(SettingsError {
                field: "warmstart_coefficient",
                value: w.to_string(),
                expected: "a number in [0, 1]",
            });
        }
        Ok(())
    }
}

impl Default for EngineSettings {
    /// Defaults chosen by measurement: see `docs/simulation.md`.
    fn default() -> Self {
        Self {
            dt_s: 1.0 / 1000.0,
            substeps: 4,
            stabilization_iterations: 4,
            pgs_iterations: 1,
            gravity_m_per_s2: 9.81,
            wheel_friction: 100.0,
            friction_combine: CombineRule::Max,
            root: RootMode::HeldLevel,
            wheel_shape: WheelShape::Ball,
            joint_damping: 0.0,
            contact_recycling: true,
            bumper_clearance_m: 0.01,
            bumper: BumperShape::Ball,
            platform_roll_pitch_inertia_kg_m2: None,
            subject: SubjectChoice::All,
            static_contact_frequency_hz: None,
            static_contact_damping_ratio: None,
            warmstart_coefficient: None,
            friction_model: None,
            joint_frequency_hz: None,
            joint_damping_ratio: None,
            allowed_linear_error: None,
            max_corrective_velocity: None,
            prediction_distance: None,
        }
    }
}

/// The largest time step accepted (s): 50 times the default, far coarser
/// than any contact this robot's wheels resolve.
pub const MAX_DT_S: f64 = 0.05;
/// The most substeps per step.
pub const MAX_SUBSTEPS: usize = 256;
/// The most PGS or stabilization iterations per substep.
pub const MAX_SOLVER_ITERATIONS: usize = 64;

/// A setting out of range.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("engine setting `{field}` = {value}: expected {expected}")]
pub struct SettingsError {
    /// The field.
    pub field: &'static str,
    /// The value given.
    pub value: String,
    /// The allowed range.
    pub expected: &'static str,
}

impl EngineSettings {
    /// The friction coefficient of a wheel on the ground: both carry
    /// `wheel_friction`, combined by `friction_combine`.
    #[must_use]
    pub fn ground_friction(&self) -> f64 {
        self.friction_combine.of_equal(self.wheel_friction)
    }

    /// Check every field.
    ///
    /// # Errors
    /// The first field out of range.
    pub fn validate(&self) -> Result<(), SettingsError> {
        let err = |field, value: String, expected| {
            Err(SettingsError {
                field,
                value,
                expected,
            })
        };
        if !(self.dt_s.is_finite() && self.dt_s > 0.0 && self.dt_s <= MAX_DT_S) {
            return err("dt_s", self.dt_s.to_string(), "a time step in (0, 0.05] s");
        }
        if !(1..=MAX_SUBSTEPS).contains(&self.substeps) {
            return err(
                "substeps",
                self.substeps.to_string(),
                "an integer in 1..=256",
            );
        }
        if !(1..=MAX_SOLVER_ITERATIONS).contains(&self.stabilization_iterations) {
            return err(
                "stabilization_iterations",
                self.stabilization_iterations.to_string(),
                "an integer in 1..=64",
            );
        }
        if !(1..=MAX_SOLVER_ITERATIONS).contains(&self.pgs_iterations) {
            return err(
                "pgs_iterations",
                self.pgs_iterations.to_string(),
                "an integer in 1..=64",
            );
        }
        if !(self.gravity_m_per_s2.is_finite() && self.gravity_m_per_s2 > 0.0) {
            return err(
                "gravity_m_per_s2",
                self.gravity_m_per_s2.to_string(),
                "a number > 0 (the wheels need a normal force to roll)",
            );
        }
        if !(self.wheel_friction.is_finite() && self.wheel_friction >= 0.0) {
            return err(
                "wheel_friction",
                self.wheel_friction.to_string(),
                "a number >= 0",
            );
        }
        if !(self.joint_damping.is_finite() && self.joint_damping >= 0.0) {
            return err(
                "joint_damping",
                self.joint_damping.to_string(),
                "a number >= 0",
            );
        }
        if !(self.bumper_clearance_m.is_finite() && self.bumper_clearance_m > 0.0) {
            return err(
                "bumper_clearance_m",
                self.bumper_clearance_m.to_string(),
                "a number > 0 (m)",
            );
        }
        if let BumperShape::RoundedTriangle {
            corner_radius_m,
            first_corner_deg,
        } = self.bumper
        {
            if !(corner_radius_m.is_finite() && corner_radius_m > 0.0) {
                return err(
                    "bumper.corner_radius_m",
                    corner_radius_m.to_string(),
                    "a number > 0 (m), below the ball bumper's radius",
                );
            }
            if !first_corner_deg.is_finite() {
                return err(
                    "bumper.first_corner_deg",
                    first_corner_deg.to_string(),
                    "a finite angle (degrees)",
                );
            }
        }
        if let Some(i) = self.platform_roll_pitch_inertia_kg_m2
            && !(i.is_finite() && i > 0.0)
        {
            return err(
                "platform_roll_pitch_inertia_kg_m2",
                i.to_string(),
                "a number > 0",
            );
        }
        self.check_rapier_solver()
    }
}
