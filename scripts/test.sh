#!/usr/bin/env bash
# Runs every test: formatting and lints (native and wasm32), the native test suite, the headless
# browser tests (wasm-bindgen-test in Chromium) and the page-level check of the release build.
# Installs whatever is missing first (scripts/ensure-tools.sh).
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="$HOME/.cargo/bin:$PATH"
export CARGO_TERM_COLOR=never

step() { printf '\n==> %s\n' "$*"; }

# Test runs are also logged, to print one total at the end.
mkdir -p target
summary=target/test-summary.log
: >"$summary"
tests() { "$@" 2>&1 | tee -a "$summary"; }

step "tools"
scripts/ensure-tools.sh

step "cargo fmt --check"
cargo fmt --check

step "cargo clippy (native, all targets)"
cargo clippy --all-targets -- -D warnings

step "cargo clippy (wasm32)"
cargo clippy --lib --target wasm32-unknown-unknown -- -D warnings
cargo clippy --target wasm32-unknown-unknown --test web -- -D warnings
cargo clippy --target wasm32-unknown-unknown --test web_share -- -D warnings
cargo clippy --target wasm32-unknown-unknown --test web_dom -- -D warnings

step "native tests"
tests cargo test

step "fuzz campaign (release, >= 1e5 cases, bounded time)"
tests cargo test --release --test fuzz_campaign -- --nocapture

step "browser tests (wasm-bindgen-test, headless Chromium)"
export CHROMEDRIVER=${CHROMEDRIVER:-/usr/bin/chromedriver}
export WASM_BINDGEN_TEST_TIMEOUT=${WASM_BINDGEN_TEST_TIMEOUT:-120}
tests cargo test --target wasm32-unknown-unknown --test web
tests cargo test --target wasm32-unknown-unknown --test web_share
tests cargo test --target wasm32-unknown-unknown --test web_dom

step "native CLI for the page check (export -> sprung metrics)"
cargo build --release --bin sprung

step "cross-check: the exported Python script (python-control 0.10, venv under target/) against sprung metrics"
scripts/export-check.sh

step "page-level check (trunk build --release, headless Chromium)"
scripts/page-check.sh

step "all tests passed"
grep -oE 'test result: [a-zA-Z]+\. [0-9]+ passed; [0-9]+ failed' "$summary" |
  awk '{ p += $4; f += $6 } END { printf "sprung: %d passed, %d failed\n", p, f }'

