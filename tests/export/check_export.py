#!/usr/bin/python3
"""`suspd export` against the C++ reader: recordings made by make_recordings (clean, a
corrupt block in the middle, a torn tail, the clean one as format version 2 wrote it)
exported with --csv, --mat and --events. The MAT
file as scipy.io.loadmat reads it holds every tick field in its documented class with the
values of expected.json (floats bit for bit, NaN payloads included) and of the CSV; `t`,
`units`, `header`, `events` and `tail` are as documented; the events CSV agrees. Then the
exit statuses and what is left on disk for foreign, truncated, damaged and unwritable cases.

    check_export.py SUSPD MAKE_RECORDINGS WORK_DIR
"""
import bisect
import csv
import json
import math
import os
import random
import struct
import subprocess
import sys

try:
    import numpy as np
    import scipy.io
except ImportError as e:  # CTest's SKIP_RETURN_CODE
    print("skipped: %s" % e)
    sys.exit(77)

suspd, make, work = sys.argv[1:4]
failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL: " + what)


def export(*args):
    return subprocess.run([suspd, "export", *args], capture_output=True)


def leftovers(directory):
    return [f for f in os.listdir(directory) if ".tmp-" in f]


os.makedirs(work, exist_ok=True)
for f in os.listdir(work):
    if f.endswith((".csv", ".mat")) or ".tmp-" in f:
        os.remove(os.path.join(work, f))
subprocess.run([make, work], check=True)

MAT_CLASS = {"uint8": np.uint8, "uint32": np.uint32, "uint64": np.uint64, "int64": np.int64,
             "float32": np.float64, "float64": np.float64}


def column_name(f):
    return f["name"] if f["unit"] == "-" else "%s[%s]" % (f["name"], f["unit"])


def float_bits(v, kind):
    return struct.unpack("<Q" if kind == "float64" else "<I", struct.pack("<d" if kind == "float64" else "<f", v))[0]


def from_bits(b, kind):
    return struct.unpack("<d" if kind == "float64" else "<f", struct.pack("<Q" if kind == "float64" else "<I", b))[0]


def same_float(a, b):
    return a == b or (math.isnan(a) and math.isnan(b))


def event_times(ticks, t_ns, events, rate):
    """The events' times as docs/recording.md defines them (the same float operations)."""
    order = sorted(range(len(ticks)), key=lambda i: ticks[i])
    st = [ticks[i] for i in order]
    out = []
    for tick in events:
        if not st:
            out.append(math.nan)
            continue
        lo = bisect.bisect_left(st, tick)
        if lo < len(st) and st[lo] == tick:
            out.append((t_ns[order[lo]] - t_ns[0]) / 1e9)
            continue
        if rate <= 0:
            out.append(math.nan)
            continue
        k = lo - 1 if lo == len(st) or (lo > 0 and tick - st[lo - 1] <= st[lo] - tick) else lo
        base = float(t_ns[order[k]] - t_ns[0])
        out.append((base + float(tick - st[k]) * (1e9 / rate)) / 1e9)
    return out


clean_fields = None
for name in ("clean", "corrupt", "torn", "v2"):
    rec = os.path.join(work, name + ".rec")
    with open(os.path.join(work, name + ".expected.json")) as f:
        want = json.load(f)
    header = json.loads(want["header_json"])
    fields = header["tick_record"]["fields"]
    if name == "clean":
        clean_fields = fields
    if name == "v2":
        # A version-2 header lists no road_cmd; the export has the version-3 columns all the
        # same, road_cmd 0 (expected.json holds what the C++ reader widened the ticks to).
        check([f["name"] for f in fields] == [f["name"] for f in clean_fields][:-1] and
              clean_fields[-1]["name"] == "road_cmd", "v2: its header lists version 3's fields but road_cmd")
        check(all(w["road_cmd"] == 0 for w in want["ticks"]), "v2: the reader's road_cmd is not 0")
        fields = clean_fields
    kinds = header["event_record"]["kinds"]
    out_csv, out_mat, out_ev = (os.path.join(work, name + s) for s in (".csv", ".mat", ".events.csv"))
    p = export(rec, "--csv", out_csv, "--mat", out_mat, "--events", out_ev)
    err = p.stderr.decode()
    intact = name in ("clean", "v2")
    check(p.returncode == (0 if intact else 1), "%s: exit %d (%s)" % (name, p.returncode, err))
    if intact:
        check(err == "", "clean: stderr %r" % err)
    else:
        check("warning" in err and ("tail " + want["tail"]) in err, "%s: the warning names the tail: %r" % (name, err))
        if want["gaps"]:
            check("damaged region" in err, "%s: the warning names the gap: %r" % (name, err))
    n = len(want["ticks"])
    ticks = [w["tick"] for w in want["ticks"]]
    t_ns = [w["t_ns"] for w in want["ticks"]]
    t_want = [(t - t_ns[0]) / 1e9 for t in t_ns]

    # The CSV: names with units, then each value as the reader's.
    with open(out_csv, newline="") as f:
        rows = list(csv.reader(f))
    check(rows[0] == ["t[s]"] + [column_name(f) for f in fields], "%s: CSV columns %s" % (name, rows[0]))
    check(len(rows) == n + 1, "%s: %d CSV rows for %d ticks" % (name, len(rows) - 1, n))
    cols = {c: [r[i] for r in rows[1:]] for i, c in enumerate(rows[0])}
    check([float(v) for v in cols["t[s]"]] == t_want, "%s: CSV t[s]" % name)
    for fd in fields:
        got = cols[column_name(fd)]
        exp = [w[fd["name"]] for w in want["ticks"]]
        if fd["type"].startswith("float"):
            vals = [float(np.float32(v)) if fd["type"] == "float32" else float(v) for v in got]
            # Bit for bit, but a NaN's payload is not in the CSV (`nan`).
            bad = [i for i, (v, e) in enumerate(zip(vals, exp))
                   if not (math.isnan(v) and math.isnan(from_bits(e, fd["type"]))) and float_bits(v, fd["type"]) != e]
        else:
            bad = [i for i, (v, e) in enumerate(zip(got, exp)) if int(v) != e]
        check(not bad, "%s: CSV %s differs at %d ticks (first %s)" % (name, fd["name"], len(bad), bad[:1]))

    # The MAT file: one struct `rec`.
    m = scipy.io.loadmat(out_mat)
    check(m["__header__"].startswith(b"MATLAB 5.0 MAT-file"), "%s: MAT header %r" % (name, m["__header__"]))
    check([k for k in m if not k.startswith("__")] == ["rec"], "%s: MAT variables %s" % (name, list(m)))
    r = m["rec"][0, 0]
    want_fields = ["t"] + [f["name"] for f in fields] + ["units", "events", "header", "tail"]
    check(list(r.dtype.names) == want_fields, "%s: rec fields %s" % (name, r.dtype.names))
    check(r["t"].dtype == np.float64 and r["t"].shape == (n, 1), "%s: rec.t %s %s" % (name, r["t"].dtype, r["t"].shape))
    check(r["t"][:, 0].tolist() == t_want, "%s: rec.t differs from (t_ns - t_ns[0]) / 1e9" % name)
    for fd in fields:
        a = r[fd["name"]]
        check(a.dtype == MAT_CLASS[fd["type"]] and a.shape == (n, 1),
              "%s: rec.%s is %s %s" % (name, fd["name"], a.dtype, a.shape))
        exp = [w[fd["name"]] for w in want["ticks"]]
        if fd["type"] == "float64":
            got = a[:, 0].view("<u8").tolist()  # bit for bit, NaN payload included
        elif fd["type"] == "float32":
            got = a[:, 0].astype(np.float32).view("<u4").tolist()
        else:
            got = [int(v) for v in a[:, 0]]
        bad = [i for i, (g, e) in enumerate(zip(got, exp)) if g != e]
        check(not bad and len(got) == n, "%s: rec.%s differs at %d ticks (first %s)" % (name, fd["name"], len(bad), bad[:1]))
        # And the MAT holds what the CSV says (NaN as NaN).
        csv_vals = np.array([float(v) for v in cols[column_name(fd)]]) if fd["type"].startswith("float") else None
        if csv_vals is not None:
            same = np.all((a[:, 0] == csv_vals) | (np.isnan(a[:, 0]) & np.isnan(csv_vals))) if fd["type"] == "float64" else \
                np.all((a[:, 0].astype(np.float32) == csv_vals.astype(np.float32)) | np.isnan(a[:, 0]))
            check(bool(same), "%s: rec.%s differs from the CSV" % (name, fd["name"]))
        else:
            check([int(v) for v in a[:, 0]] == [int(v) for v in cols[column_name(fd)]],
                  "%s: rec.%s differs from the CSV" % (name, fd["name"]))
    u = r["units"][0, 0]
    check(list(u.dtype.names) == ["t"] + [f["name"] for f in fields], "%s: units fields %s" % (name, u.dtype.names))
    check(str(u["t"][0]) == "s" and all(str(u[f["name"]][0]) == f["unit"] for f in fields), "%s: units" % name)
    check(str(r["header"][0]) == want["header_json"], "%s: rec.header is not the recording's header JSON" % name)
    check(str(r["tail"][0]) == want["tail"], "%s: rec.tail %s" % (name, r["tail"]))
    e = r["events"][0, 0]
    check(list(e.dtype.names) == ["tick", "t", "kind", "text"], "%s: events fields %s" % (name, e.dtype.names))
    m_ev = len(want["events"])
    check(e["tick"].dtype == np.uint64 and e["tick"].shape == (m_ev, 1), "%s: events.tick %s" % (name, e["tick"].shape))
    check([int(v) for v in e["tick"][:, 0]] == [w["tick"] for w in want["events"]], "%s: events.tick" % name)
    check([str(v[0]) for v in e["kind"][:, 0]] == [kinds[w["kind"]] for w in want["events"]], "%s: events.kind" % name)
    check([str(v[0]) for v in e["text"][:, 0]] == [w["text"] for w in want["events"]], "%s: events.text" % name)
    t_ev = event_times(ticks, t_ns, [w["tick"] for w in want["events"]], float(header.get("rate_hz", 0)))
    got_t = e["t"][:, 0].tolist()
    check(len(got_t) == len(t_ev) and all(same_float(a, b) for a, b in zip(got_t, t_ev)),
          "%s: events.t %s, want %s" % (name, got_t[:5], t_ev[:5]))
    # The events CSV says the same.
    with open(out_ev, newline="") as f:
        ev_rows = list(csv.reader(f))
    check(ev_rows[0] == ["tick", "t[s]", "kind", "text"], "%s: events CSV columns %s" % (name, ev_rows[0]))
    got_ev = [(int(a), float(b) if b else math.nan, c, d) for a, b, c, d in ev_rows[1:]]
    exp_ev = [(w["tick"], t, kinds[w["kind"]], w["text"]) for w, t in zip(want["events"], t_ev)]
    check(len(got_ev) == len(exp_ev) and all(g[0] == x[0] and same_float(g[1], x[1]) and g[2:] == x[2:]
                                             for g, x in zip(got_ev, exp_ev)), "%s: the events CSV differs" % name)
    check(any('"q"' in row[3] for row in ev_rows[1:]), "%s: quotes in event texts survive the CSV" % name)

# --csv - writes the same CSV to stdout; --events alone with --csv (no MAT) the same events.
clean = os.path.join(work, "clean.rec")
p = export(clean, "--csv", "-", "--events", os.path.join(work, "again.events.csv"))
with open(os.path.join(work, "clean.csv"), "rb") as f:
    check(p.returncode == 0 and p.stdout == f.read(), "--csv - differs from the CSV file (exit %d)" % p.returncode)
with open(os.path.join(work, "clean.events.csv"), "rb") as f, open(os.path.join(work, "again.events.csv"), "rb") as g:
    check(f.read() == g.read(), "the events CSV from the CSV path differs from the MAT path's")

# A recording with a header and no block: an intact, empty export.
with open(os.path.join(work, "clean.expected.json")) as f:
    hdr = json.load(f)["header_json"].encode()
with open(clean, "rb") as f:
    data = f.read()
empty = os.path.join(work, "empty.rec")
with open(empty, "wb") as f:
    f.write(data[:8 + 16 + len(hdr) + 4])
p = export(empty, "--csv", os.path.join(work, "empty.csv"), "--mat", os.path.join(work, "empty.mat"))
check(p.returncode == 0, "empty: exit %d %s" % (p.returncode, p.stderr))
if p.returncode == 0:
    r = scipy.io.loadmat(os.path.join(work, "empty.mat"))["rec"][0, 0]
    check(r["tick"].size == 0 and r["t"].size == 0 and r["events"][0, 0]["tick"].size == 0, "empty: MAT arrays not empty")
    with open(os.path.join(work, "empty.csv")) as f:
        check(len(f.read().splitlines()) == 1, "empty: CSV has rows")

# No recording, no export: exit 2 with the reason, and nothing written.
text = os.path.join(work, "not-a-recording.txt")
with open(text, "w") as f:
    f.write("tick,t_ns\n1,2\n")
cut = os.path.join(work, "cut-header.rec")
with open(cut, "wb") as f:
    f.write(data[:20])
for bad, why in ((text, "not a suspd recording"), (cut, "header"), (os.path.join(work, "missing.rec"), "cannot open"),
                 (work, "directory")):
    out = os.path.join(work, "never.csv")
    p = export(bad, "--csv", out, "--mat", os.path.join(work, "never.mat"))
    check(p.returncode == 2 and why in p.stderr.decode(), "%s: exit %d %r" % (bad, p.returncode, p.stderr))
    check(not os.path.exists(out) and not os.path.exists(os.path.join(work, "never.mat")), "%s: an output was left" % bad)
p = export(clean)
check(p.returncode == 2 and b"--csv" in p.stderr, "no output asked: exit %d %r" % (p.returncode, p.stderr))
p = export(clean, "--events", os.path.join(work, "never.csv"))
check(p.returncode == 2, "--events alone: exit %d" % p.returncode)

# Unwritable outputs: exit 2 naming the file and the cause; nothing left behind.
for args, path, cause in ((["--csv"], os.path.join(work, "no-dir", "x.csv"), "No such file or directory"),
                          (["--mat"], os.path.join(clean, "x.mat"), "Not a directory"),
                          (["--mat"], work, "Is a directory"),
                          (["--csv", os.path.join(work, "never.csv"), "--events"], os.path.join(work, "no-dir", "e.csv"),
                           "No such file or directory")):
    p = export(clean, *args, path)
    err = p.stderr.decode()
    check(p.returncode == 2 and path in err and cause in err, "unwritable %s: exit %d %r" % (path, p.returncode, err))
check(not os.path.exists(os.path.join(work, "never.csv")), "a failed export left its CSV")
check(not leftovers(work), "temporary files left: %s" % leftovers(work))

# Never a crash: damaged variants of clean.rec (cuts, flipped bytes) all end in 0, 1 or 2.
rng = random.Random(7)
codes = set()
for i in range(24):
    b = bytearray(data)
    if i % 2:
        b = b[:rng.randrange(len(b))]
    for _ in range(rng.randrange(1, 6)):
        if b:
            b[rng.randrange(len(b))] ^= 1 << rng.randrange(8)
    v = os.path.join(work, "variant.rec")
    with open(v, "wb") as f:
        f.write(b)
    p = export(v, "--csv", os.path.join(work, "variant.csv"), "--mat", os.path.join(work, "variant.mat"))
    codes.add(p.returncode)
    check(p.returncode in (0, 1, 2), "variant %d: exit %d %r" % (i, p.returncode, p.stderr[-300:]))
    if p.returncode in (0, 1):
        scipy.io.loadmat(os.path.join(work, "variant.mat"))
check(not leftovers(work), "temporary files left by the variants: %s" % leftovers(work))

print("%d failures" % len(failures))
sys.exit(1 if failures else 0)
