//! `caster-avian`: the `avian` subject of caster-validate, avian3d 0.7.0
//! (f64, headless: Bevy's minimal plugins, no renderer) behind the subject
//! protocol of docs/subject-protocol.md (version 4), on stdin and stdout.
//!
//! Built in a workspace of its own (`scripts/install-avian.sh`), so that
//! the repository's workspace never compiles Bevy. What it sets and what
//! Avian gives are in docs/engines.md ("The Avian subject").

mod drive;
mod impulses;
mod options;
mod protocol;
mod urdf;
mod world;

fn main() {
    let stdin = std::io::stdin();
    let stdout = std::io::stdout();
    if let Err(e) = protocol::serve(stdin.lock(), stdout.lock()) {
        eprintln!("caster-avian: {e}");
        std::process::exit(1);
    }
}
