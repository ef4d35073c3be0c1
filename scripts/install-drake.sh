#!/usr/bin/env bash
# Install Drake 1.51.1 through pydrake, the engine of the `drake` subject, at
# exactly that version, from its PyPI wheel (`drake`, cp311, manylinux_2_34),
# into a virtual environment of its own:
#
#   $DRAKE_HOME (default: <repo>/target/drake-1.51.1)/bin/python
#
# The `drake` subject runs the adapter `adapters/drake/caster_drake.py` with
# that interpreter, as a child process speaking the subject protocol
# (docs/subject-protocol.md). The harness finds the interpreter through
# $CASTER_DRAKE_PYTHON, else at the default path above; without either the
# subject is reported as not available and every other subject runs as before.
#
# With `--env` the script prints only the export line, for
# `eval "$(scripts/install-drake.sh --env)"`. Idempotent: an environment that
# already imports pydrake from drake 1.51.1 is kept. Only wheels are accepted.
set -euo pipefail
# Another release: DRAKE_VERSION=X.Y.Z (its own environment, target/…-X.Y.Z, beside
# this one; docs/regression-gate.md).
version=${DRAKE_VERSION:-1.51.1}
# NumPy pinned to the other Python subjects' version (drake needs >= 1.21).
numpy_version=2.2.6
repo="$(cd "$(dirname "$0")/.." && pwd)"
source "$repo/scripts/lib-python-engine.sh"
install_python_engine drake pydrake "$version" "$numpy_version" \
  "${DRAKE_HOME:-$repo/target/drake-$version}" CASTER_DRAKE_PYTHON drake "${1:-}"
