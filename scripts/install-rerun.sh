#!/usr/bin/env bash
# Install the Rerun viewer the recordings are made for (`rerun` on PATH),
# from PyPI, at the SDK's exact version. Used by .ci/run for the live-viewer
# test (crates/caster-viewer/tests/live_viewer.rs); useful to any user who
# wants to open the recordings. Idempotent: does nothing if the right
# version is already there.
set -euo pipefail
version=0.36.3
if command -v rerun >/dev/null && rerun --version 2>/dev/null | grep -q "rerun-cli $version "; then
  echo "rerun $version already installed: $(command -v rerun)"
  exit 0
fi
python3 -m pip install --quiet --disable-pip-version-check "rerun-sdk==$version"
# pyenv (as on these machines) finds a new console script only after a rehash
if command -v pyenv >/dev/null; then pyenv rehash; fi
hash -r
rerun --version
