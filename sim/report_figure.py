"""The paper's six-panel figure (Figs. 4 and 6) of any set of traces:
(a) sprung-mass acceleration, (b) sprung-mass deflection x1, (c) RSD, (d) RTF,
(e) road profile, (f) control input (valve voltage), the traces overlaid.

`suspd report REC... --png FILE` (and `--save`) runs it on a manifest it writes (JSON:
"title", "traces", each {"label", "controller", "csv"}, and optionally "time_from", what
the time axis counts from, and "colour_by": "controller", one colour per controller, as
for an experiment's overlay; CSV columns t,acc,x1,rsd,rtf,zr,u, a NaN column where the
recording has no such channel):

    python3 report_figure.py MANIFEST.json -o FIGURE.png

sim/plot_traces.py draws `suspd sim --trace` directories with the same code (draw()).
Exit status: 0 written, 2 bad input, 3 matplotlib is not installed.
"""
import argparse
import csv
import json
import math
import pathlib
import sys

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    sys.stderr.write("report_figure: matplotlib is not installed (Debian: apt install python3-matplotlib)\n")
    sys.exit(3)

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
LINESTYLE = {"passive": ":", "smc": "--", "smc-ndob": "-"}


def load(path):
    """A CSV file as {column: [floats]} (nan kept)."""
    cols = {}
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            for k, v in row.items():
                cols.setdefault(k, []).append(float(v))
    return cols


def draw(runs, out, title, road_once=False):
    """runs: [(label, columns, colour, linestyle)]. road_once: the road of the first run only
    (the same road under every run, as in `suspd sim`)."""
    fig, axes = plt.subplots(3, 2, figsize=(12, 9), sharex=True)
    for ax, (key, panel) in zip(axes.flat, PANELS):
        for i, (label, d, colour, ls) in enumerate(runs):
            y = d.get(key)
            if y is None or all(math.isnan(v) for v in y):
                continue  # the recording has no such channel
            ax.plot(d["t"], y, ls, color=colour, lw=0.9, label=label)
            if key == "zr" and road_once:
                break
        ax.set_title(panel, fontsize=10)
        ax.grid(True, alpha=0.3)
    for ax in axes[-1]:
        ax.set_xlabel("time [s]")
    if runs:
        axes[0][0].legend(loc="upper right", fontsize=8)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(out, dpi=110, format="png")  # exactly `out`, whatever its suffix
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("manifest", type=pathlib.Path, help="JSON manifest of the traces")
    ap.add_argument("-o", "--output", type=pathlib.Path, required=True, help="PNG to write")
    a = ap.parse_args()
    try:
        man = json.loads(a.manifest.read_text())
        base = a.manifest.parent
        runs = []
        colours = plt.rcParams["axes.prop_cycle"].by_key().get("color", ["k"])
        by_controller = man.get("colour_by") == "controller"
        for i, tr in enumerate(man["traces"]):
            controller = tr.get("controller")
            colour, ls = colours[i % len(colours)], LINESTYLE.get(controller, "-.")
            if by_controller and controller in STYLE:
                colour, ls = STYLE[controller]
            label = str(tr["label"])
            if controller and controller not in label:
                label = f"{controller}: {label}"  # the legend always says the controller
            runs.append((label, load(base / tr["csv"]), colour, ls))
    except (OSError, ValueError, KeyError, TypeError) as e:
        sys.stderr.write(f"report_figure: {a.manifest}: {e}\n")
        sys.exit(2)
    time_from = man.get("time_from", "each segment's start")
    title = f"{man.get('title', 'suspd report')} (time from {time_from})"
    try:
        draw(runs, a.output, title)
    except OSError as e:
        sys.stderr.write(f"report_figure: {a.output}: {e}\n")
        sys.exit(2)


if __name__ == "__main__":
    main()
