//! `caster export urdf|mjcf`: the robot as a robot-description file
//! (`caster_export`, `docs/export.md`), from Table 1, a parameters file or
//! a scene (its robot, engine settings, steering angles and bumper).

use std::io::Write;
use std::path::PathBuf;

use caster_export::{ExportSpec, Format, RobotDescription};
use caster_model::RobotParams;
use caster_registry::{RestSpec, Scene};
use caster_sim::{EngineSettings, Placement};
use clap::{Args, ValueEnum};

use crate::{CliError, write_file};

/// The formats on the command line.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum FormatArg {
    /// URDF: ROS, Gazebo, Drake, `rapier3d-urdf`.
    Urdf,
    /// MJCF: MuJoCo, `rapier3d-mjcf` (floor and options included).
    Mjcf,
}

impl FormatArg {
    fn format(self) -> Format {
        match self {
            Self::Urdf => Format::Urdf,
            Self::Mjcf => Format::Mjcf,
        }
    }
}

/// Arguments of `caster export`.
#[derive(Debug, Args)]
pub struct ExportArgs {
    /// The file format.
    format: FormatArg,
    /// Export the robot of this scene: its `[robot]`, `[engine]`, steering
    /// angles and bumper offset.
    #[arg(long, value_name = "FILE", conflicts_with = "params")]
    scene: Option<PathBuf>,
    /// Export a robot-parameters file (TOML, `RobotParams`) with the default
    /// engine settings and the wheels at φ = 0.
    #[arg(long, value_name = "FILE")]
    params: Option<PathBuf>,
    /// Write the file here instead of to standard output.
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
}

/// Run `caster export`.
pub fn run(args: &ExportArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let (robot, settings, phi_deg, bumper, made_from) = inputs(args)?;
    let placement = Placement {
        position_m: [0.0, 0.0],
        heading_rad: 0.0,
        phi_rad: caster_model::deg_to_rad(&phi_deg),
    };
    let spec = ExportSpec {
        params: &robot,
        settings: &settings,
        placement: &placement,
        bumper_centre_in_body_m: bumper,
    };
    let description =
        RobotDescription::new(&spec, &made_from).map_err(|e| CliError::usage(e.to_string()))?;
    let text = args.format.format().write(&description);
    match &args.out {
        Some(path) => {
            write_file(path, &text)?;
            writeln!(out, "Wrote {}", path.display())?;
        }
        None => write!(out, "{text}")?,
    }
    Ok(())
}

type Inputs = (RobotParams, EngineSettings, [f64; 3], [f64; 2], String);

fn inputs(args: &ExportArgs) -> Result<Inputs, CliError> {
    if let Some(path) = &args.scene {
        let scene = Scene::from_file(path).map_err(CliError::from_scene)?;
        let rest = RestSpec::of(&scene);
        return Ok((
            rest.robot,
            scene.engine,
            rest.phi_deg,
            rest.bumper_offset_m,
            format!("scene {}", file_name(path)),
        ));
    }
    let (robot, made_from) = match &args.params {
        Some(path) => (
            RobotParams::from_toml_file(path).map_err(|e| CliError::usage(e.to_string()))?,
            format!("parameters {}", file_name(path)),
        ),
        None => (RobotParams::default(), "Table 1".to_owned()),
    };
    Ok((
        robot,
        EngineSettings::default(),
        [0.0; 3],
        [0.0; 2],
        made_from,
    ))
}

/// A file's name without its folders: the header stays the same wherever
/// the scene is checked out.
fn file_name(path: &std::path::Path) -> String {
    path.file_name().map_or_else(
        || path.display().to_string(),
        |n| n.to_string_lossy().into_owned(),
    )
}
