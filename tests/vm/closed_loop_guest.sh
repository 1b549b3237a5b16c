#!/bin/sh
# closed_loop_guest.sh CONFIG DURATION — the guest side of vm_closed_loop (busybox sh + awk).
#
# suspd's own Comedi backend closes the loop through the kernel: `suspd run --backend comedi`
# reads comedi_test's AI 0-2 and 4 and drives the valve on AO 3; bench_emulator runs the plant,
# writes the sensor voltages to AO 0-2 and 4 (looped back to those AI channels) and reads the
# valve's AO 3 back on AI 3. Channels and scales are config/vm-comedi-test.yaml's.
#
# The start offset. The reference (`suspd sim`) starts its plant at rest at t = 0 with the
# controller armed from the first tick on. Here:
#   1. `bench_emulator --duration 0 --valve-init 5` publishes the bench at rest (every sensor
#      at the code of 0, the valve at u0) and exits: the plant has not started.
#   2. suspd starts, opens the card (writes the safe 5 V), zeroes on those rest codes (which
#      also removes the half-LSB offset of the code nearest 0 V) and arms smc-ndob.
#   3. Once suspd's log says ARMED, the emulator starts its plant at t = 0. Until then the
#      controller sees constant zero inputs: the estimator, the observer (d1hat = d2hat = 0)
#      and the output (exactly u0, the code already on AO 3) stay at their initial values,
#      so however long the hand-over takes, the plant's t = 0 meets a controller in the state
#      the reference's has at t = 0. The emulator's metrics cover its own run only: they are
#      the reference's metrics over the same D seconds.
#   The hand-over. suspd ticks at 200 Hz on its own deadlines. An emulator period reads the
#   valve, steps the plant one period and writes the sensors; for the loop to be the
#   reference's, each suspd tick must fall between the emulator's write and its next read.
#   Free-running at the same period, the phase of the two clocks is arbitrary (and TCG's
#   stalls move it): a tick that overlaps a period hands a sample over one period late, and
#   with one period of delay this 200 Hz loop is unstable (rms_acc ~50 m/s^2 in-process).
#   So the emulator runs --lockstep (lockstep.hpp): each period starts when suspd's new valve
#   code appears, or half a period after it was due (a repeated code, a missed tick). Both
#   run on CPU 1, suspd's loop above the emulator: a stall of that CPU stops both together.
#   4. When the emulator ends, suspd gets SIGTERM (its --duration is only a backstop, the
#      hand-over time being unknown); its stop path writes the safe voltage. The valve's code
#      just before (SUSPD-VM-VALVE-BEFORE) shows what the read-back in 5. replaced.
#   5. `bench_emulator --read-valve` reads AO 3 back through AI 3: it must be the safe code.
# Prints the emulator's JSON (SUSPD-VM-EMU), suspd's --stats-json (SUSPD-VM-STATS, one line)
# and the valve read-back (SUSPD-VM-VALVE) for closed_loop_check.py, which runs on the host.
set -u
[ $# -eq 2 ] || { echo "usage: $0 CONFIG DURATION"; exit 2; }
cfg=$1
dur=$2
rate=200

fail() {
    echo "FAIL - $*"
    exit 1
}
# The emulator's bench: the reference's road and sensors, the config's channels and scales.
bench="--rate $rate --scenario paper-bump --sensors ideal --m-per-volt 0.01 --accel-v-per-g 1 --valve-ch 3 --accel-ch 4"
show_suspd_log() { sed 's/^/SUSPD-VM suspd: /' /tmp/suspd.log; }

# 1. The bench at rest, valve at u0.
# shellcheck disable=SC2086  # $bench is a list of options
bench_emulator $bench --duration 0 --valve-init 5 >/tmp/rest.json || fail "bench_emulator could not publish the bench at rest"
echo "SUSPD-VM rest: $(cat /tmp/rest.json)"

# 2. The daemon, on the real Comedi backend.
suspd run --config "$cfg" --backend comedi --arm smc-ndob --duration $((dur + 120)) \
    --stats-json /tmp/stats.json >/tmp/suspd.log 2>&1 &
spid=$!

# 3. Wait until it is armed (the state line comes within 0.1 s of the arming tick).
n=0
until grep -q -- '-> ARMED' /tmp/suspd.log; do
    if ! kill -0 "$spid" 2>/dev/null; then
        show_suspd_log
        fail "suspd exited before arming"
    fi
    n=$((n + 1))
    if [ "$n" -gt 600 ]; then
        show_suspd_log
        kill -TERM "$spid"
        fail "suspd not armed after 60 s"
    fi
    sleep 0.1
done
echo "SUSPD-VM suspd armed after ~$((n / 10)).$((n % 10)) s; starting the plant"

# The emulator on suspd's CPU 1, below its loop (SCHED_FIFO 80).
# shellcheck disable=SC2086
taskset -c 1 bench_emulator $bench --duration "$dur" --rt-priority 70 --lockstep >/tmp/emu.json
erc=$?

# 4. What suspd drives just before it stops (the emulator is gone, the sensors frozen), then
# stop it as systemd would.
# shellcheck disable=SC2086
bench_emulator $bench --read-valve >/tmp/valve_before.json && echo "SUSPD-VM-VALVE-BEFORE $(cat /tmp/valve_before.json)"
kill -TERM "$spid"
wait "$spid"
src=$?
show_suspd_log
echo "SUSPD-VM-EMU $(cat /tmp/emu.json)"
[ -f /tmp/stats.json ] && echo "SUSPD-VM-STATS $(tr -d '\n' </tmp/stats.json)"

# 5. What the daemon left on the valve, read back through comedi_test's loopback.
# shellcheck disable=SC2086
bench_emulator $bench --read-valve >/tmp/valve.json || fail "reading the valve channel back failed"
echo "SUSPD-VM-VALVE $(cat /tmp/valve.json)"

bad=0
if [ "$erc" -eq 0 ]; then
    echo "ok - bench_emulator exited 0 (no I/O error, loopback verified)"
else
    echo "FAIL - bench_emulator exited with $erc"
    bad=1
fi
if [ "$src" -eq 0 ]; then
    echo "ok - suspd run exited 0"
else
    echo "FAIL - suspd run exited with $src"
    bad=1
fi
# The safe code, as suspd's nominal conversion makes it on +-10 V / 16 bit:
#   code = nearbyint((5 - (-10)) / 20 * 65535) = nearbyint(49151.25) = 49151.
awk '
function num(key,   s) {
    if (!match(line, "\"" key "\":[-+0-9.eE]+")) return "none"
    s = substr(line, RSTART, RLENGTH); sub(/^[^:]*:/, "", s); return s + 0
}
{ line = $0 }
END {
    code = num("code"); maxd = num("maxdata")
    if (code == "none" || maxd == "none" || !match(line, "\"range\":\\[[-+0-9.eE]+,[-+0-9.eE]+\\]")) {
        print "FAIL - no valve read-back"; exit 1
    }
    r = substr(line, RSTART + 9, RLENGTH - 10); split(r, lim, ",")
    x = (5 - lim[1]) / (lim[2] - lim[1]) * maxd
    want = int(x + 0.5)
    d = code - want; if (d < 0) d = -d
    ok = d <= 1
    printf "%s - valve AO 3 reads back code %d, the safe 5 V is code %d (%.2f): within 1 LSB\n", ok ? "ok" : "FAIL", code, want, x
    exit ok ? 0 : 1
}' /tmp/valve.json || bad=1
exit "$bad"
