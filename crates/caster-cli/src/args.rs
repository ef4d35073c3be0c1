//! Parsing of comma-separated numeric flag values, and the options every
//! `model` subcommand shares.

use std::path::PathBuf;

use caster_model::{Formulation, RobotParams, WheelDynamics};
use clap::Args;

use crate::CliError;

/// Parse `N` comma-separated finite numbers, e.g. `-1,0,0.5`.
pub fn parse_numbers<const N: usize>(text: &str) -> Result<[f64; N], String> {
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    if parts.len() != N {
        return Err(format!(
            "expected {N} comma-separated numbers (e.g. {}), got {} in `{text}`",
            ["1", "0", "0"][..N.min(3)].join(","),
            parts.len()
        ));
    }
    let mut out = [0.0; N];
    for (slot, part) in out.iter_mut().zip(&parts) {
        let v: f64 = part
            .parse()
            .map_err(|_| format!("`{part}` is not a number (in `{text}`)"))?;
        if !v.is_finite() {
            return Err(format!("`{part}` is not a finite number (in `{text}`)"));
        }
        *slot = v;
    }
    Ok(out)
}

/// Three numbers.
pub fn triple(text: &str) -> Result<[f64; 3], String> {
    parse_numbers::<3>(text)
}

/// Two numbers.
pub fn pair(text: &str) -> Result<[f64; 2], String> {
    parse_numbers::<2>(text)
}

/// A formulation name.
pub fn formulation(
    text: &str,
) -> Result<Formulation, caster_model::formulation::UnknownFormulation> {
    text.parse()
}

/// Options shared by the `model` subcommands.
#[derive(Debug, Args)]
pub struct Common {
    /// Steering angles (φ1, φ2, φ3) in degrees, e.g. `--phi-deg 60,135,315`.
    #[arg(long = "phi-deg", value_name = "A,B,C", value_parser = triple, allow_hyphen_values = true)]
    pub phi_deg: [f64; 3],
    /// Robot parameters (TOML; keys left out keep Table 1's values).
    #[arg(long, value_name = "FILE")]
    pub params: Option<PathBuf>,
    /// Which derivation: `paper` (errata applied), `paper-as-printed`, or `lagrangian` (independent).
    #[arg(long, default_value = "paper", value_parser = formulation)]
    pub formulation: Formulation,
    /// Print JSON instead of a table.
    #[arg(long)]
    pub json: bool,
}

impl Common {
    /// The robot parameters: Table 1, or the file given.
    pub fn robot(&self) -> Result<RobotParams, CliError> {
        match &self.params {
            None => Ok(RobotParams::default()),
            Some(path) => {
                RobotParams::from_toml_file(path).map_err(|e| CliError::usage(e.to_string()))
            }
        }
    }

    /// The steering angles in radians.
    pub fn phi_rad(&self) -> [f64; 3] {
        caster_model::deg_to_rad(&self.phi_deg)
    }
}

/// `--no-wheels` as the model's enum.
pub fn wheels(no_wheels: bool) -> WheelDynamics {
    if no_wheels {
        WheelDynamics::Ignored
    } else {
        WheelDynamics::Included
    }
}

/// `--threads N`: a whole number of worker threads, at least 1.
///
/// # Errors
/// The message clap prints.
pub fn thread_count(text: &str) -> Result<usize, String> {
    match text.trim().parse::<usize>() {
        Ok(0) => Err("expected at least 1 worker thread, got 0".to_owned()),
        Ok(n) => Ok(n),
        Err(_) => Err(format!(
            "expected a whole number of worker threads, got `{text}`"
        )),
    }
}

/// The worker threads in force: `--threads`, or every core.
#[must_use]
pub fn threads_or_all(threads: Option<usize>) -> usize {
    threads.unwrap_or_else(|| std::thread::available_parallelism().map_or(1, usize::from))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_negative_and_spaced_numbers() {
        assert_eq!(triple("-1, 0,2.5e-1").unwrap(), [-1.0, 0.0, 0.25]);
        assert_eq!(pair("0,-1").unwrap(), [0.0, -1.0]);
    }

    #[test]
    fn rejects_wrong_counts_and_non_numbers() {
        assert!(triple("1,2").unwrap_err().contains("expected 3"));
        assert!(triple("1,x,2").unwrap_err().contains("`x` is not a number"));
        assert!(triple("1,inf,2").unwrap_err().contains("finite"));
        assert!(pair("1,2,3").unwrap_err().contains("expected 2"));
    }
}
