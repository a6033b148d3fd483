#!/usr/bin/env bash
# Page-level check: builds the release page with Trunk and checks it in headless Chromium
# (tests/page/check.mjs). Extra arguments go to check.mjs, e.g. --measure, --screenshots DIR.
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="$HOME/.cargo/bin:$PATH"
mkdir -p target
if ! trunk build --release --dist target/dist-release >target/trunk-build.log 2>&1; then
  tail -30 target/trunk-build.log >&2
  exit 1
fi
grep -h "post-build" target/trunk-build.log >&2 || true

node tests/page/check.mjs --dist target/dist-release --screenshots target/screenshots "$@"
