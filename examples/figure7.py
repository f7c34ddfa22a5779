#!/usr/bin/env python3
"""The seed paper's Figure 7 from libdose: the dynamic characteristics of a dosing system with a
hydraulic (pump) drive and with a cam drive, on one time axis, written to a PNG.

    python3 examples/figure7.py [OUTPUT.png] [--cycles N]

Run from the source tree after `make` (the binding finds build/libdose.so.1), or with DOSE_LIBRARY
set and python/ on PYTHONPATH. Needs numpy and matplotlib.
"""

import argparse
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
try:
    import dosing
except ImportError:  # running from the source tree without PYTHONPATH
    sys.path.insert(0, os.path.join(HERE, os.pardir, "python"))
    import dosing


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("output", nargs="?", default="figure7.png", help="PNG file to write (figure7.png)")
    parser.add_argument("--cycles", type=int, default=1, help="hydraulic cycles to simulate (1); "
                        "the cam drive runs as many as fit in the same time")
    parser.add_argument("--sample", type=float, default=2e-4, help="sampling interval, s (2e-4)")
    args = parser.parse_args(argv)

    hydraulic = dosing.Model("hydraulic")
    h = hydraulic.simulate(cycles=args.cycles, sample=args.sample)
    cam = dosing.Model("cam")
    cam_cycles = max(1, int(h.t[-1] / cam.run_cycle().duration))  # as many as fit
    cam.reset()
    c = cam.simulate(cycles=cam_cycles, sample=args.sample)

    fig = dosing.plot({"hydraulic drive (gear pump)": h, "cam drive (poly7 law)": c},
                      title="Dynamic characteristics of the dosing system: hydraulic and cam drive "
                            "(libdose %s, default designs)" % dosing.version())
    fig.savefig(args.output, dpi=110)
    for name, traj in (("hydraulic", h), ("cam", c)):
        for k, cycle in enumerate(traj.cycles):
            print("%-9s cycle %d: %7.1f ms, %.3f mL delivered (%.1f %%), p_disp max %.2f MPa"
                  % (name, k + 1, cycle.duration * 1e3, cycle.v_delivered * 1e6,
                     100 * cycle.volumetric_efficiency, cycle.p_disp_max * 1e-6))
    print("wrote", args.output)
    return 0


if __name__ == "__main__":
    sys.exit(main())
