#!/usr/bin/env python3
"""closed_loop_check.py --suspd BIN --scenario FILE [--tolerance 0.2] LOG

The host side of vm_closed_loop, run after the guest passed: runs the in-process reference
`suspd sim --scenario FILE --controller smc-ndob --json` and compares it with the closed loop
the guest ran through comedi_test, read from the serial LOG (closed_loop_guest.sh's
SUSPD-VM-EMU / SUSPD-VM-STATS / SUSPD-VM-VALVE lines). Both sets of metrics are truth metrics
of the same plant, road and controller over the same duration, taken at every RK4 step.

Passes (exit 0) when rms_acc_w, rms_acc, peak_x1 and peak_rsd are each within the tolerance
(relative, default 20 %) of the reference, and the run itself was sound: the emulator ran the
scenario's duration at its rate without an I/O error, refused step or rejected sample; suspd
latched no fault; the valve read back the safe code.
"""
import argparse
import json
import subprocess
import sys

COMPARED = ["rms_acc_w", "rms_acc", "peak_x1", "peak_rsd"]
SHOWN = ["peak_acc", "rms_acc", "rms_acc_w", "peak_x1", "peak_rsd", "peak_rtf", "sat_frac", "liftoff_frac"]


def marked_json(log_text, marker):
    """The JSON object on the last line starting with MARKER (None if there is none)."""
    found = None
    for line in log_text.splitlines():
        line = line.strip("\r\n ")
        i = line.find(marker + " {")
        if i >= 0:
            found = line[i + len(marker) + 1:]
    return json.loads(found) if found is not None else None


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--suspd", required=True, help="the suspd binary (build-dir/daemon/suspd)")
    ap.add_argument("--scenario", required=True, help="the reference scenario (tests/vm/vm-paper-bump.yaml)")
    ap.add_argument("--tolerance", type=float, default=0.20, help="relative tolerance (default 0.20)")
    ap.add_argument("log", help="the guest's serial log")
    a = ap.parse_args()

    ref_run = subprocess.run([a.suspd, "sim", "--scenario", a.scenario, "--controller", "smc-ndob", "--json"],
                             capture_output=True, text=True, check=False)
    if ref_run.returncode != 0:
        print(f"FAIL - suspd sim exited with {ref_run.returncode}: {ref_run.stderr.strip()}")
        return 1
    ref_all = json.loads(ref_run.stdout)
    ref = ref_all["controllers"]["smc-ndob"]

    with open(a.log, encoding="utf-8", errors="replace") as f:
        log = f.read()
    emu = marked_json(log, "SUSPD-VM-EMU")
    stats = marked_json(log, "SUSPD-VM-STATS")
    valve = marked_json(log, "SUSPD-VM-VALVE")
    if emu is None or stats is None or valve is None:
        print("FAIL - the log lacks the SUSPD-VM-EMU, -STATS or -VALVE line")
        return 1
    vm = emu["metrics"]

    failures = []

    def check(ok, what):
        print(("ok - " if ok else "FAIL - ") + what)
        if not ok:
            failures.append(what)

    rate, dur = ref_all["rate_hz"], ref_all["sim_seconds"]
    print(f"reference: suspd sim {a.scenario}: {dur:g} s at {rate:g} Hz, in-process SimDaq")
    print(f"vm: bench_emulator {emu['duration_s']:g} s at {emu['rate_hz']:g} Hz through comedi_test, "
          f"suspd run --backend comedi; metrics at {emu['metrics_rate_hz']:g} Hz on both sides\n")
    print(f"{'metric':<14}{'in-process':>14}{'vm (comedi)':>14}{'vm/ref - 1':>12}")
    for k in SHOWN:
        r, v = ref[k], vm[k]
        rel = f"{100.0 * (v - r) / r:+.1f} %" if r != 0 else "-"
        mark = "  <- compared" if k in COMPARED else ""
        print(f"{k:<14}{r:>14.5g}{v:>14.5g}{rel:>12}{mark}")
    print()

    # The run compared is the run intended.
    check(emu["rate_hz"] == rate and emu["duration_s"] == dur,
          f"the emulator ran the reference's {dur:g} s at {rate:g} Hz")
    check(emu["periods"] == round(dur * rate), f"{emu['periods']} emulator periods = {dur:g} s x {rate:g} Hz")
    check(emu["io_errors"] == 0 and emu["plant_refused"] == "" and emu["loopback_ok"],
          "no emulator I/O error or refused plant step; the AI loopback read back the last sensor codes")
    check(emu["metrics"]["rejected"] == 0, "no non-finite metric sample")
    check("last_fault" not in stats, "suspd latched no fault" +
          (f" (got {stats['last_fault']})" if "last_fault" in stats else ""))
    check(stats.get("ticks", 0) >= emu["periods"], f"suspd ran {stats.get('ticks')} ticks, the whole run long")
    print(f"  timing (information only, TCG): emulator {emu['late_periods']} late periods (max "
          f"{emu['max_late_us']:.0f} us), real-time factor {emu['plant_time_s'] / max(emu['wall_s'], 1e-9):.3f}; "
          f"suspd {stats.get('overruns')} overruns, {stats.get('missed_ticks')} missed ticks, latency max "
          f"{stats.get('latency_us', {}).get('max', float('nan')):.0f} us; exit {stats.get('exit_reason')}")

    before = marked_json(log, "SUSPD-VM-VALVE-BEFORE")
    if before is not None:
        print(f"  valve AO {before['valve_ch']} just before SIGTERM: code {before['code']} ({before['volts']:.5f} V)")
    # The safe voltage after the run: nearbyint((5 + 10) / 20 * 65535) = 49151 on +-10 V / 16 bit.
    lo, hi = valve["range"]
    want = round((5.0 - lo) / (hi - lo) * valve["maxdata"])
    check(abs(valve["code"] - want) <= 1,
          f"valve AO {valve['valve_ch']} reads back code {valve['code']} ({valve['volts']:.5f} V), safe 5 V = code {want}")

    for k in COMPARED:
        r, v = ref[k], vm[k]
        rel = abs(v - r) / abs(r)
        check(rel <= a.tolerance,
              f"{k}: vm {v:.5g} vs in-process {r:.5g}: {100 * rel:.1f} % <= {100 * a.tolerance:.0f} %")

    print(f"\nclosed_loop_check: {'PASS' if not failures else 'FAIL'} ({len(failures)} failed)")
    return 0 if not failures else 1


if __name__ == "__main__":
    sys.exit(main())
