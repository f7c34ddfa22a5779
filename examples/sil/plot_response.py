#!/usr/bin/env python3
"""Draw the SIL response (the CSV of build/examples/sil_host, `make check-sil` writes it to
build/sil_response.csv) as an SVG: the delivered flow of every stroke against the set point,
and the stroke-rate command, with the consumer's pressure step marked.

Usage: plot_response.py CSV SVG   (docs/sil_response.svg is made so)"""
import csv
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def read(path):
    lines = open(path).read().splitlines()
    steps = [float(v) for v in re.findall(r"([0-9.]+) s \(", next(l for l in lines if l.startswith("# steps")))]
    rows = list(csv.reader(l for l in lines if l and not l.startswith("#")))
    header, data = rows[0], rows[1:]
    return {name: [float(r[i]) for r in data] for i, name in enumerate(header)}, steps


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: plot_response.py CSV SVG")
    d, (t_setpoint, t_pressure) = read(sys.argv[1])
    plt.rcParams["svg.hashsalt"] = "libdose-sil"  # the same SVG for the same CSV
    fig, (top, middle, bottom) = plt.subplots(3, 1, sharex=True, figsize=(8, 7),
                                              gridspec_kw={"height_ratios": [2, 1.5, 1]})
    t = d["t_s"]
    top.step(t, d["setpoint_ml_min"], where="pre", color="0.4", linestyle="--", label="set point")
    top.plot(t, d["flow_true_ml_min"], "o-", markersize=3, label="delivered (model)")
    top.plot(t, d["flow_est_ml_min"], "x", markersize=4, label="controller's estimate")
    top.set_ylabel("flow per stroke, mL/min")
    top.legend(loc="upper left", fontsize=8)
    error = [100.0 * (f - s) / s for f, s in zip(d["flow_true_ml_min"], d["setpoint_ml_min"])]
    middle.plot(t, error, "o-", markersize=3)
    middle.axhspan(-0.1, 0.1, color="C2", alpha=0.15, label="settling band, 0.1 %")
    middle.set_ylim(-1.2, 1.2)
    middle.set_ylabel("delivered - set point, %")
    middle.legend(loc="lower left", fontsize=8)
    bottom.plot(t, d["rate_per_min"], "o-", markersize=3, color="C2")
    bottom.set_ylabel("stroke rate, 1/min")
    bottom.set_xlabel("time, s (each point: the end of a stroke)")
    for ax in (top, middle, bottom):
        ax.grid(alpha=0.3)
        ax.axvline(t_setpoint, color="0.4", alpha=0.5)
        ax.axvline(t_pressure, color="C3", alpha=0.5)
    middle.annotate("set point 150 -> 200 mL/min", (t_setpoint, 1.2), xytext=(4, -12), textcoords="offset points", fontsize=8)
    middle.annotate("consumer pressure 6 -> 12 MPa", (t_pressure, 1.2), xytext=(4, -12), textcoords="offset points",
                    color="C3", fontsize=8)
    fig.suptitle("examples/sil: PI stroke-rate control of the hydraulic pump, 1 kHz tick")
    fig.tight_layout()
    fig.savefig(sys.argv[2], metadata={"Date": None})


if __name__ == "__main__":
    main()
