#!/usr/bin/env bash
# Build the `avian` subject's adapter: avian3d 0.7.0 (f64, headless) behind
# the subject protocol, a binary of its own, `caster-avian`, from the crate
# `adapters/avian` (a workspace of its own, with its own Cargo.lock, so the
# repository's workspace never compiles Bevy):
#
#   $CASTER_AVIAN_TARGET (default: <repo>/target/avian)/release/caster-avian
#
# From crates.io only, at the versions its Cargo.lock pins (`--locked`). A
# cold build takes about five minutes on two cores (measured: 4 min 47 s).
# The harness finds the binary through $CASTER_AVIAN_ADAPTER, else at the
# default path above; without either the subject is reported as not
# available and every other subject runs as before.
#
# With `--env` the script prints only the export line, for
# `eval "$(scripts/install-avian.sh --env)"`. Idempotent: cargo rebuilds
# nothing that is current.
set -euo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
# Another release: AVIAN_VERSION=X.Y.Z builds the same adapter source
# against that avian3d (and the Bevy it requires) in a workspace of its
# own the script writes, target/avian-X.Y.Z, its lock seeded from the
# adapter's; the pinned release itself is built there from the adapter's
# own manifest (docs/regression-gate.md). Measured: 0.5.0 and 0.6.1
# (Bevy 0.18) build and run unchanged; 0.8.0 needs Bevy 0.20, which needs rustc
# 1.97.1, newer than this machine's 1.95.
version=${AVIAN_VERSION:-0.7.0}
manifest="$repo/adapters/avian/Cargo.toml"
locked=--locked
if [[ -n "${AVIAN_VERSION:-}" ]]; then
  home="${CASTER_AVIAN_HOME:-$repo/target/avian-$version}"
  target="$home/target"
  case "$version" in
    0.7.0)
      # The pinned release's folder is the default build's, linked.
      mkdir -p "$home"
      default="${CASTER_AVIAN_TARGET:-$repo/target/avian}"
      mkdir -p "$default"
      [[ -e "$target" ]] || ln -s "$default" "$target" ;;
    0.5.*|0.6.*) bevy=0.18 ;;
    0.7.*) bevy=0.19 ;;
    *)
      echo "install-avian: AVIAN_VERSION=$version: expected a release from 0.5.0 to 0.7.x (0.8 needs Bevy 0.20 and rustc 1.97.1; docs/regression-gate.md)" >&2
      exit 2 ;;
  esac
  if [[ "$version" != 0.7.0 ]]; then
    mkdir -p "$home"
    sed -e "s|^path = \"src/main.rs\"|path = \"$repo/adapters/avian/src/main.rs\"|" \
        -e "s|^build = \"build.rs\"|build = \"$repo/adapters/avian/build.rs\"|" \
        -e "s|avian3d = { version = \"=0.7.0\"|avian3d = { version = \"=$version\"|" \
        -e "s|bevy = { version = \"0.19.0\"|bevy = { version = \"$bevy\"|" \
        "$manifest" > "$home/Cargo.toml"
    [[ -f "$home/Cargo.lock" ]] || cp "$repo/adapters/avian/Cargo.lock" "$home/Cargo.lock"
    manifest="$home/Cargo.toml"
    locked=
  fi
else
  target="${CASTER_AVIAN_TARGET:-$repo/target/avian}"
fi
binary="$target/release/caster-avian"
if [[ "${1:-}" == "--env" ]]; then
  cargo build --quiet --release $locked --manifest-path "$manifest" --target-dir "$target" >&2
  echo "export CASTER_AVIAN_ADAPTER=$binary"
else
  echo "building caster-avian (avian3d $version) into $target"
  cargo build --release $locked --manifest-path "$manifest" --target-dir "$target"
  echo "To run the avian subject: export CASTER_AVIAN_ADAPTER=$binary"
fi
