//! What every `caster model` query prints: its header line, and the
//! answer as a table or as JSON.

use std::io::Write;

use crate::CliError;
use crate::args::Common;

/// Write `value` as pretty JSON, or `table` as it is.
pub(crate) fn emit(
    out: &mut dyn Write,
    json: bool,
    value: &serde_json::Value,
    table: &str,
) -> Result<(), CliError> {
    if json {
        writeln!(
            out,
            "{}",
            serde_json::to_string_pretty(value).map_err(|e| CliError::failed(e.to_string()))?
        )?;
    } else {
        write!(out, "{table}")?;
    }
    Ok(())
}

/// The header line of a query at `common`'s configuration.
pub(crate) fn header(common: &Common, what: &str) -> String {
    let [a, b, c] = common.phi_deg;
    format!(
        "{what} at φ = ({a}°, {b}°, {c}°), formulation {}\n",
        common.formulation
    )
}
