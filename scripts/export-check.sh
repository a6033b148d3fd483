#!/usr/bin/env bash
# Cross-check of `sprung export --format python`: runs the exported script with python-control 0.10
# (numpy, scipy, control from PyPI, in a virtual environment under target/) on the paper's case and on
# the configs of tests/export/, and compares every step figure with `sprung metrics` to 1e-6 relative.
# Skips (exit 0, saying so) only when `python3 -m venv` is not available.
# Usage: scripts/export-check.sh [--cli PATH]   (default target/release/sprung, built if missing)
set -euo pipefail
cd "$(dirname "$0")/.."
export PATH="$HOME/.cargo/bin:$PATH"
cli=target/release/sprung
[ "${1:-}" = "--cli" ] && cli=$2
venv=target/export-venv
# `python3 -m venv` needs the venv module and ensurepip (Debian's python3-venv package).
if ! command -v python3 >/dev/null 2>&1 || ! python3 -c 'import venv, ensurepip' >/dev/null 2>&1; then
  echo "export-check: SKIPPED: python3 -m venv is not available on this machine (install python3-venv)" >&2
  exit 0
fi
if [ ! -x "$venv/bin/python" ] || ! "$venv/bin/python" -c 'import control, numpy, scipy; assert control.__version__.startswith("0.10.")' 2>/dev/null; then
  echo "export-check: creating $venv with numpy, scipy and control 0.10 from PyPI" >&2
  rm -rf "$venv"
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet --disable-pip-version-check numpy scipy 'control>=0.10,<0.11'
fi
[ -x "$cli" ] || cargo build --release --bin sprung
out=target/export-check
mkdir -p "$out"
worst=0
for cfg in tests/export/*.json; do
  name=$(basename "$cfg" .json)
  "$cli" export --format python --config "$cfg" >"$out/$name.py"
  "$cli" metrics --config "$cfg" >"$out/$name.sprung.json"
  "$venv/bin/python" "$out/$name.py" >"$out/$name.python.json"
  diff=$("$venv/bin/python" - "$out/$name.sprung.json" "$out/$name.python.json" <<'PY'
import json, sys
ours, theirs = (json.load(open(f)) for f in sys.argv[1:3])
worst, where = 0.0, "-"
for s in ("passive", "pid", "lqr"):
    for o in ("travel", "body_accel", "body_disp"):
        for k in ("rise_time", "peak", "settling_time", "peak_time"):
            a, b = ours[s][o][k], theirs[s][o][k]
            if (a is None) != (b is None):
                print(f"inf {s}.{o}.{k}: sprung {a}, python {b}")
                sys.exit(0)
            if a is None:
                continue
            d = 0.0 if a == b else abs(a - b) / max(abs(a), abs(b))
            if d > worst:
                worst, where = d, f"{s}.{o}.{k}"
print(f"{worst:.3e} {where}")
PY
)
  echo "export-check: $name: worst relative difference $diff" >&2
  d=${diff%% *}
  if [ "$d" = inf ] || awk -v d="$d" 'BEGIN { exit !(d > 1e-6) }'; then
    echo "export-check: FAIL: $name differs from sprung metrics by more than 1e-6 relative ($diff)" >&2
    exit 1
  fi
  worst=$(awk -v a="$worst" -v b="$d" 'BEGIN { print (b > a) ? b : a }')
done
# The MATLAB script too, when GNU Octave and its control package are installed (not on CI: it is
# optional, e.g. `apt-get install octave octave-control`).
if command -v octave >/dev/null 2>&1 && octave --no-gui --quiet --eval 'pkg load control' >/dev/null 2>&1; then
  for cfg in tests/export/*.json; do
    name=$(basename "$cfg" .json)
    mkdir -p "$out/$name-m"
    "$cli" export --format matlab --config "$cfg" >"$out/$name-m/sprung_crosscheck.m"
    (cd "$out/$name-m" && octave --no-gui --quiet --eval 'pkg load control; sprung_crosscheck()' 2>/dev/null) >"$out/$name.octave.json"
    diff=$("$venv/bin/python" - "$out/$name.sprung.json" "$out/$name.octave.json" <<'PY'
import json, sys
ours, theirs = (json.load(open(f)) for f in sys.argv[1:3])
worst = 0.0
for s in ("passive", "pid", "lqr"):
    for o in ("travel", "body_accel", "body_disp"):
        for k in ("rise_time", "peak", "settling_time", "peak_time"):
            a, b = ours[s][o][k], theirs[s][o][k]
            if (a is None) != (b is None):
                print("inf"); sys.exit(0)
            if a is not None and a != b:
                worst = max(worst, abs(a - b) / max(abs(a), abs(b)))
print(f"{worst:.3e}")
PY
)
    echo "export-check: $name: the MATLAB script in Octave: worst relative difference $diff" >&2
    if [ "$diff" = inf ] || awk -v d="$diff" 'BEGIN { exit !(d > 1e-6) }'; then
      echo "export-check: FAIL: the MATLAB script ($name, Octave) differs from sprung metrics by more than 1e-6" >&2
      exit 1
    fi
  done
else
  echo "export-check: the MATLAB script is not run: no GNU Octave with its control package here" >&2
fi
echo "export-check: ok, python-control $("$venv/bin/python" -c 'import control; print(control.__version__)') reproduces sprung metrics on $(ls tests/export/*.json | wc -l) configs; worst relative difference $worst" >&2
