#!/bin/sh
# emulator_passive_sine.sh — runs in the guest (busybox sh + awk): the bench emulator alone,
#   bench_emulator --rate 500 --duration 3 --scenario paper-sine --valve-ch 4 --valve-init 5
# with no controller, so the valve channel keeps the 5 V written at the start (passive, u = u0),
# then checks its JSON line against these values, derived by hand:
#   periods      = 3 s x 500 Hz = 1500; plant_time_s = 1500 x 20 RK4 steps x 1e-4 s = 3 s.
#   valve        5 V on +-10 V / 16 bit: code = round(15/20 x 65535) = round(49151.25) = 49151,
#                read back as -10 + 20 x 49151/65535 = 4.99992370 V at every period (min = max);
#                below u0 by 7.6e-5 V, i.e. a constant 0.0047 x 6e4 x 7.6e-5 = 0.02 N: negligible.
#   sat_frac     0: the valve stays inside (0, 10) V.
#   peak_x1      at 0.5 Hz the chassis rides the 0.02 m sine almost rigidly: the undamped
#                transmissibility is 1/(1 - (f/fn)^2) = 1.005 with fn = sqrt((ks + ka)/ms)/2pi
#                ~ 7.4 Hz (ks 26140 + ka 39.5e3 N/m at 3 bar, ms 30 kg); the start from rest under a
#                road moving at 0.02 pi = 0.063 m/s rings at ~ 0.063/46.8 = 1.3 mm, and ms(t) swings
#                +-16.6 kg. So 0.020 +- 0.002 m; MODEL.md §7 gives 0.020-0.025 m for passive on the
#                sine. Accept [0.018, 0.025].
#   peak_rsd     < 0.1 (MODEL.md §7, passive on the sine), and no lift-off (peak RTF < 1).
#   final codes  AO 0 = round((x1 / 0.01 + 10)/20 x 65535) within 0.5 code, from the printed x1;
#                loopback_ok: AI 0-3 read back the last written codes.
set -u
bench_emulator --rate 500 --duration 3 --scenario paper-sine --valve-ch 4 --valve-init 5 >/tmp/emu.json
rc=$?
cat /tmp/emu.json
[ "$rc" -eq 0 ] || { echo "FAIL - bench_emulator exited with $rc"; exit 1; }
awk '
function num(key,   s) {
    if (!match(line, "\"" key "\":[-+0-9.eE]+")) { printf "FAIL - no %s\n", key; bad = 1; return 0 }
    s = substr(line, RSTART, RLENGTH); sub(/^[^:]*:/, "", s); return s + 0
}
function expect(ok, what) { printf "%s - %s\n", ok ? "ok" : "FAIL", what; if (!ok) bad = 1 }
function abs(x) { return x < 0 ? -x : x }
/^\{/ { line = $0 }
END {
    if (line == "") { print "FAIL - no JSON line"; exit 1 }
    expect(index(line, "\"loopback_ok\":true") > 0, "loopback_ok: AI 0-3 read back the last codes")
    expect(num("io_errors") == 0, "no I/O errors")
    expect(index(line, "\"plant_refused\":\"\"") > 0, "the plant refused no step")
    expect(num("periods") == 1500, "1500 periods")
    expect(abs(num("plant_time_s") - 3) < 1e-9, "plant time 3 s")
    vmin = num("valve_v_min"); vmax = num("valve_v_max")
    expect(vmin == vmax && abs(vmin - (-10 + 20 * 49151 / 65535)) < 1e-9, "valve read back as 4.99992370 V throughout (got " vmin ".." vmax ")")
    expect(num("sat_frac") == 0, "valve never saturated")
    x = num("peak_x1"); expect(x >= 0.018 && x <= 0.025, "peak_x1 " x " in [0.018, 0.025] m")
    r = num("peak_rsd"); expect(r < 0.1, "peak_rsd " r " < 0.1")
    expect(num("liftoff_frac") == 0 && num("peak_rtf") < 1, "no tire lift-off, peak_rtf < 1")
    if (match(line, "\"codes\":\\[[0-9]+")) {
        c0 = substr(line, RSTART + 9, RLENGTH - 9) + 0
        want = (num("x1") / 0.01 + 10) / 20 * 65535
        expect(abs(c0 - want) <= 0.5, "final AO 0 code " c0 " encodes x1 (" want ")")
    } else expect(0, "final codes present")
    exit bad
}' /tmp/emu.json
