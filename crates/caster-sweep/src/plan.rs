//! A checked sweep: the file parsed, every axis resolved and checked
//! against its input's domain, the points numbered.

use caster_model::RobotParams;
use caster_registry::KNOWN_SUBJECTS;
use caster_registry::scene::{
    Approach, RestitutionMode, Scene, SceneError, Wall, check_robot_and_engine, error_at,
    parse_located,
};
use caster_sim::{EngineSettings, RootMode};

use crate::point::SplitMix64;
use crate::{Axis, AxisSpec, Compare, Input, MAX_POINTS, Point, Sample, Shard, Sweep, SweepError};

/// A checked sweep: the file, its axes resolved, its point count.
#[derive(Debug, Clone)]
pub struct SweepPlan {
    /// The sweep's name (file stem).
    pub name: String,
    /// The file as parsed.
    pub sweep: Sweep,
    /// The file's text (kept with every output, so shards can be merged and
    /// checked to come from the same sweep).
    pub text: String,
    /// Axes in [`Input::ALL`] order.
    pub axes: Vec<Axis>,
    /// Number of points.
    pub total: u64,
}

/// A checker's error builder: `(table, key, message)` to a located error.
type At<'a> = dyn Fn(&str, &str, String) -> SceneError + 'a;

mod checks;

use checks::{check_engine_sweep, check_sweep_work, count_points, resolve_axes};

impl SweepPlan {
    /// The subjects the sweep's engine points run on, in the order of its
    /// `subject` axis (outermost: each subject's points are consecutive), or
    /// the one its `engine.subject` names, the judged multibody when both
    /// are left out.
    #[must_use]
    pub fn subjects(&self) -> Vec<&'static str> {
        match &self.axes[Input::Subject.index()] {
            Axis::Values(v) => v.iter().map(|x| crate::input::subject_at(*x)).collect(),
            Axis::Uniform { .. } => vec![crate::input::subject_at(0.0)],
        }
    }

    /// Parse and check a sweep file's text; `origin` names it in errors,
    /// `name` is the sweep's name (its file stem).
    ///
    /// # Errors
    /// [`SceneError`] with the file, line, column, key and what was expected.
    pub fn from_toml_str(text: &str, origin: &str, name: &str) -> Result<Self, SceneError> {
        let sweep: Sweep = parse_located(text, origin)?;
        let at =
            |table: &str, key: &str, message: String| error_at(text, origin, table, key, message);
        check_robot_and_engine(text, origin, &sweep.robot, &sweep.engine)?;
        // The subjects: the `subject` axis, or the one `engine.subject`
        // names, the multibody when both are left out. One that is not
        // built or not available here is refused before any point runs.
        if let Some(why) = subject_unavailable(sweep.engine.subject) {
            return Err(at("engine", "subject", why));
        }
        crate::plan::checks::check_subject_axis(&sweep, &at)?;
        sweep.run.check(&sweep.engine, text, origin)?;
        // A random sample's count needs no axes: checked first, as the
        // file's own order of mistakes would be met.
        if let Sample::Random { .. } = sweep.sample {
            count_points(&sweep, &[], &at)?;
        }
        let axes = resolve_axes(&sweep, &at)?;
        if sweep.compare == Compare::Engine {
            check_engine_sweep(&sweep, &axes, &at)?;
        }
        let total = count_points(&sweep, &axes, &at)?;
        check_sweep_work(&sweep, &axes, &at)?;
        Ok(Self {
            name: name.to_owned(),
            sweep,
            text: text.to_owned(),
            axes,
            total,
        })
    }

    /// Read a sweep file.
    ///
    /// # Errors
    /// [`SceneError`] if it cannot be read or used.
    pub fn from_file(path: &std::path::Path) -> Result<Self, SceneError> {
        let text = std::fs::read_to_string(path).map_err(|e| SceneError::read(path, false, &e))?;
        Self::from_toml_str(
            &text,
            &path.display().to_string(),
            &caster_registry::scene_id(path),
        )
    }

    /// A fingerprint of the sweep file and the code that runs it: outputs
    /// and journals carry it, so a resumed run or a merge refuses parts of a
    /// different sweep.
    #[must_use]
    pub fn fingerprint(&self) -> String {
        crate::fingerprint(&format!(
            "{}\n{}\ncaster {}\nrapier {}",
            self.name,
            self.text,
            env!("CARGO_PKG_VERSION"),
            caster_sim::RAPIER_VERSION
        ))
    }

    /// Consecutive points that share a robot at rest: in a grid, all the
    /// values of the axes that do not change settling (impact step,
    /// direction, incidence, speed, restitution: the innermost five, see
    /// [`Input::changes_settling`]); in a
    /// random sample, one.
    #[must_use]
    pub fn group_size(&self) -> u64 {
        match self.sweep.sample {
            Sample::Random { .. } => 1,
            Sample::Grid => Input::ALL
                .iter()
                .zip(&self.axes)
                .filter(|(input, _)| !input.changes_settling())
                .map(|(_, a)| match a {
                    Axis::Values(v) => v.len() as u64,
                    Axis::Uniform { .. } => 1,
                })
                .product(),
        }
    }

    /// Number of groups (the grid's total is a whole number of groups).
    #[must_use]
    pub fn groups(&self) -> u64 {
        self.total.div_ceil(self.group_size())
    }

    /// The points of `shard`, in order.
    pub fn shard_points(&self, shard: Shard) -> impl Iterator<Item = u64> + '_ {
        let g = self.group_size();
        (0..shard.groups(self.groups())).flat_map(move |j| {
            let first = shard.group(j) * g;
            first..(first + g).min(self.total)
        })
    }

    /// Whether point `index` belongs to `shard`.
    #[must_use]
    pub fn in_shard(&self, shard: Shard, index: u64) -> bool {
        index < self.total && shard.contains_group(index / self.group_size())
    }

    /// Number of points of `shard`.
    #[must_use]
    pub fn shard_size(&self, shard: Shard) -> u64 {
        let g = self.group_size();
        let groups = shard.groups(self.groups());
        let last_group = self.groups() - 1;
        let full = groups * g;
        // only the sweep's last group can be short (never in a grid)
        if groups > 0 && shard.contains_group(last_group) {
            full - (self.groups() * g - self.total)
        } else {
            full
        }
    }

    /// Point number `index` (`index < total`).
    #[must_use]
    pub fn point(&self, index: u64) -> Point {
        let mut v = [0.0; Input::ALL.len()];
        match self.sweep.sample {
            Sample::Grid => {
                // mixed radix, the last axis fastest
                let mut rest = index;
                for (slot, axis) in v.iter_mut().zip(&self.axes).rev() {
                    if let Axis::Values(values) = axis {
                        let n = values.len() as u64;
                        // the remainder is below values.len(): the cast is exact
                        *slot = values[(rest % n) as usize];
                        rest /= n;
                    }
                }
            }
            Sample::Random { seed, .. } => {
                let mut g = SplitMix64(seed ^ index.wrapping_mul(0xD1B5_4A32_D192_ED03));
                g.next();
                for ((slot, axis), input) in v.iter_mut().zip(&self.axes).zip(Input::ALL) {
                    *slot = match axis {
                        Axis::Values(values) => values[(g.next() % values.len() as u64) as usize],
                        // whole numbers from `from` to `to`, both included
                        Axis::Uniform { from, to } if input.is_whole() => {
                            (from + (to - from + 1.0) * g.unit()).floor().min(*to)
                        }
                        Axis::Uniform { from, to } => from + (to - from) * g.unit(),
                    };
                }
            }
        }
        let at = |i: Input| v[i.index()];
        Point {
            index,
            subject: crate::input::subject_at(at(Input::Subject)),
            phi_deg: [at(Input::Phi1), at(Input::Phi2), at(Input::Phi3)],
            // checked whole and in 1..=MAX_SOLVER_ITERATIONS when the file was read
            stabilization_iterations: at(Input::StabilizationIterations).floor() as usize,
            wheel_friction: at(Input::WheelFriction),
            dt_s: at(Input::ImpactStep),
            direction_deg: at(Input::Direction),
            incidence_deg: at(Input::Incidence),
            speed_m_per_s: at(Input::Speed),
            restitution: at(Input::Restitution),
            bumper_height_m: at(Input::BumperHeight),
            platform_com_height_m: at(Input::PlatformComHeight),
        }
    }

    /// The engine settings at a point.
    #[must_use]
    pub fn engine_at(&self, p: &Point) -> EngineSettings {
        EngineSettings {
            dt_s: p.dt_s,
            stabilization_iterations: p.stabilization_iterations,
            wheel_friction: p.wheel_friction,
            ..self.sweep.engine
        }
    }

    /// The robot at a point: the sweep's, with the point's bumper and
    /// centre-of-mass heights (each left as the sweep file gives it where
    /// the point has its default, so the scene is the file's own).
    #[must_use]
    pub fn robot_at(&self, p: &Point) -> RobotParams {
        let robot = self.sweep.robot;
        let own = |value: f64, input: Input, given: Option<f64>| {
            if value == input.default_in(&self.sweep.engine, &robot) {
                given
            } else {
                Some(value)
            }
        };
        RobotParams {
            bumper_height_m: own(
                p.bumper_height_m,
                Input::BumperHeight,
                robot.bumper_height_m,
            ),
            platform_com_height_m: own(
                p.platform_com_height_m,
                Input::PlatformComHeight,
                robot.platform_com_height_m,
            ),
            ..robot
        }
    }

    /// The wall scene of a point: what `caster run` runs to reproduce it.
    #[must_use]
    pub fn scene_at(&self, p: &Point) -> Scene {
        let s = &self.sweep;
        let mode = if p.restitution == 0.0 {
            None
        } else {
            Some(s.wall.restitution_mode.unwrap_or(RestitutionMode::Harness))
        };
        Scene {
            description: format!(
                "point {} of sweep {}: phi ({}, {}, {}) deg, travel {} deg, incidence {} deg, {} m/s, e = {}",
                p.index,
                self.name,
                p.phi_deg[0],
                p.phi_deg[1],
                p.phi_deg[2],
                p.direction_deg,
                p.incidence_deg,
                p.speed_m_per_s,
                p.restitution
            ),
            robot: self.robot_at(p),
            approach: Approach {
                phi_deg: p.phi_deg,
                speed_m_per_s: p.speed_m_per_s,
                direction_deg: p.direction_deg,
            },
            wall: Wall {
                incidence_deg: p.incidence_deg,
                restitution: p.restitution,
                restitution_mode: mode,
                friction: s.wall.friction,
                bumper_offset_m: s.wall.bumper_offset_m,
                gap_steps: s.wall.gap_steps,
            },
            engine: EngineSettings {
                subject: self.subject_choice(p.subject),
                ..self.engine_at(p)
            },
            // A sweep file has no `[mujoco]` table: a MuJoCo point runs on
            // the subject's defaults.
            mujoco: Default::default(),
            tolerances: s.tolerances,
            run: s.run,
            repeat: None,
            corner: None,
            // Set by the run: a measured subject's best profile
            // (`caster_registry::profiles::for_subject`).
            profile: Default::default(),
        }
    }

    /// The scene key that selects `subject`: the sweep's own `engine.subject`
    /// where that is the point's (so a sweep without a subject axis writes
    /// the scenes it always wrote), else the subject by name.
    fn subject_choice(&self, subject: &str) -> caster_sim::SubjectChoice {
        let own = self.sweep.engine.subject;
        if own.name().unwrap_or(KNOWN_SUBJECTS[0]) == subject {
            return own;
        }
        let by_name = serde::de::value::StrDeserializer::<serde::de::value::Error>::new(subject);
        // every name here is a known subject's, which is a `SubjectChoice`
        serde::Deserialize::deserialize(by_name).unwrap_or(own)
    }

    /// [`SweepPlan::scene_at`] as a scene file.
    ///
    /// # Errors
    /// If TOML cannot represent the scene (it always can; kept an error, not a panic).
    pub fn scene_toml(&self, p: &Point) -> Result<String, SweepError> {
        toml::to_string(&self.scene_at(p))
            .map_err(|e| SweepError::Internal(format!("cannot write the scene: {e}")))
    }
}

/// Why a sweep cannot run on the subject `choice` names here (not built,
/// its adapter not answering, unknown), as the registry says it; `None`
/// when it can (every subject, `all`, means the multibody).
fn subject_unavailable(choice: caster_sim::SubjectChoice) -> Option<String> {
    let name = choice.name()?;
    caster_registry::SubjectFilter::from_name(name)
        .err()
        .map(|why| format!("engine.subject: {why}"))
}
