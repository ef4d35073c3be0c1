//! `caster run SCENE.toml`: one validation scene, a readable table.

use std::io::Write;
use std::path::PathBuf;

use caster_registry::{
    JudgedBy, Measured, Scene, SceneReport, Start, SubjectFilter, run_scene_as, scene_id,
};
use clap::Args;

use crate::CliError;

/// Arguments of `caster run`.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// The scene file.
    scene: PathBuf,
    /// Also write the scene's report as JSON to this file.
    #[arg(long, value_name = "FILE")]
    json: Option<PathBuf>,
    /// How the robot comes to rest, overriding the scene's `run.start`:
    /// `place` (the engine's resting state, computed) or `settle` (the
    /// reference: 0.3 s of settling, or the scene's `run.settle_s`).
    #[arg(long, value_enum)]
    start: Option<StartArg>,
    /// The subject to run the scene on (`rapier-multibody`,
    /// `rapier-impulse-joints`, `rapier-urdf-f32`; `mujoco` when built with `--features mujoco`); the scene's `[engine] subject` must select it.
    #[arg(long, value_name = "NAME", default_value = "rapier-multibody")]
    subject: String,
    #[command(flatten)]
    profile: crate::settings_args::OneProfileArgs,
    #[command(flatten)]
    viewer: ViewerArgs,
}

/// `--start`: how the robot comes to rest.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
pub enum StartArg {
    /// Placed at the engine's resting state.
    Place,
    /// Left to settle (the reference).
    Settle,
}

/// `scene` with its `run.start` overridden by `start`, if given.
#[must_use]
pub fn with_start(mut scene: Scene, start: Option<StartArg>) -> Scene {
    match start {
        Some(StartArg::Place) => scene.run.start = Start::Place,
        Some(StartArg::Settle) => scene.run.start = Start::Settle,
        None => {}
    }
    scene
}

/// Where to send a Rerun recording of the run.
#[derive(Debug, Args)]
#[group(multiple = false)]
pub struct ViewerArgs {
    /// Write a Rerun recording (.rrd) of the scene to this file.
    #[arg(long, value_name = "PATH")]
    pub rrd: Option<PathBuf>,
    /// Stream the recording to a running Rerun viewer (optionally at URL).
    #[arg(long, value_name = "URL", num_args = 0..=1, default_missing_value = "")]
    pub connect: Option<String>,
    /// Start a Rerun viewer (`rerun` on PATH) and stream the recording to it.
    #[arg(long)]
    pub spawn: bool,
}

impl ViewerArgs {
    /// The sink chosen, if any.
    #[must_use]
    pub fn sink(&self) -> Option<caster_viewer::Sink> {
        if let Some(p) = &self.rrd {
            Some(caster_viewer::Sink::File(p.clone()))
        } else if let Some(url) = &self.connect {
            Some(caster_viewer::Sink::Connect(if url.is_empty() {
                None
            } else {
                Some(url.clone())
            }))
        } else if self.spawn {
            Some(caster_viewer::Sink::Spawn)
        } else {
            None
        }
    }
}

/// Simulated time recorded after the impact, so that the bounce can be watched (s).
pub const RECORD_AFTER_IMPACT_S: f64 = 0.1;

/// A number to six decimals, or a dash.
fn f(x: Option<f64>) -> String {
    x.map_or_else(|| "—".to_owned(), |v| format!("{v:.6}"))
}

/// A relative error in per cent, signed, or a dash.
fn p(x: Option<f64>) -> String {
    x.map_or_else(|| "—".to_owned(), |v| format!("{:+.4} %", v * 100.0))
}

/// A twist, or a dash.
fn v3(x: Option<[f64; 3]>) -> String {
    x.map_or_else(
        || "—".to_owned(),
        |v| format!("({:.5}, {:.5}, {:.5})", v[0], v[1], v[2]),
    )
}

/// A readable table of one scene's report.
#[must_use]
pub fn table(r: &SceneReport) -> String {
    let mut t = format!("Scene {} on {} — {}\n", r.scene, r.subject, r.description);
    if !r.profile.is_as_stated() {
        t += &format!(
            "  settings profile {}: {}\n",
            r.profile.profile,
            r.profile.options.summary()
        );
    }
    t += &format!(
        "  restitution e = {}, mode {}: the bounce is applied by {}\n",
        r.restitution, r.restitution_mode, r.bounce_applied_by
    );
    t += &rest_line(r);
    t += &reference_lines(r);
    t += &impulse_lines(r);
    t += &spatial_lines(r);
    t += &cylinder_lines(r);
    t += &twist_lines(r);
    if let Some(s) = r.sim.as_ref() {
        t += &after_lines(r, s);
    }
    t += &residual_lines(r);
    t += &crate::run_impacts::later_lines(r);
    t += &crate::run_impacts::corner_lines(r);
    t += &format!(
        "  result: {}\n",
        if r.passed {
            "pass".to_owned()
        } else {
            format!("FAIL — {}", r.failures.join("; "))
        }
    );
    t
}

/// How the robot came to rest: its wheel loads and drop when placed.
fn rest_line(r: &SceneReport) -> String {
    match (&r.rest.placed, r.rest.settle_s) {
        (Some(p), _) => {
            let how = match p.settled_in_place_s {
                None => "placed".to_owned(),
                Some(s) if p.contacts.is_empty() => {
                    format!("settled in place by the subject for {s} s")
                }
                Some(s) => format!("placed, then settled in place by the subject for {s} s"),
            };
            let loads: Vec<String> = p
                .contacts
                .iter()
                .map(|c| format!("{:.3}", c.normal_force_n))
                .collect();
            let loads = if loads.is_empty() {
                String::new()
            } else {
                format!("wheel loads {} N, ", loads.join(", "))
            };
            format!(
                "  at rest: {how} ({loads}platform {:.3e} m below touching)\n",
                p.platform_drop_m
            )
        }
        (None, Some(s)) => format!("  at rest: settled for {s} s\n"),
        (None, None) => String::new(),
    }
}

/// What the scene is judged against, first: the impulse's reference and
/// the twist's, each with the simulated one's error from it.
fn reference_lines(r: &SceneReport) -> String {
    if r.judged_by == JudgedBy::Residuals {
        return format!("  judged against: {}\n", r.judged_by_text());
    }
    let Some(j) = &r.reference else {
        return String::new();
    };
    let sim = r.sim.as_ref();
    let law = spatial_law(r).map_or_else(String::new, |l| format!(" ({l})"));
    let mut t = format!(
        "  judged against: the impulse by {}{law}, the twist by {}{}\n",
        j.impulse_model,
        j.twist_model,
        if j.twist_judged { "" } else { " (not judged)" }
    );
    t += &format!(
        "  {:<44} {:>14.6}  (simulated {} from it)\n",
        "impulse, reference (N·s)",
        j.impulse_n_s,
        p(sim.map(|s| j.impulse_rel_error(s.impulse_n_s)))
    );
    t += &format!(
        "  {:<44} {}  (simulated {}, error {})\n",
        "twist after, reference",
        v3(Some(j.twist_after)),
        v3(sim.map(|s| s.twist_after)),
        r.twist_rel_error
            .map_or_else(|| "—".to_owned(), |v| format!("{:.4} %", v * 100.0))
    );
    t
}

/// What the planar impact model is called for `r`: the exact model held
/// level, where it is the reference; the planar model for a free root,
/// where the spatial model is.
fn planar(r: &SceneReport) -> &'static str {
    if r.spatial.is_some() {
        "planar"
    } else {
        "exact"
    }
}

/// The impulses: exact (planar), without wheels, two-mass, simulated, and its parts.
fn impulse_lines(r: &SceneReport) -> String {
    let sim = r.sim.as_ref();
    let from = planar(r);
    let mut t = format!(
        "  {:<44} {:>14}\n",
        format!("impulse, {from} model (N·s)"),
        f(r.analytic.as_ref().map(|a| a.impulse_n_s))
    );
    t += &format!(
        "  {:<44} {:>14}  ({} from {from})\n",
        "impulse, without wheel dynamics (N·s)",
        f(r.incomplete.as_ref().map(|a| a.impulse_n_s)),
        p(r.incomplete_rel_error)
    );
    t += &format!(
        "  {:<44} {:>14}\n",
        "impulse, two-mass explanation (N·s)",
        f(r.two_mass.as_ref().map(|a| a.impulse_n_s))
    );
    t += &format!(
        "  {:<44} {:>14}  ({} from {from}, {} from two-mass)\n",
        "impulse, simulated (N·s)",
        f(sim.map(|s| s.impulse_n_s)),
        p(r.impulse_rel_error),
        p(r.two_mass_rel_error)
    );
    if let Some(s) = sim {
        t += &format!(
            "  {:<44} {:>14.6} + {:.6} by the harness\n",
            "  of which the engine's (N·s)", s.engine_impulse_n_s, s.harness_impulse_n_s
        );
        t += &format!(
            "  {:<44} {:>14.6}\n",
            "tangential impulse at the wall (N·s)", s.tangential_impulse_n_s
        );
        t += &format!(
            "  {:<44} {:>14.6}  ({} from contacts{})\n",
            "impulse from the momentum change (N·s)",
            s.momentum_impulse_n_s,
            p(r.momentum_rel_error),
            if r.spatial.is_some() {
                "; the planar balance, which a free root's ground impulses break: not judged, the residuals' momentum is"
            } else {
                ""
            }
        );
        t += &format!(
            "  {:<44} {}\n",
            "twist before (sim)",
            v3(Some(s.twist_before))
        );
    }
    t
}

/// The impact's residuals from the engine's own numbers, one law a line,
/// each against its tolerance.
fn residual_lines(r: &SceneReport) -> String {
    let Some(res) = &r.residuals else {
        return String::new();
    };
    let mut t = "  residuals of the impact (the engine's own numbers; relative):\n".to_owned();
    t += &crate::run_impacts::residual_rows(res, "    ");
    t
}

/// The spatial model's friction law, for a free root.
fn spatial_law(r: &SceneReport) -> Option<String> {
    r.spatial.as_ref().map(|s| s.impact.law.to_string())
}

/// The spatial model's prediction for a free root: the reference there.
fn spatial_lines(r: &SceneReport) -> String {
    let Some(s) = &r.spatial else {
        return String::new();
    };
    let i = &s.impact;
    let law = spatial_law(r).unwrap_or_default();
    let fates: Vec<&str> = i.wheels.iter().map(|w| w.fate()).collect();
    let two_mass = &s.two_mass;
    let bounce = r
        .sim
        .as_ref()
        .map(|m| (m.impulse_n_s - two_mass.impulse_n_s) / two_mass.impulse_n_s);
    format!(
        "  {:<44} {:>14.6}  (simulated {} from it)\n  {:<44} {:>14.6}  (simulated {} from it)\n  {:<44} {} ({})\n  {:<44} {}\n",
        format!("impulse, spatial model, {law} (N·s)"),
        i.wall_impulse_n_s,
        p(r.spatial_rel_error),
        "impulse, spatial two-mass explanation (N·s)",
        two_mass.impulse_n_s,
        p(bounce),
        "  wheels 1, 2, 3",
        fates.join(", "),
        i.modes.join(" → "),
        "twist after, spatial model",
        v3(Some(i.twist_after))
    )
}

/// The cylinder model's sticking solution (cylinder wheels on a free
/// root): shown beside the residuals that judge the scene.
fn cylinder_lines(r: &SceneReport) -> String {
    let Some(c) = &r.cylinder else {
        return String::new();
    };
    let i = &c.impact;
    format!(
        "  {:<44} {:>14.6}  (simulated {} from it)
  {:<44} {} (needs μ ≥ {:.4})
  {:<44} {}  (simulated {} from it)
",
        format!("impulse, cylinder model, {} (N·s)", i.law),
        i.wall_impulse_n_s,
        p(r.cylinder_rel_error),
        "  every end sticking, mode",
        i.mode,
        i.friction_needed,
        "twist after, cylinder model",
        v3(Some(i.twist_after)),
        r.cylinder_twist_rel_error
            .map_or_else(|| "—".to_owned(), |v| format!("{:.4} %", v * 100.0))
    )
}

/// The twist after impact, exact and simulated.
fn twist_lines(r: &SceneReport) -> String {
    let mut t = format!(
        "  {:<44} {}\n",
        format!("twist after, {} model", planar(r)),
        v3(r.analytic.as_ref().map(|a| a.twist_after))
    );
    t += &format!(
        "  {:<44} {}  (error {} from the reference)\n",
        "twist after, simulated",
        v3(r.sim.as_ref().map(|s| s.twist_after)),
        r.twist_rel_error
            .map_or_else(|| "—".to_owned(), |v| format!("{:.4} %", v * 100.0))
    );
    t
}

/// What the engine measured after the impact: restitution, energy, slip,
/// steps and joint rates beside the exact model's.
fn after_lines(r: &SceneReport, s: &Measured) -> String {
    let mut t = format!(
        "  {:<44} {:>14.6}\n",
        "effective restitution −v_n⁺/v_n⁻", s.effective_restitution
    );
    t += &format!(
        "  {:<44} {:>14.6}  (exact {})\n",
        "energy lost (J)",
        s.energy_lost_j,
        f(r.analytic.as_ref().map(|a| a.energy_lost_j))
    );
    t += &format!(
        "  {:<44} {:>14.3e}\n",
        "max wheel slip during impact (m/s)", s.max_slip_during_impact_m_per_s
    );
    t += &format!(
        "  {:<44} {:>14}\n",
        "steps with wall impulse", s.impact_steps
    );
    for i in 0..3 {
        let [a, b, c] = s.chain_rates_after[i];
        let exact = r.analytic_chain_rates_after.map(|x| x[i]);
        t += &format!(
            "  chain {} (η̇, θ̇, φ̇) after: sim ({a:.4}, {b:.4}, {c:.4}) exact {}\n",
            i + 1,
            exact.map_or_else(
                || "—".to_owned(),
                |[x, y, z]| format!("({x:.4}, {y:.4}, {z:.4})")
            )
        );
    }
    t
}

/// The subject `--subject` names, if the scene selects it.
fn subject_of(args: &RunArgs, scene: &Scene) -> Result<&'static str, CliError> {
    let name = match SubjectFilter::from_name(&args.subject) {
        Ok(SubjectFilter::Only(name)) => name,
        Ok(SubjectFilter::All) => {
            return Err(CliError::usage(
                "--subject all: `caster run` runs one subject; `caster validate` runs them all"
                    .to_owned(),
            ));
        }
        Err(e) => return Err(CliError::usage(format!("--subject: {e}"))),
    };
    if scene.engine.subject.includes(name) {
        Ok(name)
    } else {
        Err(CliError::usage(format!(
            "{}: `engine.subject` does not select {name}: run it with --subject naming the subject it selects",
            args.scene.display()
        )))
    }
}

/// Run `caster run`.
pub fn run(args: &RunArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let scene = Scene::from_file(&args.scene).map_err(CliError::from_scene)?;
    let scene = with_start(scene, args.start);
    let id = scene_id(&args.scene);
    let subject = subject_of(args, &scene)?;
    let scene = args.profile.configure(&scene, subject)?;
    // The scene runs and its report is written whatever happens to the
    // recording; a recording that fails is said last, with exit code 3.
    let (report, recorded) = match args.viewer.sink() {
        None => (run_scene_as(&id, &scene, subject), Ok(())),
        Some(sink) => {
            caster_viewer::record_scene_on(&id, &scene, subject, &sink, RECORD_AFTER_IMPACT_S)
        }
    };
    write!(out, "{}", table(&report))?;
    if let Some(path) = &args.json {
        crate::write_file(path, &crate::to_json(&report)?)?;
    }
    if let Err(e) = recorded {
        return Err(CliError::io(format!(
            "no recording: {e} (the scene ran: {}{})",
            if report.passed { "pass" } else { "fail" },
            if args.json.is_some() {
                "; its report is written"
            } else {
                ""
            }
        )));
    }
    if let Some(p) = &args.viewer.rrd {
        writeln!(
            out,
            "Recording: {} (open it with `rerun {}`)",
            p.display(),
            p.display()
        )?;
    }
    if report.passed {
        Ok(())
    } else {
        Err(CliError::failed(format!("scene {} failed", report.scene)))
    }
}
