"""dosesim optimize on the worked example's cam problem (examples/cam_design.sh, harmonic law): evaluations
per second at --jobs 1 and 2, the optimum against the best of Latin hypercubes of 500 and 1000 designs of the
same box, and dosing.optimize (scipy) on the same problem.

    python3 bench/optimize.py        (after make; DOSESIM, DOSE_LIBRARY and PYTHONPATH as make check sets them)
"""
import csv
import os
import random
import subprocess
import sys
import tempfile
import time

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), ".."))
DOSESIM = os.environ.get("DOSESIM", os.path.join(ROOT, "build", "dosesim"))
sys.path.insert(0, os.path.join(ROOT, "python"))
import dosing  # noqa: E402

SPACE = [("gear.ratio", 5.0, 30.0), ("plunger.stroke", 0.01, 0.035), ("dispenser.bore", 0.015, 0.035)]
LAW, CYCLES, TOLERANCE, LIMIT, TARGET = "harmonic", 2, 0.01, 7.5e6, 6e-6


def optimize(jobs, budget, log):
    args = [DOSESIM, "optimize", "--drive", "cam", "--set", "cam.law=" + LAW, "--cycles", str(CYCLES),
            "--minimize", "duration", "--target-dose", str(TARGET), "--subject-to", f"dose_error <= {TOLERANCE}",
            "--subject-to", f"p_disp_max <= {LIMIT}", "--budget", str(budget), "--jobs", str(jobs), "--log", log]
    for name, lo, hi in SPACE:
        args += ["--vary", f"{name}={lo}:{hi}"]
    start = time.perf_counter()
    subprocess.run(args, check=True, capture_output=True)
    seconds = time.perf_counter() - start
    with open(log, newline="") as f:
        rows = list(csv.DictReader(f))
    best = min(float(r["duration"]) for r in rows if r["feasible"] == "1")
    return seconds, len(rows), best


def feasible_duration(values):
    try:
        m = dosing.Model("cam", params={"cam.law": LAW, **dict(zip([n for n, _, _ in SPACE], values))})
        m.validate()
        cycles = [m.run_cycle() for _ in range(CYCLES)]
    except dosing.DoseError:
        return None
    last = cycles[-1]
    if any(c.flags & 3 for c in cycles) or abs(last.v_delivered - TARGET) / TARGET > TOLERANCE or last.p_disp_max > LIMIT:
        return None
    return last.duration


def hypercube(n, seed):
    rng = random.Random(seed)
    columns = []
    for _, lo, hi in SPACE:
        cells = list(range(n))
        rng.shuffle(cells)
        columns.append([lo + (c + rng.random()) / n * (hi - lo) for c in cells])
    start = time.perf_counter()
    found = [d for d in (feasible_duration(v) for v in zip(*columns)) if d is not None]
    return time.perf_counter() - start, len(found), min(found) if found else float("nan")


def main():
    d = tempfile.mkdtemp()
    print(f"cam problem, {LAW} law: least duration, dose within {TOLERANCE:.0%} of 6 mL, p_disp_max <= 7.5 MPa")
    print(f"{'method':34s} {'evaluations':>11s} {'seconds':>8s} {'evals/s':>8s} {'best duration, ms':>18s}")
    one = optimize(1, 300, os.path.join(d, "one.csv"))
    two = optimize(2, 300, os.path.join(d, "two.csv"))
    for label, (s, n, best) in (("dosesim optimize --jobs 1", one), ("dosesim optimize --jobs 2", two)):
        print(f"{label:34s} {n:11d} {s:8.2f} {n / s:8.0f} {best * 1e3:18.2f}")
    print(f"{'  speed-up on 2 jobs':34s} {one[0] / two[0]:31.2f}")
    for n in (500, 1000):
        s, nfeasible, best = hypercube(n, 20261217)
        print(f"{'Latin hypercube (' + str(nfeasible) + ' feasible)':34s} {n:11d} {s:8.2f} {n / s:8.0f} {best * 1e3:18.2f}")
    start = time.perf_counter()
    r = dosing.optimize({"drive": "cam", "cam.law": LAW}, vary={n: (lo, hi) for n, lo, hi in SPACE},
                        minimize="duration", target_dose=TARGET, cycles=CYCLES, budget=300,
                        subject_to=[f"dose_error <= {TOLERANCE}", f"p_disp_max <= {LIMIT}"])
    s = time.perf_counter() - start
    print(f"{'dosing.optimize (scipy COBYLA)':34s} {r.nevals:11d} {s:8.2f} {r.nevals / s:8.0f} {r.criterion * 1e3:18.2f}")


if __name__ == "__main__":
    main()
