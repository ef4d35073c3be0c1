//! Section 5 as files: each section computes its rows and turns them into
//! data files (CSV, JSON), SVG figures and a part of the Markdown numbers
//! table of `docs/reproduction.md`. The caller decides where they go.

mod circle;
mod forces;
mod geometry;
mod singularity;
mod tracking;

use caster_model::{ModelError, RobotParams};
use caster_sim::SimError;

pub use singularity::SLICE_PHI2_DEG;

use crate::{Circle, ForceRow, GeometryRow, SingularityRow, TrackRow};

/// Line colours of the figures.
const COLORS: [&str; 5] = ["#d62728", "#1f77b4", "#2ca02c", "#ff7f0e", "#9467bd"];

/// The finest singularity-scan step (degrees): the scan is a cube of
/// `(360 / step)³` configurations held in memory, 373 248 at 5° (46 656 at
/// the default 10°); 1° would be 4.7 × 10⁷ rows, gigabytes.
pub const MIN_SCAN_STEP_DEG: u32 = 5;

/// What to reproduce.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// Circle radius (m); the paper does not give it.
    pub radius_m: f64,
    /// Impulse-geometry direction step (degrees; divides 360).
    pub direction_step_deg: u32,
    /// Singularity-scan grid step (degrees; divides 360).
    pub scan_step_deg: u32,
    /// Run the 60 s feed-forward tracking in Rapier (the slowest part).
    pub tracking: bool,
    /// Worker threads for the Rapier scenes.
    pub threads: usize,
}

/// Files made by the reproduction, by name, in the order made.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Outputs {
    /// Data files (`circle.json`, `forces.csv`, …) and their text.
    pub data: Vec<(String, String)>,
    /// Figures (`fig04_forces_with_wheels.svg`, …) and their SVG.
    pub figures: Vec<(String, String)>,
    /// The numbers table (Markdown).
    pub markdown: String,
}

impl Outputs {
    fn data(&mut self, name: &str, text: String) {
        self.data.push((name.to_owned(), text));
    }
    fn figure(&mut self, name: &str, svg: String) {
        self.figures.push((name.to_owned(), svg));
    }
}

/// Everything the reproduction computed: its files, and the rows a
/// recording draws.
#[derive(Debug, Clone)]
pub struct Reproduction {
    /// The files.
    pub outputs: Outputs,
    /// The circle's configuration.
    pub circle: Circle,
    /// The operational forces along the circle.
    pub forces: Vec<ForceRow>,
    /// The impulse geometry.
    pub geometry: Vec<GeometryRow>,
    /// The singularity scan.
    pub singularity: Vec<SingularityRow>,
    /// The tracking runs, if asked for.
    pub tracking: Option<Vec<TrackRow>>,
}

/// Why the reproduction stopped.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ReproduceError {
    /// The options are out of range.
    #[error("{0}")]
    Options(String),
    /// The model refused a configuration.
    #[error(transparent)]
    Model(#[from] ModelError),
    /// The engine failed in the tracking runs.
    #[error(transparent)]
    Sim(#[from] SimError),
    /// A value could not be serialized.
    #[error("cannot serialize: {0}")]
    Internal(String),
}

/// One CSV column: its header, and how a row prints its value.
type CsvColumn<'a, T> = (String, Box<dyn Fn(&T) -> String + 'a>);

/// A column printing a value with `Display` (floats shortest round trip).
fn col<'a, T, V: std::fmt::Display>(
    name: impl Into<String>,
    value: impl Fn(&T) -> V + 'a,
) -> CsvColumn<'a, T> {
    (name.into(), Box::new(move |r| value(r).to_string()))
}

/// `rows` as CSV: the header and every row from the same columns, so a
/// column cannot be added to one and not the other. No value contains a
/// comma or a quote (numbers and booleans), so none is quoted.
fn csv<T>(rows: &[T], columns: &[CsvColumn<'_, T>]) -> String {
    let mut out = columns
        .iter()
        .map(|(name, _)| name.as_str())
        .collect::<Vec<_>>()
        .join(",");
    out.push('\n');
    for r in rows {
        let cells: Vec<String> = columns.iter().map(|(_, value)| value(r)).collect();
        out += &cells.join(",");
        out.push('\n');
    }
    out
}

/// Pretty JSON with a final newline.
fn json<T: serde::Serialize>(value: &T) -> Result<String, ReproduceError> {
    serde_json::to_string_pretty(value)
        .map(|s| s + "\n")
        .map_err(|e| ReproduceError::Internal(e.to_string()))
}

impl Options {
    /// Check the options.
    ///
    /// # Errors
    /// [`ReproduceError::Options`] naming the option and what was expected.
    pub fn check(&self) -> Result<(), ReproduceError> {
        if !(self.radius_m.is_finite() && self.radius_m > 0.0) {
            return Err(ReproduceError::Options(format!(
                "--radius: expected a length > 0 m, got {}",
                self.radius_m
            )));
        }
        let divides = |s: u32| s != 0 && 360 % s == 0;
        if !divides(self.direction_step_deg) || !divides(self.scan_step_deg) {
            return Err(ReproduceError::Options(
                "--direction-step-deg and --scan-step-deg must divide 360".to_owned(),
            ));
        }
        if self.scan_step_deg < MIN_SCAN_STEP_DEG {
            return Err(ReproduceError::Options(format!(
                "--scan-step-deg {}: expected at least {MIN_SCAN_STEP_DEG} (the scan holds (360/step)³ configurations)",
                self.scan_step_deg
            )));
        }
        Ok(())
    }
}

/// Reproduce Section 5 at `params`.
///
/// # Errors
/// Options out of range, a configuration the model refuses, a tracking run
/// that diverges.
pub fn reproduce(params: &RobotParams, opts: &Options) -> Result<Reproduction, ReproduceError> {
    opts.check()?;
    let mut o = Outputs::default();
    let circle = circle::circle(params, opts, &mut o)?;
    let forces = forces::forces(params, opts, &mut o)?;
    let geometry = geometry::impulse_geometry(opts, &mut o);
    let singularity = singularity::singularity(params, opts, &mut o);
    let tracking = if opts.tracking {
        Some(tracking::tracking(params, opts, &mut o)?)
    } else {
        None
    };
    Ok(Reproduction {
        outputs: o,
        circle,
        forces,
        geometry,
        singularity,
        tracking,
    })
}
