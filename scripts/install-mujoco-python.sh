#!/usr/bin/env bash
# Install MuJoCo's Python bindings (the PyPI wheel `mujoco`, which ships the
# C library it binds) at exactly one release, the engine of the
# `mujoco-python` subject, into a virtual environment of its own:
#
#   $MUJOCO_PYTHON_HOME (default: <repo>/target/mujoco-python-3.17.0)/bin/python
#
# The `mujoco-python` subject runs the adapter `adapters/mujoco/caster_mujoco.py`
# with that interpreter, as a child process speaking the subject protocol
# (docs/subject-protocol.md): the same MJCF and the same steps as the
# in-process `mujoco` subject, on whichever MuJoCo release the environment
# holds. The harness finds the interpreter through $CASTER_MUJOCO_PYTHON,
# else at the default path above; without either the subject is reported as
# not available and every other subject runs as before.
#
# With `--env` the script prints only the export line, for
# `eval "$(scripts/install-mujoco-python.sh --env)"`. Idempotent: an
# environment that already imports mujoco at the version is kept. Only
# wheels are accepted.
set -euo pipefail
# Another release: MUJOCO_PYTHON_VERSION=X.Y.Z (its own environment,
# target/…-X.Y.Z, beside this one; docs/regression-gate.md). The default is
# the release the in-process `mujoco` subject links (crates/caster-mujoco).
version=${MUJOCO_PYTHON_VERSION:-3.17.0}
# NumPy pinned to the other Python subjects' version, but for the releases
# built against NumPy 1 (before 3.2), which take its last release: under
# NumPy 2, MuJoCo 2.3.7 and 3.0.1 import and step but read the contact
# struct's arrays wrong (`frame` all zeros, `pos` strided), measured; the
# adapter refuses such a pairing by name. 3.1.6 reads them right under
# either; 3.1 is given NumPy 1 like the releases before it.
case "$version" in
  2.*|3.0.*|3.1.*) numpy_version=1.26.4 ;;
  *) numpy_version=2.2.6 ;;
esac
repo="$(cd "$(dirname "$0")/.." && pwd)"
source "$repo/scripts/lib-python-engine.sh"
install_python_engine mujoco mujoco "$version" "$numpy_version" \
  "${MUJOCO_PYTHON_HOME:-$repo/target/mujoco-python-$version}" CASTER_MUJOCO_PYTHON mujoco-python "${1:-}"
