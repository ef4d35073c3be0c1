//! Avian, a child-process subject: avian3d 0.7.0 (f64, headless), the
//! robot as seven rigid bodies and Avian's XPBD revolute joints (Avian has
//! no reduced coordinates), built as a binary of its own,
//! `adapters/avian` (`scripts/install-avian.sh`), which speaks the subject
//! protocol (`docs/subject-protocol.md`). A binary, not a crate of this
//! workspace, so that the workspace never compiles Bevy.

use std::path::PathBuf;

use caster_process::{Adapter, AdapterCommand, ProcessSubject};

/// The name of the Avian subject.
pub const AVIAN_NAME: &str = "avian";
/// The avian3d version the adapter is built and measured at.
pub const AVIAN_VERSION: &str = "0.7.0";

/// Avian (avian3d 0.7.0), through the `caster-avian` binary.
#[derive(Debug, Clone, Copy)]
pub struct AvianAdapter;

/// The Avian subject.
pub type Avian = ProcessSubject<AvianAdapter>;

impl Adapter for AvianAdapter {
    const NAME: &'static str = AVIAN_NAME;
    const ENGINE_BOUNCE_BY: &'static str = "the engine (Avian's restitution: the wall's coefficient times the bumper's, applied after the substeps, its threshold set to 0 m/s)";
    const MEASURED_BECAUSE: &'static str = "measured, not judged: Avian runs as a child process (avian3d 0.7.0); it has no reduced coordinates, so the robot is seven bodies and XPBD joints, which do not hold Table 1's 0.05 kg steering links still at rest at any of its settings tried, and its gaps and their causes are in docs/engines.md";

    /// `$CASTER_AVIAN_ADAPTER` (else `target/avian/release/caster-avian`,
    /// where `scripts/install-avian.sh` builds it).
    fn command() -> Result<AdapterCommand, String> {
        let repo = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
        let binary = std::env::var_os("CASTER_AVIAN_ADAPTER").map_or_else(
            || repo.join("target/avian/release/caster-avian"),
            PathBuf::from,
        );
        if !binary.exists() {
            return Err(format!(
                "no caster-avian (avian3d {AVIAN_VERSION}) at {} (run scripts/install-avian.sh, or set CASTER_AVIAN_ADAPTER)",
                binary.display()
            ));
        }
        Ok(AdapterCommand::new(binary, &[]))
    }
}
