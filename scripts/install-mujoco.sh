#!/usr/bin/env bash
# Install the MuJoCo C library that the `mujoco` subject links against
# (crates/caster-mujoco, cargo feature `mujoco`), at exactly the version the
# mujoco-rs crate is built for: 3.17.0 for mujoco-rs 7.0.0+mj-3.17.0.
#
# The library comes from the PyPI wheel `mujoco==3.17.0`, which ships
# `mujoco/libmujoco.so.3.17.0` and its headers. The wheel is downloaded,
# never installed (a wheel is a zip file), so no Python is needed at run
# time. Result, under $MUJOCO_HOME (default: <repo>/target/mujoco-3.17.0):
#
#   lib/libmujoco.so.3.17.0   the library from the wheel
#   lib/libmujoco.so          symlink: the name the linker looks for
#   include/mujoco/*.h        the headers
#
# Then, to build and run with MuJoCo (the script prints the same lines):
#
#   export MUJOCO_DYNAMIC_LINK_DIR=$MUJOCO_HOME/lib
#   export LD_LIBRARY_PATH=$MUJOCO_HOME/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}
#   cargo test --workspace --features mujoco
#
# With `--env` the script prints only the two export lines, for
# `eval "$(scripts/install-mujoco.sh --env)"`. Idempotent: an existing
# library of the right version is kept. Linux x86_64 only (the wheel's
# platform); anything else is refused with a message.
set -euo pipefail
version=3.17.0
repo="$(cd "$(dirname "$0")/.." && pwd)"
home="${MUJOCO_HOME:-$repo/target/mujoco-$version}"
env_only=0
if [[ "${1:-}" == "--env" ]]; then env_only=1; fi

say() { if [[ $env_only == 0 ]]; then echo "$@"; else echo "$@" >&2; fi; }

if [[ "$(uname -s)-$(uname -m)" != "Linux-x86_64" ]]; then
  echo "install-mujoco.sh: the PyPI wheel used here is for Linux x86_64; this is $(uname -s)-$(uname -m)." >&2
  echo "Install MuJoCo $version yourself and set MUJOCO_DYNAMIC_LINK_DIR to its lib/ directory." >&2
  exit 1
fi

lib="$home/lib/libmujoco.so.$version"
if [[ -f "$lib" ]]; then
  say "MuJoCo $version already installed: $lib"
else
  work="$(mktemp -d)"
  trap 'rm -rf "$work"' EXIT
  say "downloading the PyPI wheel mujoco==$version (not installing it)"
  python3 -m pip download --quiet --disable-pip-version-check --no-deps \
    --only-binary=:all: --dest "$work" "mujoco==$version" >&2
  wheel="$(ls "$work"/mujoco-"$version"-*.whl)"
  mkdir -p "$home/lib" "$home/include"
  python3 - "$wheel" "$home" "$version" <<'PY'
import sys, zipfile, pathlib
wheel, home, version = sys.argv[1], pathlib.Path(sys.argv[2]), sys.argv[3]
with zipfile.ZipFile(wheel) as z:
    names = z.namelist()
    so = f"mujoco/libmujoco.so.{version}"
    if so not in names:
        sys.exit(f"install-mujoco.sh: {wheel} has no {so}")
    (home / "lib" / f"libmujoco.so.{version}").write_bytes(z.read(so))
    for n in names:
        if n.startswith("mujoco/include/") and not n.endswith("/"):
            dest = home / "include" / n[len("mujoco/include/"):]
            dest.parent.mkdir(parents=True, exist_ok=True)
            dest.write_bytes(z.read(n))
PY
  say "installed $lib"
fi
ln -sfn "libmujoco.so.$version" "$home/lib/libmujoco.so"

echo "export MUJOCO_DYNAMIC_LINK_DIR=$home/lib"
echo "export LD_LIBRARY_PATH=$home/lib\${LD_LIBRARY_PATH:+:\$LD_LIBRARY_PATH}"
