#!/usr/bin/env python3
"""Draw the SIL responses (the CSV of build/examples/sil_host; `make check-sil` writes it to
build/sil_response.csv) as one SVG: per drive, the delivered flow of every stroke against the
set point, its error in percent, and the controller's command (hydraulic: stroke rate; cam:
u), with the set-point and pressure steps marked.

Usage: plot_response.py CSV SVG   (docs/sil_response.svg is made so)"""
import csv
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

COMMAND = {"hydraulic": "stroke rate, 1/min", "cam": "motor command u"}
STEPS = {"hydraulic": ("set point 150 -> 200 mL/min", "consumer 6 -> 12 MPa"),
         "cam": ("set point 612 -> 606 mL/min", "consumer 6 -> 8 MPa")}


def read(path):
    """{drive: (columns, (t_setpoint, t_pressure))} from the CSV and its '# drive: steps' lines."""
    lines = open(path).read().splitlines()
    steps = {}
    for line in lines:
        m = re.match(r"# (\w+): steps at t = ([0-9.]+) s \(set point\) and ([0-9.]+) s", line)
        if m:
            steps[m.group(1)] = (float(m.group(2)), float(m.group(3)))
    rows = list(csv.reader(l for l in lines if l and not l.startswith("#")))
    header, data = rows[0], rows[1:]
    result = {}
    for drive in steps:
        mine = [r for r in data if r[0] == drive]
        result[drive] = ({name: [float(r[i]) for r in mine] for i, name in enumerate(header) if i > 0}, steps[drive])
    return result


def panel(axes, drive, d, steps):
    top, middle, bottom = axes
    t = d["t_s"]
    top.step(t, d["setpoint_ml_min"], where="pre", color="0.4", linestyle="--", label="set point")
    top.plot(t, d["flow_true_ml_min"], "o-", markersize=3, label="delivered (model)")
    top.plot(t, d["flow_est_ml_min"], "x", markersize=4, label="controller's estimate")
    top.set_ylabel("flow per stroke, mL/min")
    top.set_title(f"{drive} drive")
    top.legend(loc="best", fontsize=7)
    error = [100.0 * (f - s) / s for f, s in zip(d["flow_true_ml_min"], d["setpoint_ml_min"])]
    middle.plot(t, error, "o-", markersize=3)
    middle.axhspan(-0.1, 0.1, color="C2", alpha=0.15, label="settling band, 0.1 %")
    middle.set_ylim(-1.2, 1.2)
    middle.set_ylabel("delivered - set point, %")
    middle.legend(loc="lower left", fontsize=7)
    bottom.plot(t, d["command"], "o-", markersize=3, color="C2")
    bottom.set_ylabel(COMMAND[drive])
    bottom.set_xlabel("time, s (each point: the end of a stroke)")
    for ax in axes:
        ax.grid(alpha=0.3)
        ax.axvline(steps[0], color="0.4", alpha=0.5)
        ax.axvline(steps[1], color="C3", alpha=0.5)
    for (label, when, color) in ((STEPS[drive][0], steps[0], "0.2"), (STEPS[drive][1], steps[1], "C3")):
        middle.annotate(label, (when, 1.2), xytext=(3, -11), textcoords="offset points", fontsize=7, color=color)


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: plot_response.py CSV SVG")
    data = read(sys.argv[1])
    plt.rcParams["svg.hashsalt"] = "libdose-sil"  # the same SVG for the same CSV
    fig, axes = plt.subplots(3, len(data), figsize=(11, 7), squeeze=False,
                             gridspec_kw={"height_ratios": [2, 1.5, 1]})
    for col, (drive, (d, steps)) in enumerate(data.items()):
        panel([axes[row][col] for row in range(3)], drive, d, steps)
    fig.suptitle("examples/sil: PI flow control against the libdose model, 1 kHz tick")
    fig.tight_layout()
    fig.savefig(sys.argv[2], metadata={"Date": None})


if __name__ == "__main__":
    main()
