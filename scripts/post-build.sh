#!/usr/bin/env bash
# Trunk post-build hook: optimise the release wasm with binaryen's wasm-opt from the npm registry
# (tests/page/node_modules, installed by scripts/ensure-tools.sh). Debian bookworm's binaryen (108) is
# too old: it corrupts wasm-bindgen's reference-types table, so it is not used.
set -euo pipefail
[ "${TRUNK_PROFILE:-debug}" = "release" ] || exit 0
src=${TRUNK_SOURCE_DIR:-$(cd "$(dirname "$0")/.." && pwd)}
opt="$src/tests/page/node_modules/.bin/wasm-opt"
if [ ! -x "$opt" ]; then
  # An unoptimised release build is over its size budget and slower: fail rather than pass silently.
  echo "post-build: $opt is missing (run scripts/ensure-tools.sh); refusing to ship an unoptimised wasm" >&2
  exit 1
fi
# SPRUNG_WASM_NAMES=1 keeps the functions' names, for a profile (tests/page/profile.mjs); -g changes
# no code, only adds the names section.
names=()
[ "${SPRUNG_WASM_NAMES:-0}" = 1 ] && names=(-g)
for f in "$TRUNK_STAGING_DIR"/*.wasm; do
  [ -e "$f" ] || continue
  before=$(stat -c %s "$f")
  # The features rustc enables by default for wasm32-unknown-unknown (wasm-bindgen relies on reference types),
  # and SIMD (.cargo/config.toml enables simd128). -Os: as fast as -O3 on this code within the noise,
  # and 2.7 KB smaller gzipped (BENCHMARKS.md, "Sixth pass"). --converge repeats it until the size
  # stops falling. The producers and target-features sections are for tools, not browsers: 231 bytes
  # gzipped. --low-memory-unused lets wasm-opt fold a constant added to an address into the load's or
  # store's offset (1.6 KB gzipped, BENCHMARKS.md, "Fourteenth pass"): its assumption, that nothing
  # is stored in the first 1 KB of memory, holds for rustc's wasm32 layout, where the 1 MiB stack
  # comes first and grows down towards address 0, and the data begins at 1 MiB.
  "$opt" -Os --converge --low-memory-unused --strip-producers --strip-target-features --enable-simd --enable-bulk-memory --enable-nontrapping-float-to-int --enable-sign-ext --enable-mutable-globals \
    --enable-reference-types --enable-multivalue "${names[@]}" "$f" -o "$f.opt"
  mv "$f.opt" "$f"
  echo "post-build: $("$opt" --version) -Os $(basename "$f"): $before -> $(stat -c %s "$f") bytes" >&2
done
