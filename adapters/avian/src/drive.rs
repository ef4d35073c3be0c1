//! Reading and driving the Avian robot: link frames and joint rates from
//! the bodies' states, the 12 velocities set on seven bodies, the step's
//! contact impulses per pair, settling, saving and restoring.

use avian3d::dynamics::solver::SolverConfig;
use avian3d::math::{Quaternion, Vector};
use avian3d::prelude::*;
use bevy::prelude::*;
use serde_json::{Value, json};

use crate::impulses::StepImpulses;
use crate::protocol::{BodyReading, PairImpulse, Readings, Refused};
use crate::world::{MAX_WALLS, OTHER_FRICTION, REST_SETTLE_S, Root, World};

/// A body's state: link frame origin and rotation, centre-of-mass velocity, angular velocity.
#[derive(Debug, Clone, Copy)]
struct State {
    origin: Vector,
    rot: Quaternion,
    v_com: Vector,
    omega: Vector,
}

impl World {
    fn state(&self, name: &str) -> State {
        let e = self.bodies[name].entity;
        let w = self.app.world();
        State {
            origin: w.get::<Position>(e).map_or(Vector::ZERO, |p| p.0),
            rot: w.get::<Rotation>(e).map_or(Quaternion::IDENTITY, |r| r.0),
            v_com: w.get::<LinearVelocity>(e).map_or(Vector::ZERO, |v| v.0),
            omega: w.get::<AngularVelocity>(e).map_or(Vector::ZERO, |v| v.0),
        }
    }

    fn com_world(&self, name: &str, s: &State) -> Vector {
        s.origin + s.rot * self.bodies[name].com
    }

    /// The velocity of the link frame's origin.
    fn origin_velocity(&self, name: &str, s: &State) -> Vector {
        s.v_com + s.omega.cross(s.origin - self.com_world(name, s))
    }

    fn set_body(&mut self, name: &str, v_com: Vector, omega: Vector) {
        let e = self.bodies[name].entity;
        let mut e = self.app.world_mut().entity_mut(e);
        e.insert((LinearVelocity(v_com), AngularVelocity(omega)));
    }

    /// A revolute joint's angle from zero and its rate.
    fn hinge(&self, joint: &str) -> (f64, f64) {
        let h = &self.hinges[joint];
        let (p, c) = (self.state(&h.parent), self.state(&h.child));
        let rel = (p.rot * h.origin.rot).inverse() * c.rot;
        let s = Vector::new(rel.x, rel.y, rel.z).dot(h.axis);
        let mut angle = 2.0 * s.atan2(rel.w);
        if angle > std::f64::consts::PI {
            angle -= 2.0 * std::f64::consts::PI;
        } else if angle <= -std::f64::consts::PI {
            angle += 2.0 * std::f64::consts::PI;
        }
        let rate = (c.omega - p.omega).dot(c.rot * h.axis);
        (angle, rate)
    }

    fn kinetic_energy(&self) -> f64 {
        self.bodies
            .iter()
            .map(|(name, b)| {
                let s = self.state(name);
                let w_body = s.rot.inverse() * s.omega;
                0.5 * b.mass_kg * s.v_com.length_squared()
                    + 0.5 * (b.inertia_kg_m2 * w_body * w_body).element_sum()
            })
            .sum()
    }

    /// The step's impulses between robot body `name` (first) and `other`.
    fn pair_impulse(&self, name: &str, other: Entity) -> PairImpulse {
        let me = self.bodies[name].entity;
        let mut out = PairImpulse::default();
        for (&(b1, b2, ..), sum) in &self.app.world().resource::<StepImpulses>().points {
            let (sign, at) = if (b1, b2) == (me, other) {
                (-1.0, sum.at_1)
            } else if (b1, b2) == (other, me) {
                (1.0, sum.at_2)
            } else {
                continue;
            };
            let (n, t) = (sign * sum.normal, sign * sum.tangential);
            if n == Vector::ZERO && t == Vector::ZERO {
                continue;
            }
            out.points += 1;
            out.normal_n_s += n.length();
            out.tangential_n_s += t.length();
            out.normal += n;
            out.tangential += t;
            out.moment += at.cross(n + t);
        }
        out
    }

    pub fn readings(&self) -> Readings {
        let bodies = self
            .reported
            .iter()
            .map(|name| {
                let s = self.state(name);
                BodyReading {
                    name: name.clone(),
                    position: s.origin,
                    orientation_xyzw: [s.rot.x, s.rot.y, s.rot.z, s.rot.w],
                    velocity: self.origin_velocity(name, &s),
                    angular_velocity: s.omega,
                }
            })
            .collect();
        let steer: Vec<(f64, f64)> = self.steer.iter().map(|j| self.hinge(j)).collect();
        let walls = (0..MAX_WALLS)
            .map(|k| {
                if k < self.placed {
                    self.pair_impulse(&self.bumper, self.walls[k])
                } else {
                    PairImpulse::default()
                }
            })
            .collect();
        Readings {
            time_s: self.time_s,
            bodies,
            steering_rad: steer.iter().map(|s| s.0).collect(),
            steering_rate: steer.iter().map(|s| s.1).collect(),
            wheel_rate: self.spin.iter().map(|j| self.hinge(j).1).collect(),
            kinetic_energy_j: self.kinetic_energy(),
            walls,
            wheels: self
                .wheels
                .iter()
                .map(|w| self.pair_impulse(w, self.ground))
                .collect(),
        }
    }

    /// One step, with the pending push applied as a force over it.
    pub fn step(&mut self) {
        let platform = self.bodies["platform"].entity;
        if let Some((impulse, point)) = self.push.take() {
            let s = self.state("platform");
            let force = impulse / self.dt;
            let torque = (point - self.com_world("platform", &s)).cross(force);
            self.app
                .world_mut()
                .entity_mut(platform)
                .insert((ConstantForce(force), ConstantTorque(torque)));
            self.advance();
            self.app
                .world_mut()
                .entity_mut(platform)
                .insert((ConstantForce(Vector::ZERO), ConstantTorque(Vector::ZERO)));
        } else {
            self.advance();
        }
        self.time_s += self.dt;
    }

    /// The 12 velocities: the platform frame origin's velocity and angular
    /// velocity (platform frame), then steering and wheel rates; every
    /// other body's from the joints, parent before child.
    pub fn set_velocity(&mut self, nu: &[f64]) {
        let p = self.state("platform");
        let mut omega = p.rot * Vector::new(nu[3], nu[4], nu[5]);
        if self.root == Root::HeldLevel {
            omega = Vector::new(0.0, 0.0, omega.z);
        }
        let v_origin = p.rot * Vector::new(nu[0], nu[1], nu[2]);
        let mut known =
            std::collections::HashMap::from([("platform".to_owned(), (v_origin, omega))]);
        let com = self.com_world("platform", &p);
        self.set_body("platform", v_origin + omega.cross(com - p.origin), omega);
        // Each joint's rate: the steering joints', then the wheels', in
        // `nu`'s order; any other joint's is zero.
        let rates: std::collections::BTreeMap<String, f64> = self
            .steer
            .iter()
            .chain(&self.spin)
            .zip(&nu[6..])
            .map(|(j, r)| (j.clone(), *r))
            .collect();
        for link in self.order.clone().iter().skip(1) {
            let Some((joint, h)) = self.hinges.iter().find(|(_, h)| &h.child == link) else {
                continue;
            };
            let rate = rates.get(joint).copied().unwrap_or(0.0);
            let (parent, child) = (self.state(&h.parent), self.state(link));
            let (v_parent, w_parent) = known[&h.parent];
            let anchor = parent.origin + parent.rot * h.origin.xyz;
            let w_child = w_parent + rate * (child.rot * h.axis);
            let v_anchor = v_parent + w_parent.cross(anchor - parent.origin);
            let v_child = v_anchor + w_child.cross(child.origin - anchor);
            let com = self.com_world(link, &child);
            known.insert(link.clone(), (v_child, w_child));
            self.set_body(link, v_child + w_child.cross(com - child.origin), w_child);
        }
    }

    pub fn stop(&mut self) {
        let names: Vec<String> = self.bodies.keys().cloned().collect();
        for n in names {
            self.set_body(&n, Vector::ZERO, Vector::ZERO);
        }
    }

    /// Settle on the wheels for REST_SETTLE_S with the joints and the
    /// horizontal motion held, the clock kept.
    pub fn rest(&mut self) -> Value {
        let z0 = self.state("platform").origin.z;
        let steps = ((REST_SETTLE_S / self.dt).round() as u64).max(1);
        for _ in 0..steps {
            self.advance();
            let s = self.state("platform");
            let v = s.rot.inverse() * self.origin_velocity("platform", &s);
            let w = s.rot.inverse() * s.omega;
            let mut nu = vec![0.0; 6 + 2 * self.steer.len()];
            nu[2..5].copy_from_slice(&[v.z, w.x, w.y]);
            self.set_velocity(&nu);
        }
        self.stop();
        let s = self.state("platform");
        let z = s.rot * Vector::Z;
        json!({"method": "settled", "steps": steps, "platform_drop_m": z0 - s.origin.z,
               "platform_tilt_rad": [(-z.y).atan2(z.z), z.x.atan2(z.z)]})
    }

    pub fn record(&self) -> Value {
        let solver = self.app.world().resource::<SolverConfig>();
        let substeps = self.options.substeps;
        // Avian's own split (its schedule's `timestep.div_f64(substeps)`).
        let substep_ns = std::time::Duration::from_nanos(self.dt_ns)
            .div_f64(f64::from(substeps))
            .as_nanos();
        let lost_ns = i128::from(self.dt_ns) - i128::from(substeps) * substep_ns as i128;
        json!({
            "engine": "avian3d",
            "version": crate::protocol::AVIAN_VERSION,
            "multibody": "none: seven rigid bodies and Avian's XPBD revolute joints (Avian has no reduced coordinates)",
            "settings": {
                "dt_s": self.dt,
                "options": self.options.to_json(),
                "substeps": substeps,
                "substep_ns": substep_ns as u64,
                "substep_time_lost_per_step_ns": lost_ns as i64,
                "solver": "soft-step TGS contacts (warm start, biased solve, relaxation per substep), XPBD joints after each substep's relaxation",
                "contact_damping_ratio": solver.contact_damping_ratio,
                "contact_frequency_factor": solver.contact_frequency_factor,
                "max_overlap_solve_speed_m_per_s": solver.max_overlap_solve_speed,
                "warm_start_coefficient": solver.warm_start_coefficient,
                "restitution_threshold_m_per_s": solver.restitution_threshold,
                "restitution_iterations": solver.restitution_iterations,
                "restitution": "product of the two bodies' coefficients (wall e times bumper 1), applied after the substeps above the threshold",
                "friction": "Coulomb's cone per contact point, minimum of the two bodies' coefficients (ground and bumper carry 1e9)",
                "other_friction": OTHER_FRICTION,
                "ground_friction_in_force": self.ground_friction,
                "joint_damping": self.joint_damping,
                "joints": "RevoluteJoint (XPBD), compliance 0, at the URDF's joint frames",
                "mass_properties": "the URDF's, as Avian's f32 Mass, AngularInertia and CenterOfMass (no collider density)",
                "rest_settle_s": REST_SETTLE_S,
                "sleeping": false,
                "root": match self.root { Root::Free => "free", Root::HeldLevel => "held_level" },
                "hold": if self.root == Root::HeldLevel { "the platform's rotations about the world x and y axes locked (LockedAxes)" } else { "none" },
                "impulses": "summed from the solver's constraints after every substep's relaxation, plus the restitution pass (ContactPoint::normal_impulse adds the accumulated impulse twice per substep and Avian keeps no friction total)",
                "threads": 1,
            }
        })
    }

    pub fn save(&self) -> Value {
        let mut names: Vec<&String> = self.bodies.keys().collect();
        names.sort();
        let bodies: Vec<Value> = names
            .iter()
            .map(|n| {
                let s = self.state(n);
                json!({"name": n, "p": [s.origin.x, s.origin.y, s.origin.z],
                       "q": [s.rot.x, s.rot.y, s.rot.z, s.rot.w],
                       "v": [s.v_com.x, s.v_com.y, s.v_com.z],
                       "w": [s.omega.x, s.omega.y, s.omega.z]})
            })
            .collect();
        json!({"time_s": self.time_s, "bodies": bodies})
    }

    pub fn restore(&mut self, state: &Value) -> Result<(), Refused> {
        let bad = || Refused::new("bad request: `state`: not one this adapter saved");
        self.time_s = state
            .get("time_s")
            .and_then(Value::as_f64)
            .ok_or_else(bad)?;
        for b in state
            .get("bodies")
            .and_then(Value::as_array)
            .ok_or_else(bad)?
        {
            let name = b.get("name").and_then(Value::as_str).ok_or_else(bad)?;
            let entity = self.bodies.get(name).ok_or_else(bad)?.entity;
            let get = |k: &str, n: usize| -> Result<Vec<f64>, Refused> {
                let v: Vec<f64> = b
                    .get(k)
                    .and_then(Value::as_array)
                    .ok_or_else(bad)?
                    .iter()
                    .filter_map(Value::as_f64)
                    .collect();
                if v.len() == n { Ok(v) } else { Err(bad()) }
            };
            let (p, q, v, w) = (get("p", 3)?, get("q", 4)?, get("v", 3)?, get("w", 3)?);
            self.app.world_mut().entity_mut(entity).insert((
                Position(Vector::new(p[0], p[1], p[2])),
                Rotation(Quaternion::from_xyzw(q[0], q[1], q[2], q[3])),
                LinearVelocity(Vector::new(v[0], v[1], v[2])),
                AngularVelocity(Vector::new(w[0], w[1], w[2])),
            ));
        }
        Ok(())
    }
}
