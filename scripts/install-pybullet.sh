#!/usr/bin/env bash
# Install PyBullet 3.2.7, the engine of the `bullet` subject, at exactly that
# version, from its PyPI wheel, into a virtual environment of its own:
#
#   $PYBULLET_HOME (default: <repo>/target/pybullet-3.2.7)/bin/python
#
# The `bullet` subject runs the adapter `adapters/bullet/caster_bullet.py`
# with that interpreter, as a child process speaking the subject protocol
# (docs/subject-protocol.md). The harness finds the interpreter through
# $CASTER_BULLET_PYTHON, else at the default path above; without either the
# subject is reported as not available and every other subject runs as before.
#
# With `--env` the script prints only the export line, for
# `eval "$(scripts/install-pybullet.sh --env)"`. Idempotent: an environment
# that already imports PyBullet 3.2.7 is kept. Only the wheel is accepted
# (no source build: it takes 20 minutes and a C++ toolchain).
set -euo pipefail
# Another release: PYBULLET_VERSION=X.Y.Z (its own environment, target/…-X.Y.Z, beside
# this one; docs/regression-gate.md).
version=${PYBULLET_VERSION:-3.2.7}
# PyBullet's wheel is built against NumPy 2 and imports it: pinned too.
# Earlier wheels were built against NumPy 1 (measured: 3.2.6 fails to
# import under NumPy 2), and take its last release.
case "$version" in
  3.2.7) numpy_version=2.2.6 ;;
  *) numpy_version=1.26.4 ;;
esac
# 3.2.6 and 3.2.7 are the only releases with a wheel for Python 3.11: the
# earlier ones are compiled from PyPI's source distribution with the
# system's C++ compiler (g++; 10 minutes for 3.2.5 on two cores, measured).
case "$version" in
  3.2.6|3.2.7) ;;
  *) export BUILD_FROM_SOURCE=1 ;;
esac
repo="$(cd "$(dirname "$0")/.." && pwd)"
source "$repo/scripts/lib-python-engine.sh"
install_python_engine pybullet pybullet "$version" "$numpy_version" \
  "${PYBULLET_HOME:-$repo/target/pybullet-$version}" CASTER_BULLET_PYTHON bullet "${1:-}"
