#!/usr/bin/env bash
# Writes scripts/link-order.txt: the functions of the release `sprung` binary that `sprung help` and
# `sprung metrics` (the paper's case at 5 s and at 60 s) run, one symbol a line, sorted. build.rs
# has the linker place them first in .text, together, where the linker can (it tries a trivial link
# first; BENCHMARKS.md, "Tenth pass"): scattered over the binary, they cost a page fault per 64 KB
# of code that they touch.
#
# Run by hand after a toolchain update, a dependency update or a change of the paths that
# `sprung metrics` takes; never in CI. A stale list costs only the layout: a symbol that is no
# longer in the binary is skipped (`benches/peer/run.sh` says how many are found).
#
# Usage: scripts/link-order.sh   (needs valgrind and nm: apt-get install valgrind binutils)
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="$HOME/.cargo/bin:$PATH"
for tool in valgrind nm; do
  command -v "$tool" >/dev/null || { echo "link-order: $tool is missing" >&2; exit 2; }
done
fail() { echo "link-order: $1 failed" >&2; exit 1; }
# Built without the old list, in a target folder of its own: the new list then depends on the code
# alone.
SPRUNG_LINK_ORDER=0 CARGO_TARGET_DIR=target/link-order cargo build --release --bin sprung --quiet ||
  fail "cargo build"
bin=target/link-order/release/sprung
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
printf '{}\n' >"$work/5s.json"
printf '{"duration": 60}\n' >"$work/60s.json"
run() {
  valgrind --tool=callgrind --demangle=no --callgrind-out-file="$work/cg.$1" "${@:2}" \
    >/dev/null 2>"$work/log.$1" || { cat "$work/log.$1" >&2; fail "callgrind on ${*:2}"; }
}
run help "$bin" help
run 5s "$bin" metrics --config "$work/5s.json"
run 60s "$bin" metrics --config "$work/60s.json"
# Every function callgrind saw run (its fn= and cfn= lines), kept where the binary defines it as
# code. Names with LTO's numeric suffix (`name.260`) are left out: the number changes with unrelated
# edits.
sed -nE 's/^c?fn=\([0-9]+\) (.+)$/\1/p' "$work"/cg.* | grep -Ev '\.[0-9]+$' | LC_ALL=C sort -u >"$work/ran"
nm --defined-only "$bin" | awk '$2 ~ /^[tTwW]$/ { print $3 }' | LC_ALL=C sort -u >"$work/code"
LC_ALL=C comm -12 "$work/ran" "$work/code" >scripts/link-order.txt
echo "link-order: $(wc -l <scripts/link-order.txt) functions in scripts/link-order.txt"
