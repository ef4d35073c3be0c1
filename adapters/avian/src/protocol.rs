//! The subject protocol's adapter side (docs/subject-protocol.md, version
//! 4), as `adapters/protocol/caster_protocol.py` is for the Python
//! adapters: one JSON object a line each way, one reply per request, in
//! order; readings packed as little-endian doubles in base64 when asked.

use std::io::{BufRead, Write};
use std::time::Instant;

use avian3d::math::Vector;
use base64::Engine as _;
use serde_json::{Map, Value, json};

use crate::world::World;

pub const PROTOCOL: u64 = 4;
pub const ADAPTER: &str = "caster-avian 2";
/// The avian3d release this build resolved (`build.rs`): 0.7.0 from this
/// workspace's lock, another from `scripts/install-avian.sh`'s.
pub const AVIAN_VERSION: &str = env!("CASTER_AVIAN_VERSION");

/// A request the adapter cannot honour: an `ok: false` reply.
#[derive(Debug)]
pub struct Refused(pub String);

impl Refused {
    pub fn new(why: &str) -> Self {
        Self(why.to_owned())
    }
}

pub fn field<'a>(v: &'a Value, key: &str) -> Result<&'a Value, Refused> {
    v.get(key)
        .ok_or_else(|| Refused(format!("bad request: no `{key}`")))
}

pub fn float(v: &Value, key: &str) -> Result<f64, Refused> {
    field(v, key)?
        .as_f64()
        .filter(|x| x.is_finite())
        .ok_or_else(|| Refused(format!("bad request: `{key}`: expected a finite number")))
}

fn floats(v: &Value, key: &str, n: usize) -> Result<Vec<f64>, Refused> {
    let bad = || Refused(format!("bad request: `{key}`: expected {n} finite numbers"));
    let list = field(v, key)?.as_array().ok_or_else(bad)?;
    let out: Vec<f64> = list
        .iter()
        .filter_map(Value::as_f64)
        .filter(|x| x.is_finite())
        .collect();
    if out.len() == n && list.len() == n {
        Ok(out)
    } else {
        Err(bad())
    }
}

pub fn vector(v: &Value, key: &str) -> Result<Vector, Refused> {
    let x = floats(v, key, 3)?;
    Ok(Vector::new(x[0], x[1], x[2]))
}

pub fn pair(v: &Value, key: &str) -> Result<[f64; 2], Refused> {
    let x = floats(v, key, 2)?;
    Ok([x[0], x[1]])
}

/// The velocities of `set_velocity`: 6 for the platform, 2 per chain.
pub fn velocities(v: &Value, key: &str, chains: usize) -> Result<Vec<f64>, Refused> {
    floats(v, key, 6 + 2 * chains)
}

pub fn string_list(v: &Value, key: &str) -> Result<Vec<String>, Refused> {
    let bad = || Refused(format!("bad request: `{key}`: expected a list of names"));
    field(v, key)?
        .as_array()
        .ok_or_else(bad)?
        .iter()
        .map(|s| s.as_str().map(str::to_owned).ok_or_else(bad))
        .collect()
}

/// One pair impulse: what `readings` carries per wall and per wheel.
#[derive(Debug, Clone, Copy, Default)]
pub struct PairImpulse {
    pub normal_n_s: f64,
    pub tangential_n_s: f64,
    pub points: usize,
    pub normal: Vector,
    pub tangential: Vector,
    pub moment: Vector,
}

/// A body's reading: link frame origin, orientation, origin velocity, angular velocity.
pub struct BodyReading {
    pub name: String,
    pub position: Vector,
    pub orientation_xyzw: [f64; 4],
    pub velocity: Vector,
    pub angular_velocity: Vector,
}

pub struct Readings {
    pub time_s: f64,
    pub bodies: Vec<BodyReading>,
    pub steering_rad: Vec<f64>,
    pub steering_rate: Vec<f64>,
    pub wheel_rate: Vec<f64>,
    pub kinetic_energy_j: f64,
    pub walls: Vec<PairImpulse>,
    pub wheels: Vec<PairImpulse>,
}

fn arr(v: Vector) -> Value {
    json!([v.x, v.y, v.z])
}

impl PairImpulse {
    fn json(&self) -> Value {
        json!({"normal_n_s": self.normal_n_s, "tangential_n_s": self.tangential_n_s,
               "points": self.points, "normal_on_first_in_world": arr(self.normal),
               "tangential_on_first_in_world": arr(self.tangential),
               "moment_on_first_about_origin_in_world": arr(self.moment)})
    }

    fn numbers(&self, out: &mut Vec<f64>) {
        out.extend([self.normal_n_s, self.tangential_n_s, self.points as f64]);
        for v in [self.normal, self.tangential, self.moment] {
            out.extend([v.x, v.y, v.z]);
        }
    }
}

impl Readings {
    fn json(&self) -> Value {
        let bodies: Vec<Value> = self
            .bodies
            .iter()
            .map(|b| {
                json!({"name": b.name, "position_m": arr(b.position),
                       "orientation_xyzw": b.orientation_xyzw,
                       "velocity_m_per_s": arr(b.velocity),
                       "angular_velocity_rad_per_s": arr(b.angular_velocity)})
            })
            .collect();
        json!({"time_s": self.time_s, "bodies": bodies, "steering_rad": self.steering_rad,
               "steering_rate_rad_per_s": self.steering_rate,
               "wheel_rate_rad_per_s": self.wheel_rate, "kinetic_energy_j": self.kinetic_energy_j,
               "walls": self.walls.iter().map(PairImpulse::json).collect::<Vec<_>>(),
               "wheels": self.wheels.iter().map(PairImpulse::json).collect::<Vec<_>>()})
    }

    /// The protocol's packed order.
    fn numbers(&self) -> Vec<f64> {
        let mut v = vec![self.time_s];
        for b in &self.bodies {
            v.extend([b.position.x, b.position.y, b.position.z]);
            v.extend(b.orientation_xyzw);
            v.extend([b.velocity.x, b.velocity.y, b.velocity.z]);
            v.extend([
                b.angular_velocity.x,
                b.angular_velocity.y,
                b.angular_velocity.z,
            ]);
        }
        v.extend(&self.steering_rad);
        v.extend(&self.steering_rate);
        v.extend(&self.wheel_rate);
        v.push(self.kinetic_energy_j);
        for i in self.walls.iter().chain(&self.wheels) {
            i.numbers(&mut v);
        }
        v
    }
}

/// The adapter's state between requests.
#[derive(Default)]
pub struct Server {
    world: Option<World>,
    packed: bool,
}

enum Body {
    Plain(Map<String, Value>),
    WithReadings(Map<String, Value>, Readings),
}

fn plain(pairs: Value) -> Body {
    match pairs {
        Value::Object(m) => Body::Plain(m),
        _ => Body::Plain(Map::new()),
    }
}

impl Server {
    fn world(&mut self, op: &str) -> Result<&mut World, Refused> {
        self.world
            .as_mut()
            .ok_or_else(|| Refused(format!("`{op}` before `build`")))
    }

    fn handle(&mut self, msg: &Value) -> Result<Body, Refused> {
        let op = msg.get("op").and_then(Value::as_str).unwrap_or("");
        match op {
            "hello" => {
                self.packed = msg
                    .get("packed_readings")
                    .and_then(Value::as_bool)
                    .unwrap_or(false);
                Ok(plain(
                    json!({"protocol": PROTOCOL, "engine": "avian3d", "version": AVIAN_VERSION,
                    "adapter": ADAPTER, "roots": ["free", "held_level"], "rest": "settled",
                    "packed_readings": self.packed,
                    "options": crate::options::Options::default().to_json()}),
                ))
            }
            "build" => {
                self.world = None;
                let world = World::new(msg)?;
                let r = world.readings();
                self.world = Some(world);
                Ok(Body::WithReadings(Map::new(), r))
            }
            "rest" => {
                let w = self.world(op)?;
                let rest = w.rest();
                Ok(Body::WithReadings(obj(json!({"rest": rest})), w.readings()))
            }
            "step" => {
                let n = msg.get("n").and_then(Value::as_u64).unwrap_or(1);
                let w = self.world(op)?;
                for _ in 0..n {
                    w.step();
                }
                Ok(Body::WithReadings(Map::new(), w.readings()))
            }
            "set_velocity" => {
                let w = self.world(op)?;
                let nu = velocities(msg, "nu", w.steer.len())?;
                w.set_velocity(&nu);
                Ok(Body::WithReadings(Map::new(), w.readings()))
            }
            "stop" => {
                let w = self.world(op)?;
                w.stop();
                Ok(Body::WithReadings(Map::new(), w.readings()))
            }
            "set_dt" => {
                let dt = float(msg, "dt_s")?;
                self.world(op)?.set_dt(dt)?;
                Ok(plain(json!({})))
            }
            "wall" => {
                let walls = field(msg, "walls")?
                    .as_array()
                    .ok_or_else(|| Refused::new("bad request: `walls`: expected a list of walls"))?
                    .clone();
                self.world(op)?.set_walls(&walls)?;
                Ok(plain(json!({})))
            }
            "push" => {
                let j = vector(msg, "impulse_in_world")?;
                let p = vector(msg, "point_in_world")?;
                self.world(op)?.push = Some((j, p));
                Ok(plain(json!({})))
            }
            "record" => {
                let r = self.world(op)?.record();
                Ok(plain(json!({"record": r})))
            }
            "save" => {
                let s = self.world(op)?.save();
                Ok(plain(json!({"state": s})))
            }
            "restore" => {
                let state = field(msg, "state")?.clone();
                let w = self.world(op)?;
                w.restore(&state)?;
                Ok(Body::WithReadings(Map::new(), w.readings()))
            }
            other => Err(Refused(format!("unknown op `{other}`"))),
        }
    }

    /// One request line to one reply line (`None` for `bye`).
    pub fn reply(&mut self, line: &str) -> Option<String> {
        let started = Instant::now();
        let msg: Value = match serde_json::from_str(line) {
            Ok(v) => v,
            Err(e) => return Some(refused(Value::Null, &format!("bad request: {e}"), started)),
        };
        let id = msg.get("id").cloned().unwrap_or(Value::Null);
        if msg.get("op").and_then(Value::as_str) == Some("bye") {
            return None;
        }
        let body = match self.handle(&msg) {
            Ok(b) => b,
            Err(Refused(why)) => return Some(refused(id, &why, started)),
        };
        let engine_s = started.elapsed().as_secs_f64();
        let mut out = Map::new();
        out.insert("id".into(), id.clone());
        out.insert("ok".into(), Value::Bool(true));
        match body {
            Body::Plain(m) => out.extend(m),
            Body::WithReadings(m, r) => {
                out.extend(m);
                let numbers = r.numbers();
                if numbers.iter().any(|x| !x.is_finite()) {
                    return Some(refused(
                        id,
                        "the engine's state is not finite (NaN or infinity)",
                        started,
                    ));
                }
                if self.packed {
                    let bytes: Vec<u8> = numbers.iter().flat_map(|x| x.to_le_bytes()).collect();
                    out.insert(
                        "readings_packed".into(),
                        Value::String(base64::engine::general_purpose::STANDARD.encode(bytes)),
                    );
                } else {
                    out.insert("readings".into(), r.json());
                }
            }
        }
        out.insert("engine_s".into(), json!(engine_s));
        Some(Value::Object(out).to_string())
    }
}

fn obj(v: Value) -> Map<String, Value> {
    match v {
        Value::Object(m) => m,
        _ => Map::new(),
    }
}

fn refused(id: Value, why: &str, started: Instant) -> String {
    json!({"id": id, "ok": false, "error": why, "engine_s": started.elapsed().as_secs_f64()})
        .to_string()
}

/// Answer requests from `input` on `output` until `bye` or the end of input.
pub fn serve(input: impl BufRead, mut output: impl Write) -> std::io::Result<()> {
    let mut server = Server::default();
    for line in input.lines() {
        let line = line?;
        if line.trim().is_empty() {
            continue;
        }
        match server.reply(&line) {
            Some(reply) => {
                writeln!(output, "{reply}")?;
                output.flush()?;
            }
            None => {
                let id = serde_json::from_str::<Value>(&line)
                    .ok()
                    .and_then(|v| v.get("id").cloned())
                    .unwrap_or(Value::Null);
                writeln!(output, "{}", json!({"id": id, "ok": true}))?;
                output.flush()?;
                break;
            }
        }
    }
    Ok(())
}
