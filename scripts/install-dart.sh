#!/usr/bin/env bash
# Install DART 6.20.0 through dartpy, the engine of the `dart` subject, at
# exactly that version, from its PyPI wheel, into a virtual environment of
# its own:
#
#   $DARTPY_HOME (default: <repo>/target/dartpy-6.20.0)/bin/python
#
# The `dart` subject runs the adapter `adapters/dart/caster_dart.py` with that
# interpreter, as a child process speaking the subject protocol
# (docs/subject-protocol.md). The harness finds the interpreter through
# $CASTER_DART_PYTHON, else at the default path above; without either the
# subject is reported as not available and every other subject runs as before.
#
# With `--env` the script prints only the export line, for
# `eval "$(scripts/install-dart.sh --env)"`. Idempotent: an environment that
# already imports dartpy 6.20.0 is kept. Only the wheel is accepted.
set -euo pipefail
# Another release: DARTPY_VERSION=X.Y.Z (its own environment, target/…-X.Y.Z, beside
# this one; docs/regression-gate.md).
version=${DARTPY_VERSION:-6.20.0}
# dartpy needs NumPy >= 1.21.5: pinned, the bullet subject's version.
numpy_version=2.2.6
repo="$(cd "$(dirname "$0")/.." && pwd)"
source "$repo/scripts/lib-python-engine.sh"
install_python_engine dartpy dartpy "$version" "$numpy_version" \
  "${DARTPY_HOME:-$repo/target/dartpy-$version}" CASTER_DART_PYTHON dart "${1:-}"
