//! A checked sweep: the file parsed, every axis resolved and checked
//! against its input's domain, the points numbered.

use caster_harness::scene::{
    Approach, RestitutionMode, Scene, SceneError, Wall, check_robot_and_engine, error_at,
    parse_located,
};
use caster_model::RobotParams;
use caster_sim::{EngineSettings, RootMode};

use crate::point::SplitMix64;
use crate::{
    Axis, AxisSpec, Column, Compare, Input, MAX_POINTS, Point, Row, Sample, Shard, Sweep,
    SweepError,
};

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

/// The values (or range ends) an axis takes.
fn ends(axis: &Axis) -> Vec<f64> {
    match axis {
        Axis::Values(v) => v.clone(),
        Axis::Uniform { from, to } => vec![*from, *to],
    }
}

/// A grid range's values, both ends included.
fn grid_values(from: f64, to: f64, n: u64) -> Vec<f64> {
    (0..n)
        .map(|k| {
            if n == 1 {
                from
            } else {
                from + (to - from) * (k as f64) / ((n - 1) as f64)
            }
        })
        .collect()
}

/// One axis as the file writes it, resolved for the sample kind.
fn resolve(
    input: Input,
    spec: Option<&AxisSpec>,
    default: f64,
    grid: bool,
    at: &At<'_>,
) -> Result<Axis, SceneError> {
    let name = input.name();
    let err = |message: String| Err(at("axes", name, message));
    let axis = match spec {
        None => Axis::Values(vec![default]),
        Some(AxisSpec::Fixed(v)) => Axis::Values(vec![*v]),
        Some(AxisSpec::Values { values }) if values.is_empty() => {
            return err(format!(
                "axes.{name}.values is empty: expected at least one value"
            ));
        }
        Some(AxisSpec::Values { values }) => Axis::Values(values.clone()),
        Some(AxisSpec::Range { from, to, steps }) => match (grid, steps) {
            (true, None) => {
                return err(format!(
                    "axes.{name}: a grid range needs `steps` (the number of values, both ends included)"
                ));
            }
            (true, Some(0)) => return err(format!("axes.{name}.steps = 0: expected at least 1")),
            (true, Some(n)) => Axis::Values(grid_values(*from, *to, *n)),
            (false, Some(_)) => {
                return err(format!(
                    "axes.{name}.steps: a random sample draws uniformly from {{ from, to }}; `steps` is for grids"
                ));
            }
            (false, None) => Axis::Uniform {
                from: *from,
                to: *to,
            },
        },
    };
    for v in ends(&axis) {
        if let Err(expected) = input.check(v) {
            return err(format!("axes.{name} takes {v}: expected {expected}"));
        }
    }
    Ok(axis)
}

/// Every axis, in [`Input::ALL`] order.
fn resolve_axes(sweep: &Sweep, at: &At<'_>) -> Result<Vec<Axis>, SceneError> {
    let grid = sweep.sample == Sample::Grid;
    let mut axes = Vec::with_capacity(Input::ALL.len());
    for input in Input::ALL {
        let spec = input.spec(&sweep.axes);
        let name = input.name();
        // μ also sets the spatial model's friction, which a free root's
        // analytic comparison computes.
        let spatial_mu = input == Input::WheelFriction && sweep.engine.root == RootMode::Free;
        if input.is_engine_setting()
            && spec.is_some()
            && sweep.compare == Compare::Analytic
            && !spatial_mu
        {
            return Err(at(
                "axes",
                name,
                format!(
                    "axes.{name} varies the engine, but compare = \"analytic\" runs no engine: remove it or set compare = \"engine\""
                ),
            ));
        }
        axes.push(resolve(
            input,
            spec,
            input.default_in(&sweep.engine, &sweep.robot),
            grid,
            at,
        )?);
    }
    Ok(axes)
}

/// An engine sweep: the engine settings at the ends of the engine axes are
/// valid, and a bouncing sweep says who bounces.
fn check_engine_sweep(sweep: &Sweep, axes: &[Axis], at: &At<'_>) -> Result<(), SceneError> {
    for input in Input::ALL.into_iter().filter(|i| i.is_engine_setting()) {
        for v in ends(&axes[input.index()]) {
            if let Err(e) = input.set_in(sweep.engine, v).validate() {
                let name = input.name();
                return Err(at(
                    "axes",
                    name,
                    format!(
                        "axes.{name} takes {v}: engine.{} expected {}",
                        e.field, e.expected
                    ),
                ));
            }
        }
    }
    let bouncing = match &axes[Input::Restitution.index()] {
        Axis::Values(v) => v.iter().any(|e| *e > 0.0),
        Axis::Uniform { to, .. } => *to > 0.0,
    };
    match (bouncing, sweep.wall.restitution_mode) {
        (true, None) => Err(at(
            "wall",
            "restitution_mode",
            "compare = \"engine\" with restitution > 0 needs wall.restitution_mode = \"engine\" (Rapier's bounce) or \"harness\" (the bounce applied by the harness)".to_owned(),
        )),
        (true, Some(RestitutionMode::Plastic)) => Err(at(
            "wall",
            "restitution_mode",
            "wall.restitution_mode = \"plastic\" needs every restitution to be 0".to_owned(),
        )),
        _ => Ok(()),
    }
}

/// The number of points, at most [`MAX_POINTS`].
fn count_points(sweep: &Sweep, axes: &[Axis], at: &At<'_>) -> Result<u64, SceneError> {
    match sweep.sample {
        Sample::Random { count, .. } if count == 0 || count > MAX_POINTS => Err(at(
            "sample",
            "count",
            format!("sample.count = {count}: expected 1 to {MAX_POINTS} points"),
        )),
        Sample::Random { count, .. } => Ok(count),
        Sample::Grid => {
            let n = axes
                .iter()
                .filter_map(|a| match a {
                    Axis::Values(v) => Some(v.len() as u64),
                    Axis::Uniform { .. } => None,
                })
                .fold(1u64, u64::saturating_mul);
            if n > MAX_POINTS {
                return Err(at(
                    "axes",
                    "",
                    format!(
                        "axes: the grid has {n} points: expected at most {MAX_POINTS} (split it into several sweeps)"
                    ),
                ));
            }
            Ok(n)
        }
    }
}

/// Every point within the scene work budget: the most expensive point the
/// axes reach (the base settings were checked with `[run]` as a scene's),
/// located at the `[axes]` table.
fn check_sweep_work(sweep: &Sweep, axes: &[Axis], at: &At<'_>) -> Result<(), SceneError> {
    let worst = worst_engine(&sweep.engine, axes);
    match caster_harness::scene::budget::Work::of(&sweep.run, &worst).check() {
        Ok(()) => Ok(()),
        Err(over) => Err(at(
            "axes",
            "",
            format!(
                "the most expensive point (dt_s = {}, stabilization_iterations = {}) exceeds the scene work budget: {over}",
                worst.dt_s, worst.stabilization_iterations
            ),
        )),
    }
}

/// The engine settings of the sweep's most expensive point: the finest
/// impact step and the most stabilization iterations its axes reach (the
/// other inputs do not change the work of a point).
fn worst_engine(engine: &EngineSettings, axes: &[Axis]) -> EngineSettings {
    let axis = |i: Input| axes[i.index()].extent();
    let most = axis(Input::StabilizationIterations).1;
    EngineSettings {
        dt_s: axis(Input::ImpactStep).0,
        // checked whole and in 1..=MAX_SOLVER_ITERATIONS: the cast is exact
        stabilization_iterations: most as usize,
        ..*engine
    }
}

impl SweepPlan {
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
        // Sweeps run on the multibody alone: a scene's subject choice
        // would silently not apply.
        if !sweep.engine.subject.is_all() && !sweep.engine.subject.includes("rapier-multibody") {
            return Err(at(
                "engine",
                "subject",
                "engine.subject: sweeps run on rapier-multibody only; leave the key out (or \"rapier-multibody\"), and run other subjects' scenes with `caster validate --subject`".to_owned(),
            ));
        }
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
            &caster_harness::scene_id(path),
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
            engine: self.engine_at(p),
            // Sweeps run on the multibody only (`from_toml_str` refuses any
            // other subject), so a sweep file has no `[mujoco]` table.
            mujoco: Default::default(),
            tolerances: s.tolerances,
            run: s.run,
        }
    }

    /// Why `row` is not a row of this sweep, if it is not: a point number
    /// beyond the sweep, or an input that is not its point's value bit for
    /// bit (a file edited or damaged, or written by another sweep). Rows
    /// read back from a journal or a shard's `points.csv` are checked with
    /// it, so that no damaged row is merged or resumed as data.
    #[must_use]
    pub fn foreign_row(&self, row: &Row) -> Option<String> {
        if row.point >= self.total {
            return Some(format!(
                "point {} is beyond the sweep's {} points",
                row.point, self.total
            ));
        }
        let p = self.point(row.point);
        Input::ALL.into_iter().find_map(|input| {
            let want = input.of(&p);
            match row.get(Column::Input(input)) {
                Some(got) if got.to_bits() == want.to_bits() => None,
                got => Some(format!(
                    "point {}'s {} is {} in the file, {want} in the sweep (the file was changed, or written by another sweep)",
                    row.point,
                    input.name(),
                    got.map_or_else(|| "empty".to_owned(), |g| g.to_string())
                )),
            }
        })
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
