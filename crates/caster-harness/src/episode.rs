//! The impact episode as a state machine:
//! `Approaching → InContact → (Pushed →) Done`.
//!
//! The episode starts with the first step that carries wall impulse; the
//! state of the step before it is the pre-impact state. Plastic: it ends
//! when compression ends (the contact's normal velocity back within
//! [`COMPRESSION_END_FRACTION`] of the approach speed). Harness: at
//! compression end the harness pushes `e·J_c` for one step, which ends it.
//! Engine: it ends with the last step that carries wall impulse (the
//! engine bounces inside the step). The machine is pure: it sees one
//! [`Observation`] per step and says what to do; the run owns the engine.

use caster_subject::{PairImpulse, SimState};

use crate::scene::RestitutionMode;

/// The end of compression: the contact's normal velocity has come back to
/// within this fraction of the approach speed (the plastic solve drives it
/// to zero up to the solver's residual).
pub const COMPRESSION_END_FRACTION: f64 = 1e-3;

/// The engine's state at the end of one step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Snapshot {
    /// Pose, twist and joint rates.
    pub state: SimState,
    /// Kinetic energy (J).
    pub kinetic_energy_j: f64,
}

/// What one step showed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Observation {
    /// The state after the step.
    pub now: Snapshot,
    /// The impulse of the wall this impact meets, in the step.
    pub wall: PairImpulse,
    /// Every other wall's impulse in the step, summed (zero with one wall;
    /// the momentum balance counts it).
    pub other_walls: PairImpulse,
    /// Each wheel's impulse from the ground in the step.
    pub wheels: [PairImpulse; 3],
    /// Each wheel's slip velocity (m/s).
    pub wheel_slip_m_per_s: [[f64; 2]; 3],
    /// The contact point's velocity along the wall normal (m/s; negative approaching).
    pub contact_normal_velocity_m_per_s: f64,
}

impl Observation {
    /// The first reading that is not a finite number, by name: a scene
    /// that reads one stops there (a NaN compares false, and would keep an
    /// impact from ever ending or a check from ever failing).
    #[must_use]
    pub fn non_finite(&self) -> Option<&'static str> {
        let s = &self.now.state;
        let finite = |xs: &[f64]| xs.iter().all(|x| x.is_finite());
        let chains = s
            .chains
            .iter()
            .all(|c| finite(&[c.phi_rad, c.eta_dot, c.theta_dot, c.phi_dot]));
        [
            ("kinetic energy", finite(&[self.now.kinetic_energy_j])),
            (
                "platform twist",
                finite(&s.twist_in_body)
                    && s.vertical_velocity_m_per_s.is_finite()
                    && finite(&s.spatial_velocity),
            ),
            (
                "platform pose",
                finite(&s.position_m) && s.heading_rad.is_finite(),
            ),
            ("joint state", chains),
            (
                "wall impulse",
                finite_impulse(&self.wall) && finite_impulse(&self.other_walls),
            ),
            ("wheel impulse", self.wheels.iter().all(finite_impulse)),
            (
                "wheel slip",
                self.wheel_slip_m_per_s.iter().all(|w| finite(w)),
            ),
            (
                "contact velocity",
                self.contact_normal_velocity_m_per_s.is_finite(),
            ),
        ]
        .into_iter()
        .find_map(|(name, ok)| (!ok).then_some(name))
    }
}

/// Every number of a pair impulse is finite.
fn finite_impulse(p: &PairImpulse) -> bool {
    [p.normal_n_s, p.tangential_n_s]
        .iter()
        .chain(&p.normal_on_first_in_world)
        .chain(&p.tangential_on_first_in_world)
        .all(|x| x.is_finite())
}

/// Sums over the steps of the episode.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Sums {
    /// The engine's normal impulse at the wall (N·s).
    pub engine_impulse_n_s: f64,
    /// The wall's tangential impulse magnitudes (N·s).
    pub tangential_impulse_n_s: f64,
    /// Steps in which the wall carried normal impulse.
    pub steps_with_impulse: usize,
    /// The worst wheel slip seen (m/s).
    pub max_slip_m_per_s: f64,
}

impl Sums {
    fn add(&mut self, o: &Observation) {
        self.engine_impulse_n_s += o.wall.normal_n_s;
        self.tangential_impulse_n_s += o.wall.tangential_n_s;
        if o.wall.normal_n_s > 0.0 {
            self.steps_with_impulse += 1;
        }
        for s in o.wheel_slip_m_per_s {
            self.max_slip_m_per_s = self.max_slip_m_per_s.max(s[0].hypot(s[1]));
        }
    }
}

/// A complete impact: the states around it and what it summed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Impact {
    /// The last step without wall impulse.
    pub pre: Snapshot,
    /// The end of the episode.
    pub post: Snapshot,
    /// The sums over the episode.
    pub sums: Sums,
    /// The restitution impulse the harness applied (harness mode; else 0) (N·s).
    pub harness_impulse_n_s: f64,
}

/// Where the episode is.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Episode {
    /// No wall impulse yet; `before` is the latest state.
    Approaching {
        /// The state after the latest step.
        before: Snapshot,
    },
    /// The wall carries impulse.
    InContact {
        /// The pre-impact state.
        pre: Snapshot,
        /// Sums so far.
        sums: Sums,
        /// Engine mode: the latest state with wall impulse.
        last_impulse: Option<Snapshot>,
    },
    /// Harness mode: the restitution push is applied in the coming step.
    Pushed {
        /// The pre-impact state.
        pre: Snapshot,
        /// Sums so far.
        sums: Sums,
        /// The push (N·s).
        harness_impulse_n_s: f64,
    },
    /// The impact is over.
    Done(Impact),
}

/// What the run must do after a step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Action {
    /// Step again (or stop, if the episode is done).
    Continue,
    /// Apply this impulse along the wall normal at the contact point, then step.
    Push {
        /// The impulse (N·s).
        impulse_n_s: f64,
    },
}

/// How an episode ends: its restitution mode, and the approach speed that
/// scales the end of compression.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rules {
    /// Who bounces.
    pub mode: RestitutionMode,
    /// Coefficient of restitution.
    pub restitution: f64,
    /// |v_n| of the approach at the contact (m/s).
    pub approach_normal_speed_m_per_s: f64,
    /// Engine mode: the impact lasts while a contact still approaches, not
    /// only while the wall carries impulse (a corner: the second contact
    /// may come steps after the first's bounce).
    pub until_separated: bool,
}

impl Episode {
    /// An episode before the first step, from the state the robot is set rolling in.
    #[must_use]
    pub fn start(before: Snapshot) -> Self {
        Self::Approaching { before }
    }

    /// Whether a step with this wall impulse is still part of the approach.
    #[must_use]
    pub fn is_approach(&self, wall_normal_impulse_n_s: f64) -> bool {
        matches!(self, Self::Approaching { .. }) && wall_normal_impulse_n_s == 0.0
    }

    /// The harness push that acts in the coming step (N·s; 0 if none).
    #[must_use]
    pub fn push_in_flight_n_s(&self) -> f64 {
        match self {
            Self::Pushed {
                harness_impulse_n_s,
                ..
            } if *harness_impulse_n_s > 0.0 => *harness_impulse_n_s,
            _ => 0.0,
        }
    }

    /// Whether any wall impulse has been seen.
    #[must_use]
    pub fn started(&self) -> bool {
        !matches!(self, Self::Approaching { .. })
    }

    /// The finished impact, if the episode is done.
    #[must_use]
    pub fn impact(&self) -> Option<&Impact> {
        match self {
            Self::Done(impact) => Some(impact),
            _ => None,
        }
    }

    /// The episode after one more step.
    #[must_use]
    pub fn advance(self, o: &Observation, rules: &Rules) -> (Self, Action) {
        match self {
            Self::Approaching { before } if o.wall.normal_n_s > 0.0 => Self::InContact {
                pre: before,
                sums: Sums::default(),
                last_impulse: None,
            }
            .in_contact(o, rules),
            Self::Approaching { .. } => (Self::Approaching { before: o.now }, Action::Continue),
            Self::InContact { .. } => self.in_contact(o, rules),
            Self::Pushed {
                pre,
                mut sums,
                harness_impulse_n_s,
            } => {
                sums.add(o);
                let impact = Impact {
                    pre,
                    post: o.now,
                    sums,
                    harness_impulse_n_s,
                };
                (Self::Done(impact), Action::Continue)
            }
            Self::Done(_) => (self, Action::Continue),
        }
    }

    /// A step with the wall in contact: sum it, and end the episode as the
    /// mode says.
    fn in_contact(self, o: &Observation, rules: &Rules) -> (Self, Action) {
        let Self::InContact {
            pre,
            mut sums,
            last_impulse,
        } = self
        else {
            return (self, Action::Continue);
        };
        sums.add(o);
        let compressed = o.contact_normal_velocity_m_per_s
            >= -COMPRESSION_END_FRACTION * rules.approach_normal_speed_m_per_s;
        let done = |post| {
            Self::Done(Impact {
                pre,
                post,
                sums,
                harness_impulse_n_s: 0.0,
            })
        };
        match rules.mode {
            RestitutionMode::Plastic if compressed => (done(o.now), Action::Continue),
            RestitutionMode::Harness if compressed => {
                let harness_impulse_n_s = rules.restitution * sums.engine_impulse_n_s;
                let next = Self::Pushed {
                    pre,
                    sums,
                    harness_impulse_n_s,
                };
                (
                    next,
                    Action::Push {
                        impulse_n_s: harness_impulse_n_s,
                    },
                )
            }
            RestitutionMode::Engine if o.wall.normal_n_s > 0.0 => (
                Self::InContact {
                    pre,
                    sums,
                    last_impulse: Some(o.now),
                },
                Action::Continue,
            ),
            RestitutionMode::Engine
                if rules.until_separated && o.contact_normal_velocity_m_per_s < 0.0 =>
            {
                (
                    Self::InContact {
                        pre,
                        sums,
                        last_impulse,
                    },
                    Action::Continue,
                )
            }
            // The first step in contact carries impulse, so `last_impulse` is set.
            RestitutionMode::Engine => (done(last_impulse.unwrap_or(o.now)), Action::Continue),
            RestitutionMode::Plastic | RestitutionMode::Harness => (
                Self::InContact {
                    pre,
                    sums,
                    last_impulse,
                },
                Action::Continue,
            ),
        }
    }
}
