//! Avian's own settings the adapter takes in `build` (protocol version 4),
//! each at Avian's default (`SubstepCount::default()`,
//! `SolverConfig::default()`) unless the request's `options` set it; the
//! handshake lists them with those defaults. The harness's settings
//! profiles (`settings/avian.*.toml`) choose them; none is the adapter's.

use avian3d::dynamics::solver::SolverConfig;
use avian3d::prelude::SubstepCount;
use serde_json::{Map, Value, json};

use crate::protocol::Refused;

/// The options in force for one world.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// `SubstepCount`: substeps per step (Avian's default 6). Avian's clock
    /// divides a step's `Duration` among them in whole nanoseconds, so a
    /// step the count does not divide loses the remainder each step (the
    /// record says how much).
    pub substeps: u32,
    /// `SolverConfig::contact_damping_ratio`.
    pub contact_damping_ratio: f64,
    /// `SolverConfig::contact_frequency_factor`.
    pub contact_frequency_factor: f64,
    /// `SolverConfig::max_overlap_solve_speed` (m/s).
    pub max_overlap_solve_speed_m_per_s: f64,
    /// `SolverConfig::warm_start_coefficient`.
    pub warm_start_coefficient: f64,
    /// `SolverConfig::restitution_threshold` (m/s): no bounce below this
    /// approach (Avian's default 1 m/s, above some scenes' approach).
    pub restitution_threshold_m_per_s: f64,
    /// `SolverConfig::restitution_iterations`.
    pub restitution_iterations: usize,
}

impl Default for Options {
    /// Avian's own defaults.
    fn default() -> Self {
        let s = SolverConfig::default();
        Self {
            substeps: SubstepCount::default().0,
            contact_damping_ratio: s.contact_damping_ratio,
            contact_frequency_factor: s.contact_frequency_factor,
            max_overlap_solve_speed_m_per_s: s.max_overlap_solve_speed,
            warm_start_coefficient: s.warm_start_coefficient,
            restitution_threshold_m_per_s: s.restitution_threshold,
            restitution_iterations: s.restitution_iterations,
        }
    }
}

/// The most substeps accepted (a step of this robot at 1000 substeps takes
/// longer than the protocol's 10 s deadline allows for a scene's steps).
const MAX_SUBSTEPS: u64 = 1000;

impl Options {
    /// Every option with its value, as the handshake and the record list them.
    pub fn to_json(self) -> Value {
        json!({
            "substeps": self.substeps,
            "contact_damping_ratio": self.contact_damping_ratio,
            "contact_frequency_factor": self.contact_frequency_factor,
            "max_overlap_solve_speed_m_per_s": self.max_overlap_solve_speed_m_per_s,
            "warm_start_coefficient": self.warm_start_coefficient,
            "restitution_threshold_m_per_s": self.restitution_threshold_m_per_s,
            "restitution_iterations": self.restitution_iterations,
        })
    }

    /// The build request's `options` over Avian's defaults; an option the
    /// adapter does not take, or a value of the wrong kind, is refused by name.
    pub fn read(msg: &Value) -> Result<Self, Refused> {
        let mut o = Self::default();
        let Some(given) = msg.get("options") else {
            return Ok(o);
        };
        let empty = Map::new();
        let given = match given {
            Value::Null => &empty,
            Value::Object(m) => m,
            _ => {
                return Err(Refused::new(
                    "`options`: expected an object of option names and values",
                ));
            }
        };
        for (name, v) in given {
            let number = || {
                v.as_f64()
                    .filter(|x| x.is_finite() && *x >= 0.0)
                    .ok_or_else(|| {
                        Refused(format!(
                            "option `{name}` = {v}: expected a finite number >= 0"
                        ))
                    })
            };
            let count = |max: u64| {
                v.as_u64().filter(|n| (1..=max).contains(n)).ok_or_else(|| {
                    Refused(format!(
                        "option `{name}` = {v}: expected an integer in 1..={max}"
                    ))
                })
            };
            match name.as_str() {
                "substeps" => o.substeps = count(MAX_SUBSTEPS)? as u32,
                "contact_damping_ratio" => o.contact_damping_ratio = number()?,
                "contact_frequency_factor" => o.contact_frequency_factor = number()?,
                "max_overlap_solve_speed_m_per_s" => o.max_overlap_solve_speed_m_per_s = number()?,
                "warm_start_coefficient" => o.warm_start_coefficient = number()?,
                "restitution_threshold_m_per_s" => o.restitution_threshold_m_per_s = number()?,
                "restitution_iterations" => {
                    o.restitution_iterations = count(MAX_SUBSTEPS)? as usize
                }
                _ => {
                    let known = Self::default().to_json();
                    let names: Vec<&str> = known
                        .as_object()
                        .map_or_else(Vec::new, |m| m.keys().map(String::as_str).collect());
                    return Err(Refused(format!(
                        "no option `{name}` (this adapter takes: {})",
                        names.join(", ")
                    )));
                }
            }
        }
        Ok(o)
    }

    /// Avian's solver configuration with these options.
    pub fn solver_config(self) -> SolverConfig {
        SolverConfig {
            contact_damping_ratio: self.contact_damping_ratio,
            contact_frequency_factor: self.contact_frequency_factor,
            max_overlap_solve_speed: self.max_overlap_solve_speed_m_per_s,
            warm_start_coefficient: self.warm_start_coefficient,
            restitution_threshold: self.restitution_threshold_m_per_s,
            restitution_iterations: self.restitution_iterations,
        }
    }
}
