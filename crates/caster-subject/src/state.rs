//! What a subject reports of its robot: the state read back from the
//! engine ([`SimState`], from the raw [`StateReads`]), one step's impulse
//! between two colliders ([`PairImpulse`]), where the robot starts
//! ([`Placement`]), what placing it at rest computed ([`RestRecord`]), a
//! wall's coefficients ([`WallMaterial`]) and what can go wrong
//! ([`SimError`]). Every engine speaks these types; none computes them
//! from the model.

use caster_model::kinematics::CHAINS;

use crate::settings::{CombineRule, SettingsError};

/// What can go wrong building or driving the simulated robot.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    /// Robot parameters out of range.
    #[error(transparent)]
    Params(#[from] caster_model::ParamsError),
    /// Engine settings out of range.
    #[error(transparent)]
    Settings(#[from] SettingsError),
    /// Rapier refused a joint (it would close a loop).
    #[error("rapier refused the multibody joint {0}")]
    Joint(&'static str),
    /// An engine refused the robot's file (the loader's own message).
    #[error("the engine refused the robot: {0}")]
    Load(String),
    /// A child-process subject's adapter failed (it timed out, exited,
    /// wrote what is not the protocol, or refused a request): the
    /// protocol's message, with the child's last stderr lines.
    #[error("the child-process subject failed: {0}")]
    Process(String),
    /// A subject in another process (`crate::remote`) failed: its own
    /// error's message, word for word.
    #[error("{0}")]
    Remote(String),
    /// The robot cannot be placed at rest where it stands.
    #[error("cannot place the robot at rest: {0}")]
    Rest(RestFailure),
    /// The simulation produced a non-finite number.
    #[error("the simulation diverged at t = {time_s} s: {what} is not finite")]
    Diverged {
        /// Simulated time.
        time_s: f64,
        /// Which quantity.
        what: &'static str,
    },
}

/// Where the robot starts.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Placement {
    /// Platform centre `C` in the world, (m).
    pub position_m: [f64; 2],
    /// Platform heading `β` (rad).
    pub heading_rad: f64,
    /// Steering angles `φ` (rad).
    pub phi_rad: [f64; CHAINS],
}

/// One chain's state.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ChainState {
    /// Steering angle `φ` (rad, accumulated, not wrapped).
    pub phi_rad: f64,
    /// `η̇ = ω − φ̇` (rad/s).
    pub eta_dot: f64,
    /// Wheel spin rate `θ̇` (rad/s).
    pub theta_dot: f64,
    /// Steering rate `φ̇` (rad/s).
    pub phi_dot: f64,
}

/// The state read back from the engine.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SimState {
    /// Simulated time (s).
    pub time_s: f64,
    /// Platform centre in the world `(x, y, z)` (m).
    pub position_m: [f64; 3],
    /// Platform heading `β` (rad).
    pub heading_rad: f64,
    /// Platform twist `(v_x, v_y, ω)`, body frame, from the generalized velocities.
    pub twist_in_body: [f64; 3],
    /// Platform vertical velocity (m/s).
    pub vertical_velocity_m_per_s: f64,
    /// Each chain.
    pub chains: [ChainState; CHAINS],
    /// All 12 generalized velocities in the spatial model's coordinates
    /// (`spatial_velocity` of `caster-sim`'s robot).
    pub spatial_velocity: [f64; 12],
}

/// What an engine reads of its robot, from which [`SimState`] follows.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StateReads {
    /// Simulated time (s).
    pub time_s: f64,
    /// Platform centre `C` in the world (m).
    pub position_m: [f64; 3],
    /// Platform heading `β` (rad).
    pub heading_rad: f64,
    /// Velocity of `C`, world frame (m/s).
    pub velocity_of_c_in_world: [f64; 3],
    /// Platform angular velocity, world frame (rad/s).
    pub angular_velocity_in_world: [f64; 3],
    /// Steering angles `φ` (rad).
    pub phi_rad: [f64; CHAINS],
    /// The 12 spatial velocities (platform body frame, then `φ̇`, `θ̇`).
    pub spatial_velocity: [f64; 12],
}

impl SimState {
    /// The state from an engine's reads: the planar twist is `C`'s velocity
    /// turned into the heading's frame and the yaw rate; each chain's
    /// `η̇ = ω − φ̇` (every subject reads its state this way).
    #[must_use]
    pub fn from_reads(r: &StateReads) -> Self {
        let (s, c) = r.heading_rad.sin_cos();
        let [vx, vy, vz] = r.velocity_of_c_in_world;
        let twist = [
            c * vx + s * vy,
            -s * vx + c * vy,
            r.angular_velocity_in_world[2],
        ];
        let nu = r.spatial_velocity;
        let chains = std::array::from_fn(|i| ChainState {
            phi_rad: r.phi_rad[i],
            eta_dot: twist[2] - nu[6 + i],
            theta_dot: nu[9 + i],
            phi_dot: nu[6 + i],
        });
        Self {
            time_s: r.time_s,
            position_m: r.position_m,
            heading_rad: r.heading_rad,
            twist_in_body: twist,
            vertical_velocity_m_per_s: vz,
            chains,
            spatial_velocity: nu,
        }
    }
}

/// Normal and tangential impulse of one step between two colliders.
#[derive(Debug, Clone, Copy, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct PairImpulse {
    /// Sum of the normal impulses (N·s, ≥ 0).
    pub normal_n_s: f64,
    /// The impulse on the first collider's body, world frame (N·s), normal part.
    pub normal_on_first_in_world: [f64; 3],
    /// Sum of the magnitudes of the tangential (friction) impulses (N·s).
    pub tangential_n_s: f64,
    /// The tangential (friction) impulse on the first collider's body,
    /// world frame (N·s): the vector sum over the contact points.
    pub tangential_on_first_in_world: [f64; 3],
    /// The moment of the normal and tangential impulses on the first
    /// collider's body about the world origin, world frame (N·m·s):
    /// `Σ r × (P_n + P_t)` over the contact points. With the impulse it is
    /// the contact's whole wrench (a line contact's too).
    pub moment_on_first_about_origin_in_world: [f64; 3],
    /// Number of contact points that carried impulse.
    pub points: usize,
}

/// Impulses on several colliders of one body against the same other (a
/// bumper made of several parts against a wall) add up.
impl std::iter::Sum for PairImpulse {
    fn sum<I: Iterator<Item = Self>>(iter: I) -> Self {
        iter.fold(Self::default(), |a, b| Self {
            normal_n_s: a.normal_n_s + b.normal_n_s,
            normal_on_first_in_world: std::array::from_fn(|k| {
                a.normal_on_first_in_world[k] + b.normal_on_first_in_world[k]
            }),
            tangential_n_s: a.tangential_n_s + b.tangential_n_s,
            tangential_on_first_in_world: std::array::from_fn(|k| {
                a.tangential_on_first_in_world[k] + b.tangential_on_first_in_world[k]
            }),
            moment_on_first_about_origin_in_world: std::array::from_fn(|k| {
                a.moment_on_first_about_origin_in_world[k]
                    + b.moment_on_first_about_origin_in_world[k]
            }),
            points: a.points + b.points,
        })
    }
}

/// Contact coefficients of a wall.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WallMaterial {
    /// Restitution coefficient.
    pub restitution: f64,
    /// How the wall's and the bumper's restitution combine.
    pub restitution_combine: CombineRule,
    /// Friction coefficient.
    pub friction: f64,
    /// How the wall's and the bumper's friction combine.
    pub friction_combine: CombineRule,
}

/// Why cylinder wheels are not placed: Rapier gives a lying cylinder three
/// contact points along its lowest line, off the vertical below the axle,
/// sharing the load unevenly; this model of the rest state does not cover
/// them.
pub const PLACE_CYLINDER: &str = "placement models ball wheels; a cylinder's line contact is not modelled: let the robot settle instead (run.start = \"settle\")";

/// Why a robot cannot be placed at rest.
#[derive(
    Debug, Clone, Copy, PartialEq, Eq, thiserror::Error, serde::Serialize, serde::Deserialize,
)]
pub enum RestFailure {
    /// Cylinder wheels: their line contact is not modelled ([`PLACE_CYLINDER`]).
    #[error("{PLACE_CYLINDER}")]
    CylinderWheels,
    /// The engine's generalized mass matrix cannot be inverted.
    #[error("the mass matrix is singular")]
    SingularMass,
    /// The rest equations have no unique solution (e.g. collinear wheels).
    #[error("the wheels cannot support the robot (singular support)")]
    SingularSupport,
    /// A wheel's load came out negative or not a number.
    #[error("a wheel would have to pull on the ground")]
    WheelPulls,
    /// Gravity does work on a coordinate the wheels cannot balance.
    #[error("the weight is not balanced by the wheels alone")]
    Unbalanced,
}

/// One ground contact point at rest.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RestContact {
    /// The wheel it belongs to.
    pub wheel: usize,
    /// Normal force it carries (N).
    pub normal_force_n: f64,
    /// Its penetration into the ground (m, positive in penetration).
    pub penetration_m: f64,
    /// The engine's projected mass at the point, `1/(J M⁻¹ Jᵀ)` (kg).
    pub projected_mass_kg: f64,
}

/// What placing at rest computed: recorded with the scene.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RestRecord {
    /// The contact points, wheel by wheel.
    pub contacts: Vec<RestContact>,
    /// How far the platform was lowered from the touching pose (m).
    pub platform_drop_m: f64,
    /// Roll and pitch it was turned by (rad; zero with the root held level).
    pub platform_tilt_rad: [f64; 2],
    /// Steps taken at rest afterwards for the warm start.
    pub warm_start_steps: usize,
    /// Simulated time the engine was stepped at rest, without advancing
    /// the clock, after or instead of a solve (s): `None` for a robot placed
    /// from the contact law alone. A subject that cannot place its robot
    /// (MuJoCo, a child process without a contact-law placement, cylinder
    /// wheels) or whose joints must sag (impulse joints) says so here, and
    /// the report says it was settled, not placed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub settled_in_place_s: Option<f64>,
}

/// The platform frame's velocity for a rolling twist, in the platform
/// frame, as the subject protocol's `set_velocity` carries it: the frame
/// origin's velocity `Rᵀ (c·u_x − s·u_y, s·u_x + c·u_y, 0)` and the angular
/// velocity `Rᵀ (0, 0, ω)`, with `R` the platform's orientation
/// (`orientation_xyzw`, normalized) and `s, c` its heading's sine and
/// cosine. Every subject that sets a twist through the platform frame
/// computes it here (the child-process robot for its adapter, and MuJoCo
/// in process, so that MuJoCo through either door starts from the same
/// bits).
#[must_use]
pub fn platform_twist_in_body(
    orientation_xyzw: [f64; 4],
    twist_in_body: &[f64; 3],
) -> ([f64; 3], [f64; 3]) {
    use nalgebra::{Quaternion, UnitQuaternion, Vector3};
    let [x, y, z, w] = orientation_xyzw;
    let rotation = UnitQuaternion::from_quaternion(Quaternion::new(w, x, y, z));
    let axis = rotation * Vector3::x();
    let (s, c) = axis.y.atan2(axis.x).sin_cos();
    let u = twist_in_body;
    let inv = rotation.inverse();
    let v = inv * Vector3::new(c * u[0] - s * u[1], s * u[0] + c * u[1], 0.0);
    let w = inv * Vector3::new(0.0, 0.0, u[2]);
    ([v.x, v.y, v.z], [w.x, w.y, w.z])
}
