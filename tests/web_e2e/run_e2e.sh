#!/usr/bin/env bash
# The web page end to end: `suspd run --backend sim` recording every tick, `suspd web` in
# front of its control socket, the page in headless Chromium (page_e2e.js); then the
# recording's events must hold the lambda change at the tick the page showed, done "via web".
#
#   run_e2e.sh SUSPD SOURCE_DIR        env: SUSPD_WEB_SCREENSHOT=FILE.png saves the page
#                                      (a relative FILE is in SOURCE_DIR: docs/web.png)
#
# Exit 77 (skipped) when Debian's chromium, node or the npm packages are missing.
set -euo pipefail
SUSPD=$1
SRC=$2
MODULES=$SRC/node_modules
skip() { echo "web_e2e: skipped: $*"; exit 77; }
[[ -x /usr/bin/chromium ]] || skip "/usr/bin/chromium missing (apt-get install chromium)"
command -v node >/dev/null || skip "node missing (apt-get install nodejs)"
[[ -d $MODULES/playwright-core ]] || skip "$MODULES/playwright-core missing (run tools/setup-debian.sh)"

T=$(mktemp -d "${TMPDIR:-/tmp}/suspd-web-e2e.XXXXXX")
daemon_pid="" web_pid=""
finish() {
  local rc=$?
  [[ -n $web_pid ]] && kill "$web_pid" 2>/dev/null && wait "$web_pid" 2>/dev/null
  [[ -n $daemon_pid ]] && kill -9 "$daemon_pid" 2>/dev/null && wait "$daemon_pid" 2>/dev/null
  if [[ $rc != 0 && $rc != 77 ]]; then
    for f in "$T"/*.log; do echo "---- $f"; tail -n 40 "$f"; done
  fi
  rm -rf "$T"
  exit "$rc"
}
trap finish EXIT
cd "$SRC"

wait_for() {  # wait_for SECONDS DESCRIPTION COMMAND...
  local until=$((SECONDS + $1)) what=$2
  shift 2
  until "$@"; do
    ((SECONDS < until)) || { echo "web_e2e: $what did not happen within its time" >&2; return 1; }
    sleep 0.2
  done
}

# The road plays the scenario by itself (no experiment needed), so the traces show a bump.
# The supervisor's stall and overrun limits are relaxed: this test is about the page, and
# beside a parallel test run the unprioritised loop stalls and the simulated bench catches
# up in bursts: an acceleration FAULT (beyond 40 m/s^2) latched before the disarm could be
# seen, 2 runs in 3 under `ctest -j2 -LE "vm|fuzz|package|unit"`. The supervisor has tests
# of its own.
sock=$T/suspd.sock
"$SUSPD" run --backend sim --config config/sim.yaml --set socket.path="$sock" --set recording.dir="$T" \
  --set channels.zero_samples=100 --set sim.road=scenario --record "$T/e2e.rec" \
  --set supervisor.max_gap_s=1.0 --set supervisor.max_consecutive_overruns=1000 --set supervisor.acc_limit=1000 \
  > "$T/daemon.log" 2>&1 &
daemon_pid=$!
wait_for 30 "the daemon's READY" grep -q READY "$T/daemon.log"

port=$(node -e 'const s=require("net").createServer().listen(0,"127.0.0.1",()=>{console.log(s.address().port);s.close()})')
"$SUSPD" web --config config/sim.yaml --set socket.path="$sock" --set web.listen="127.0.0.1:$port" > "$T/web.log" 2>&1 &
web_pid=$!
answers() { python3 -c 'import sys, urllib.request; urllib.request.urlopen(sys.argv[1], timeout=1)' "$1" 2>/dev/null; }
wait_for 20 "suspd web answering on port $port" answers "http://127.0.0.1:$port/"

node tests/web_e2e/page_e2e.js "http://127.0.0.1:$port/" "$MODULES" "${SUSPD_WEB_SCREENSHOT:-}" > "$T/page.json"
echo "web_e2e: page: $(cat "$T/page.json")"

kill "$web_pid"; wait "$web_pid" || true; web_pid=""
kill -TERM "$daemon_pid"
rc=0; wait "$daemon_pid" || rc=$?; daemon_pid=""
[[ $rc == 0 ]] || { echo "web_e2e: the daemon exited $rc on SIGTERM" >&2; exit 1; }

"$SUSPD" recording info --json "$T/e2e.rec" > "$T/info.json"
# The page's tick and the recording's must agree, and the event must say who asked.
node - "$T/page.json" "$T/info.json" <<'JS'
const fs = require("fs");
const page = JSON.parse(fs.readFileSync(process.argv[2], "utf8"));
const info = JSON.parse(fs.readFileSync(process.argv[3], "utf8"));
const events = info.events || [];
const gain = events.filter((e) => e.kind === "gain_change" && /lambda/.test(e.text));
const at = gain.find((e) => e.tick === page.gain_tick);
const fail = (why) => {
  console.error("web_e2e: " + why + "\nevents: " + JSON.stringify(events, null, 1));
  process.exit(1);
};
if (!at) fail(`no gain_change event naming lambda at tick ${page.gain_tick} (the page's tick)`);
if (!/via web /.test(at.text)) fail(`the lambda change does not name "via web": ${at.text}`);
if (gain.length !== 1) fail(`${gain.length} lambda changes recorded, expected 1 (the invalid one must not land)`);
for (const what of ["arm", "disarm"]) {
  const ev = events.find((e) => e.kind === "state_change" && new RegExp("^" + what + " by .* via web ").test(e.text));
  if (!ev) fail(`no ${what} event by the page ("${what} by ... via web ...")`);
}
console.log(`web_e2e: ok: "${at.text}" at tick ${at.tick}`);
JS
