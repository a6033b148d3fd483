#!/usr/bin/env bash
# Page-level check: builds the release page with Trunk and checks it in headless Chromium
# (tests/page/check.mjs). Extra arguments go to check.mjs, e.g. --measure, --screenshots DIR.
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="$HOME/.cargo/bin:$PATH"
trunk build --release --dist target/dist-release >/dev/null
( cd tests/page && { [ -d node_modules/playwright-core ] || npm ci --no-audit --no-fund --silent; } )
node tests/page/check.mjs --dist target/dist-release --screenshots target/screenshots "$@"
