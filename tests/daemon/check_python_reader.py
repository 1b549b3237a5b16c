#!/usr/bin/python3
"""tools/suspd_recording.py against the C++ writer and reader, and `suspd recording info`
against both: recordings made by make_recordings (clean, a corrupt block in the middle,
a torn tail) must decode to exactly what RecordingReader reads - every field of every
tick (integers exactly, floats bit for bit), the events, the gaps and the tail.

    check_python_reader.py MAKE_RECORDINGS SUSPD TOOLS_DIR WORK_DIR
"""
import json
import os
import subprocess
import sys

make, suspd, tools, work = sys.argv[1:5]
sys.path.insert(0, tools)
import suspd_recording  # noqa: E402

failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL: " + what)


os.makedirs(work, exist_ok=True)
subprocess.run([make, work], check=True)
for name in ("clean", "corrupt", "torn", "v2"):
    path = os.path.join(work, name + ".rec")
    with open(os.path.join(work, name + ".expected.json")) as f:
        want = json.load(f)
    rec = suspd_recording.read(path)
    t = rec.ticks
    check(len(t) == len(want["ticks"]), "%s: %d ticks, the C++ reader read %d" % (name, len(t), len(want["ticks"])))
    names = set(rec.tick_dtype.names)
    check(names == set(want["ticks"][0]), "%s: fields %s differ from TickRecord's members" % (name, sorted(names ^ set(want["ticks"][0]))))
    for field in sorted(names & set(want["ticks"][0])):
        col = t[field]
        if col.dtype.kind == "f":  # compare bit patterns: NaN payloads, -0 and subnormals included
            col = col.view("<u%d" % col.dtype.itemsize)
        got = [int(v) for v in col]
        exp = [int(w[field]) for w in want["ticks"]]
        bad = [i for i, (a, b) in enumerate(zip(got, exp)) if a != b]
        check(not bad and len(got) == len(exp), "%s: field %s differs at %d ticks (first: row %s)" % (name, field, len(bad), bad[:1]))
    kinds = rec.header["event_record"]["kinds"]
    exp_events = [(e["tick"], kinds[e["kind"]], e["text"]) for e in want["events"]]
    check(rec.events == exp_events, "%s: events differ" % name)
    check([(o, b) for o, b, _ in rec.gaps] == [(g["offset"], g["bytes"]) for g in want["gaps"]],
          "%s: gaps %s, the C++ reader's %s" % (name, rec.gaps, want["gaps"]))
    check((rec.tail, rec.tail_offset) == (want["tail"], want["tail_offset"]),
          "%s: tail %s at %d, the C++ reader's %s at %d" % (name, rec.tail, rec.tail_offset, want["tail"], want["tail_offset"]))

    # The same file through `suspd recording info --json`.
    p = subprocess.run([suspd, "recording", "info", "--json", path], capture_output=True, text=True)
    info = json.loads(p.stdout)
    check(p.returncode == (0 if name in ("clean", "v2") else 1), "%s: recording info exit %d" % (name, p.returncode))
    check(info["ticks"] == len(want["ticks"]) and info["tail"]["state"] == want["tail"] and
          info["event_records"] == len(want["events"]) and len(info["gaps"]) == len(want["gaps"]),
          "%s: recording info disagrees: %s" % (name, {k: info[k] for k in ("ticks", "tail", "event_records", "gaps")}))

# Each damaged file shows what it must: the corrupt block lost 64 ticks and was resynced
# past; the torn tail ends inside the last block; the CLI's exit statuses hold.
clean, corrupt, torn = (suspd_recording.read(os.path.join(work, n + ".rec")) for n in ("clean", "corrupt", "torn"))
check(len(clean.ticks) == 1000 and clean.intact(), "clean: 1000 ticks, intact")
check(len(corrupt.ticks) == 1000 - 64 and len(corrupt.gaps) == 1 and corrupt.tail == "clean",
      "corrupt: one gap of one block, then reading goes on to a clean end")
check(corrupt.gaps and corrupt.gaps[0][2] == "CRC mismatch in the block", "corrupt: the gap names the CRC")
check(torn.tail == "torn" and not torn.gaps, "torn: a torn tail, no gap")
not_rec = os.path.join(work, "not-a-recording.txt")
with open(not_rec, "w") as f:
    f.write("hello\n")
try:
    suspd_recording.read(not_rec)
    check(False, "a text file reads as a recording")
except suspd_recording.NotARecording as e:
    check("bad magic" in str(e), "a text file: %s" % e)
p = subprocess.run([sys.executable, os.path.join(tools, "suspd_recording.py"), not_rec], capture_output=True, text=True)
check(p.returncode == 2 and "not a suspd recording" in p.stderr, "the Python CLI on a text file: exit %d" % p.returncode)
p = subprocess.run([suspd, "recording", "info", not_rec], capture_output=True, text=True)
check(p.returncode == 2 and "not a suspd recording" in p.stderr, "recording info on a text file: exit %d %s" % (p.returncode, p.stderr))
p = subprocess.run([sys.executable, os.path.join(tools, "suspd_recording.py"), os.path.join(work, "corrupt.rec")],
                   capture_output=True, text=True)
check(p.returncode == 1 and "CRC mismatch" in p.stdout and "u_out" in p.stdout, "the Python CLI on corrupt.rec: exit %d" % p.returncode)

print("%d failures" % len(failures))
sys.exit(1 if failures else 0)
