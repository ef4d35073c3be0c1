#!/usr/bin/env bash
# Install Rerun's web viewer for the report site's replays (`caster report`,
# docs/report.md), at exactly the SDK's version (0.36.3): the viewer that
# the PyPI wheel `rerun-notebook==0.36.3` ships (`static/widget.js` and
# `static/re_viewer_bg.wasm`), downloaded, never installed.
#
# The site must work opened from the file system, where Chromium refuses
# module scripts and `fetch` of local files. So the viewer is rewritten as
# one classic script, as the wheel itself does for its "inline" mode
# (`rerun_notebook._inline_widget`): the Wasm gzipped and base64-encoded
# into the script between the wheel's own INLINE-MARKER comments, and the
# module's `export` replaced by `window.CasterRerunWidget`. Result, under
# $CASTER_RERUN_WEB_VIEWER (default <repo>/target/rerun-web-viewer-0.36.3):
#
#   rerun-viewer.js   the viewer, one classic script (about 21 MB)
#   VERSION           0.36.3, checked by `caster report`
#
# With `--env` the script prints only the export line, for
# `eval "$(scripts/install-rerun-web-viewer.sh --env)"`. Idempotent.
set -euo pipefail
version=0.36.3
repo="$(cd "$(dirname "$0")/.." && pwd)"
home="${CASTER_RERUN_WEB_VIEWER:-$repo/target/rerun-web-viewer-$version}"
env_only=0
if [[ "${1:-}" == "--env" ]]; then env_only=1; fi
say() { if [[ $env_only == 0 ]]; then echo "$@"; else echo "$@" >&2; fi; }

if [[ -f "$home/rerun-viewer.js" && "$(cat "$home/VERSION" 2>/dev/null)" == "$version" ]]; then
  say "Rerun's web viewer $version already installed: $home"
else
  work="$(mktemp -d)"
  trap 'rm -rf "$work"' EXIT
  say "downloading the PyPI wheel rerun-notebook==$version (not installing it)"
  python3 -m pip download --quiet --disable-pip-version-check --no-deps \
    --only-binary=:all: --dest "$work" "rerun-notebook==$version" >&2
  wheel="$(ls "$work"/rerun_notebook-"$version"-*.whl)"
  mkdir -p "$home"
  python3 - "$wheel" "$home" <<'PY'
import base64, gzip, pathlib, sys, zipfile
wheel, home = sys.argv[1], pathlib.Path(sys.argv[2])
with zipfile.ZipFile(wheel) as z:
    js = z.read("rerun_notebook/static/widget.js").decode()
    wasm = z.read("rerun_notebook/static/re_viewer_bg.wasm")
# mtime=0: the same wheel gives the same script, byte for byte.
data = base64.b64encode(gzip.compress(wasm, 9, mtime=0)).decode()
fetch = f"""
    const response = await fetch("data:application/octet-stream;base64,{data}");
    const blob = await response.blob();
    const stream = blob.stream().pipeThrough(new DecompressionStream("gzip"));
    const buffer = await new Response(stream).arrayBuffer();
    return new Response(buffer, {{ "headers": {{ "Content-Type": "application/wasm" }} }});
"""
open_marker, close_marker = "//!<INLINE-MARKER-OPEN>", "//!<INLINE-MARKER-CLOSE>"
start = js.find(open_marker)
end = js.find(close_marker, start)
export = js.rfind("export {")
if start < 0 or end < 0 or export < end or "widget_default as default" not in js[export:]:
    sys.exit(f"install-rerun-web-viewer.sh: {wheel}'s widget.js is not shaped as expected (markers or export missing)")
js = js[: start + len(open_marker)] + fetch + js[end:export] + "window.CasterRerunWidget = widget_default;\n"
if "import.meta" in js:
    sys.exit("install-rerun-web-viewer.sh: widget.js still uses import.meta outside the inlined fetch")
(home / "rerun-viewer.js").write_text(js)
PY
  echo "$version" > "$home/VERSION"
  say "Rerun's web viewer $version: $home/rerun-viewer.js"
fi
echo "export CASTER_RERUN_WEB_VIEWER=$home"
