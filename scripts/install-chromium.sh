#!/usr/bin/env bash
# Install what the report site's browser test needs (tests/browser/,
# docs/report.md): Debian's Chromium (the package `chromium`, from the
# machine's package registry; root or sudo) and playwright-core, which
# drives it, from npm at the version tests/browser/package-lock.json pins
# (`npm ci`: no browser is downloaded, Chromium is Debian's). Node.js must
# be on PATH. With `--env` the script prints only the export line naming
# the browser, for `eval "$(scripts/install-chromium.sh --env)"`.
# Idempotent.
set -euo pipefail
repo="$(cd "$(dirname "$0")/.." && pwd)"
env_only=0
if [[ "${1:-}" == "--env" ]]; then env_only=1; fi
say() { if [[ $env_only == 0 ]]; then echo "$@"; else echo "$@" >&2; fi; }

if ! command -v node >/dev/null || ! command -v npm >/dev/null; then
  echo "install-chromium.sh: the browser test runs on Node.js: install node and npm (Debian: apt-get install nodejs npm)" >&2
  exit 1
fi
browser="${CASTER_CHROMIUM:-/usr/bin/chromium}"
if [[ -x "$browser" ]]; then
  say "Chromium already installed: $("$browser" --version 2>/dev/null | head -1)"
else
  sudo=""
  if [[ "$(id -u)" != 0 ]]; then
    if command -v sudo >/dev/null; then sudo=sudo; else
      echo "install-chromium.sh: installing Debian's chromium needs root (or sudo)" >&2
      exit 1
    fi
  fi
  say "installing Debian's chromium (apt-get)"
  $sudo apt-get update -qq >&2
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq chromium >&2
  browser=/usr/bin/chromium
fi
if [[ ! -d "$repo/tests/browser/node_modules/playwright-core" ]]; then
  say "installing playwright-core (npm ci, tests/browser/package-lock.json)"
  (cd "$repo/tests/browser" && npm ci --no-audit --no-fund --silent >&2)
fi
echo "export CASTER_CHROMIUM=$browser"
