"""Parameter studies from Python: :func:`sweep`, the counterpart of ``dosesim sweep``.

``dosing.sweep(base, vary=..., cycles=...)`` runs every design of a study and returns one row a
design with the columns of ``dosesim sweep``'s CSV: ``index``, the varied parameters, ``status``
(ok, invalid, stalled, step_cap, failed), ``message``, ``cycles`` (cycles run to their end), the last
cycle's figures and the first cycle's, prefixed ``first.``. SI units; ``UNITS`` (and the DataFrame's
``attrs["units"]``) name them.

The designs are those the command line makes from the same axes: a grid axis ``(lo, hi, n)`` or
``(lo, hi, n, "log")`` has the values ((n-1-k) lo + k hi) / (n-1), listed values are taken as they
are, several axes make the full grid with the first varying slowest, and ``lhs=N`` draws the same
Latin hypercube (splitmix64 from ``seed``) over ``(lo, hi)`` or ``(lo, hi, "log")`` ranges as
``--lhs N --seed S``. So a study run here and with ``dosesim sweep`` gives the same numbers.

Designs run in threads by default (ctypes releases the GIL in every C call, so they run in
parallel); ``executor`` takes any :class:`concurrent.futures.Executor` instead, e.g. a Dask
distributed client's ``client.get_executor()``. For executors in other processes the base (its
hooks included) must pickle: a drive name, a dict, or a Model whose hooks are module-level
functions.
"""

import concurrent.futures
import ctypes
import math
import os
from collections.abc import Mapping

from . import _lib
from .errors import EMAXSTEPS, ESTALL, DoseError
from .model import Model, _CYCLE_FIELDS, _numpy, param_info

__all__ = ["sweep", "DEFAULT_MAX_STEPS", "STATUS_WORDS"]

#: Integration steps one design may take, all its cycles together (dosesim sweep --max-steps).
DEFAULT_MAX_STEPS = 500000
STATUS_WORDS = ("ok", "invalid", "stalled", "step_cap", "failed")

_FIGURES = ["flags"] + [name for name in _CYCLE_FIELDS if name != "flags"]
_COUNTS = {"flags", "nsteps", "nrejected", "nfev", "nevents", "njac", "ndecomp"}
_FIGURE_UNITS = {"t_start": "s", "duration": "s", "forward_duration": "s", "v_delivered": "m^3",
                 "v_intake": "m^3", "v_geometric": "m^3", "volumetric_efficiency": "1",
                 "p_disp_max": "Pa", "p_disp_min": "Pa", "p_pow_max": "Pa", "omega_min": "rad/s",
                 "omega_max": "rad/s", "motor_torque_max": "N*m", "e_motor": "J", "mean_power": "W",
                 "pressure_angle_max": "rad"}


# ---- the base design -------------------------------------------------------------------------

class _Base:
    """What every design starts from: the drive, the parameters, the hooks. Plain data, so that it
    pickles for executors in other processes (when the hooks do)."""

    def __init__(self, drive, params, motor=None, cam=None, motor_table=None, cam_table=None):
        self.drive = drive
        self.params = params
        self.motor = motor
        self.cam = cam
        self.motor_table = motor_table  # (omega_motor, torque) lists, or None
        self.cam_table = cam_table      # (phi, lift) lists, or None

    def model(self):
        m = Model(self.drive)
        for name, value in self.params.items():
            if name == "cam.law" and value in ("user", "table"):
                continue  # set_cam and set_cam_table set it
            m[name] = value
        if self.motor is not None:
            m.set_motor(self.motor)
        if self.cam is not None:
            m.set_cam(self.cam)
        if self.motor_table is not None:
            m.set_motor_table(*self.motor_table)
        if self.cam_table is not None:
            m.set_cam_table(*self.cam_table)
        return m


def _base_of(base):
    if isinstance(base, str):
        return _Base(base, {})
    if isinstance(base, Model):
        return _Base(base.drive, base.as_dict(), base._motor, base._cam, base.motor_table, base.cam_table)
    if isinstance(base, Mapping):
        params = dict(base)
        drive = params.pop("drive", "hydraulic")
        return _Base(drive, params)
    raise TypeError("sweep: base must be a drive name, a Model or a dict of parameters, not %r" % (base,))


# ---- the designs -----------------------------------------------------------------------------

def _is_axis(spec):
    return isinstance(spec, tuple)


def _axis_parts(name, spec, with_n):
    """(lo, hi, n, log) of a tuple axis."""
    parts = list(spec)
    log = False
    if parts and isinstance(parts[-1], str):
        if parts[-1] != "log":
            raise ValueError("vary[%r] = %r: the last member of an axis may only be 'log'" % (name, spec))
        log = True
        parts = parts[:-1]
    if len(parts) != (3 if with_n else 2):
        raise ValueError("vary[%r] = %r: expected %s" % (
            name, spec, "(lo, hi, n) or (lo, hi, n, 'log')" if with_n else "(lo, hi) or (lo, hi, 'log') with lhs"))
    lo, hi = float(parts[0]), float(parts[1])
    n = int(parts[2]) if with_n else None
    if not (math.isfinite(lo) and math.isfinite(hi)):
        raise ValueError("vary[%r]: lo and hi must be finite" % name)
    if with_n and (n < 1 or n != parts[2]):
        raise ValueError("vary[%r]: n = %r must be a whole number >= 1" % (name, parts[2]))
    if log and not (lo > 0 and hi > 0):
        raise ValueError("vary[%r]: a logarithmic axis needs lo > 0 and hi > 0" % name)
    return lo, hi, n, log


def _grid_values(lo, hi, n, log):
    """The values of a grid axis, computed as cli/study_design.c does (bit for bit)."""
    values = []
    for k in range(n):
        if n == 1:
            v = lo
        elif k == n - 1:
            v = hi
        else:
            below, above, span = float(n - 1 - k), float(k), float(n - 1)
            v = (math.exp((below * math.log(lo) + above * math.log(hi)) / span) if log
                 else (below * lo + above * hi) / span)
        values.append(v)
    return values


_MASK = (1 << 64) - 1


class _SplitMix64:
    """The generator of cli/study_design.c: the same stream from the same seed."""

    def __init__(self, seed):
        self.state = int(seed) & _MASK

    def next(self):
        self.state = (self.state + 0x9E3779B97F4A7C15) & _MASK
        z = self.state
        z = ((z ^ (z >> 30)) * 0xBF58476D1CE4E5B9) & _MASK
        z = ((z ^ (z >> 27)) * 0x94D049BB133111EB) & _MASK
        return z ^ (z >> 31)

    def uniform(self):
        return float(self.next() >> 11) * 2.0 ** -53


def _lhs(axes, n, seed):
    rng = _SplitMix64(seed)
    columns = []
    for lo, hi, _, log in axes:
        perm = list(range(n))
        for i in range(n - 1, 0, -1):
            k = int(rng.uniform() * float(i + 1))
            perm[i], perm[k] = perm[k], perm[i]
        a, b = (math.log(lo), math.log(hi)) if log else (lo, hi)
        column = []
        for i in range(n):
            u = (float(perm[i]) + rng.uniform()) / float(n)
            x = a + (b - a) * u
            column.append(math.exp(x) if log else x)
        columns.append(column)
    return [tuple(c[i] for c in columns) for i in range(n)]


def _designs_of(vary, lhs, seed, designs):
    """(names, list of value tuples)."""
    if designs is not None:
        if vary or lhs:
            raise ValueError("sweep: designs gives the designs; it does not go with vary or lhs")
        if hasattr(designs, "to_dict"):  # a DataFrame
            designs = designs.to_dict("records")
        designs = [dict(d) for d in designs]
        if not designs:
            raise ValueError("sweep: designs is empty")
        names = list(designs[0])
        for k, d in enumerate(designs):
            if list(d) != names:
                raise ValueError("sweep: design %d has the parameters %s, design 0 has %s" % (k, list(d), names))
        return names, [tuple(d[n] for n in names) for d in designs]
    if not vary:
        raise ValueError("sweep: no designs: give vary={name: values or (lo, hi, n)} or designs=[...]")
    names = list(vary)
    if lhs:
        axes = []
        for name in names:
            if not _is_axis(vary[name]):
                raise ValueError("vary[%r]: lhs takes ranges (lo, hi) or (lo, hi, 'log')" % name)
            axes.append(_axis_parts(name, vary[name], with_n=False))
        return names, _lhs(axes, int(lhs), seed)
    columns = []
    for name in names:
        spec = vary[name]
        if _is_axis(spec):
            columns.append(_grid_values(*_axis_parts(name, spec, with_n=True)))
        else:
            values = list(spec)
            if not values:
                raise ValueError("vary[%r]: no values" % name)
            columns.append(values)
    total = 1
    for c in columns:
        total *= len(c)
    rows = []
    for d in range(total):
        rest, stride, row = d, total, []
        for c in columns:
            stride //= len(c)
            row.append(c[rest // stride])
            rest %= stride
        rows.append(tuple(row))
    return names, rows


# ---- one design ------------------------------------------------------------------------------

def _figures(cycle):
    return [getattr(cycle, name) for name in _FIGURES] if cycle is not None else [None] * len(_FIGURES)


def _run_cycle(m):
    """dose_run_cycle with the figures kept also when it fails (rc, Cycle struct)."""
    c = _lib.new(_lib.Cycle)
    rc = m._cdll.dose_run_cycle(m._handle, ctypes.byref(c))
    return rc, c


def _run_design(base, names, index, values, cycles, max_steps):
    """One row: [index, *values, status, message, cycles_done, *last figures, *first figures]."""
    status, message, done, first, last = "ok", "", 0, None, None
    m = None
    try:
        try:
            m = base.model()
            for name, value in zip(names, values):
                m[name] = value
            m.validate()
        except DoseError as err:
            return [index, *values, "invalid", str(err), 0] + _figures(None) + _figures(None)
        own_budget = m["solver.max_steps"]
        used = 0
        for i in range(cycles):
            left = max_steps - used
            if left <= 0:
                status = "step_cap"
                message = "cycle %d: the design's step cap of %d steps was used up" % (i + 1, max_steps)
                break
            m["solver.max_steps"] = min(left, own_budget)
            rc, c = _run_cycle(m)
            used += c.nsteps + c.nrejected  # the library's budget counts every step attempted
            if i == 0:
                first = c
            last = c
            pending, m._cb.pending = m._cb.pending, None
            if pending is not None:
                status, message = "failed", "cycle %d: %s: %s" % (i + 1, type(pending).__name__, pending)
                break
            if rc < 0:
                status = "stalled" if rc == ESTALL else "step_cap" if rc == EMAXSTEPS else "failed"
                if rc == EMAXSTEPS and left < own_budget:
                    message = "cycle %d: the design's step cap of %d steps was used up" % (i + 1, max_steps)
                else:
                    text = m._cdll.dose_last_error(m._handle).decode()
                    message = "cycle %d: %s" % (i + 1, text or _lib.strerror(rc))
                break
            done = i + 1
    finally:
        if m is not None:
            m.close()
    return [index, *values, status, message, done] + _figures(last) + _figures(first)


def _run_chunk(base, names, items, cycles, max_steps):
    """The task an executor runs: a list of (index, values) -> their rows."""
    return [_run_design(base, names, index, values, cycles, max_steps) for index, values in items]


# ---- the study -------------------------------------------------------------------------------

def columns(names):
    """The columns of a study that varies `names`, as ``dosesim sweep`` writes them."""
    return (["index", *names, "status", "message", "cycles"] + _FIGURES
            + ["first." + f for f in _FIGURES])


def units(names):
    """{column: SI unit} for a study that varies `names` ("" where there is none)."""
    out = {c: "" for c in columns(names)}
    for name in names:
        out[name] = param_info(name).unit
    for f, unit in _FIGURE_UNITS.items():
        out[f] = out["first." + f] = unit
    return out


def _cores():
    """The cores this process may run on (a container or taskset may allow fewer than exist)."""
    try:
        return len(os.sched_getaffinity(0)) or 1
    except (AttributeError, OSError):
        return os.cpu_count() or 1


def sweep(base="hydraulic", vary=None, lhs=None, seed=1, designs=None, cycles=3, jobs=None,
          executor=None, max_steps=DEFAULT_MAX_STEPS, chunk=None):
    """Run a parameter study; a pandas DataFrame with one row a design (a dict of numpy arrays,
    column -> array, when pandas is not installed).

    base:      a drive name ("hydraulic", "cam"), a :class:`Model` (its parameters and hooks), or a
               dict of parameters (with an optional "drive").
    vary:      {name: spec}: a list (or array) of values, a grid axis (lo, hi, n) or
               (lo, hi, n, "log"); with ``lhs``, ranges (lo, hi) or (lo, hi, "log").
    lhs, seed: a Latin hypercube of ``lhs`` designs, as ``dosesim sweep --lhs N --seed S``.
    designs:   instead of vary: a list of {name: value} (or a DataFrame), one design each.
    cycles:    cycles per design from its initial state; the last is reported, the first too
               (columns "first.*").
    jobs:      threads (default: one per core), when no executor is given.
    executor:  any concurrent.futures.Executor (a thread or process pool, a Dask client's
               ``get_executor()``); designs go to it in chunks.
    max_steps: integration steps one design may take, all cycles together.

    Designs that are invalid, stall or hit the step cap are rows with their status and message;
    the study goes on.
    """
    b = _base_of(base)
    names, values = _designs_of(vary, lhs, seed, designs)
    cycles, max_steps = int(cycles), int(max_steps)
    if cycles < 1:
        raise ValueError("sweep: cycles = %r must be >= 1" % cycles)
    workers = int(jobs) if jobs else _cores()
    items = list(enumerate(values))
    size = int(chunk) if chunk else max(1, min(64, len(items) // (4 * workers) or 1))
    chunks = [items[k:k + size] for k in range(0, len(items), size)]
    own = executor is None
    pool = concurrent.futures.ThreadPoolExecutor(workers) if own else executor
    try:
        futures = [pool.submit(_run_chunk, b, names, c, cycles, max_steps) for c in chunks]
        rows = [row for f in futures for row in f.result()]
    finally:
        if own:
            pool.shutdown()
    rows.sort(key=lambda row: row[0])
    return _table(names, rows)


def _table(names, rows):
    np = _numpy("studies (dosing.sweep)")
    cols = columns(names)
    data = {}
    for k, name in enumerate(cols):
        column = [row[k] for row in rows]
        figure = name[6:] if name.startswith("first.") else name
        if name in ("status", "message") or (k <= len(names) and name != "index"
                                             and any(isinstance(v, str) for v in column)):
            data[name] = np.array(column, dtype=object)
        elif name in ("index", "cycles") or (figure in _COUNTS and None not in column):
            data[name] = np.array(column, dtype=np.int64)
        else:
            data[name] = np.array([np.nan if v is None else float(v) for v in column])
    try:
        import pandas
    except ImportError:
        return data
    df = pandas.DataFrame(data, columns=cols)
    df.attrs["units"] = units(names)
    return df
