#!/usr/bin/env bash
# Install MuJoCo Warp 4.2.0 (the PyPI wheel `mujoco-warp`, with the MuJoCo C
# release it is built with, `mujoco-core` 4.2.0, and NVIDIA Warp 1.20.1),
# the engine of the `mujoco-warp` subject, at exactly those versions, from
# their PyPI wheels, into a virtual environment of its own:
#
#   $MUJOCO_WARP_HOME (default: <repo>/target/mujoco-warp-4.2.0)/bin/python
#
# The `mujoco-warp` subject runs `adapters/mujoco/caster_mujoco_warp.py` with
# that interpreter (the MuJoCo C adapter's robot and settings, MuJoCo Warp's
# steps on Warp's CPU device); the same interpreter runs the C adapter
# `caster_mujoco.py` on MuJoCo C 4.2.0, so the two differ only in who steps
# (docs/engines.md, "MuJoCo Warp"). The harness finds the interpreter
# through $CASTER_MUJOCO_WARP_PYTHON, else at the default path above.
#
# Warp compiles MuJoCo Warp's kernels for the CPU the first time they run
# and keeps them in $MUJOCO_WARP_HOME/warp-cache (the adapter's default):
# the script steps the exported robot's shapes once so that no subject's
# first build waits for it.
#
# With `--env` the script prints only the export line. Idempotent. Only
# wheels are accepted.
set -euo pipefail
version=${MUJOCO_WARP_VERSION:-4.2.0}
warp_version=1.20.1
numpy_version=2.4.6
repo="$(cd "$(dirname "$0")/.." && pwd)"
home="${MUJOCO_WARP_HOME:-$repo/target/mujoco-warp-$version}"
python="$home/bin/python"
env_only=0
if [[ "${1:-}" == "--env" ]]; then env_only=1; fi
say() { if [[ $env_only == 0 ]]; then echo "$@"; else echo "$@" >&2; fi; }
installed() {
  [[ -x "$python" ]] && "$python" - "$version" "$warp_version" <<'PY' 2>/dev/null
import sys
from importlib.metadata import version
import mujoco_warp  # noqa: F401  (the import itself is the check)
ok = (version("mujoco-warp"), version("mujoco-core"), version("warp-lang")) == (sys.argv[1], sys.argv[1], sys.argv[2])
sys.exit(0 if ok else 1)
PY
}
if installed; then
  say "mujoco-warp $version (mujoco-core $version, warp-lang $warp_version) already installed: $python"
else
  say "installing the PyPI wheels mujoco-warp==$version mujoco-core==$version warp-lang==$warp_version into $home"
  python3 -m venv "$home" >&2
  "$python" -m pip install --quiet --disable-pip-version-check --only-binary=:all: \
    "mujoco-warp==$version" "mujoco-core==$version" "warp-lang==$warp_version" "numpy==$numpy_version" >&2
  installed || { echo "$0: $python does not import mujoco_warp $version" >&2; exit 1; }
  say "mujoco-warp $version installed: $python"
fi
stamp="$home/warp-cache/.warmed-by-$(cat "$repo"/adapters/mujoco/caster_mujoco{,_warp,_warm}.py | sha256sum | cut -c1-16)"
if [[ ! -e "$stamp" ]]; then
  say "compiling MuJoCo Warp's kernels for the CPU (once)"
  "$python" "$repo/adapters/mujoco/caster_mujoco_warm.py" >&2
  mkdir -p "$home/warp-cache" && touch "$stamp"
fi
if [[ $env_only == 1 ]]; then
  echo "export CASTER_MUJOCO_WARP_PYTHON=$python"
else
  echo "To run the mujoco-warp subject: export CASTER_MUJOCO_WARP_PYTHON=$python"
fi
