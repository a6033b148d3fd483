#!/usr/bin/env bash
# Installs what building and testing Sprung needs, and only what is missing or at the wrong version:
#   - the wasm32-unknown-unknown target (rustup);
#   - wasm-bindgen-cli at exactly the wasm-bindgen version locked in Cargo.lock;
#   - trunk 0.21.x (0.22 needs a newer rustc);
#   - Debian's chromium and chromium-driver (browser tests);
#   - the npm packages of tests/page (playwright-core for the page check, binaryen's wasm-opt).
# Usage: scripts/ensure-tools.sh [--no-browser] [--no-trunk]
set -euo pipefail
cd "$(dirname "$0")/.."

want_browser=1
want_trunk=1
for arg in "$@"; do
  case "$arg" in
    --no-browser) want_browser=0 ;;
    --no-trunk) want_trunk=0 ;;
    *) echo "ensure-tools: unknown option $arg" >&2; exit 2 ;;
  esac
done

export PATH="$HOME/.cargo/bin:$PATH"
say() { echo "ensure-tools: $*" >&2; }

# fmt and clippy run first in scripts/test.sh (a minimal rustup profile lacks them; this is a no-op
# when they are there).
for component in rustfmt clippy; do
  if ! rustup component list --installed 2>/dev/null | grep -q "^$component"; then
    say "adding the rustup component $component"
    rustup component add "$component"
  fi
done

if ! rustup target list --installed | grep -qx wasm32-unknown-unknown; then
  say "adding the wasm32-unknown-unknown target"
  rustup target add wasm32-unknown-unknown
fi

# The wasm-bindgen version in Cargo.lock (generate the lock file first if it is missing).
[ -f Cargo.lock ] || cargo generate-lockfile
wb_version=$(awk '/^name = "wasm-bindgen"$/ { getline; gsub(/version = |"/, ""); print; exit }' Cargo.lock)
if [ -z "$wb_version" ]; then
  say "cannot find wasm-bindgen in Cargo.lock"; exit 1
fi
have_wb=$(wasm-bindgen --version 2>/dev/null | awk '{print $2}' || true)
if [ "$have_wb" != "$wb_version" ]; then
  say "installing wasm-bindgen-cli $wb_version (found '${have_wb:-none}'); this builds from source, about 8 minutes"
  # Not --locked: one of its locked dependencies is missing from the registry.
  cargo install wasm-bindgen-cli --version "$wb_version" --force
fi

if [ "$want_trunk" = 1 ]; then
  have_trunk=$(trunk --version 2>/dev/null | awk '{print $2}' || true)
  case "$have_trunk" in
    0.21.*) ;;
    *)
      say "installing trunk ~0.21 (found '${have_trunk:-none}'); this builds from source, about 15 minutes"
      cargo install --locked trunk --version '~0.21' --force
      ;;
  esac
fi

apt_missing=()
if [ "$want_browser" = 1 ]; then
  command -v chromium >/dev/null 2>&1 || apt_missing+=(chromium)
  command -v chromedriver >/dev/null 2>&1 || apt_missing+=(chromium-driver)
fi
if [ ${#apt_missing[@]} -gt 0 ]; then
  say "installing Debian packages: ${apt_missing[*]}"
  SUDO=""
  [ "$(id -u)" = 0 ] || SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq "${apt_missing[@]}" >/dev/null
fi
if ! command -v npm >/dev/null 2>&1; then
  say "installing Debian packages: nodejs npm"
  SUDO=""
  [ "$(id -u)" = 0 ] || SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq nodejs npm >/dev/null
fi
node_major=$(node -e 'console.log(process.versions.node.split(".")[0])' 2>/dev/null || echo 0)
if [ "$node_major" -lt 20 ]; then
  say "Node.js 20 or newer is needed (playwright-core 1.66 and binaryen 132 require it); found major version $node_major"
  exit 1
fi
if [ ! -x tests/page/node_modules/.bin/wasm-opt ] || [ ! -d tests/page/node_modules/playwright-core ] \
   || [ ! -f tests/page/node_modules/axe-core/axe.min.js ] \
   || [ tests/page/package-lock.json -nt tests/page/node_modules/.package-lock.json ]; then
  say "installing the npm packages of tests/page (playwright-core, axe-core, binaryen)"
  (cd tests/page && npm ci --no-audit --no-fund --silent)
fi
say "ok: $(wasm-bindgen --version 2>/dev/null), $(trunk --version 2>/dev/null || echo 'no trunk'), $(chromium --version 2>/dev/null || echo 'no chromium'), $(tests/page/node_modules/.bin/wasm-opt --version 2>/dev/null || echo 'no wasm-opt')"
