//! `caster-rapier`: the Rapier subjects of caster-validate (`caster-sim`'s
//! own source) compiled against a chosen release of `rapier3d-f64`, served
//! call for call over stdin and stdout (`caster_subject::remote`). Built by
//! `scripts/install-rapier.sh`, which writes this workspace's manifests
//! for the release; the harness runs it as the `rapier-release-multibody`
//! and `rapier-release-impulse-joints` subjects (`docs/engines.md`).
//!
//! Usage: `caster-rapier rapier-multibody` or
//! `caster-rapier rapier-impulse-joints`, then requests on stdin.

use std::io::{self, BufWriter};
use std::process::ExitCode;

use caster_sim::{RAPIER_VERSION, RapierImpulseJoints, RapierMultibody};
use caster_subject::remote::serve;

fn main() -> ExitCode {
    let subject = std::env::args().nth(1).unwrap_or_default();
    let input = io::stdin().lock();
    let output = BufWriter::new(io::stdout().lock());
    let served = match subject.as_str() {
        "rapier-multibody" => serve::<RapierMultibody>(RAPIER_VERSION, input, output),
        "rapier-impulse-joints" => serve::<RapierImpulseJoints>(RAPIER_VERSION, input, output),
        other => {
            eprintln!(
                "caster-rapier (rapier3d-f64 {RAPIER_VERSION}): no subject `{other}`: \
                 expected `rapier-multibody` or `rapier-impulse-joints`"
            );
            return ExitCode::from(2);
        }
    };
    match served {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("caster-rapier: {e}");
            ExitCode::FAILURE
        }
    }
}
