#!/usr/bin/env python3
"""bench/simulate.py: recording a trajectory from Python against running the cycle (issue 15).

For each drive's default design, one cycle (the model going on from the last, as Model.run does):
  - run_cycle: Model.run_cycle, nothing recorded (the floor a recording is measured against);
  - simulate: Model.simulate(cycles=1, sample=1e-4), the samples written by the library's recorder
    (dose_set_recorder) into numpy arrays, no Python call per sample;
  - observer: the way simulate() recorded before the recorder (libdose 1.1), a ctypes observer at
    the same interval copying each dose_sample_t into numpy chunks (one Python call and one
    memmove per sample), for the side by side.
Each figure is the median of REPEAT x ROUNDS calls, each timed alone, in rounds of ROUNDS calls of
each kind in turn: the median is the cost of a call whose arrays come from memory the process has
used before; the first call of a round can pay several milliseconds more on a machine where
fresh pages are slow to fault in (a cycle's record at 1e-4 s is 2.8 MB for the hydraulic drive).

Run from the repository after `make`:
    python3 bench/simulate.py
"""
import ctypes
import os
import statistics
import sys
import time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "python"))
os.environ.setdefault("DOSE_LIBRARY", os.path.join(ROOT, "build", "libdose.so.1"))

import numpy as np  # noqa: E402

import dosing  # noqa: E402
from dosing import _lib  # noqa: E402

REPEAT = 5
ROUNDS = 10
SAMPLE = 1e-4


def observer_simulate(model, interval, first=8192):
    """One cycle recorded the way simulate() did before the recorder: a ctypes observer copying each
    dose_sample_t into growing numpy chunks (one Python call and one memmove per sample)."""
    dtype = np.dtype(_lib.Sample)
    size, memmove = dtype.itemsize, ctypes.memmove
    chunks, state = [], {"buf": np.empty(first, dtype), "n": 0}
    state["base"] = state["buf"].ctypes.data

    def observer(address, user):
        if state["n"] == len(state["buf"]):
            chunks.append(state["buf"])
            state["buf"] = np.empty(2 * len(state["buf"]), dtype)
            state["base"], state["n"] = state["buf"].ctypes.data, 0
        memmove(state["base"] + state["n"] * size, address, size)
        state["n"] += 1
        return 0

    fn = _lib.OBSERVER_FN(observer)
    model._cdll.dose_set_observer(model._handle, fn, None, interval)
    model.run_cycle()
    model._cdll.dose_set_observer(model._handle, _lib.OBSERVER_FN(), None, 0.0)
    return np.concatenate(chunks + [state["buf"][:state["n"]]])


def call_times(fn, n):
    """The times of n calls of fn, each measured alone."""
    times = []
    for _ in range(n):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return times


def main():
    print("| drive | samples/cycle | run_cycle ms | simulate ms | ratio | Python observer ms | ratio |")
    print("|---|---|---|---|---|---|---|")
    for drive in ("hydraulic", "cam"):
        plain, recorded, observed = dosing.Model(drive), dosing.Model(drive), dosing.Model(drive)
        n = recorded.simulate(cycles=1, sample=SAMPLE).n
        times = {"run": [], "sim": [], "obs": []}
        for _ in range(REPEAT):
            times["run"] += call_times(plain.run_cycle, ROUNDS)
            times["sim"] += call_times(lambda: recorded.simulate(cycles=1, sample=SAMPLE), ROUNDS)
            times["obs"] += call_times(lambda: observer_simulate(observed, SAMPLE), ROUNDS)
        best = {name: statistics.median(t) for name, t in times.items()}
        print("| %s | %d | %.3f | %.3f | %.2f | %.3f | %.2f |" % (
            drive, n, 1e3 * best["run"], 1e3 * best["sim"], best["sim"] / best["run"], 1e3 * best["obs"],
            best["obs"] / best["run"]))


if __name__ == "__main__":
    main()
