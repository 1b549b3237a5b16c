#!/usr/bin/env bash
# Wake-up latency of the daemon's loop beside cyclictest's, on this machine, at the same
# priority and interval: `suspd run --backend sim --duration S` at 1 kHz, then
# `cyclictest --mlockall --priority=P --interval=1000 --duration=S`. Prints both
# distributions (min, mean, p99, p99.9, max, in us) and the daemon/cyclictest ratios.
#
#   bench/latency.sh [SECONDS]        env: BUILD=build PRIO=80 CPU=1 CONCURRENT=0 PAGES=0
#
# Needs root (or CAP_SYS_NICE + unlimited memlock) for SCHED_FIFO and mlockall, and
# rt-tests for cyclictest. CONCURRENT=1 runs both at once (they then compete for cores).
# PAGES=N also runs `suspd web` on the daemon and N headless Chromium pages on it for the
# daemon's whole run (Debian's chromium driven by playwright-core from the npm packages,
# tools/setup-debian.sh): the loop's figures with browsers watching, to compare with PAGES=0.
set -euo pipefail
cd "$(dirname "$0")/.."
DUR=${1:-30}
BUILD=${BUILD:-build}
PRIO=${PRIO:-80}
CPU=${CPU:-1}
PAGES=${PAGES:-0}
SUSPD=$BUILD/daemon/suspd
command -v cyclictest >/dev/null || { echo "latency: cyclictest missing (apt-get install rt-tests)" >&2; exit 2; }
[[ -x $SUSPD ]] || { echo "latency: $SUSPD missing (build first)" >&2; exit 2; }
[[ $PAGES =~ ^[0-9]+$ ]] || { echo "latency: PAGES=$PAGES is not a number of pages" >&2; exit 2; }
if ((PAGES > 0)); then
  [[ -x /usr/bin/chromium ]] || { echo "latency: PAGES needs /usr/bin/chromium (apt-get install chromium)" >&2; exit 2; }
  command -v node >/dev/null || { echo "latency: PAGES needs node (apt-get install nodejs)" >&2; exit 2; }
  [[ -d node_modules/playwright-core ]] || { echo "latency: PAGES needs node_modules/playwright-core (run tools/setup-debian.sh)" >&2; exit 2; }
fi
out=$(mktemp -d)
bg_pids=()
cleanup() {
  for p in "${bg_pids[@]}"; do kill "$p" 2>/dev/null || true; done
  for p in "${bg_pids[@]}"; do wait "$p" 2>/dev/null || true; done
  rm -rf "$out"
}
trap cleanup EXIT

run_suspd() {
  "$SUSPD" run --config config/sim.yaml --backend sim --arm smc-ndob --duration "$DUR" \
    --stats-json "$out/suspd.json" --set loop.priority="$PRIO" --set loop.cpu="$CPU" \
    --set socket.path="$out/suspd.sock" > "$out/suspd.log" 2>&1
}
# N pages on `suspd web` until killed; each page is the real one (its scopes redraw on every frame).
run_pages() {
  node - "$PWD/node_modules" "$1" "$PAGES" > "$out/pages.log" 2>&1 <<'JS' &
const [modules, url, n] = process.argv.slice(2);
const { chromium } = require(modules + "/playwright-core");
(async () => {
  // handleSIGTERM off: the pages are asked what they saw before the browser closes.
  const browser = await chromium.launch({ executablePath: "/usr/bin/chromium", args: ["--no-sandbox"],
                                          handleSIGTERM: false, handleSIGINT: false });
  const pages = [];
  process.on("SIGTERM", async () => {
    const frames = await Promise.all(pages.map((p) => p.evaluate(() => document.body.dataset.frames || "0").catch(() => "?")));
    console.log(`frames each page received: ${frames.join(", ")}`);
    await browser.close();
    process.exit(0);
  });
  for (let i = 0; i < Number(n); i++) {
    // One context per page: N separate browser tabs, each with its own event stream.
    const page = await (await browser.newContext({ viewport: { width: 1440, height: 900 } })).newPage();
    await page.goto(url);
    pages.push(page);
  }
  console.log(`${n} pages open`);
})().catch((e) => { console.error(e.message); process.exit(1); });
JS
  bg_pids+=($!)
}
# With PAGES: `suspd web` and the pages first (the web process retries the socket every
# second until the daemon is up), so the pages watch the daemon's whole run.
run_suspd_watched() {
  local port until=$((SECONDS + 60))
  port=$(node -e 'const s=require("net").createServer().listen(0,"127.0.0.1",()=>{console.log(s.address().port);s.close()})')
  "$SUSPD" web --config config/sim.yaml --set socket.path="$out/suspd.sock" --set web.listen="127.0.0.1:$port" \
    > "$out/web.log" 2>&1 &
  bg_pids+=($!)
  until python3 -c 'import sys, urllib.request; urllib.request.urlopen(sys.argv[1], timeout=1)' \
      "http://127.0.0.1:$port/" 2>/dev/null; do
    ((SECONDS < until)) || { echo "latency: suspd web did not answer" >&2; cat "$out/web.log" >&2; exit 1; }
    sleep 0.1
  done
  run_pages "http://127.0.0.1:$port/"
  until grep -q "pages open" "$out/pages.log" 2>/dev/null; do
    ((SECONDS < until)) || { echo "latency: the $PAGES pages did not open" >&2; cat "$out/pages.log" >&2; exit 1; }
    sleep 0.2
  done
  local rc=0
  run_suspd || rc=$?
  for p in "${bg_pids[@]}"; do kill "$p" 2>/dev/null || true; done
  for p in "${bg_pids[@]}"; do wait "$p" 2>/dev/null || true; done
  bg_pids=()
  # Proof the pages were live, not just loaded (printed after the figures).
  grep "^frames each page" "$out/pages.log" > "$out/pages.txt" || echo "frames each page received: unknown" > "$out/pages.txt"
  return "$rc"
}
if ((PAGES > 0)); then run_daemon=run_suspd_watched; else run_daemon=run_suspd; fi
run_cyclictest() {
  # -h: histogram in 1 us bins up to 20 ms (for p99/p99.9); -q: summary only.
  cyclictest --mlockall --priority="$PRIO" --interval=1000 --duration="$DUR" --affinity="$CPU" \
    -q -h 20000 > "$out/cyclictest.txt" 2>&1
}
if [[ "${CONCURRENT:-0}" == 1 ]]; then
  $run_daemon & p=$!; run_cyclictest; wait $p
else
  $run_daemon; run_cyclictest
fi

/usr/bin/python3 - "$out/suspd.json" "$out/cyclictest.txt" "$DUR" "$PAGES" <<'PY'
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
pages = int(sys.argv[4])
watched = f", {pages} browser page{'s' if pages != 1 else ''} on suspd web during the daemon's run" if pages else ""
print(f"({sys.argv[3]} s each, {n} cyclictest samples{watched}; targets: p99 ratio <= 1.2, max ratio <= 1.5)")
PY
[[ -f $out/pages.txt ]] && cat "$out/pages.txt"
exit 0
