#!/usr/bin/env python3
"""A parameter study of the hydraulic drive: delivery pressure x dispenser bore x motor slip.

    python3 examples/sweep_hydraulic.py [STUDY.csv]

runs 7 delivery pressures (2 ... 14 MPa) x 4 bores (14 ... 26 mm) x 4 critical slips of the motor
(0.15 ... 0.6), 112 designs of 2 cycles each, with dosing.sweep on every core, and prints what the
study shows (docs/python.md, "Parameter studies"). With a file name it reads the rows of

    dosesim sweep --vary line.delivery_pressure=2e6:14e6:7 --vary dispenser.bore=0.014:0.026:4 \\
                  --vary motor.critical_slip=0.15:0.6:4 --cycles 2 --out STUDY.csv

instead, which are the same numbers. Every statement printed is computed from the rows.

What it shows:

1. The volumetric efficiency falls in a straight line with the delivery pressure, and faster for
   a small bore. Before the delivery valve opens, the plunger must compress the liquid it holds
   from the supply to the delivery pressure; the volume that takes is lost to the delivery. The
   liquid's bulk modulus and the elastic barrel wall give the chamber an effective modulus
   K = 1 / (1/K_liquid + D/(E S)), and the loss per pascal should be about (1 + V_dead/V_geo)/K:
   the swept volume and the dead volume both have to be compressed, and the dead volume weighs
   more in a small bore. The script fits the slope for each bore and sets this estimate beside it.
2. The cycle time hardly depends on the load: the pump is a displacement machine turned by an
   asynchronous motor near its synchronous speed. A softer motor (larger critical slip) slows
   more under load; the study gives by how much.
3. The mean motor power grows as delivery pressure x swept volume (the hydraulic work p V per
   cycle, plus the friction and the losses); the script gives the work ratio E_motor / (p V_out).
"""
import csv
import math
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "python"))
os.environ.setdefault("DOSE_LIBRARY", os.path.join(HERE, "..", "build", "libdose.so.1"))

import dosing  # noqa: E402

PRESSURES = (2e6, 14e6, 7)
BORES = (0.014, 0.026, 4)
SLIPS = (0.15, 0.6, 4)
NAMES = ("line.delivery_pressure", "dispenser.bore", "motor.critical_slip")


def rows_from_sweep():
    table = dosing.sweep("hydraulic", vary=dict(zip(NAMES, (PRESSURES, BORES, SLIPS))), cycles=2)
    return {name: np.asarray(table[name]) for name in table}


def rows_from_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    out = {}
    for name in rows[0]:
        values = [r[name] for r in rows]
        try:
            out[name] = np.array([float(v) if v != "" else math.nan for v in values])
        except ValueError:
            out[name] = np.array(values, dtype=object)
    return out


def effective_modulus(m):
    """1 / (1/K_liquid + D/(E S)): the liquid and the elastic barrel in series."""
    wall = m["dispenser.bore"] / (m["dispenser.wall_modulus"] * m["dispenser.wall_thickness"])
    return 1.0 / (1.0 / m["dispenser.liquid_modulus"] + wall)


def main():
    r = rows_from_csv(sys.argv[1]) if len(sys.argv) > 1 else rows_from_sweep()
    p, bore, slip = (r[n] for n in NAMES)
    ok = r["status"] == "ok"
    print("%d designs, %d ran all their cycles; statuses: %s" % (
        len(p), ok.sum(), ", ".join("%s %d" % (s, (r["status"] == s).sum()) for s in sorted(set(r["status"])))))

    print("\n1. Volumetric efficiency against delivery pressure (last cycle, all slips pooled)")
    print("   bore mm   eta_V at 2 MPa   at 14 MPa   loss per MPa, fitted   (1 + V_dead/V_geo)/K   R^2")
    m = dosing.Model("hydraulic")
    for b in np.unique(bore):
        sel = ok & (bore == b)
        x, y = p[sel] - m["line.supply_pressure"], r["volumetric_efficiency"][sel]
        slope, intercept = np.polyfit(x, y, 1)
        fit = slope * x + intercept
        r2 = 1.0 - np.sum((y - fit) ** 2) / np.sum((y - y.mean()) ** 2)
        m["dispenser.bore"] = b
        v_geo = r["v_geometric"][sel][0]
        estimate = (1.0 + m["dispenser.dead_volume"] / v_geo) / effective_modulus(m)
        print("   %7.1f   %14.5f   %9.5f   %20.3e   %20.3e   %.5f" % (
            b * 1e3, y[p[sel] == p.min()].mean(), y[p[sel] == p.max()].mean(), -slope * 1e6, estimate * 1e6, r2))

    print("\n2. Cycle duration (s) against delivery pressure and critical slip (bore 22 mm)")
    b = np.unique(bore)[2]
    slips = np.unique(slip)
    print("   p MPa  " + "".join("   s_k %.2f" % s for s in slips))
    for pv in np.unique(p):
        cells = [r["duration"][ok & (bore == b) & (p == pv) & (slip == s)][0] for s in slips]
        print("   %5.1f  " % (pv * 1e-6) + "".join("   %9.4f" % c for c in cells))
    low, high = p.min(), p.max()
    for s in (slips[0], slips[-1]):
        d_low = r["duration"][ok & (bore == b) & (p == low) & (slip == s)][0]
        d_high = r["duration"][ok & (bore == b) & (p == high) & (slip == s)][0]
        print("   critical slip %.2f: %.2f %% longer at %.0f MPa than at %.0f MPa" % (
            s, 100.0 * (d_high / d_low - 1.0), high * 1e-6, low * 1e-6))
    first = np.nanmax(np.abs(r["duration"][ok] - r["first.duration"][ok]) / r["duration"][ok])
    print("   the first cycle (from rest) differs from the second by at most %.2f %% in duration" % (100 * first))

    print("\n3. Energy: the motor's energy per cycle against the hydraulic work p V_out")
    ratio = r["e_motor"][ok] / ((p[ok] - m["line.supply_pressure"]) * r["v_delivered"][ok])
    for pv in (low, high):
        sel = p[ok] == pv
        print("   at %4.1f MPa: E_motor / (p V_out) from %.2f to %.2f (mean power %.1f ... %.1f W)" % (
            pv * 1e-6, ratio[sel].min(), ratio[sel].max(), r["mean_power"][ok][sel].min(),
            r["mean_power"][ok][sel].max()))


if __name__ == "__main__":
    main()
