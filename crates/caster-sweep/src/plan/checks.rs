//! The sweep's checks, each small: every axis resolved against its input's
//! domain, an engine sweep's subject and settings, the number of points and
//! the work of the most expensive one.

#[allow(clippy::wildcard_imports)]
use super::*;

/// The values (or range ends) an axis takes.
pub(super) fn ends(axis: &Axis) -> Vec<f64> {
    match axis {
        Axis::Values(v) => v.clone(),
        Axis::Uniform { from, to } => vec![*from, *to],
    }
}

/// A grid range's values, both ends included.
pub(super) fn grid_values(from: f64, to: f64, n: u64) -> Vec<f64> {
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
pub(super) fn resolve(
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

/// The `subject` axis: an engine sweep's, each subject named once, built
/// and available here, and not given twice (`[engine] subject` too).
pub(super) fn check_subject_axis(sweep: &Sweep, at: &At<'_>) -> Result<(), SceneError> {
    let Some(axis) = &sweep.axes.subject else {
        return Ok(());
    };
    let err = |message: String| Err(at("axes", "subject", message));
    if sweep.compare == Compare::Analytic {
        return err("axes.subject varies the engine, but compare = \"analytic\" runs no engine: remove it or set compare = \"engine\"".to_owned());
    }
    if !sweep.engine.subject.is_all() {
        return err(
            "axes.subject and engine.subject both name the subject: give it in one place"
                .to_owned(),
        );
    }
    let names = axis.names();
    if names.is_empty() {
        return err("axes.subject is empty: expected at least one subject".to_owned());
    }
    for (k, name) in names.iter().enumerate() {
        if !caster_registry::KNOWN_SUBJECTS.contains(name) {
            return err(format!(
                "axes.subject takes `{name}`: expected subjects by name, of {}",
                caster_registry::KNOWN_SUBJECTS.join(", ")
            ));
        }
        if names[..k].contains(name) {
            return err(format!("axes.subject names `{name}` twice"));
        }
        if let Err(why) = caster_registry::SubjectFilter::from_name(name) {
            return err(format!("axes.subject: {why}"));
        }
    }
    Ok(())
}

/// The subject axis as values ([`Input::Subject`]'s: positions in
/// `KNOWN_SUBJECTS`), or `None` where the file leaves it out.
fn subject_spec(sweep: &Sweep) -> Option<AxisSpec> {
    let names = sweep.axes.subject.as_ref()?.names();
    let values = names
        .iter()
        .map(|n| crate::input::subject_index(n))
        .collect();
    Some(AxisSpec::Values { values })
}

/// Every axis, in [`Input::ALL`] order.
pub(super) fn resolve_axes(sweep: &Sweep, at: &At<'_>) -> Result<Vec<Axis>, SceneError> {
    let grid = sweep.sample == Sample::Grid;
    let mut axes = Vec::with_capacity(Input::ALL.len());
    let subjects = subject_spec(sweep);
    for input in Input::ALL {
        let spec = if input == Input::Subject {
            subjects.as_ref()
        } else {
            input.spec(&sweep.axes)
        };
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
pub(super) fn check_engine_sweep(
    sweep: &Sweep,
    axes: &[Axis],
    at: &At<'_>,
) -> Result<(), SceneError> {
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
pub(super) fn count_points(sweep: &Sweep, axes: &[Axis], at: &At<'_>) -> Result<u64, SceneError> {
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
pub(super) fn check_sweep_work(
    sweep: &Sweep,
    axes: &[Axis],
    at: &At<'_>,
) -> Result<(), SceneError> {
    let worst = worst_engine(&sweep.engine, axes);
    match caster_registry::scene::budget::Work::of(&sweep.run, &worst).check() {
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
pub(super) fn worst_engine(engine: &EngineSettings, axes: &[Axis]) -> EngineSettings {
    let axis = |i: Input| axes[i.index()].extent();
    let most = axis(Input::StabilizationIterations).1;
    EngineSettings {
        dt_s: axis(Input::ImpactStep).0,
        // checked whole and in 1..=MAX_SOLVER_ITERATIONS: the cast is exact
        stabilization_iterations: most as usize,
        ..*engine
    }
}
