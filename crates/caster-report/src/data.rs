//! The field page (`field.html#/scenes/17/sim/impulse_n_s`) every number
//! links to, and the data it reads: the report's scene runs as scripts of
//! [`RUNS_PER_FILE`] runs each (`data/runs-<k>.js`), since a page opened
//! from the file system may load scripts but not fetch JSON.

use std::path::Path;

use serde_json::Value;

use crate::ReportError;
use crate::html::Page;

/// Scene runs per data file.
pub const RUNS_PER_FILE: usize = 100;

/// Write `data/runs-<k>.js` for every chunk of `runs`.
///
/// # Errors
/// A file that cannot be written.
pub fn write_data(runs: &[Value], out: &Path) -> Result<usize, ReportError> {
    let dir = out.join("data");
    std::fs::create_dir_all(&dir).map_err(|source| ReportError::Io {
        path: dir.clone(),
        source,
    })?;
    let mut files = 0;
    for (k, chunk) in runs.chunks(RUNS_PER_FILE).enumerate() {
        let mut text = String::from("window.CASTER_RUNS = window.CASTER_RUNS || {};\n");
        for (i, run) in chunk.iter().enumerate() {
            text.push_str(&format!(
                "window.CASTER_RUNS[{}] = {};\n",
                k * RUNS_PER_FILE + i,
                serde_json::to_string(run).unwrap_or_else(|_| "null".to_owned())
            ));
        }
        let path = dir.join(format!("runs-{k}.js"));
        std::fs::write(&path, text).map_err(|source| ReportError::Io { path, source })?;
        files += 1;
    }
    Ok(files)
}

/// `field.html`.
#[must_use]
pub fn field_page() -> String {
    let mut page = Page::new("A field of report.json", 0);
    page.push(
        "<p id=\"where\" class=\"muted\"></p>\n<p>Value: <code id=\"value\">…</code></p>\n\
         <p>The scene run it belongs to, as <code>report.json</code> has it:</p>\n<pre id=\"field\"></pre>\n",
    );
    page.script("assets/field.js");
    page.finish()
}
