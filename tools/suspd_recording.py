#!/usr/bin/python3
"""Read a suspd recording with numpy, from the file alone (docs/recording.md).

The header's JSON lists the tick record's fields (name, type, offset, unit), so this
reader builds its numpy dtype from the file and needs none of suspd's sources. Damaged
blocks are skipped exactly as suspd's own reader does: it scans on for the next block
whose header and CRC verify, and reports the skipped bytes as gaps and how the file ends.

    tools/suspd_recording.py REC            # summary: ticks, fields, events, tail, gaps

    from suspd_recording import read
    rec = read("run.rec"); rec.ticks["u_out"], rec.events, rec.tail

Format versions 3 and 2 are read; a version-2 file (before `road_cmd`) gets a road_cmd
column of zeros, as suspd's reader gives it, so code written for version 3 reads both.

Exit status of the command: 0 intact, 1 damaged but readable, 2 not a recording.
"""
import json
import mmap
import os
import signal
import stat
import struct
import sys
import zlib

import numpy as np

FILE_MAGIC = b"SUSPDREC"
BLOCK_MAGIC = b"SBLK"
FORMAT_VERSION = 3  # the newest block framing and layout this reader knows
OLDEST_FORMAT_VERSION = 2  # version 2: the same, with no road_cmd (widened on reading)
BLOCK_TICKS, BLOCK_EVENTS = 1, 2
MAX_BLOCK_RECORDS = 1 << 16
_TYPES = {"uint8": "<u1", "uint32": "<u4", "uint64": "<u8", "int64": "<i8", "float32": "<f4", "float64": "<f8"}


class NotARecording(Exception):
    """The file is no recording this reader can decode; the message says why."""


def record_dtype(layout):
    """A numpy structured dtype from a header's record layout ({"size", "fields"})."""
    names, formats, offsets = [], [], []
    for f in layout["fields"]:
        t = f["type"]
        if t in _TYPES:
            fmt = _TYPES[t]
        elif t.startswith("char[") and t.endswith("]"):
            fmt = "S%d" % int(t[5:-1])
        else:
            raise NotARecording("field %r has a type this reader does not know: %r" % (f["name"], t))
        names.append(f["name"])
        formats.append(fmt)
        offsets.append(int(f["offset"]))
    return np.dtype({"names": names, "formats": formats, "offsets": offsets, "itemsize": int(layout["size"])})


class Recording:
    def __init__(self):
        self.path = ""
        self.format_version = 0
        self.header_json = ""
        self.header = {}
        self.tick_dtype = None
        self.ticks = None     # numpy structured array, one row per tick, in file order
        self.events = []      # (tick, kind name, text)
        self.blocks = 0
        self.unknown_blocks = 0
        self.gaps = []        # (offset, bytes, reason): regions skipped, in file order
        self.tail = "clean"   # "clean", "torn" or "corrupt"
        self.tail_offset = 0  # the first byte not accepted at the end
        self.message = ""     # why reading stopped, when not clean

    def intact(self):
        return self.tail == "clean" and not self.gaps


class _Reader:
    def __init__(self, buf, tick_size, event_size):
        self.buf = buf
        self.sizes = {BLOCK_TICKS: tick_size, BLOCK_EVENTS: event_size}
        self.tick_size = tick_size

    def check(self, at):
        """("end"|"ok"|"torn"|"bad", why, kind, count, payload bytes) of the block at `at`."""
        buf = self.buf
        if at >= len(buf):
            return ("end", "", 0, 0, 0)
        if len(buf) - at < 16:
            return ("torn", "file ends inside a block header", 0, 0, 0)
        if buf[at:at + 4] != BLOCK_MAGIC:
            return ("bad", "bad block magic", 0, 0, 0)
        kind, _reserved, count, nbytes = struct.unpack_from("<HHII", buf, at + 4)
        rec = self.sizes.get(kind, 0)
        ok = count <= MAX_BLOCK_RECORDS and (nbytes == count * rec if rec else nbytes <= MAX_BLOCK_RECORDS * self.tick_size)
        if not ok:
            return ("bad", "impossible block length", kind, count, nbytes)
        end = at + 16 + nbytes
        if end + 4 > len(buf):
            return ("torn", "file ends inside the block", kind, count, nbytes)
        if zlib.crc32(buf[at + 4:end]) != struct.unpack_from("<I", buf, end)[0]:
            return ("bad", "CRC mismatch in the block", kind, count, nbytes)
        return ("ok", "", kind, count, nbytes)

    def resync(self, rec, start, bad):
        """The next offset to read at, or None when reading stops (rec.tail set)."""
        torn_at, torn_why = None, ""
        pos = self.buf.find(BLOCK_MAGIC, start + 1)
        while pos != -1:
            c = self.check(pos)
            if c[0] == "ok":
                rec.gaps.append((start, pos - start, bad[1]))
                return pos
            if c[0] == "torn" and torn_at is None:
                torn_at, torn_why = pos, c[1]
            pos = self.buf.find(BLOCK_MAGIC, pos + 1)
        if bad[0] == "bad" and torn_at is not None:
            rec.gaps.append((start, torn_at - start, bad[1]))
            rec.tail, rec.tail_offset, rec.message = "torn", torn_at, "%s at offset %d" % (torn_why, torn_at)
            return None
        rec.tail = "torn" if bad[0] == "torn" else "corrupt"
        rec.tail_offset, rec.message = start, "%s at offset %d" % (bad[1], start)
        return None


def _header(buf, path, rec):
    if buf[:min(len(buf), 8)] != FILE_MAGIC[:min(len(buf), 8)]:
        raise NotARecording("%s: not a suspd recording (bad magic)" % path)
    if len(buf) < 24:
        raise NotARecording("%s: truncated header" % path)
    version, tick_size, event_size, json_len = struct.unpack_from("<IIII", buf, 8)
    if not OLDEST_FORMAT_VERSION <= version <= FORMAT_VERSION:
        raise NotARecording("%s: format version %d, this reader reads versions %d to %d"
                            % (path, version, OLDEST_FORMAT_VERSION, FORMAT_VERSION))
    if tick_size == 0 or event_size == 0:
        raise NotARecording("%s: corrupt header (record sizes %d/%d)" % (path, tick_size, event_size))
    if len(buf) < 24 + json_len + 4:
        raise NotARecording("%s: truncated header" % path)
    if zlib.crc32(buf[8:24 + json_len]) != struct.unpack_from("<I", buf, 24 + json_len)[0]:
        raise NotARecording("%s: corrupt header (CRC mismatch)" % path)
    rec.format_version = version
    rec.header_json = bytes(buf[24:24 + json_len]).decode("utf-8", "replace")
    try:
        rec.header = json.loads(rec.header_json)
        layout, events = rec.header["tick_record"], rec.header["event_record"]
        sizes = int(layout["size"]), int(events["size"])
        tick_dt, event_dt = record_dtype(layout), record_dtype(events)
        kinds = events.get("kinds", [])
    except NotARecording as e:
        raise NotARecording("%s: %s" % (path, e))
    except (ValueError, KeyError, TypeError, AttributeError, IndexError) as e:
        raise NotARecording("%s: the header holds no usable record layout (%s: %s); a recording of an older "
                            "suspd lists none: `suspd recording info` reads it" % (path, type(e).__name__, e))
    if sizes != (tick_size, event_size):
        raise NotARecording("%s: the header's record sizes %d/%d differ from the file's %d/%d"
                            % ((path,) + sizes + (tick_size, event_size)))
    return tick_size, event_size, tick_dt, event_dt, kinds if isinstance(kinds, list) else []


def _widened(ticks):
    """Version-2 ticks with the road_cmd column version 3 added (zeros), after the others."""
    if "road_cmd" in ticks.dtype.names:
        return ticks
    dt = ticks.dtype
    wide = np.dtype({"names": list(dt.names) + ["road_cmd"],
                     "formats": [dt.fields[n][0] for n in dt.names] + ["<f8"],
                     "offsets": [dt.fields[n][1] for n in dt.names] + [dt.itemsize],
                     "itemsize": dt.itemsize + 8})
    out = np.zeros(len(ticks), dtype=wide)
    for n in dt.names:
        out[n] = ticks[n]
    return out


def read(path):
    """Reads the whole recording; raises NotARecording (with the reason) if it is none."""
    rec = Recording()
    rec.path = path
    if not stat.S_ISREG(os.stat(path).st_mode):  # a FIFO would block the open
        raise NotARecording("%s: not a regular file, not a recording" % path)
    with open(path, "rb") as f:
        try:
            buf = mmap.mmap(f.fileno(), 0, access=mmap.ACCESS_READ)
        except ValueError:  # an empty file cannot be mapped
            buf = b""
    try:
        tick_size, event_size, tick_dt, event_dt, kinds = _header(buf, path, rec)
        rec.tick_dtype = tick_dt
        r = _Reader(buf, tick_size, event_size)
        at = 24 + struct.unpack_from("<I", buf, 20)[0] + 4
        chunks = []
        while True:
            c = r.check(at)
            if c[0] == "end":
                rec.tail, rec.tail_offset = "clean", at
                break
            if c[0] != "ok":
                at = r.resync(rec, at, c)
                if at is None:
                    break
                continue
            _, _, kind, count, nbytes = c
            if kind == BLOCK_TICKS:
                chunks.append(np.frombuffer(buf, dtype=tick_dt, count=count, offset=at + 16).copy())
            elif kind == BLOCK_EVENTS:
                # Copies, never views: the map is closed at the end, and a view would pin it.
                for e in np.frombuffer(buf, dtype=event_dt, count=count, offset=at + 16).copy():
                    k = int(e["kind"])
                    text = bytes(e["text"]).split(b"\0", 1)[0].decode("utf-8", "replace")
                    rec.events.append((int(e["tick"]), kinds[k] if k < len(kinds) else "kind %d" % k, text))
            else:
                rec.unknown_blocks += 1
            rec.blocks += 1
            at += 16 + nbytes + 4
        rec.ticks = np.concatenate(chunks) if chunks else np.zeros(0, dtype=tick_dt)
        if rec.format_version == 2:
            rec.ticks = _widened(rec.ticks)
            rec.tick_dtype = rec.ticks.dtype
    finally:
        if isinstance(buf, mmap.mmap):
            buf.close()
    return rec


def _summary(rec):
    h = rec.header
    t = rec.ticks
    out = ["recording  %s" % rec.path,
           "version    format %d%s, suspd %s" % (rec.format_version,
                                                    " (older: no road_cmd, read as 0)" if rec.format_version < FORMAT_VERSION else "",
                                                    h.get("suspd_version", "?")),
           "backend    %s, %s Hz, start %s" % (h.get("backend", "?"), h.get("rate_hz", "?"), h.get("start_time", "?"))]
    if len(t):
        span = (float(t["t_ns"][-1]) - float(t["t_ns"][0])) * 1e-9
        out.append("ticks      %d (%d..%d), %.3f s" % (len(t), t["tick"][0], t["tick"][-1], span))
    else:
        out.append("ticks      0")
    out.append("events     %d" % len(rec.events))
    out.append("tail       %s%s" % (rec.tail, " (%s)" % rec.message if rec.message else ""))
    out.append("gaps       %s" % (", ".join("%d bytes at offset %d (%s)" % (b, o, why) for o, b, why in rec.gaps) or "none"))
    out.append("")
    out.append("%-12s %-8s %6s  %-6s %14s %14s" % ("field", "type", "offset", "unit", "min", "max"))
    units = {f["name"]: f.get("unit", "") for f in h["tick_record"]["fields"]}
    units.setdefault("road_cmd", "m")  # a version-2 header does not list it
    for name in rec.tick_dtype.names:
        col = t[name]
        lo = hi = "-"
        if len(col):
            finite = col[np.isfinite(col)] if col.dtype.kind == "f" else col
            if len(finite):
                fmt = "%d" if col.dtype.kind in "iu" else "%.6g"
                lo, hi = fmt % finite.min(), fmt % finite.max()
        out.append("%-12s %-8s %6d  %-6s %14s %14s" % (name, rec.tick_dtype.fields[name][0].name,
                                                        rec.tick_dtype.fields[name][1], units.get(name, ""), lo, hi))
    return "\n".join(out)


def main(argv):
    if len(argv) != 2 or argv[1] in ("-h", "--help"):
        print(__doc__.strip())
        return 0 if len(argv) == 2 else 2
    try:
        rec = read(argv[1])
    except NotARecording as e:
        print("suspd_recording: %s" % e, file=sys.stderr)
        return 2
    except OSError as e:
        print("suspd_recording: %s: %s" % (argv[1], e.strerror), file=sys.stderr)
        return 2
    print(_summary(rec))
    return 0 if rec.intact() else 1


if __name__ == "__main__":
    # Piped into head or less: end quietly when the reader goes away, as a shell tool does.
    signal.signal(signal.SIGPIPE, signal.SIG_DFL)
    sys.exit(main(sys.argv))
