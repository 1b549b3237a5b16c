#!/usr/bin/python3
"""Turn `suspd sim --trace DIR` traces into the paper's six-panel figure (Figs. 4 and 6):
(a) sprung-mass acceleration, (b) sprung-mass deflection x1, (c) RSD, (d) RTF,
(e) road profile, (f) control input (valve voltage), one line per controller.

    sim/plot_traces.py DIR [-o FIGURE.png] [--scenario NAME]
"""
import argparse
import csv
import pathlib
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

PANELS = [
    ("acc", "(a) sprung mass acceleration [m/s²]"),
    ("x1", "(b) sprung mass deflection x1 [m]"),
    ("rsd", "(c) relative suspension deflection [-]"),
    ("rtf", "(d) relative tire force [-]"),
    ("zr", "(e) road profile [m]"),
    ("u", "(f) control input (valve) [V]"),
]
ORDER = ["passive", "smc", "smc-ndob"]
STYLE = {"passive": ("tab:gray", "-"), "smc": ("tab:blue", "--"), "smc-ndob": ("tab:red", "-")}


def load(path):
    cols = {}
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            for k, v in row.items():
                cols.setdefault(k, []).append(float(v))
    return cols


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

    fig, axes = plt.subplots(3, 2, figsize=(12, 9), sharex=True)
    for ax, (key, title) in zip(axes.flat, PANELS):
        for c in ORDER:
            if c not in by_ctrl:
                continue
            d = load(by_ctrl[c])
            colour, ls = STYLE[c]
            ax.plot(d["t"], d[key], ls, color=colour, lw=0.9, label=c)
            if key == "zr":
                break  # the road is the same for every controller
        ax.set_title(title, fontsize=10)
        ax.grid(True, alpha=0.3)
    for ax in axes[-1]:
        ax.set_xlabel("time [s]")
    axes[0][0].legend(loc="upper right", fontsize=9)
    fig.suptitle(f"suspd sim --scenario {scen}")
    fig.tight_layout()
    out = a.output or a.dir / f"{scen}.png"
    fig.savefig(out, dpi=110)
    print(out)


if __name__ == "__main__":
    main()
