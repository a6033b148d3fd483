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
# Budgets that are deterministic are enforced here, on every run: the release wasm is optimised by
# wasm-opt (scripts/post-build.sh) and is at most 350 KB (350 000 bytes) gzipped (gzip -9).
if ! grep -q "post-build: .* -Os " target/trunk-build.log; then
  echo "page-check: the release wasm was not optimised by wasm-opt (see target/trunk-build.log)" >&2
  exit 1
fi
budget=350000
for wasm in target/dist-release/*.wasm; do
  gz=$(gzip -9 -c "$wasm" | wc -c)
  echo "page-check: $(basename "$wasm") is $(stat -c %s "$wasm") bytes, $gz gzipped (budget $budget)" >&2
  if [ "$gz" -gt "$budget" ]; then
    echo "page-check: $(basename "$wasm") is over its size budget: $gz > $budget bytes gzipped" >&2
    exit 1
  fi
done

node tests/page/check.mjs --dist target/dist-release --screenshots target/screenshots "$@"
