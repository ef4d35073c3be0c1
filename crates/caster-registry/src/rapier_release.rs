//! The Rapier subjects at any release of `rapier3d-f64`: `caster-sim`'s
//! own source built against that release by `scripts/install-rapier.sh`
//! (the adapter `adapters/rapier`, a workspace of its own under
//! `target/rapier-<version>`) and driven call for call from here
//! ([`caster_process::remote`]). They exist to run other releases than the
//! one this build links (`caster history`, `docs/regression-gate.md`); at
//! that release each is its in-process subject bit for bit
//! (`tests/tests/rapier_release.rs`), so they run only when named and the
//! engines table keeps its Rapier columns.

use std::path::PathBuf;

use caster_process::remote::{RemoteKind, RemoteSubject};
use caster_sim::{RapierImpulseJoints, RapierMultibody};
use caster_subject::{EngineBounce, Subject};

/// The multibody at another release.
pub const RAPIER_RELEASE_MULTIBODY_NAME: &str = "rapier-release-multibody";
/// The impulse joints at another release.
pub const RAPIER_RELEASE_IMPULSE_NAME: &str = "rapier-release-impulse-joints";
/// The variable that names the adapter's binary.
pub const ADAPTER_VAR: &str = "CASTER_RAPIER_ADAPTER";
/// Where `scripts/install-rapier.sh` puts the linked release's adapter.
const DEFAULT_ADAPTER: &str = "target/rapier-0.36.1/target/release/caster-rapier";

/// `$CASTER_RAPIER_ADAPTER`, else the linked release's build in the
/// repository.
fn adapter() -> Result<PathBuf, String> {
    let repo = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..");
    let path =
        std::env::var_os(ADAPTER_VAR).map_or_else(|| repo.join(DEFAULT_ADAPTER), PathBuf::from);
    if path.is_file() {
        Ok(path)
    } else {
        Err(format!(
            "no Rapier release adapter at {} (${ADAPTER_VAR}): build one with `RAPIER_VERSION=X.Y.Z scripts/install-rapier.sh`",
            path.display()
        ))
    }
}

/// Why a release subject is measured: only the linked release is judged.
const MEASURED_BECAUSE: &str = "measured, not judged: a Rapier subject built against another rapier3d-f64 release (adapters/rapier); the judged subject is the release this build links";

/// The multibody (`rapier-multibody`) at the adapter's release.
#[derive(Debug, Clone, Copy)]
pub struct ReleaseMultibody;

impl RemoteKind for ReleaseMultibody {
    const NAME: &'static str = RAPIER_RELEASE_MULTIBODY_NAME;
    const SERVES: &'static str = RapierMultibody::NAME;
    const MEASURED_BECAUSE: &'static str = MEASURED_BECAUSE;
    const ENGINE_BOUNCE: EngineBounce = RapierMultibody::ENGINE_BOUNCE;
    const ENGINE_BOUNCE_BY: &'static str = RapierMultibody::ENGINE_BOUNCE_BY;
    const HEADLINE_KEYS: &'static [&'static str] = caster_sim::HEADLINE_KEYS;
    fn program() -> Result<PathBuf, String> {
        adapter()
    }
}

/// The impulse joints (`rapier-impulse-joints`) at the adapter's release.
#[derive(Debug, Clone, Copy)]
pub struct ReleaseImpulseJoints;

impl RemoteKind for ReleaseImpulseJoints {
    const NAME: &'static str = RAPIER_RELEASE_IMPULSE_NAME;
    const SERVES: &'static str = RapierImpulseJoints::NAME;
    /// The in-process subject's reason, which no release has changed.
    const MEASURED_BECAUSE: &'static str = RapierImpulseJoints::MEASURED_BECAUSE;
    const ENGINE_BOUNCE: EngineBounce = RapierImpulseJoints::ENGINE_BOUNCE;
    const ENGINE_BOUNCE_BY: &'static str = RapierImpulseJoints::ENGINE_BOUNCE_BY;
    const HEADLINE_KEYS: &'static [&'static str] = caster_sim::HEADLINE_KEYS;
    fn program() -> Result<PathBuf, String> {
        adapter()
    }
}

/// The multibody at another release, as a subject.
pub type RapierReleaseMultibody = RemoteSubject<ReleaseMultibody>;
/// The impulse joints at another release, as a subject.
pub type RapierReleaseImpulseJoints = RemoteSubject<ReleaseImpulseJoints>;

/// Whose settings files a release subject runs: its in-process subject's.
#[must_use]
pub fn profiles_of(subject: &str) -> Option<&'static str> {
    match subject {
        RAPIER_RELEASE_MULTIBODY_NAME => Some(RapierMultibody::NAME),
        RAPIER_RELEASE_IMPULSE_NAME => Some(RapierImpulseJoints::NAME),
        _ => None,
    }
}
