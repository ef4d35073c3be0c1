#!/usr/bin/env bash
# Install Newton 1.9.0 (and NVIDIA Warp 1.20.1, on which it runs), the
# engine of the `newton-*` subjects, at exactly those versions, from their
# PyPI wheels, into a virtual environment of its own:
#
#   $NEWTON_HOME (default: <repo>/target/newton-1.9.0)/bin/python
#
# The subjects run the adapter `adapters/newton/caster_newton.py` with that
# interpreter (one subject per Newton solver, the solver its argument), as
# a child process speaking the subject protocol (docs/subject-protocol.md).
# The harness finds the interpreter through $CASTER_NEWTON_PYTHON, else at
# the default path above; without either the subjects are reported as not
# available and every other subject runs as before.
#
# Warp compiles its kernels for the CPU the first time each runs (about a
# minute for a solver on two cores) and keeps them in
# $NEWTON_HOME/warp-cache (the adapter's default; WARP_CACHE_PATH overrides
# it): the script runs every solver's adapter once on a short scene so that
# no subject's first build waits for it (the protocol gives a build 60 s).
#
# With `--env` the script prints only the export line, for
# `eval "$(scripts/install-newton.sh --env)"`. Idempotent: an environment
# that already imports newton 1.9.0 is kept. Only wheels are accepted.
set -euo pipefail
version=${NEWTON_VERSION:-1.9.0}
warp_version=1.20.1
# NumPy as pip resolved it for newton 1.9.0 (it needs NumPy 2), pinned.
numpy_version=2.4.6
repo="$(cd "$(dirname "$0")/.." && pwd)"
home="${NEWTON_HOME:-$repo/target/newton-$version}"
python="$home/bin/python"
env_only=0
if [[ "${1:-}" == "--env" ]]; then env_only=1; fi
say() { if [[ $env_only == 0 ]]; then echo "$@"; else echo "$@" >&2; fi; }
installed() {
  [[ -x "$python" ]] && "$python" - "$version" "$warp_version" <<'PY' 2>/dev/null
import sys
from importlib.metadata import version
import newton  # noqa: F401  (the import itself is the check)
sys.exit(0 if (version("newton"), version("warp-lang")) == (sys.argv[1], sys.argv[2]) else 1)
PY
}
if installed; then
  say "newton $version (warp-lang $warp_version) already installed: $python"
else
  say "installing the PyPI wheels newton==$version warp-lang==$warp_version into $home"
  python3 -m venv "$home" >&2
  "$python" -m pip install --quiet --disable-pip-version-check --only-binary=:all: \
    "newton==$version" "warp-lang==$warp_version" "numpy==$numpy_version" >&2
  installed || { echo "$0: $python does not import newton $version" >&2; exit 1; }
  say "newton $version installed: $python"
fi
# Warm Warp's kernel cache: every solver, both roots, a wall and a step.
stamp="$home/warp-cache/.warmed-by-$(cat "$repo"/adapters/newton/{caster_newton,warm_cache}.py | sha256sum | cut -c1-16)"
if [[ ! -e "$stamp" ]]; then
  say "compiling Newton's kernels for the CPU (once; about a minute per solver)"
  for solver in $("$python" "$repo/adapters/newton/warm_cache.py" --solvers 2>/dev/null); do
    "$python" "$repo/adapters/newton/warm_cache.py" "$solver" >&2
  done
  mkdir -p "$home/warp-cache" && touch "$stamp"
fi
if [[ $env_only == 1 ]]; then
  echo "export CASTER_NEWTON_PYTHON=$python"
else
  echo "To run the newton-* subjects: export CASTER_NEWTON_PYTHON=$python"
fi
