#!/usr/bin/env bash
# Trunk post-build hook: optimise the release wasm with Debian's wasm-opt when it is installed.
set -euo pipefail
[ "${TRUNK_PROFILE:-debug}" = "release" ] || exit 0
command -v wasm-opt >/dev/null 2>&1 || { echo "post-build: no wasm-opt, skipping" >&2; exit 0; }
for f in "$TRUNK_STAGING_DIR"/*.wasm; do
  [ -e "$f" ] || continue
  before=$(stat -c %s "$f")
  wasm-opt -O3 --enable-bulk-memory --enable-nontrapping-float-to-int --enable-sign-ext --enable-mutable-globals "$f" -o "$f.opt"
  mv "$f.opt" "$f"
  echo "post-build: wasm-opt -O3 $(basename "$f"): $before -> $(stat -c %s "$f") bytes" >&2
done
