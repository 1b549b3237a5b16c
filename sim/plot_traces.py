#!/usr/bin/python3
"""Turn `suspd sim --trace DIR` traces into the paper's six-panel figure (Figs. 4 and 6):
(a) sprung-mass acceleration, (b) sprung-mass deflection x1, (c) RSD, (d) RTF,
(e) road profile, (f) control input (valve voltage), one line per controller.

    sim/plot_traces.py DIR [-o FIGURE.png] [--scenario NAME]
"""
import argparse
import pathlib
import sys

sys.dont_write_bytecode = True  # no __pycache__ left in the source tree
sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from report_figure import ORDER, STYLE, draw, load  # noqa: E402  (the same figure as `suspd report --png`)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("dir", type=pathlib.Path, help="directory written by suspd sim --trace")
    ap.add_argument("-o", "--output", type=pathlib.Path, help="PNG to write (default DIR/<scenario>.png)")
    ap.add_argument("--scenario", help="scenario name prefix of the CSV files (default: the only one)")
    a = ap.parse_args()

    files = sorted(a.dir.glob("*.csv"))
    runs = {}
    for f in files:
        stem = f.stem
        for c in sorted(ORDER, key=len, reverse=True):
            if stem.endswith("-" + c):
                scen = stem[: -len(c) - 1]
                if a.scenario is None or scen == a.scenario:
                    runs.setdefault(scen, {})[c] = f
                break
    if not runs:
        sys.exit(f"plot_traces: no traces in {a.dir}")
    if len(runs) > 1 and a.scenario is None:
        sys.exit(f"plot_traces: several scenarios in {a.dir} ({', '.join(runs)}); pick one with --scenario")
    scen, by_ctrl = next(iter(runs.items()))

    runs = []
    for c in ORDER:
        if c in by_ctrl:
            colour, ls = STYLE[c]
            runs.append((c, load(by_ctrl[c]), colour, ls))
    out = a.output or a.dir / f"{scen}.png"
    draw(runs, out, f"suspd sim --scenario {scen}", road_once=True)
    print(out)


if __name__ == "__main__":
    main()
