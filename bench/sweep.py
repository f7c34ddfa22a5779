#!/usr/bin/env python3
"""bench/sweep.py: the throughput of parameter studies (issue 16), figures side by side.

  - dosesim sweep at --jobs 1 and --jobs 2, and dosesim-mpi at 1, 2, 3 ranks (oversubscribed),
    for the default hydraulic and cam designs: designs per second, and the scaling efficiency
    rate(jobs 2) / (2 rate(jobs 1));
  - the sweep's overhead at --jobs 1 over bench/sweep_loop (a bare C loop of dose_run_cycle on
    the same designs): the program's start, the rows, the journal and the file included;
  - dosing.sweep with threads against the same designs in a plain Python loop.

Run from the repository after `make` and `make build/bench/sweep_loop`:
    python3 bench/sweep.py [N_BORE N_PRESSURE CYCLES]     (default 20 20 2: 400 designs)
Each figure is the best of REPEAT runs (the machine may be shared).
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
BUILD = os.path.join(ROOT, "build")
DOSESIM = os.path.join(BUILD, "dosesim")
DOSESIM_MPI = os.path.join(BUILD, "dosesim-mpi")
LOOP = os.path.join(BUILD, "bench", "sweep_loop")
REPEAT = 3
sys.path.insert(0, os.path.join(ROOT, "python"))
os.environ.setdefault("DOSE_LIBRARY", os.path.join(BUILD, "libdose.so.1"))


def best(fn):
    return min(fn() for _ in range(REPEAT))


def timed(cmd, cwd):
    t0 = time.monotonic()
    subprocess.run(cmd, cwd=cwd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.monotonic() - t0


def main():
    nb, np_, cycles = (int(a) for a in (sys.argv[1:4] if len(sys.argv) >= 4 else (20, 20, 2)))
    n = nb * np_
    study = ["--vary", "dispenser.bore=0.016:0.024:%d" % nb, "--vary", "line.delivery_pressure=3e6:8e6:%d" % np_,
             "--cycles", str(cycles), "--quiet"]
    tmp = tempfile.mkdtemp(prefix="bench-sweep-")
    print("%d designs x %d cycles, best of %d, %d cores" % (n, cycles, REPEAT, os.cpu_count() or 1))
    print("%-10s %-26s %10s %10s" % ("drive", "runner", "time, s", "designs/s"))
    try:
        for drive in ("hydraulic", "cam"):
            args = ["--drive", drive] + study
            out = os.path.join(tmp, "s.csv")
            loop = best(lambda: float(re.search(r"in ([0-9.]+) s", subprocess.run(
                [LOOP, drive, str(nb), str(np_), str(cycles)], capture_output=True, text=True,
                check=True).stdout).group(1)))
            rates = {}
            for jobs in (1, 2):
                t = best(lambda: timed([DOSESIM, "sweep", *args, "--jobs", str(jobs), "--out", out], tmp))
                rates[jobs] = n / t
                print("%-10s %-26s %10.3f %10.1f" % (drive, "dosesim sweep --jobs %d" % jobs, t, n / t))
            print("%-10s %-26s %10.3f %10.1f" % (drive, "bare C loop (sweep_loop)", loop, n / loop))
            if os.path.exists(DOSESIM_MPI) and shutil.which("mpirun"):
                # mpirun's start of the job is timed on a study of one design and set apart
                for ranks in (1, 2, 3):
                    mpi = ["mpirun", "-np", str(ranks), "--oversubscribe", "--allow-run-as-root", DOSESIM_MPI, "sweep"]
                    t = best(lambda: timed([*mpi, *args, "--out", out], tmp))
                    t0 = best(lambda: timed([*mpi, "--drive", drive, "--vary", "dispenser.bore=0.02", "--cycles", "1",
                                             "--quiet", "--out", out], tmp))
                    print("%-10s %-26s %10.3f %10.1f   (%.1f/s after the job's start of %.2f s)" % (
                        drive, "dosesim-mpi, %d rank%s" % (ranks, "s" * (ranks > 1)), t, n / t, n / max(t - t0, 1e-9),
                        t0))
            print("%-10s scaling efficiency on 2 cores: %.2f; overhead of --jobs 1 over the bare loop: %+.1f%%" % (
                drive, rates[2] / (2 * rates[1]), 100.0 * (n / rates[1] - loop) / loop))
        python_threads(nb, np_, cycles)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def python_threads(nb, np_, cycles):
    import dosing
    vary = {"dispenser.bore": (0.016, 0.024, nb), "line.delivery_pressure": (3e6, 8e6, np_)}
    names, designs = dosing.study._designs_of(vary, None, 1, None)

    def plain_loop():
        t0 = time.monotonic()
        for values in designs:
            m = dosing.Model("hydraulic", params=dict(zip(names, values)))
            m.run(cycles)
            m.close()
        return time.monotonic() - t0

    def threads(jobs):
        t0 = time.monotonic()
        dosing.sweep("hydraulic", vary=vary, cycles=cycles, jobs=jobs)
        return time.monotonic() - t0

    n = len(designs)
    t_loop = best(plain_loop)
    print("%-10s %-26s %10.3f %10.1f" % ("hydraulic", "Python plain loop", t_loop, n / t_loop))
    for jobs in (1, 2):
        t = best(lambda: threads(jobs))
        print("%-10s %-26s %10.3f %10.1f   (%.2f x the plain loop)" % (
            "hydraulic", "dosing.sweep, %d thread%s" % (jobs, "s" * (jobs > 1)), t, n / t, t_loop / t))


if __name__ == "__main__":
    main()
