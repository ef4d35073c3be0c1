//! The 3D replays: the run's Rerun recordings (`<label>.rrd` beside its
//! `report.json`, as `caster validate --rrd` and `caster run --rrd` write
//! them) written as scripts the scene pages load (`replays/<label>.js`,
//! the recording as base64), and Rerun's web viewer copied into the site
//! (`viewer/rerun-viewer.js`, which `scripts/install-rerun-web-viewer.sh`
//! makes from the `rerun-notebook` wheel at the SDK's version).

use std::path::Path;

use base64::Engine as _;

use crate::ReportError;

/// The viewer's script, as the install script writes it.
pub const VIEWER_SCRIPT: &str = "rerun-viewer.js";
/// The file beside it that names the viewer's version.
pub const VIEWER_VERSION_FILE: &str = "VERSION";

/// Copy the web viewer from `dir` into the site, after checking that it is
/// the version the recordings are written for.
///
/// # Errors
/// The viewer is missing, of another version, or cannot be copied.
pub fn install_viewer(dir: &Path, version: &str, out: &Path) -> Result<(), ReportError> {
    let version_file = dir.join(VIEWER_VERSION_FILE);
    let found = std::fs::read_to_string(&version_file).map_err(|source| ReportError::Io {
        path: version_file.clone(),
        source,
    })?;
    if found.trim() != version {
        return Err(ReportError::ViewerVersion {
            path: version_file,
            found: found.trim().to_owned(),
            expected: version.to_owned(),
        });
    }
    let from = dir.join(VIEWER_SCRIPT);
    let to_dir = out.join("viewer");
    std::fs::create_dir_all(&to_dir).map_err(|source| ReportError::Io {
        path: to_dir.clone(),
        source,
    })?;
    std::fs::copy(&from, to_dir.join(VIEWER_SCRIPT))
        .map_err(|source| ReportError::Io { path: from, source })?;
    Ok(())
}

/// Write `replays/<label>.js` from `<from>/<label>.rrd` if the recording
/// exists; whether it did.
///
/// # Errors
/// The recording exists but cannot be read, or the script not written.
pub fn write_replay(from: &Path, label: &str, out: &Path) -> Result<bool, ReportError> {
    let rrd = from.join(format!("{label}.rrd"));
    if !rrd.is_file() {
        return Ok(false);
    }
    let bytes = std::fs::read(&rrd).map_err(|source| ReportError::Io {
        path: rrd.clone(),
        source,
    })?;
    let dir = out.join("replays");
    std::fs::create_dir_all(&dir).map_err(|source| ReportError::Io {
        path: dir.clone(),
        source,
    })?;
    let script = format!(
        "window.CASTER_RRD = window.CASTER_RRD || {{}};\nwindow.CASTER_RRD[{}] = \"{}\";\n",
        serde_json::Value::String(label.to_owned()),
        base64::engine::general_purpose::STANDARD.encode(bytes)
    );
    let path = dir.join(format!("{label}.js"));
    std::fs::write(&path, script).map_err(|source| ReportError::Io { path, source })?;
    Ok(true)
}
