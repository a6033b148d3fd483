#!/usr/bin/env bash
# Builds the page and serves it at http://127.0.0.1:8080 (installs what is missing first).
# Pass --debug for a faster, unoptimised build.
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="$HOME/.cargo/bin:$PATH"
scripts/ensure-tools.sh --no-browser
release=--release
[ "${1:-}" = "--debug" ] && release=
exec trunk serve $release
