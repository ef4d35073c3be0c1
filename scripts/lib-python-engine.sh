# Sourced by scripts/install-pybullet.sh and scripts/install-dart.sh: an
# engine's PyPI wheel, at exactly its version, in a virtual environment of
# its own under target/, and the export line that points the harness at
# its interpreter.
#
#   install_python_engine DIST MODULE VERSION NUMPY_VERSION HOME ENV_VAR SUBJECT [--env]
#
# DIST is the PyPI name, MODULE what is imported to check it, HOME the
# environment's folder, ENV_VAR the variable the harness reads, SUBJECT the
# subject's name for the closing line. With `--env` only the export line
# goes to stdout (for `eval "$(…)"`). Idempotent: an environment that
# already imports DIST at VERSION is kept. Only wheels are accepted, but
# for DIST itself where the caller sets BUILD_FROM_SOURCE=1 (a release
# that has no wheel for this Python: pip compiles its source distribution).
install_python_engine() {
  local dist=$1 module=$2 version=$3 numpy_version=$4 home=$5 env_var=$6 subject=$7
  local env_only=0
  if [[ "${8:-}" == "--env" ]]; then env_only=1; fi
  say() { if [[ $env_only == 0 ]]; then echo "$@"; else echo "$@" >&2; fi; }
  local python="$home/bin/python"
  installed() {
    [[ -x "$python" ]] && "$python" - "$dist" "$version" "$module" <<'PY' 2>/dev/null
import importlib
import sys
from importlib.metadata import version
importlib.import_module(sys.argv[3])  # the import itself is the check
sys.exit(0 if version(sys.argv[1]) == sys.argv[2] else 1)
PY
  }
  if installed; then
    say "$dist $version already installed: $python"
  else
    say "installing the PyPI wheel $dist==$version into $home"
    python3 -m venv "$home" >&2
    local binary=":all:"
    if [[ "${BUILD_FROM_SOURCE:-0}" == 1 ]]; then
      binary="numpy"
      say "$dist $version has no wheel for this Python: building it from its source distribution (about ten minutes)"
    fi
    "$python" -m pip install --quiet --disable-pip-version-check --only-binary="$binary" \
      "$dist==$version" "numpy==$numpy_version" >&2
    installed || { echo "$0: $python does not import $dist $version" >&2; exit 1; }
    say "$dist $version installed: $python"
  fi
  if [[ $env_only == 1 ]]; then
    echo "export $env_var=$python"
  else
    echo "To run the $subject subject: export $env_var=$python"
  fi
}
