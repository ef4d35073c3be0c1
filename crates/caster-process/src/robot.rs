//! The robot an adapter simulates, driven and read as `caster-sim` drives
//! and reads its own: the state from the adapter's body frames and joint
//! rates ([`SimState::from_reads`]), slip from the wheels' velocities, the
//! impulses as the adapter reports them.
//!
//! A request that cannot report failure through its signature (setting a
//! twist, placing a wall) keeps its error, and the next [`ProcessRobot::step`]
//! returns it, so a scene ends with it instead of running on without the
//! change.

use std::sync::{Arc, Mutex, PoisonError};

use caster_export::{ExportSpec, RobotDescription};
use caster_model::RobotParams;
use caster_model::kinematics::{CHAINS, chain_rates};
use caster_sim::{
    CombineRule, EngineSettings, Placement, RestRecord, SimError, SimRobot, WallMaterial,
};
use caster_subject::EngineOptions;
use nalgebra::Vector3;
use serde::Serialize;

use crate::child::{AdapterCommand, Connection};
use crate::error::{ProcessError, field};
use crate::pool;
use crate::wire::{
    BuildRequest, Hello, Readings, Request, RestReply, Roles, RootPose, WallRequest,
};

mod link;
mod read;

pub use read::readings_finite;

/// A child-process subject's record: the handshake and every setting the
/// adapter reports in force.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ProcessRecord {
    /// The engine (the adapter's handshake).
    pub engine: String,
    /// Its version.
    pub version: String,
    /// The adapter and its version.
    pub adapter: String,
    /// The protocol version spoken.
    pub protocol: u32,
    /// How the robot came to rest: `placed` from the engine's contact law,
    /// or `settled` by stepping.
    pub rest: String,
    /// The root.
    pub root: caster_sim::RootMode,
    /// The adapter's `record` reply (engine name, version, every setting).
    pub record: serde_json::Value,
}

/// The bodies every reading carries, in order: platform, links, wheels.
pub const BODIES: [&str; 7] = [
    "platform", "link_1", "link_2", "link_3", "wheel_1", "wheel_2", "wheel_3",
];

/// The robot in an adapter's engine, behind the subject protocol.
#[derive(Debug)]
pub struct ProcessRobot {
    command: Arc<AdapterCommand>,
    build: Arc<BuildRequest>,
    /// The child, once connected (a clone starts without one).
    conn: Mutex<Option<Connection>>,
    /// The state a clone returns to when it connects.
    restore: Option<serde_json::Value>,
    hello: Hello,
    record: serde_json::Value,
    readings: Readings,
    params: RobotParams,
    settings: EngineSettings,
    phi0_rad: [f64; CHAINS],
    bumper_radius_m: f64,
    bumper: (f64, CombineRule),
    /// The walls placed, in order: point, inward normal, material.
    walls: Vec<([f64; 2], [f64; 2], WallMaterial)>,
    failed: Option<ProcessError>,
}

impl ProcessRobot {
    /// Export the robot `caster-sim` would build from these inputs as URDF
    /// and have the adapter `command` build it.
    ///
    /// # Errors
    /// Invalid parameters or settings, or any failure of the adapter
    /// ([`SimError::Process`] with the protocol's message).
    pub fn build(
        params: &RobotParams,
        settings: &EngineSettings,
        placement: &Placement,
        bumper_centre_in_body_m: [f64; 2],
        options: &EngineOptions,
        command: &AdapterCommand,
    ) -> Result<Self, SimError> {
        let spec = ExportSpec {
            params,
            settings,
            placement,
            bumper_centre_in_body_m,
        };
        let description = RobotDescription::new(&spec, "a child-process subject")?;
        let build = build_request(&description, settings, options);
        let mut robot = Self {
            command: Arc::new(command.clone()),
            build: Arc::new(build),
            conn: Mutex::new(None),
            restore: None,
            hello: Hello::default(),
            record: serde_json::Value::Null,
            readings: Readings::default(),
            params: *params,
            settings: *settings,
            phi0_rad: placement.phi_rad,
            bumper_radius_m: SimRobot::bumper_radius(params, settings, bumper_centre_in_body_m),
            bumper: (0.0, CombineRule::Max),
            walls: Vec::new(),
            failed: None,
        };
        robot.connect().map_err(load)?;
        if !robot.hello.roots.contains(&settings.root) {
            return Err(SimError::Load(format!(
                "{} {} cannot build a {:?} root (it builds {:?})",
                robot.hello.engine, robot.hello.version, settings.root, robot.hello.roots
            )));
        }
        robot.record = robot.fetch_record().map_err(load)?;
        Ok(robot)
    }

    /// Keep the first error of a request whose caller cannot take it.
    fn keep<T>(&mut self, result: Result<T, ProcessError>) {
        if let Err(e) = result {
            self.failed.get_or_insert(e);
        }
    }

    /// What the adapter said in its handshake.
    #[must_use]
    pub fn hello(&self) -> &Hello {
        &self.hello
    }

    /// The record a report carries: the handshake, the root and the
    /// adapter's record of every setting in force.
    #[must_use]
    pub fn process_record(&self) -> ProcessRecord {
        let hello = &self.hello;
        ProcessRecord {
            engine: hello.engine.clone(),
            version: hello.version.clone(),
            adapter: hello.adapter.clone(),
            protocol: hello.protocol,
            rest: hello.rest.clone(),
            root: self.settings.root,
            record: self.record.clone(),
        }
    }

    /// The adapter's record of every setting in force (its `record` reply).
    #[must_use]
    pub fn record(&self) -> &serde_json::Value {
        &self.record
    }

    /// The command the adapter runs as.
    #[must_use]
    pub fn command(&self) -> &AdapterCommand {
        &self.command
    }

    /// The robot parameters it was built from.
    #[must_use]
    pub fn params(&self) -> &RobotParams {
        &self.params
    }

    /// The engine settings in force.
    #[must_use]
    pub fn settings(&self) -> &EngineSettings {
        &self.settings
    }

    /// The last readings.
    #[must_use]
    pub fn readings(&self) -> &Readings {
        &self.readings
    }

    /// Advance one time step.
    ///
    /// # Errors
    /// A kept error of an earlier request, the adapter's failure, or a
    /// non-finite state ([`SimError::Diverged`]).
    pub fn step(&mut self) -> Result<(), SimError> {
        self.step_n(1)
    }

    /// Advance `n` time steps in one request.
    ///
    /// # Errors
    /// As [`ProcessRobot::step`].
    pub fn step_n(&mut self, n: u32) -> Result<(), SimError> {
        if let Some(e) = self.failed.take() {
            return Err(load(e));
        }
        self.call(&Request::Step { n }).map_err(load)?;
        if !readings_finite(&self.readings) {
            return Err(SimError::Diverged {
                time_s: self.readings.time_s,
                what: "a reading of the child-process subject",
            });
        }
        Ok(())
    }

    /// Bring the robot to rest as the adapter does (it says how).
    ///
    /// # Errors
    /// The adapter's failure.
    pub fn place_at_rest(&mut self) -> Result<RestRecord, SimError> {
        let reply = self.call(&Request::Rest).map_err(load)?;
        let rest: RestReply =
            field(&reply, Some("rest"), "rest", "the rest record").map_err(load)?;
        Ok(RestRecord {
            contacts: Vec::new(),
            platform_drop_m: rest.platform_drop_m,
            platform_tilt_rad: rest.platform_tilt_rad,
            warm_start_steps: rest.steps,
            settled_in_place_s: (rest.method == "settled")
                .then_some(rest.steps as f64 * self.settings.dt_s),
        })
    }

    /// Every velocity to zero.
    pub fn stop(&mut self) {
        let r = self.call(&Request::Stop);
        self.keep(r);
    }

    /// Change the time step.
    ///
    /// # Errors
    /// An invalid time step, or the adapter's failure.
    pub fn set_dt(&mut self, dt_s: f64) -> Result<(), SimError> {
        let settings = EngineSettings {
            dt_s,
            ..self.settings
        };
        settings.validate()?;
        self.defer(&Request::SetDt { dt_s }).map_err(load)?;
        self.settings = settings;
        self.record = self.fetch_record().map_err(load)?;
        Ok(())
    }

    /// Simulated time (s).
    #[must_use]
    pub fn time_s(&self) -> f64 {
        self.readings.time_s
    }

    /// Bumper radius (m).
    #[must_use]
    pub fn bumper_radius_m(&self) -> f64 {
        self.bumper_radius_m
    }

    /// The bumper's restitution and how it combines with the wall's.
    pub fn set_bumper_restitution(&mut self, restitution: f64, combine: CombineRule) {
        self.bumper = (restitution, combine);
        // The bumper's coefficients reach the adapter combined into the
        // wall's: without a wall there is nothing to send.
        if !self.walls.is_empty() {
            let r = self.send_wall();
            self.keep(r);
        }
    }

    /// Put one more wall (a half-space) through `point_m` with inward
    /// normal `normal_in_world`; every wall is sent again, in order.
    pub fn add_wall(
        &mut self,
        point_m: [f64; 2],
        normal_in_world: [f64; 2],
        material: &WallMaterial,
    ) {
        self.walls.push((point_m, normal_in_world, *material));
        let r = self.send_wall();
        self.keep(r);
    }

    /// The walls with the bumper's coefficients combined into them (the
    /// bumper's friction is zero, as `caster-sim`'s).
    fn send_wall(&mut self) -> Result<(), ProcessError> {
        let (e_bumper, _) = self.bumper;
        let walls = self
            .walls
            .iter()
            .map(|&(point_m, normal_in_world, m)| WallRequest {
                point_m,
                normal_in_world,
                restitution: m.restitution_combine.combine(e_bumper, m.restitution),
                friction: m.friction_combine.combine(0.0, m.friction),
            })
            .collect();
        self.defer(&Request::Wall { walls })
    }

    /// Set the robot rolling with a body-frame twist: every joint rate from
    /// Eqs. (13)–(15), as `caster_sim::SimRobot::set_twist` does.
    pub fn set_twist(&mut self, twist_in_body: &[f64; 3]) {
        let u = Vector3::from(*twist_in_body);
        let rates = chain_rates(&self.params, &self.phi_rad(), &u);
        let orientation = self
            .readings
            .bodies
            .first()
            .map_or([0.0, 0.0, 0.0, 1.0], |b| b.orientation_xyzw);
        let (v, w) = caster_subject::platform_twist_in_body(orientation, twist_in_body);
        let mut nu = [v, w].concat();
        nu.extend((0..CHAINS).map(|i| rates[i][2]));
        nu.extend((0..CHAINS).map(|i| rates[i][1]));
        let r = self.call(&Request::SetVelocity { nu });
        self.keep(r);
    }

    /// Apply an impulse (N·s, world) at a world point of the platform
    /// during the next step.
    pub fn push_platform(&mut self, impulse_in_world: [f64; 3], point_in_world: [f64; 3]) {
        let r = self.defer(&Request::Push {
            impulse_in_world,
            point_in_world,
        });
        self.keep(r);
    }
}

impl Clone for ProcessRobot {
    /// A copy in a child of its own: the state is saved now and restored
    /// in the copy's child when it is first used (an idle child from the
    /// pool, or a new one).
    fn clone(&self) -> Self {
        let (restore, failed) = match self.saved() {
            Ok(state) => (Some(state), self.failed.clone()),
            Err(e) => (None, Some(e)),
        };
        Self {
            command: Arc::clone(&self.command),
            build: Arc::clone(&self.build),
            conn: Mutex::new(None),
            restore,
            hello: self.hello.clone(),
            record: self.record.clone(),
            readings: self.readings.clone(),
            params: self.params,
            settings: self.settings,
            phi0_rad: self.phi0_rad,
            bumper_radius_m: self.bumper_radius_m,
            bumper: self.bumper,
            walls: self.walls.clone(),
            failed,
        }
    }
}

impl Drop for ProcessRobot {
    /// A child that never failed goes back to the pool; one that did was
    /// already dropped (killed and reaped).
    fn drop(&mut self) {
        let slot = self.conn.get_mut().unwrap_or_else(PoisonError::into_inner);
        if let Some(mut conn) = slot.take()
            && self.failed.is_none()
            && conn.finish_pending().is_ok()
        {
            pool::give_back(conn);
        }
    }
}

/// The build request for an exported robot.
fn build_request(
    d: &RobotDescription,
    settings: &EngineSettings,
    options: &EngineOptions,
) -> BuildRequest {
    let names = |prefix: &str| (1..=CHAINS).map(|i| format!("{prefix}_{i}")).collect();
    BuildRequest {
        urdf: caster_export::to_urdf(d),
        mjcf: Some(caster_export::to_mjcf(d)),
        root: settings.root,
        pose: RootPose {
            position_m: d.root_position_m,
            heading_rad: d.root_heading_rad,
        },
        dt_s: settings.dt_s,
        gravity_m_per_s2: settings.gravity_m_per_s2,
        ground_friction: settings.ground_friction(),
        joint_damping: settings.joint_damping,
        roles: Roles {
            bumper: BODIES[0].to_owned(),
            wheels: names("wheel"),
        },
        bodies: BODIES.iter().map(|s| (*s).to_owned()).collect(),
        steering_joints: names("steer"),
        wheel_joints: names("spin"),
        options: options.clone(),
    }
}

/// A protocol failure as the engine boundary's error.
fn load(e: ProcessError) -> SimError {
    SimError::Process(e.to_string())
}
