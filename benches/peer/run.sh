#!/usr/bin/env bash
# The peer comparison of BENCHMARKS.md ("Against python-control"), run by hand, never in CI.
#
# The workload is one "slider moved" update: the LQR design, three simulations over the same road
# samples and the step figures. The peer is the script `sprung export --format python` writes (eq. 4's
# plant, `ct.lqr`, the PID and passive loops, three `ct.forced_response` calls, the step figures),
# timed in-process, best of 5; ours is `sprung metrics` as a whole process, less the start-up of
# `sprung help`, best of 30. Both for the paper's 5 s case and for 60 s at 1 ms.
#
# Usage: benches/peer/run.sh [--install]
#   --install  create the virtual environment target/export-venv (numpy, scipy, control 0.10 from
#              PyPI) when it is missing; without it, a missing environment is an error.
set -euo pipefail
cd "$(dirname "$0")/../.."
export PATH="$HOME/.cargo/bin:$PATH"
venv=target/export-venv
if [ ! -x "$venv/bin/python" ]; then
  if [ "${1:-}" != "--install" ]; then
    echo "peer: $venv is missing; run benches/peer/run.sh --install" >&2
    exit 2
  fi
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet --disable-pip-version-check numpy scipy 'control>=0.10,<0.11'
fi
cargo build --release --bin sprung >/dev/null 2>&1
cli=target/release/sprung
out=target/peer
mkdir -p "$out"
printf '{}\n' >"$out/paper_5s.json"
printf '{"duration": 60}\n' >"$out/paper_60s.json"

# Best of N wall-clock runs of a command, in ms.
best_ms() {
  local n=$1
  shift
  "$venv/bin/python" - "$n" "$@" <<'PY'
import subprocess, sys, time
n, cmd = int(sys.argv[1]), sys.argv[2:]
best = float("inf")
for _ in range(n):
    t = time.perf_counter()
    subprocess.run(cmd, stdout=subprocess.DEVNULL, check=True)
    best = min(best, time.perf_counter() - t)
print(f"{best * 1e3:.3f}")
PY
}

# The code layout of build.rs: how many of scripts/link-order.txt's functions the binary has, and how
# many of those come first in its code (all of them where the layout applied). That the list is
# current (that it names what `sprung metrics` runs now) only scripts/link-order.sh can say: it
# rewrites the list.
listed=$(wc -l <scripts/link-order.txt)
code() { nm -n --defined-only "$cli" | awk '$2 ~ /^[tTwW]$/ { print $3 }'; }
found=$(code | LC_ALL=C sort -u | LC_ALL=C comm -12 - scripts/link-order.txt | wc -l)
# (awk, not head, which would end the pipe early and fail it under pipefail)
first=$(code | awk -v n="$found" 'NR <= n' | LC_ALL=C sort -u |
  LC_ALL=C comm -12 - scripts/link-order.txt | wc -l)
echo "link order: $found of the $listed functions of scripts/link-order.txt are in $cli, $first of them first"
echo "machine: $(lscpu | sed -n 's/^Model name: *//p'), $(nproc) cores; load $(cut -d' ' -f1-3 /proc/loadavg); $(date -u +%FT%TZ)"
echo "python-control $("$venv/bin/python" -c 'import control; print(control.__version__)'), $(rustc --version)"
printf '| size | python-control | sprung | ratio |\n|---|---|---|---|\n'
for size in 5s 60s; do
  cfg=$out/paper_$size.json
  "$cli" export --format python --config "$cfg" >"$out/peer_$size.py"
  # The script in-process: its imports once, then the whole script (design, three simulations,
  # figures) five times with its output discarded; the best run.
  peer=$("$venv/bin/python" - "$out/peer_$size.py" <<'PY'
import contextlib, io, sys, time
import numpy, scipy, control  # noqa: F401  (imported once, outside the timing)
code = compile(open(sys.argv[1]).read(), sys.argv[1], "exec")
best = float("inf")
for _ in range(5):
    t = time.perf_counter()
    with contextlib.redirect_stdout(io.StringIO()):
        exec(code, {"__name__": "__main__"})
    best = min(best, time.perf_counter() - t)
print(f"{best * 1e3:.3f}")
PY
)
  whole=$(best_ms 30 "$cli" metrics --config "$cfg")
  start=$(best_ms 30 "$cli" help)
  ours=$(awk -v a="$whole" -v b="$start" 'BEGIN { printf "%.3f", a - b }')
  ratio=$(awk -v p="$peer" -v o="$ours" 'BEGIN { printf "%.0f", p / o }')
  echo "| $size at 1 ms | $peer ms | $ours ms ($whole − $start start-up) | ${ratio}× |"
done
