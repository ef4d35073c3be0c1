//! The child-process subjects whose adapter is a Python script, run by the
//! interpreter of a virtual environment its install script fills at a
//! pinned version (`scripts/install-*.sh`).

use std::path::PathBuf;

use caster_process::AdapterCommand;

/// Where a Python adapter and its interpreter are.
pub(crate) struct PythonAdapter {
    /// The variable that names the interpreter (`CASTER_BULLET_PYTHON`).
    pub python_var: &'static str,
    /// The variable that names the script (`CASTER_BULLET_ADAPTER`).
    pub adapter_var: &'static str,
    /// The interpreter's default path in the repository
    /// (`target/pybullet-3.2.7/bin/python`).
    pub default_python: &'static str,
    /// The script's path in the repository (`adapters/bullet/caster_bullet.py`).
    pub script: &'static str,
    /// The engine and version it needs (`PyBullet 3.2.7`).
    pub engine: &'static str,
    /// The script that installs it (`scripts/install-pybullet.sh`).
    pub install: &'static str,
}

impl PythonAdapter {
    /// `$python_var` (else the default interpreter) running `$adapter_var`
    /// (else the repository's script), unbuffered.
    pub(crate) fn command(&self) -> Result<AdapterCommand, String> {
        let repo = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
        let python = std::env::var_os(self.python_var)
            .map_or_else(|| repo.join(self.default_python), PathBuf::from);
        let script = std::env::var_os(self.adapter_var)
            .map_or_else(|| repo.join(self.script), PathBuf::from);
        if !python.exists() {
            return Err(format!(
                "no Python with {} at {} (run {}, or set {})",
                self.engine,
                python.display(),
                self.install,
                self.python_var
            ));
        }
        if !script.exists() {
            return Err(format!(
                "no adapter at {} (set {})",
                script.display(),
                self.adapter_var
            ));
        }
        let script = script.to_string_lossy().into_owned();
        Ok(AdapterCommand::new(python, &["-u", &script]))
    }
}
