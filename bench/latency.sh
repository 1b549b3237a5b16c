#!/usr/bin/env bash
# Wake-up latency of the daemon's loop beside cyclictest's, on this machine, at the same
# priority and interval: `suspd run --backend sim --duration S` at 1 kHz, then
# `cyclictest --mlockall --priority=P --interval=1000 --duration=S`. Prints both
# distributions (min, mean, p99, p99.9, max, in us) and the daemon/cyclictest ratios.
#
#   bench/latency.sh [SECONDS]        env: BUILD=build PRIO=80 CPU=1 CONCURRENT=0
#
# Needs root (or CAP_SYS_NICE + unlimited memlock) for SCHED_FIFO and mlockall, and
# rt-tests for cyclictest. CONCURRENT=1 runs both at once (they then compete for cores).
set -euo pipefail
cd "$(dirname "$0")/.."
DUR=${1:-30}
BUILD=${BUILD:-build}
PRIO=${PRIO:-80}
CPU=${CPU:-1}
SUSPD=$BUILD/daemon/suspd
command -v cyclictest >/dev/null || { echo "latency: cyclictest missing (apt-get install rt-tests)" >&2; exit 2; }
[[ -x $SUSPD ]] || { echo "latency: $SUSPD missing (build first)" >&2; exit 2; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

run_suspd() {
  "$SUSPD" run --config config/sim.yaml --backend sim --arm smc-ndob --duration "$DUR" \
    --stats-json "$out/suspd.json" --set loop.priority="$PRIO" --set loop.cpu="$CPU" \
    --set socket.path="$out/suspd.sock" > "$out/suspd.log" 2>&1
}
run_cyclictest() {
  # -h: histogram in 1 us bins up to 20 ms (for p99/p99.9); -q: summary only.
  cyclictest --mlockall --priority="$PRIO" --interval=1000 --duration="$DUR" --affinity="$CPU" \
    -q -h 20000 > "$out/cyclictest.txt" 2>&1
}
if [[ "${CONCURRENT:-0}" == 1 ]]; then
  run_suspd & p=$!; run_cyclictest; wait $p
else
  run_suspd; run_cyclictest
fi

/usr/bin/python3 - "$out/suspd.json" "$out/cyclictest.txt" "$DUR" <<'PY'
import json, sys
s = json.load(open(sys.argv[1]))["latency_us"]
hist, mn, mx, avg = {}, None, None, None
for line in open(sys.argv[2]):
    p = line.split()
    if len(p) >= 2 and p[0].isdigit() and p[1].isdigit():
        hist[int(p[0])] = hist.get(int(p[0]), 0) + int(p[1])
    elif line.startswith("# Min Latencies:"): mn = float(p[-1])
    elif line.startswith("# Max Latencies:"): mx = float(p[-1])
    elif line.startswith("# Avg Latencies:"): avg = float(p[-1])
n = sum(hist.values())
def pct(q):
    acc = 0
    for us in sorted(hist):
        acc += hist[us]
        if acc >= q * n: return float(us)
    return float(mx or 0)
c = {"min": mn, "mean": avg, "p99": pct(0.99), "p999": pct(0.999), "max": mx}
print(f"{'latency [us]':14}{'min':>9}{'mean':>9}{'p99':>9}{'p99.9':>9}{'max':>9}")
for name, d in (("suspd", s), ("cyclictest", c)):
    print(f"{name:14}" + "".join(f"{d[k]:9.1f}" for k in ("min", "mean", "p99", "p999", "max")))
print(f"{'ratio':14}" + "".join(f"{(s[k] / c[k]) if c[k] else float('nan'):9.2f}" for k in ("min", "mean", "p99", "p999", "max")))
print(f"({sys.argv[3]} s each, {n} cyclictest samples; targets: p99 ratio <= 1.2, max ratio <= 1.5)")
PY
