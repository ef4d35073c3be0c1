//! The harness's side of the remote wire (`caster_subject::remote`): a
//! [`Subject`] whose every call is made by a child process that runs the
//! same subject's source against another release of its engine.
//!
//! One child holds every instance cloned from one build: a clone is made
//! in the child ([`Call::Clone`]) and shares the pipe, each call a request
//! and its reply under one lock. Every reply to a call that may change the
//! instance carries its reads ([`View`]), so a read costs no round trip and
//! changes nothing. A call whose trait method cannot fail keeps its error
//! for the next one that can.

use std::collections::VecDeque;
use std::io::{BufRead, BufReader, BufWriter, Write};
use std::marker::PhantomData;
use std::path::PathBuf;
use std::process::{Child, ChildStdin, ChildStdout, Command, Stdio};
use std::sync::{Arc, Mutex, PoisonError};

use caster_model::RobotParams;
use caster_subject::remote::{Answer, Call, OwnedBuildSpec, REMOTE_VERSION, Reply, Request, View};
use caster_subject::{
    BuildSpec, CombineRule, DrawnSubject, EngineBounce, EngineReport, PairImpulse, Pose,
    RestRecord, Rotation, SimError, SimState, Subject, WallMaterial, WheelShape,
};

use crate::child::keep_tail;

/// A subject served by a remote adapter: its name here, the subject it
/// asks the adapter for, and where the adapter is.
pub trait RemoteKind: Send + Sync + 'static {
    /// The subject's name in reports.
    const NAME: &'static str;
    /// The subject the adapter serves (its [`Subject::NAME`] there).
    const SERVES: &'static str;
    /// [`Subject::JUDGED`].
    const JUDGED: bool = false;
    /// [`Subject::MEASURED_BECAUSE`].
    const MEASURED_BECAUSE: &'static str;
    /// [`Subject::ENGINE_BOUNCE`].
    const ENGINE_BOUNCE: EngineBounce;
    /// [`Subject::ENGINE_BOUNCE_BY`].
    const ENGINE_BOUNCE_BY: &'static str;
    /// The served subject's [`EngineReport::headline_keys`].
    const HEADLINE_KEYS: &'static [&'static str];
    /// The adapter's program, or why it cannot be found here.
    ///
    /// # Errors
    /// What is missing and how to build it.
    fn program() -> Result<PathBuf, String>;
}

/// One adapter process and its pipes.
#[derive(Debug)]
struct Link {
    child: Child,
    input: Option<BufWriter<ChildStdin>>,
    output: BufReader<ChildStdout>,
    stderr: Arc<Mutex<VecDeque<String>>>,
}

impl Link {
    fn start(program: &PathBuf, serves: &str) -> Result<Self, String> {
        let mut child = Command::new(program)
            .arg(serves)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .map_err(|e| format!("cannot start {}: {e}", program.display()))?;
        let (Some(input), Some(output), Some(err)) =
            (child.stdin.take(), child.stdout.take(), child.stderr.take())
        else {
            return Err(format!("{}: no pipes", program.display()));
        };
        let stderr = Arc::new(Mutex::new(VecDeque::new()));
        let tail = Arc::clone(&stderr);
        std::thread::spawn(move || keep_tail(err, &tail));
        Ok(Self {
            child,
            input: Some(BufWriter::new(input)),
            output: BufReader::new(output),
            stderr,
        })
    }

    fn stderr_tail(&self) -> String {
        let t = self.stderr.lock().unwrap_or_else(PoisonError::into_inner);
        t.iter().cloned().collect::<Vec<_>>().join("\n")
    }

    /// One request and its reply; a broken pipe or a reply that is not
    /// the wire's is an error with the child's last stderr lines.
    fn call(&mut self, instance: u32, call: Call) -> Result<Answer, SimError> {
        let request = Request { instance, call };
        let broken = |link: &Self, what: String| {
            SimError::Process(format!(
                "remote adapter: {what}; stderr: {}",
                link.stderr_tail()
            ))
        };
        let sent = self.input.as_mut().map(|input| {
            serde_json::to_writer(&mut *input, &request)
                .map_err(std::io::Error::from)
                .and_then(|()| input.write_all(b"\n"))
                .and_then(|()| input.flush())
        });
        match sent {
            Some(Ok(())) => {}
            Some(Err(e)) => return Err(broken(self, format!("cannot write: {e}"))),
            None => return Err(broken(self, "closed".to_owned())),
        }
        let mut line = String::new();
        match self.output.read_line(&mut line) {
            Ok(0) => return Err(broken(self, "exited".to_owned())),
            Ok(_) => {}
            Err(e) => return Err(broken(self, format!("cannot read: {e}"))),
        }
        let reply: Reply = serde_json::from_str(&line)
            .map_err(|e| broken(self, format!("not a reply ({e}): {}", line.trim_end())))?;
        reply.map_err(SimError::from)
    }
}

impl Drop for Link {
    fn drop(&mut self) {
        self.input = None;
        if self.child.wait().is_err() {
            let _ = self.child.kill();
        }
    }
}

/// A subject run by a remote adapter of kind `K`.
#[derive(Debug)]
pub struct RemoteSubject<K> {
    link: Arc<Mutex<Link>>,
    instance: Option<u32>,
    view: Box<View>,
    robot: RobotParams,
    wheel_shape: WheelShape,
    /// The error of a call that could not report it.
    deferred: Option<SimError>,
    kind: PhantomData<fn() -> K>,
}

/// The engine version a remote adapter of kind `K` was built against, or
/// why it cannot run here (the adapter started and greeted once).
///
/// # Errors
/// The adapter is missing, or does not answer the handshake.
pub fn remote_version<K: RemoteKind>() -> Result<String, String> {
    let mut link = Link::start(&K::program()?, K::SERVES)?;
    hello::<K>(&mut link).map_err(|e| e.to_string())
}

fn hello<K: RemoteKind>(link: &mut Link) -> Result<String, SimError> {
    let call = Call::Hello {
        subject: K::SERVES.to_owned(),
        version: REMOTE_VERSION,
    };
    Ok(link.call(0, call)?.engine_version.unwrap_or_default())
}

fn missing_view() -> SimError {
    SimError::Process("remote adapter: a reply without the instance's reads".to_owned())
}

impl<K: RemoteKind> RemoteSubject<K> {
    fn lock(&self) -> std::sync::MutexGuard<'_, Link> {
        self.link.lock().unwrap_or_else(PoisonError::into_inner)
    }

    /// Make `call` on this instance and keep its reads.
    fn call(&mut self, call: Call) -> Result<Answer, SimError> {
        if let Some(e) = self.deferred.take() {
            return Err(e);
        }
        let instance = self.instance.ok_or_else(|| {
            SimError::Process("remote adapter: the instance was never made".to_owned())
        })?;
        let mut answer = self.lock().call(instance, call)?;
        *self.view = *answer.view.take().ok_or_else(missing_view)?;
        Ok(answer)
    }

    /// A call whose trait method cannot fail: its error waits for the next.
    fn call_or_defer(&mut self, call: Call) {
        if let Err(e) = self.call(call) {
            self.deferred = Some(e);
        }
    }
}

impl<K: RemoteKind> Clone for RemoteSubject<K> {
    fn clone(&self) -> Self {
        let copy = match (self.instance, &self.deferred) {
            (_, Some(e)) => Err(e.clone()),
            (None, None) => Err(SimError::Process("remote adapter: no instance".to_owned())),
            (Some(k), None) => self.lock().call(k, Call::Clone),
        };
        let (instance, deferred) = match copy {
            Ok(answer) => (answer.instance, None),
            Err(e) => (None, Some(e)),
        };
        Self {
            link: Arc::clone(&self.link),
            instance,
            view: self.view.clone(),
            robot: self.robot,
            wheel_shape: self.wheel_shape,
            deferred,
            kind: PhantomData,
        }
    }
}

impl<K> Drop for RemoteSubject<K> {
    fn drop(&mut self) {
        if let Some(k) = self.instance {
            let mut link = self.link.lock().unwrap_or_else(PoisonError::into_inner);
            let _ = link.call(k, Call::Drop);
        }
    }
}

fn pose([x, y, z, qx, qy, qz, qw]: [f64; 7]) -> Pose {
    Pose::from_parts([x, y, z].into(), Rotation::from_xyzw(qx, qy, qz, qw))
}

impl<K: RemoteKind> DrawnSubject for RemoteSubject<K> {
    fn params(&self) -> &RobotParams {
        &self.robot
    }
    fn wheel_shape(&self) -> WheelShape {
        self.wheel_shape
    }
    fn body_poses(&self) -> (Pose, [Pose; 3], [Pose; 3]) {
        let p = &self.view.poses;
        (
            pose(p[0]),
            std::array::from_fn(|i| pose(p[1 + i])),
            std::array::from_fn(|i| pose(p[4 + i])),
        )
    }
}

impl<K: RemoteKind> Subject for RemoteSubject<K> {
    const NAME: &'static str = K::NAME;
    const ENGINE_BOUNCE: EngineBounce = K::ENGINE_BOUNCE;
    const ENGINE_BOUNCE_BY: &'static str = K::ENGINE_BOUNCE_BY;
    const JUDGED: bool = K::JUDGED;
    const MEASURED_BECAUSE: &'static str = K::MEASURED_BECAUSE;

    fn build(spec: &BuildSpec<'_>) -> Result<Self, SimError> {
        let program = K::program().map_err(SimError::Process)?;
        let mut link = Link::start(&program, K::SERVES).map_err(SimError::Process)?;
        hello::<K>(&mut link)?;
        let mut answer = link.call(0, Call::Build(Box::new(OwnedBuildSpec::of(spec))))?;
        let view = answer.view.take().ok_or_else(missing_view)?;
        Ok(Self {
            link: Arc::new(Mutex::new(link)),
            instance: answer.instance,
            view,
            robot: *spec.robot,
            wheel_shape: spec.settings.wheel_shape,
            deferred: None,
            kind: PhantomData,
        })
    }
    fn step(&mut self) -> Result<(), SimError> {
        self.call(Call::Step).map(drop)
    }
    fn place_at_rest(&mut self) -> Result<RestRecord, SimError> {
        self.call(Call::PlaceAtRest)?
            .rest
            .ok_or_else(|| SimError::Process("remote adapter: no rest record".to_owned()))
    }
    fn stop(&mut self) {
        self.call_or_defer(Call::Stop);
    }
    fn set_dt(&mut self, dt_s: f64) -> Result<(), SimError> {
        self.call(Call::SetDt { dt_s }).map(drop)
    }
    fn time_s(&self) -> f64 {
        self.view.time_s
    }
    fn state(&self) -> SimState {
        self.view.state
    }
    fn kinetic_energy_j(&self) -> f64 {
        self.view.kinetic_energy_j
    }
    fn wheel_slip_m_per_s(&self) -> [[f64; 2]; 3] {
        self.view.wheel_slip_m_per_s
    }
    fn bumper_radius_m(&self) -> f64 {
        self.view.bumper_radius_m
    }
    fn set_bumper_restitution(&mut self, restitution: f64, combine: CombineRule) {
        self.call_or_defer(Call::SetBumperRestitution {
            restitution,
            combine,
        });
    }
    fn add_wall(&mut self, point_m: [f64; 2], normal_in_world: [f64; 2], material: &WallMaterial) {
        self.call_or_defer(Call::AddWall {
            point_m,
            normal_in_world,
            material: material.into(),
        });
    }
    fn wall_impulse(&self, wall: usize) -> PairImpulse {
        self.view.walls.get(wall).copied().unwrap_or_default()
    }
    fn wheel_ground_impulses(&self) -> [PairImpulse; 3] {
        self.view.wheels
    }
    fn set_twist(&mut self, twist_in_body: &[f64; 3]) {
        self.call_or_defer(Call::SetTwist {
            twist_in_body: *twist_in_body,
        });
    }
    fn push_platform(&mut self, impulse_in_world: [f64; 3], point_in_world: [f64; 3]) {
        self.call_or_defer(Call::PushPlatform {
            impulse_in_world,
            point_in_world,
        });
    }
    fn engine_record(&self) -> EngineReport {
        let e = &self.view.engine;
        EngineReport::from_parts(
            e.headline.clone(),
            K::HEADLINE_KEYS,
            e.root,
            e.record.clone(),
        )
    }
}
