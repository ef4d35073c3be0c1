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
version=3.2.7
# PyBullet's wheel is built against NumPy 2 and imports it: pinned too.
numpy_version=2.2.6
repo="$(cd "$(dirname "$0")/.." && pwd)"
home="${PYBULLET_HOME:-$repo/target/pybullet-$version}"
env_only=0
if [[ "${1:-}" == "--env" ]]; then env_only=1; fi

say() { if [[ $env_only == 0 ]]; then echo "$@"; else echo "$@" >&2; fi; }

python="$home/bin/python"
installed() {
  [[ -x "$python" ]] && "$python" - "$version" <<'PY' 2>/dev/null
import sys
from importlib.metadata import version
import pybullet  # noqa: F401  (the import itself is the check)
sys.exit(0 if version("pybullet") == sys.argv[1] else 1)
PY
}

if installed; then
  say "PyBullet $version already installed: $python"
else
  say "installing the PyPI wheel pybullet==$version into $home"
  python3 -m venv "$home" >&2
  "$python" -m pip install --quiet --disable-pip-version-check --only-binary=:all: \
    "pybullet==$version" "numpy==$numpy_version" >&2
  installed || { echo "install-pybullet.sh: $python does not import pybullet $version" >&2; exit 1; }
  say "PyBullet $version installed: $python"
fi

if [[ $env_only == 1 ]]; then
  echo "export CASTER_BULLET_PYTHON=$python"
else
  echo "To run the bullet subject: export CASTER_BULLET_PYTHON=$python"
fi
