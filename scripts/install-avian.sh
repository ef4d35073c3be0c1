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
target="${CASTER_AVIAN_TARGET:-$repo/target/avian}"
binary="$target/release/caster-avian"
if [[ "${1:-}" == "--env" ]]; then
  cargo build --quiet --release --locked --manifest-path "$repo/adapters/avian/Cargo.toml" \
    --target-dir "$target" >&2
  echo "export CASTER_AVIAN_ADAPTER=$binary"
else
  echo "building caster-avian (avian3d 0.7.0) into $target"
  cargo build --release --locked --manifest-path "$repo/adapters/avian/Cargo.toml" --target-dir "$target"
  echo "To run the avian subject: export CASTER_AVIAN_ADAPTER=$binary"
fi
