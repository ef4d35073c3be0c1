#!/usr/bin/env bash
# Build the Rapier subjects at one release of `rapier3d-f64`: the adapter
# `caster-rapier` (adapters/rapier/src/main.rs) serves `caster-sim`'s own
# source compiled against that release, call for call
# (caster_subject::remote), as the `rapier-release-multibody` and
# `rapier-release-impulse-joints` subjects:
#
#   $CASTER_RAPIER_HOME (default: <repo>/target/rapier-0.36.1)/target/release/caster-rapier
#
# The script writes a workspace of its own under that directory (three
# manifests: the binary, `caster-subject` and `caster-sim` pointed at the
# repository's source, the release pinned exactly) so that several
# releases build side by side and the repository's workspace never
# compiles them. Its Cargo.lock starts from the repository's, so every
# crate the release does not change stays at the repository's version; a
# release's own API differences are `crates/caster-sim/src/robot/compat.rs`
# (cfg by release range, set by adapters/rapier/build-engine.rs from the
# resolved lock). A cold build takes about three minutes on two cores.
#
# The harness finds the binary through $CASTER_RAPIER_ADAPTER, else at the
# default path above; without either the subjects are reported as not
# available and every other subject runs as before.
#
# RAPIER_VERSION=X.Y.Z picks the release (default 0.36.1, the one the
# repository links). With `--env` the script prints only the export line,
# for `eval "$(scripts/install-rapier.sh --env)"`. Idempotent: cargo
# rebuilds nothing that is current.
#
# A branch instead of a release (an engine's own CI, docs/regression-gate.md):
# RAPIER_PATH=<rapier checkout>/crates/rapier3d-f64 builds against that
# crate as a path dependency, in target/rapier-branch unless
# CASTER_RAPIER_HOME says otherwise; its version is read from its manifest,
# and PARRY_VERSION (and NALGEBRA_VERSION) name its parry3d-f64 (nalgebra)
# where it is not a release below.
set -euo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
if [[ -n "${RAPIER_PATH:-}" ]]; then
  if [[ ! -f "$RAPIER_PATH/Cargo.toml" ]]; then
    echo "install-rapier: RAPIER_PATH=$RAPIER_PATH: expected the rapier3d-f64 crate's folder (with its Cargo.toml)" >&2
    exit 2
  fi
  RAPIER_PATH="$(cd "$RAPIER_PATH" && pwd)"
  version=$(sed -n 's/^version = "\(.*\)"/\1/p' "$RAPIER_PATH/Cargo.toml" | head -1)
  rapier_dep="{ path = \"$RAPIER_PATH\", features = [\"enhanced-determinism\"] }"
  home="${CASTER_RAPIER_HOME:-$repo/target/rapier-branch}"
else
  version=${RAPIER_VERSION:-0.36.1}
  rapier_dep="{ version = \"=$version\", features = [\"enhanced-determinism\"] }"
  home="${CASTER_RAPIER_HOME:-$repo/target/rapier-$version}"
fi
# parry3d-f64 and nalgebra as the release requires them (its published
# manifest): caster-subject speaks parry's Pose and caster-sim multiplies
# Rapier's nalgebra matrices, so both take the release's own.
nalgebra=${NALGEBRA_VERSION:-0.35}
if [[ -n "${PARRY_VERSION:-}" ]]; then
  parry=$PARRY_VERSION
else case "$version" in
  0.33.0) parry=0.28 ;;
  0.34.*) parry=0.29 ;;
  0.35.0-glamx*) parry=0.30.2-glamx0.2-b ; nalgebra=0.34 ;;
  0.35.*) parry=0.30 ;;
  0.36.*) parry=0.31.1 ;;
  0.32.*|0.33.0-alpha*)
    echo "install-rapier: RAPIER_VERSION=$version: it has no PhysicsWorld and keeps a multibody joint's coordinates private, both of which the Rapier subjects use (measured on 0.32.0); expected a release from 0.33.0 to 0.36.1 (docs/regression-gate.md)" >&2
    exit 2 ;;
  *)
    echo "install-rapier: RAPIER_VERSION=$version: expected a release from 0.33.0 to 0.36.1 (caster-sim's source speaks Rapier's glam API, 0.32 on; or PARRY_VERSION for a branch; docs/regression-gate.md)" >&2
    exit 2 ;;
esac
fi
mkdir -p "$home/boundary" "$home/engine"
cat > "$home/Cargo.toml" <<TOML
# Written by scripts/install-rapier.sh for rapier3d-f64 $version${RAPIER_PATH:+ at $RAPIER_PATH}.
[package]
name = "caster-rapier"
version = "0.1.0"
edition = "2024"
publish = false
[workspace]
members = ["boundary", "engine"]
[[bin]]
name = "caster-rapier"
path = "$repo/adapters/rapier/src/main.rs"
[dependencies]
caster-sim = { path = "engine" }
caster-subject = { path = "boundary" }
[profile.release]
debug = false
TOML
cat > "$home/boundary/Cargo.toml" <<TOML
[package]
name = "caster-subject"
version = "0.1.0"
edition = "2024"
publish = false
[lib]
path = "$repo/crates/caster-subject/src/lib.rs"
[dependencies]
caster-model = { path = "$repo/crates/caster-model" }
parry3d-f64 = { version = "=$parry", default-features = false, features = ["required-features", "std", "alloc", "enhanced-determinism"] }
nalgebra = { version = "$nalgebra", default-features = false, features = ["std", "macros"] }
serde = { version = "1", features = ["derive"] }
serde_json = { version = "1", features = ["float_roundtrip"] }
thiserror = "2"
TOML
cat > "$home/engine/Cargo.toml" <<TOML
[package]
name = "caster-sim"
version = "0.1.0"
edition = "2024"
publish = false
build = "$repo/adapters/rapier/build-engine.rs"
[lib]
path = "$repo/crates/caster-sim/src/lib.rs"
[dependencies]
caster-model = { path = "$repo/crates/caster-model" }
caster-subject = { path = "../boundary" }
rapier3d-f64 = $rapier_dep
nalgebra = { version = "$nalgebra", default-features = false, features = ["std", "macros"] }
serde = { version = "1", features = ["derive"] }
thiserror = "2"
TOML
[[ -f "$home/Cargo.lock" ]] || cp "$repo/Cargo.lock" "$home/Cargo.lock"
binary="$home/target/release/caster-rapier"
if [[ "${1:-}" == "--env" ]]; then
  cargo build --quiet --release --manifest-path "$home/Cargo.toml" >&2
  echo "export CASTER_RAPIER_ADAPTER=$binary"
else
  echo "building caster-rapier (rapier3d-f64 $version) into $home"
  cargo build --release --manifest-path "$home/Cargo.toml"
  echo "To run the rapier-release subjects: export CASTER_RAPIER_ADAPTER=$binary"
fi
