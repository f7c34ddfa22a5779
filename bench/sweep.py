#!/usr/bin/env python3
"""bench/sweep.py: the throughput of parameter studies (issue 16), figures side by side.

  - dosesim sweep at --jobs 1 and --jobs 2, and dosesim-mpi at 1, 2, 3 ranks (oversubscribed),
    for the default hydraulic and cam designs: designs per second, and the scaling efficiency
    rate(jobs 2) / (2 rate(jobs 1));
  - the sweep's overhead at --jobs 1 over bench/sweep_loop (a bare C loop of dose_run_cycle on
    the same designs): the program's start, the rows, the journal and the file included; in time,
    and (when valgrind is installed) in instructions executed, counted by callgrind on a study of
    100 designs, which no other load on the machine disturbs;
  - dosing.sweep with threads against the same designs in a plain Python loop.

Run from the repository after `make` and `make build/bench/sweep_loop`:
    python3 bench/sweep.py [N_BORE N_PRESSURE CYCLES]     (default 20 20 2: 400 designs)
Each figure is the best of REPEAT runs, the runs of the compared programs interleaved. Beside the
wall-clock time, the CPU time (user + system of the process and its threads) is given: on a
shared machine it is the steadier measure of the work a runner adds, while the scaling needs the
wall clock and idle cores.
"""
import os
import re
import resource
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
REPEAT = 5
sys.path.insert(0, os.path.join(ROOT, "python"))
os.environ.setdefault("DOSE_LIBRARY", os.path.join(BUILD, "libdose.so.1"))


def best(fn):
    return min(fn() for _ in range(REPEAT))


def timed(cmd, cwd):
    """(wall, cpu) seconds of one run of cmd."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.monotonic()
    subprocess.run(cmd, cwd=cwd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    wall = time.monotonic() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def best_interleaved(commands, cwd):
    """The least wall and the least CPU time of each command, over REPEAT rounds of all of them."""
    walls = [[] for _ in commands]
    cpus = [[] for _ in commands]
    for _ in range(REPEAT):
        for k, cmd in enumerate(commands):
            wall, cpu = timed(cmd, cwd)
            walls[k].append(wall)
            cpus[k].append(cpu)
    return [(min(w), min(c)) for w, c in zip(walls, cpus)]


def main():
    nb, np_, cycles = (int(a) for a in (sys.argv[1:4] if len(sys.argv) >= 4 else (20, 20, 2)))
    n = nb * np_
    study = ["--vary", "dispenser.bore=0.016:0.024:%d" % nb, "--vary", "line.delivery_pressure=3e6:8e6:%d" % np_,
             "--cycles", str(cycles), "--quiet"]
    tmp = tempfile.mkdtemp(prefix="bench-sweep-")
    print("%d designs x %d cycles, best of %d, %d cores" % (n, cycles, REPEAT, os.cpu_count() or 1))
    print("%-10s %-26s %8s %10s %12s" % ("drive", "runner", "wall, s", "designs/s", "CPU ms/design"))
    line = "%-10s %-26s %8.3f %10.1f %12.3f"
    try:
        for drive in ("hydraulic", "cam"):
            args = ["--drive", drive] + study
            out = os.path.join(tmp, "s.csv")
            commands = [[LOOP, drive, str(nb), str(np_), str(cycles)]] + [
                [DOSESIM, "sweep", *args, "--jobs", str(jobs), "--out", out] for jobs in (1, 2)]
            (loop_wall, loop_cpu), (w1, c1), (w2, c2) = best_interleaved(commands, tmp)
            print(line % (drive, "bare C loop (sweep_loop)", loop_wall, n / loop_wall, 1e3 * loop_cpu / n))
            print(line % (drive, "dosesim sweep --jobs 1", w1, n / w1, 1e3 * c1 / n))
            print(line % (drive, "dosesim sweep --jobs 2", w2, n / w2, 1e3 * c2 / n))
            if os.path.exists(DOSESIM_MPI) and shutil.which("mpirun"):
                # mpirun's start of the job is timed on a study of one design and set apart
                for ranks in (1, 2, 3):
                    mpi = ["mpirun", "-np", str(ranks), "--oversubscribe", "--allow-run-as-root", DOSESIM_MPI, "sweep"]
                    (t, _), (t0, _) = best_interleaved([[*mpi, *args, "--out", out],
                                                        [*mpi, "--drive", drive, "--vary", "dispenser.bore=0.02",
                                                         "--cycles", "1", "--quiet", "--out", out]], tmp)
                    print("%-10s %-26s %8.3f %10.1f   (%.1f/s after the job's start of %.2f s)" % (
                        drive, "dosesim-mpi, %d rank%s" % (ranks, "s" * (ranks > 1)), t, n / t,
                        n / max(t - t0, 1e-9), t0))
            print("%-10s scaling efficiency on 2 cores, wall: %.2f (CPU per design, jobs 1 / jobs 2: %.2f); "
                  "overhead of --jobs 1 over the bare loop: wall %+.1f%%, CPU %+.1f%%" % (
                      drive, w1 / (2 * w2), c1 / c2, 100.0 * (w1 - loop_wall) / loop_wall,
                      100.0 * (c1 - loop_cpu) / loop_cpu))
            pair_wall = best(lambda: pair_of_loops(drive, nb, np_, cycles, tmp))
            ceiling = loop_wall / (2 * pair_wall)
            print("%-10s the machine's own ceiling: two bare loops at once, each on half the designs, %.3f s: "
                  "efficiency %.2f; the sweep's --jobs 2 reaches %.2f of it" % (
                      drive, pair_wall, ceiling, (w1 / (2 * w2)) / ceiling))
        if shutil.which("valgrind"):
            instructions(tmp)
        python_threads(nb, np_, cycles)
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


def pair_of_loops(drive, nb, np_, cycles, cwd):
    """Wall time of two independent bare loops run at once, each on half the bore axis: what two
    processes that share nothing get from this machine's two cores (its caches, memory bus and
    clock under load), the ceiling any runner's scaling is held against."""
    half = [nb // 2, nb - nb // 2]
    t0 = time.monotonic()
    runs = [subprocess.Popen([LOOP, drive, str(h), str(np_), str(cycles)], cwd=cwd,
                             stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL) for h in half]
    for r in runs:
        if r.wait() != 0:
            raise RuntimeError("sweep_loop failed")
    return time.monotonic() - t0


def callgrind_instructions(cmd, cwd):
    r = subprocess.run(["valgrind", "--tool=callgrind", "--callgrind-out-file=/dev/null", *cmd], cwd=cwd,
                       capture_output=True, text=True, check=True)
    return int(re.search(r"Collected : (\d+)", r.stderr).group(1))


def instructions(tmp):
    """Instructions of the bare loop and of dosesim sweep --jobs 1 on 10 x 10 designs, 2 cycles."""
    study = ["--vary", "dispenser.bore=0.016:0.024:10", "--vary", "line.delivery_pressure=3e6:8e6:10",
             "--cycles", "2", "--quiet", "--jobs", "1", "--out", os.path.join(tmp, "i.csv")]
    for drive in ("hydraulic", "cam"):
        loop = callgrind_instructions([LOOP, drive, "10", "10", "2"], tmp)
        sweep = callgrind_instructions([DOSESIM, "sweep", "--drive", drive, *study], tmp)
        print("%-10s instructions for 100 designs (callgrind): bare loop %.4g, dosesim sweep --jobs 1 %.4g: "
              "overhead %+.1f%%" % (drive, loop, sweep, 100.0 * (sweep - loop) / loop))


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
    times = {"loop": [], 1: [], 2: []}
    for _ in range(REPEAT):  # interleaved, as above
        times["loop"].append(plain_loop())
        for jobs in (1, 2):
            times[jobs].append(threads(jobs))
    t_loop = min(times["loop"])
    print("%-10s %-26s %8.3f %10.1f" % ("hydraulic", "Python plain loop", t_loop, n / t_loop))
    for jobs in (1, 2):
        t = min(times[jobs])
        print("%-10s %-26s %8.3f %10.1f   (%.2f x the plain loop)" % (
            "hydraulic", "dosing.sweep, %d thread%s" % (jobs, "s" * (jobs > 1)), t, n / t, t_loop / t))


if __name__ == "__main__":
    main()
