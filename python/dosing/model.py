"""The dosing model from Python: :class:`Model` and the records it returns.

A :class:`Model` owns one ``dose_model_t``. It is not shared between threads: use one model per
thread (the C library has no global state, and the binding releases the GIL during every C call,
so models in distinct threads run in parallel).
"""

import ctypes
import dataclasses
import enum
import math
import operator
import threading
from collections.abc import Mapping

from . import _lib
from . import _interrupt
from .errors import (EINTERRUPTED, EINVAL, EMISUSE, ERANGE, ESTALL, EUNKNOWN, FULL, DoseError, InvalidParameterError,
                     MisuseError, StallError, UnknownParameterError, error_class)

__all__ = ["Model", "Mode", "ParamInfo", "Parameter", "Cycle", "State", "Sample", "Trajectory",
           "parameters", "param_info", "version", "version_number", "library_path", "strerror",
           "kloss", "DRIVES", "COLUMNS"]

class _DriveTable(Mapping):
    """Drive name -> number, as the library lists its drives (dose_drive_count, dose_drive_info),
    in the order of their numbers; read from the library on first use."""

    _lock = threading.Lock()

    def __init__(self):
        self._drives = None  # ((name, number, description, reports), ...)

    def _table(self):
        if self._drives is None:
            with self._lock:
                if self._drives is None:
                    lib = _lib.lib()
                    drives = []
                    for d in range(lib.dose_drive_count()):
                        info = _lib.new(_lib.DriveInfo)
                        rc = lib.dose_drive_info(d, ctypes.byref(info))
                        if rc != 0:
                            raise DoseError("dose_drive_info(%d) failed: %s" % (d, _lib.strerror(rc)), rc,
                                            "dose_drive_info")
                        drives.append((info.name.decode(), d, info.description.decode(), info.reports))
                    self._drives = tuple(drives)
        return self._drives

    def __getitem__(self, name):
        for drive in self._table():
            if drive[0] == name:
                return drive[1]
        raise KeyError(name)

    def __iter__(self):
        return iter([drive[0] for drive in self._table()])

    def __len__(self):
        return len(self._table())

    def __repr__(self):
        return repr(dict(self))

    def name(self, number):
        """The name of drive `number`, or None."""
        table = self._table()
        return table[number][0] if 0 <= number < len(table) else None

    def description(self, name):
        return self._table()[self[name]][2]

    def reports(self, number):
        """Its DOSE_REPORTS_* flags."""
        return self._table()[number][3]


#: Drive names accepted by Model (the paper's D: "cam" 0, "hydraulic" 1, and any other drive the
#: library has), a read-only mapping name -> number.
DRIVES = _DriveTable()


class Mode(enum.IntEnum):
    """Plunger modes of the hybrid automaton (DOSE_MODE_*)."""
    STUCK = _lib.MODE_STUCK
    SLIDE_FWD = _lib.MODE_SLIDE_FWD
    SLIDE_BWD = _lib.MODE_SLIDE_BWD
    AT_BOTTOM = _lib.MODE_AT_BOTTOM
    AT_TOP = _lib.MODE_AT_TOP


# ---- library-wide information ----------------------------------------------------------------

def version():
    """The loaded library's version, "MAJOR.MINOR.PATCH"."""
    return _lib.lib().dose_version_string().decode()


def version_number():
    """The loaded library's dose_version(): MAJOR*10000 + MINOR*100 + PATCH."""
    return _lib.lib().dose_version()


def library_path():
    """Where the shared library was loaded from."""
    return _lib.library_path()


def strerror(code):
    """dose_strerror(code): a short description of a status or error code."""
    return _lib.strerror(code)


def kloss(omega_motor, sync_speed, breakdown_torque, critical_slip):
    """The Kloss law of the built-in motor: M = 2 M_k s s_k / (s^2 + s_k^2), s = (w0 - w_m)/w0.

    Written in the same order of operations as the C library (multiplied through by w0^2:
    2 M_k d a / (d^2 + a^2), d = w0 - w_m, a = s_k w0), so that a motor hook built on it
    reproduces the built-in motor to the last bit."""
    lag = sync_speed - omega_motor
    slip_speed = critical_slip * sync_speed
    return 2.0 * breakdown_torque * lag * slip_speed / (lag * lag + slip_speed * slip_speed)


_KINDS = {_lib.PARAM_REAL: "real", _lib.PARAM_INTEGER: "integer", _lib.PARAM_ENUM: "enum"}


@dataclasses.dataclass(frozen=True)
class ParamInfo:
    """What dose_param_info says of one parameter."""
    index: int
    name: str
    unit: str
    doc: str
    kind: str                 # "real", "integer" or "enum"
    labels: tuple             # enumerations: the labels (value = label index), else ()
    drives: frozenset         # {"cam", "hydraulic"}: the drives that use it
    default_cam: float        # (dose_param_info's, for 1.0 callers; default() has every drive's)
    default_hydraulic: float
    min: float
    max: float
    min_open: bool            # value must be > min (else >= min)
    max_open: bool            # value must be < max (else <= max)
    defaults: tuple = ()      # ((drive name, default), ...) for every drive (dose_param_default)

    def default(self, drive):
        """The default value for a drive ("cam", "hydraulic", ...), typed as Model returns it."""
        name = DRIVES.name(_drive_number(drive))
        return _typed(self, dict(self.defaults)[name])

    @property
    def bounds(self):
        """The bounds as interval text, e.g. "(0, inf)" or "[1e-12, 0.1]"."""
        return _bounds_text(self)


def _bounds_text(p):
    low = "(" if p.min_open or math.isinf(p.min) else "["
    high = ")" if p.max_open or math.isinf(p.max) else "]"
    return "%s%g, %g%s" % (low, p.min, p.max, high)


_info_lock = threading.Lock()
_infos = None


def _param_infos():
    global _infos
    if _infos is None:
        with _info_lock:
            if _infos is None:
                lib = _lib.lib()
                infos = []
                for i in range(lib.dose_param_count()):
                    c = _lib.new(_lib.ParamInfo)
                    rc = lib.dose_param_info(i, ctypes.byref(c))
                    if rc != 0:
                        raise DoseError("dose_param_info(%d) failed: %s" % (i, _lib.strerror(rc)), rc,
                                        "dose_param_info")
                    flags = c.flags
                    defaults = []
                    for name, d in DRIVES.items():
                        value = ctypes.c_double()
                        rc = lib.dose_param_default(i, d, ctypes.byref(value))
                        if rc != 0:
                            raise DoseError("dose_param_default(%d, %d) failed: %s" % (i, d, _lib.strerror(rc)),
                                            rc, "dose_param_default")
                        defaults.append((name, value.value))
                    infos.append(ParamInfo(
                        index=i,
                        name=c.name.decode(),
                        unit=c.unit.decode(),
                        doc=c.doc.decode(),
                        kind=_KINDS.get(flags & _lib.PARAM_KIND_MASK, "real"),
                        labels=tuple(c.labels[k].decode() for k in range(c.nlabels)) if c.labels else (),
                        drives=frozenset(name for name, d in DRIVES.items() if c.drives & (1 << d)),
                        default_cam=c.default_cam,
                        default_hydraulic=c.default_hydraulic,
                        min=c.min,
                        max=c.max,
                        min_open=bool(flags & _lib.PARAM_MIN_OPEN),
                        max_open=bool(flags & _lib.PARAM_MAX_OPEN),
                        defaults=tuple(defaults),
                    ))
                _infos = (tuple(infos), {p.name: p for p in infos})
    return _infos


def parameters(drive=None):
    """Every parameter's :class:`ParamInfo` in the library's table order; with a drive, only those
    that drive uses."""
    infos = _param_infos()[0]
    if drive is None:
        return list(infos)
    name = DRIVES.name(_drive_number(drive))
    return [p for p in infos if name in p.drives]


def param_info(name):
    """The :class:`ParamInfo` of one parameter by dotted name."""
    try:
        return _param_infos()[1][name]
    except KeyError:
        err = UnknownParameterError("unknown parameter '%s'" % name, EUNKNOWN, "dose_param_find")
        err.parameter = name
        raise err from None


def _typed(info, raw):
    if info.kind == "enum":
        k = int(raw)
        return info.labels[k] if 0 <= k < len(info.labels) else k
    if info.kind == "integer":
        return int(raw)
    return raw


def _drive_number(drive):
    if isinstance(drive, str):
        try:
            return DRIVES[drive]
        except KeyError:
            raise ValueError("drive = %r: must be one of %s" % (drive, ", ".join(map(repr, DRIVES)))) from None
    try:
        number = operator.index(drive)
    except TypeError:
        number = None
    if number is not None and DRIVES.name(number) is not None:
        return int(number)
    raise ValueError("drive = %r: must be one of %s" % (drive, ", ".join(map(repr, DRIVES))))


def _c_string(text, what):
    """text as the C string the library reads. C strings end at a NUL, so a name or a label
    with one inside would be cut there silently ("dispenser.bore\\0x" setting dispenser.bore)."""
    if not isinstance(text, str):
        raise TypeError("%s must be a str, not %s" % (what, type(text).__name__))
    if "\0" in text:
        raise ValueError("%s %r contains a NUL character" % (what, text))
    return text.encode()


# ---- records -----------------------------------------------------------------------------------

def _struct_fields(struct_type):
    return [name for name, _ in struct_type._fields_ if name != "size"]


@dataclasses.dataclass(frozen=True)
class Cycle:
    """The figures of one cycle (dose_cycle_t; docs/model.md section 8). SI units."""
    flags: int
    t_start: float                 # s
    duration: float                # s
    forward_duration: float        # s, delivery stroke (hydraulic: to x = L; cam: the rise)
    v_delivered: float             # m^3
    v_intake: float                # m^3
    v_geometric: float             # m^3, A2*L
    volumetric_efficiency: float   # v_delivered / v_geometric
    p_disp_max: float              # Pa
    p_disp_min: float              # Pa
    p_pow_max: float               # Pa (0 for the cam drive)
    omega_min: float               # rad/s, driven shaft
    omega_max: float               # rad/s
    motor_torque_max: float        # N*m at the motor shaft
    e_motor: float                 # J
    mean_power: float              # W
    pressure_angle_max: float      # rad (cam; 0 hydraulic)
    nsteps: int
    nrejected: int
    nfev: int
    nevents: int
    njac: int
    ndecomp: int

    @property
    def stalled(self):
        return bool(self.flags & _lib.FLAG_STALLED)

    @property
    def cavitation(self):
        return bool(self.flags & _lib.FLAG_CAVITATION)

    @property
    def stiff(self):
        return bool(self.flags & _lib.FLAG_STIFF)

    @property
    def relief(self):
        """The hydraulic drive's relief valve was open in this cycle (DOSE_FLAG_RELIEF)."""
        return bool(self.flags & _lib.FLAG_RELIEF)

    @classmethod
    def _from_c(cls, c):
        return cls(**{name: getattr(c, name) for name in _CYCLE_FIELDS})


_CYCLE_FIELDS = _struct_fields(_lib.Cycle)


def _pandas():
    try:
        import pandas
    except ImportError:
        raise ImportError("dosing: to_pandas() needs pandas: apt-get install python3-pandas, or pip install "
                          "pandas") from None
    return pandas


class CycleTable(list):
    """A list of :class:`Cycle` (what ``Model.run`` returns and ``Trajectory.cycles`` holds),
    which pandas users can turn into a DataFrame."""

    def to_pandas(self):
        """A pandas DataFrame: one row per cycle (index ``cycle``, from 1), one column per figure
        of dose_cycle_t (SI units) plus the flags as the booleans stalled, cavitation, stiff."""
        pd = _pandas()
        rows = [dict(dataclasses.asdict(c), stalled=c.stalled, cavitation=c.cavitation, stiff=c.stiff)
                for c in self]
        frame = pd.DataFrame(rows, columns=_CYCLE_FIELDS + ["stalled", "cavitation", "stiff"])
        frame.index = pd.RangeIndex(1, len(rows) + 1, name="cycle")
        return frame


@dataclasses.dataclass
class State:
    """The model's state (dose_state_t). ``m.state`` returns one; assigning one sets the state
    (p7 and p8 come from the parameters and are ignored when setting)."""
    mode: Mode
    t: float
    phi: float
    omega: float
    x: float
    v: float
    p_pow: float
    p_disp: float
    p7: float
    p8: float
    v_out: float
    v_in: float
    e_motor: float
    u: float

    @classmethod
    def _from_c(cls, c):
        values = {name: getattr(c, name) for name in _STATE_FIELDS}
        values["mode"] = _mode(values["mode"])
        return cls(**values)

    def _to_c(self):
        c = _lib.new(_lib.State)
        for name in _STATE_FIELDS:
            setattr(c, name, int(getattr(self, name)) if name == "mode" else float(getattr(self, name)))
        return c


_STATE_FIELDS = _struct_fields(_lib.State)


@dataclasses.dataclass(frozen=True)
class Sample:
    """The instantaneous sample of the current state: state plus flows and torques
    (dose_sample_t)."""
    mode: Mode
    t: float
    phi: float
    omega: float
    x: float
    v: float
    p_pow: float
    p_disp: float
    p7: float
    p8: float
    v_out: float
    v_in: float
    e_motor: float
    u: float
    q_delivery: float    # Q1, to the consumer, m^3/s
    q_supply: float      # Q2, from the tank, m^3/s
    q_unload: float      # power chamber to the pump inlet, m^3/s
    motor_torque: float  # N*m at the motor shaft
    drive_torque: float  # N*m on the driven shaft
    load_torque: float   # N*m on the driven shaft
    pressure_angle: float  # rad
    q_relief: float      # power chamber through the relief valve to the pump inlet, m^3/s

    @classmethod
    def _from_c(cls, c):
        values = {name: getattr(c, name) for name in _SAMPLE_FIELDS}
        values["mode"] = _mode(values["mode"])
        return cls(**values)


_SAMPLE_FIELDS = _struct_fields(_lib.Sample)


def _mode(value):
    try:
        return Mode(value)
    except ValueError:
        return value


@dataclasses.dataclass(frozen=True)
class Parameter:
    """One parameter of a model as ``m.params[name]`` shows it: its current value and what the
    library's table says of it."""
    name: str
    value: object      # float; int for integer parameters; the label (str) for enumerations
    raw: float         # the value as the C library holds it
    default: object    # for this model's drive, typed as value
    unit: str
    doc: str
    kind: str
    labels: tuple
    min: float
    max: float
    min_open: bool
    max_open: bool
    drives: frozenset

    @property
    def bounds(self):
        """The bounds as interval text, e.g. "(0, inf)" or "[1e-12, 0.1]"."""
        return _bounds_text(self)


#: The columns of a simulation (the same as dosesim's CSV), with their units.
COLUMNS = ("t", "phi", "omega", "x", "v", "p_pow", "p_disp", "Q1", "Q2", "drive_torque",
           "motor_torque", "u", "mode")
UNITS = {"t": "s", "phi": "rad", "omega": "rad/s", "x": "m", "v": "m/s", "p_pow": "Pa",
         "p_disp": "Pa", "Q1": "m^3/s", "Q2": "m^3/s", "drive_torque": "N*m",
         "motor_torque": "N*m", "u": "1", "mode": ""}
_COLUMN_SOURCE = {"Q1": "q_delivery", "Q2": "q_supply"}


def _numpy(what="trajectories (Model.simulate)"):
    """numpy, which only trajectories and studies need: the rest of the binding runs on any Python 3."""
    try:
        import numpy
    except ImportError:
        raise ImportError("dosing: %s need numpy: apt-get install python3-numpy, or pip install numpy"
                          % what) from None
    return numpy


def __getattr__(name):
    # SAMPLE_DTYPE: numpy's view of dose_sample_t (the same layout, from the ctypes declaration),
    # made when first asked for, so that importing dosing does not need numpy
    if name == "SAMPLE_DTYPE":
        return _numpy().dtype(_lib.Sample)
    raise AttributeError("module %r has no attribute %r" % (__name__, name))


class _Columns(Mapping):
    """The columns of a record of samples, each made a contiguous array when first asked for."""

    def __init__(self, samples):
        self._samples = samples
        self._made = {}

    def __getitem__(self, name):
        column = self._made.get(name)
        if column is None:
            if name not in COLUMNS:
                raise KeyError(name)
            column = _numpy().ascontiguousarray(self._samples[_COLUMN_SOURCE.get(name, name)])
            self._made[name] = column
        return column

    def __iter__(self):
        return iter(COLUMNS)

    def __len__(self):
        return len(COLUMNS)


class Trajectory(Mapping):
    """Time series of a simulation: a mapping of column name -> 1-D numpy array.

    The columns are those of dosesim's CSV (:data:`COLUMNS`): t, phi, omega, x, v, p_pow, p_disp,
    Q1 (delivery flow), Q2 (supply flow), drive_torque, motor_torque, u, mode; they are also
    attributes (``traj.t``, ``traj.Q1``). ``samples`` is the whole record as a numpy structured
    array with every field of dose_sample_t (also v_out, v_in, e_motor, q_unload, load_torque,
    pressure_angle). ``cycles`` lists the :class:`Cycle` figures of the cycles simulated.

    Samples are in time order: the sampling grid, plus every event and the start of every run. At
    an event the time repeats: the row before and the row after the switch.
    """

    def __init__(self, samples, cycles=(), drive=None):
        self.samples = samples
        self.cycles = CycleTable(cycles)
        self.drive = drive
        self._columns = _Columns(samples)

    columns = COLUMNS
    units = UNITS

    def __getitem__(self, name):
        return self._columns[name]

    def __iter__(self):
        return iter(COLUMNS)

    def __len__(self):
        return len(COLUMNS)

    def __getattr__(self, name):
        columns = self.__dict__.get("_columns")
        if columns is not None and name in columns:
            return columns[name]
        raise AttributeError("%s has no attribute or column %r" % (type(self).__name__, name))

    @property
    def n(self):
        """Number of samples (rows)."""
        return len(self.samples)

    def to_pandas(self, all_fields=False):
        """A pandas DataFrame of the columns (:data:`COLUMNS`, SI units; ``attrs["units"]`` maps
        each to its unit), or with ``all_fields`` every field of dose_sample_t. Rows in time order;
        at an event the time repeats (before and after the switch), so the index is a plain range."""
        pd = _pandas()
        if all_fields:
            names = [name for name in self.samples.dtype.names if name != "size"]
            frame = pd.DataFrame({name: self.samples[name] for name in names})
        else:
            frame = pd.DataFrame({name: self._columns[name] for name in COLUMNS})
            frame.attrs["units"] = dict(UNITS)
        return frame

    def __repr__(self):
        t = self._columns["t"]
        span = " t = %.6g .. %.6g s" % (t[0], t[-1]) if len(t) else ""
        return "<Trajectory drive=%r, %d samples,%s %d cycle(s)>" % (self.drive, len(t), span,
                                                                       len(self.cycles))


class _Recording:
    """A dose_recorder_t over numpy arrays of dose_sample_t: the library writes the samples (no
    Python call per sample); when the array is full (DOSE_FULL) :meth:`drain` keeps it and puts
    one twice as large in its place, and the run goes on exactly where it stopped."""

    def __init__(self, interval, first=16384):
        np = _numpy()
        self._np = np
        self._dtype = np.dtype(_lib.Sample)
        self.struct = _lib.new(_lib.Recorder)
        self.struct.sample_size = ctypes.sizeof(_lib.Sample)
        self.struct.interval = interval
        self._chunks = []
        self._give(first)

    def _give(self, capacity):
        self._buf = self._np.empty(capacity, self._dtype)
        self.struct.samples = self._buf.ctypes.data
        self.struct.capacity = capacity
        self.struct.count = 0

    def drain(self):
        self._chunks.append(self._buf[:self.struct.count])
        self._give(2 * self.struct.capacity)

    def samples(self):
        """Everything recorded so far, in one array (the one array itself when it never filled)."""
        last = self._buf[:self.struct.count]
        return self._np.concatenate(self._chunks + [last]) if self._chunks else last


# ---- the model -------------------------------------------------------------------------------

#: The library's messages for a failed hook: "motor hook returned a non-finite torque at motor
#: speed W rad/s, t = T s: <where>" and "cam hook failed at phi = P rad, t = T s: <where>"
#: (src/model/hook_context.c adds the time and the place).
_HOOK_FAILURES = (("motor", "motor hook returned a non-finite torque"), ("cam", "cam hook failed"),
                  ("cam", "cam hook returned a non-finite value"))


def _hook_failure_context(message):
    """(hook, " at ...") of a library message about a failed hook, or None."""
    for hook, prefix in _HOOK_FAILURES:
        if message.startswith(prefix + " at "):
            return hook, message[len(prefix):]
    return None


class _Callbacks:
    """What the C callbacks share with the model: the Python exception a hook raised, kept for
    re-raising once the C call has returned. (Held by the model and the hooks' closures; the
    closures never refer to the model itself, so no reference cycle keeps it alive.)

    ``busy`` counts the C calls in progress on the model that may call its hooks (the busy guard:
    inside them, a call that changes or runs the model raises MisuseError), ``running`` names the
    outermost, and ``close_pending`` says that close() was called inside one: the model is freed
    when it returns."""
    __slots__ = ("pending", "busy", "running", "close_pending")

    def __init__(self):
        self.pending = None
        self.busy = 0
        self.running = None
        self.close_pending = False


#: How often (in steps) a run calls back into Python, where a Ctrl-C is noticed (_interrupt.py):
#: 1000 steps are 10-50 ms of a long call, and the callback costs about 1 us of them.
PROGRESS_STEPS = 1000


def _progress(t, steps, user):
    return 0  # (the interpreter runs a pending SIGINT handler on the way in)


_PROGRESS = _lib.PROGRESS_FN(_progress)


class Model:
    """A dosing-system model (one ``dose_model_t``).

    ``Model("hydraulic")`` or ``Model("cam")``, parameters at their defaults; give parameters as
    ``params={"dispenser.bore": 0.02, "pump.type": "vane"}`` and/or as keywords with ``__`` for
    the dots (``dispenser__bore=0.02``); keywords are applied after ``params``. Enumerations take
    their label or their index. ``motor_table=(omega_motor, torque)`` and ``cam_table=(phi,
    lift)`` give measured curves (:meth:`set_motor_table`, :meth:`set_cam_table`).

    ``m["dispenser.bore"]`` reads and sets a parameter; ``m.params`` is a read-only mapping of
    the drive's parameters with their units, docs, bounds and defaults.
    """

    def __init__(self, drive="hydraulic", params=None, *, motor_table=None, cam_table=None, **kwargs):
        self._h = None
        self._cdll = _lib.lib()
        self._drive = _drive_number(drive)
        self._cb = _Callbacks()
        self._motor_fn = self._cam_fn = self._observer_fn = None  # CFUNCTYPE objects kept alive
        self._motor = self._cam = self._observer = None           # the Python callables
        self._observer_interval = 0.0
        self._law_before_cam_hook = None
        self._motor_table = self._cam_table = None  # (ctypes arrays the library points into)
        self._law_before_cam_table = None
        self._cycle_run = None  # the built-in controller's memory between run_for calls
        h = self._cdll.dose_model_new(self._drive)
        if not h:
            raise MemoryError("dose_model_new(%d) failed" % self._drive)
        self._h = h
        self._free = self._cdll.dose_model_free  # reachable from __del__ at interpreter exit
        # Python code every PROGRESS_STEPS steps of a run, so that a Ctrl-C is seen during a long
        # call without Python hooks too (_interrupt.py)
        self._progress_fn = _PROGRESS
        self._check(self._cdll.dose_set_progress(h, self._progress_fn, None, PROGRESS_STEPS), "dose_set_progress")
        if params:
            self.update(params)
        if kwargs:
            self.update({key.replace("__", "."): value for key, value in kwargs.items()})
        if motor_table is not None:
            self.set_motor_table(*motor_table)
        if cam_table is not None:
            self.set_cam_table(*cam_table)

    # -- lifetime --

    def close(self):
        """Free the C model now (also done when the object is collected). Called from inside a
        hook or observer of this model, it frees the model when the running call returns."""
        if self._cb.busy:
            self._cb.close_pending = True
            return
        h, self._h = self._h, None
        if h:
            self._free(h)

    def interrupt(self):
        """Stop the run in progress on this model (step, run_cycle, simulate) at its next step
        boundary; it raises InterruptedRunError, the model usable. Safe from any thread."""
        if self._h:
            self._cdll.dose_interrupt(self._h)

    def _refuse_inside(self, what):
        """The busy guard: inside a hook or observer of this model, a call that changes or runs it
        would pull the state from under the running integrator."""
        if self._cb.busy:
            raise MisuseError("%s called from inside a hook or observer of this model (during %s); "
                              "the model is left as it was" % (what, self._cb.running), EMISUSE, what)

    def _native(self, function, *args, long_call=False):
        """A C call that may run the hooks (the busy guard around it, a close() inside it done
        after it); a long one (stepping, a cycle) maps Ctrl-C to dose_interrupt for its
        duration and raises KeyboardInterrupt after it."""
        callbacks = self._cb
        handle = self._handle
        if callbacks.busy == 0:
            callbacks.running = function
        callbacks.busy += 1
        try:
            if not long_call:
                return getattr(self._cdll, function)(handle, *args)
            seen = _interrupt.begin(self._cdll, handle)
            try:
                rc = getattr(self._cdll, function)(handle, *args)
            finally:
                sigint = _interrupt.end(seen)
            if sigint:
                callbacks.pending = None  # whatever a hook raised meanwhile: Ctrl-C wins
                raise KeyboardInterrupt
            return rc
        finally:
            callbacks.busy -= 1
            if callbacks.busy == 0 and callbacks.close_pending:
                callbacks.close_pending = False
                self.close()

    def __del__(self):
        if getattr(self, "_h", None):
            self.close()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    @property
    def _handle(self):
        if not self._h:
            raise ValueError("the model is closed")
        return self._h

    def __repr__(self):
        if not self._h:
            return "<dosing.Model %s (closed)>" % self.drive
        s = self.state
        return "<dosing.Model %s t=%.6g s x=%.6g m mode=%s>" % (
            self.drive, s.t, s.x, s.mode.name if isinstance(s.mode, Mode) else s.mode)

    @property
    def drive(self):
        """"hydraulic" or "cam"."""
        return DRIVES.name(self._drive)

    # -- errors --

    def _raise_pending(self, rc, function):
        exc, self._cb.pending = self._cb.pending, None
        if hasattr(exc, "add_note"):
            # A call that evaluates a hook without running (dose_set on a model at its initial
            # state places the plunger on the cam) may go on after the hook failed and succeed:
            # then the library has nothing to say, and "success" would be the wrong word.
            message = self._cdll.dose_last_error(self._h).decode() if self._h and rc < 0 else ""
            hook = _hook_failure_context(message)
            if hook is not None:
                # the library's words for where the hook was asked (the speed or the angle, the
                # time, an integrator stage or a point of the solution), with what it raised
                exc.add_note("(%s hook raised %r%s; inside a libdose callback during %s)"
                             % (hook[0], exc, hook[1], function))
            elif rc < 0:
                exc.add_note("(raised inside a libdose callback during %s; the library said: %s)"
                             % (function, message or _lib.strerror(rc)))
            else:
                exc.add_note("(raised inside a libdose callback during %s)" % function)
        raise exc

    def _error(self, rc, function, cls=None):
        message = self._cdll.dose_last_error(self._h).decode() if self._h else ""
        if not message:
            message = "%s: %s" % (function, _lib.strerror(rc))
        return (cls or error_class(rc))(message, rc, function)

    def _check(self, rc, function):
        """Raise what a C call's result means: a Python exception from a hook first, then a
        negative code as a DoseError."""
        if self._cb.pending is not None:
            self._raise_pending(rc, function)
        if rc < 0:
            raise self._error(rc, function)
        return rc

    # -- parameters --

    def __setitem__(self, name, value):
        cname = _c_string(name, "a parameter name")
        self._refuse_inside("setting %s" % name)
        if isinstance(value, str):
            function = "dose_set_string"
            rc = self._native(function, cname, _c_string(value, "%s: the value" % name))
        else:
            function = "dose_set"
            try:
                number = float(value)
            except (TypeError, ValueError):
                raise TypeError("%s: value %r is neither a number nor a label" % (name, value)) from None
            rc = self._native(function, cname, number)
        if self._cb.pending is not None:
            self._raise_pending(rc, "%s(%s)" % (function, name))
        if rc < 0:
            cls = InvalidParameterError if rc in (EINVAL, ERANGE) else None
            err = self._error(rc, function, cls)
            err.parameter = name
            raise err

    def __getitem__(self, name):
        value = ctypes.c_double()
        rc = self._cdll.dose_get(self._handle, _c_string(name, "a parameter name"), ctypes.byref(value))
        if rc < 0:
            err = self._error(rc, "dose_get")
            err.parameter = name
            raise err
        return _typed(_param_infos()[1][name], value.value)

    def get(self, name, default=None):
        """m[name], or default for an unknown name."""
        try:
            return self[name]
        except UnknownParameterError:
            return default

    def update(self, params=None, **kwargs):
        """Set several parameters: a mapping of dotted names, and/or keywords with ``__`` for
        ``.``. The values are checked one by one, the rules across parameters when a run starts
        (or by :meth:`validate`)."""
        if params:
            for name, value in dict(params).items():
                self[name] = value
        for key, value in kwargs.items():
            self[key.replace("__", ".")] = value

    @property
    def params(self):
        """A read-only mapping view of the parameters of this model's drive:
        name -> :class:`Parameter` (value, unit, doc, default, bounds, labels)."""
        return ParamsView(self)

    def as_dict(self):
        """{name: value} of every parameter of the drive (enumerations as labels): a design that
        ``Model(drive, params=...)`` rebuilds."""
        return {p.name: self[p.name] for p in parameters(self.drive)}

    def validate(self):
        """Check the rules across parameters; raises InconsistentParametersError naming every
        parameter involved."""
        self._check(self._cdll.dose_validate(self._handle), "dose_validate")

    # -- state --

    def reset(self):
        """Back to the default initial state (t = 0, integrals 0); parameters and hooks kept."""
        self._refuse_inside("reset()")
        self._check(self._native("dose_reset"), "dose_reset")

    @property
    def state(self):
        """The state as a :class:`State`; assign a State (e.g. ``dataclasses.replace(m.state,
        x=0.01)``) to set it (the next :meth:`step` restarts the integrator there; :meth:`snapshot`
        saves a run whole)."""
        c = _lib.new(_lib.State)
        self._check(self._cdll.dose_get_state(self._handle, ctypes.byref(c)), "dose_get_state")
        return State._from_c(c)

    @state.setter
    def state(self, s):
        c = s._to_c() if isinstance(s, State) else State(**dict(s))._to_c()
        self._refuse_inside("setting the state")
        self._check(self._native("dose_set_state", ctypes.byref(c)), "dose_set_state")

    def snapshot(self):
        """The whole run as bytes (dose_snapshot_save): parameters, state and the integrator
        where :meth:`step` carries it on; :meth:`restore` goes on from it bit for bit. Assigning
        :attr:`state` instead restarts the next step (docs/api.md, "Ticks")."""
        size = self._cdll.dose_snapshot_size()
        buf = ctypes.create_string_buffer(size)
        self._refuse_inside("snapshot()")
        self._check(self._cdll.dose_snapshot_save(self._handle, buf, size), "dose_snapshot_save")
        return buf.raw

    def restore(self, data):
        """Make the model what it was when :meth:`snapshot` gave ``data`` (a model of the same
        drive; dose_snapshot_restore): the same calls then give the same results, to the bit."""
        data = bytes(data)
        self._refuse_inside("restore()")
        self._check(self._cdll.dose_snapshot_restore(self._handle, data, len(data)), "dose_snapshot_restore")

    def get_sample(self):
        """The instantaneous :class:`Sample` (state, flows, torques) of the current state."""
        c = _lib.new(_lib.Sample)
        self._check(self._native("dose_get_sample", ctypes.byref(c)), "dose_get_sample")
        return Sample._from_c(c)

    @property
    def stats(self):
        """Integrator statistics accumulated since creation (dose_get_stats), as a dict."""
        c = _lib.new(_lib.OdeStats)
        self._check(self._cdll.dose_get_stats(self._handle, ctypes.byref(c)), "dose_get_stats")
        return {name: getattr(c, name) for name in _struct_fields(_lib.OdeStats)}

    # -- running --

    def step(self, dt, u=1.0):
        """Advance exactly dt seconds with the control input u in [0, 1] held (through any
        events); returns the new :class:`State`. For controller loops."""
        self._refuse_inside("step()")
        self._check(self._native_recorded(None, "dose_step", float(dt), float(u)), "dose_step")
        return self.state

    def _native_recorded(self, recording, function, *args):
        """A long C call that runs the model, repeated after draining the recorder for as long as
        it says the recorder is full (DOSE_FULL): the run goes on where it stopped."""
        while True:
            rc = self._native(function, *args, long_call=True)
            if rc != FULL or recording is None or self._cb.pending is not None:
                return rc
            recording.drain()

    def run_cycle(self):
        """One cycle with the built-in controller; returns its :class:`Cycle` figures.

        Raises StallError (with ``.cycle``: the figures so far) if the cycle does not end within
        cycle.t_max; the model stays usable."""
        return self._run_cycle(None)

    def _run_cycle(self, recording):
        c = _lib.new(_lib.Cycle)
        self._refuse_inside("run_cycle()")
        rc = self._native_recorded(recording, "dose_run_cycle", ctypes.byref(c))
        if self._cb.pending is not None:
            self._raise_pending(rc, "dose_run_cycle")
        if rc < 0:
            err = self._error(rc, "dose_run_cycle")
            if rc == ESTALL:
                err.cycle = Cycle._from_c(c)
            raise err
        return Cycle._from_c(c)

    def run_for(self, dt):
        """Advance exactly dt seconds under the built-in controller of :meth:`run_cycle`, going
        on with the cycle under way (dose_run_for): cycles end and begin as repeated
        :meth:`run_cycle` calls would have them; a cycle that outlasts cycle.t_max ends flagged
        stalled. Returns ``(current, ended)``: the :class:`Cycle` figures so far of the cycle
        under way, and the list of the cycles that ended within dt (at most the last one's
        figures are kept: earlier ones in the same call appear as ``None``).

        The controller's memory lives in the model object (:attr:`cycle_run`)."""
        if self._cycle_run is None:
            self._cycle_run = _lib.new(_lib.CycleRun)
        current, last = _lib.new(_lib.Cycle), _lib.new(_lib.Cycle)
        rc = self._cdll.dose_run_for(self._handle, float(dt), ctypes.byref(self._cycle_run),
                                     ctypes.byref(current), ctypes.byref(last))
        self._check(rc, "dose_run_for")
        ended = [None] * (rc - 1) + [Cycle._from_c(last)] if rc > 0 else []
        return Cycle._from_c(current), ended

    @property
    def cycle_run(self):
        """The built-in controller's memory between :meth:`run_for` calls, as bytes: save it with
        :attr:`state` and assign both back to go on exactly from there (None: no run_for yet)."""
        return None if self._cycle_run is None else bytes(self._cycle_run)

    @cycle_run.setter
    def cycle_run(self, data):
        if data is None:
            self._cycle_run = None
            return
        data = bytes(data)
        if len(data) != ctypes.sizeof(_lib.CycleRun):
            raise ValueError("cycle_run: %d bytes, want %d (from Model.cycle_run)"
                             % (len(data), ctypes.sizeof(_lib.CycleRun)))
        self._cycle_run = _lib.CycleRun.from_buffer_copy(data)

    def run(self, cycles=1):
        """``cycles`` cycles in a row, each starting where the last ended; a list of
        :class:`Cycle`. A stall raises StallError with ``.cycle`` (the partial figures) and
        ``.cycles`` (the cycles completed before it)."""
        return self._run(cycles, None)

    def _run(self, cycles, recording):
        done = CycleTable()
        for _ in range(int(cycles)):
            try:
                done.append(self._run_cycle(recording))
            except StallError as err:
                err.cycles = CycleTable(done)
                raise
        return done

    def simulate(self, cycles=1, sample=5e-4, *, duration=None, u=1.0):
        """Simulate and record the time series; returns a :class:`Trajectory` of numpy arrays
        with the columns of dosesim's CSV.

        ``cycles`` cycles with the built-in controller (their figures in ``.cycles``), or, with
        ``duration``, that many seconds with the control input ``u`` held (dose_step).
        ``sample``: the sampling interval in seconds of model time (dense output), plus every
        event and the start of every run; 0 or None records every accepted integrator step.

        A stall raises StallError with ``.trajectory`` (what was recorded), ``.cycle`` and
        ``.cycles``. A Python observer set with set_observer is suspended meanwhile.
        """
        self._refuse_inside("simulate()")
        interval = 0.0 if sample is None else float(sample)
        recording = _Recording(interval)
        self._install_observer(None, 0.0)
        self._check(self._cdll.dose_set_recorder(self._handle, ctypes.byref(recording.struct)), "simulate")
        figures = []
        try:
            if duration is None:
                figures = self._run(cycles, recording)
            else:
                self._refuse_inside("step()")
                self._check(self._native_recorded(recording, "dose_step", float(duration), float(u)), "dose_step")
        except StallError as err:
            err.trajectory = Trajectory(recording.samples(), list(err.cycles) + [err.cycle], self.drive)
            raise
        finally:
            self._cdll.dose_set_recorder(self._handle, None)
            self._install_observer(self._observer_fn, self._observer_interval)
        return Trajectory(recording.samples(), figures, self.drive)

    # -- hooks --

    def set_motor(self, f):
        """Replace the motor's characteristic: ``f(omega_motor) -> torque`` (rad/s -> N*m at
        the motor shaft). None restores the built-in Kloss law.

        An exception raised inside f stops the run and is re-raised from the call that ran the
        model (run_cycle, step, ...). A non-finite result stops it with CallbackError."""
        self._refuse_inside("set_motor()")
        if f is None:
            self._check(self._cdll.dose_set_motor(self._handle, _lib.MOTOR_FN(), None), "dose_set_motor")
            self._motor = self._motor_fn = None
            self._motor_table = None
            return
        if not callable(f):
            raise TypeError("set_motor: %r is not callable" % (f,))
        callbacks = self._cb
        nan = math.nan

        def motor(omega_motor, user):
            if callbacks.pending is not None:
                return nan
            try:
                return float(f(omega_motor))
            except BaseException as e:  # noqa: B902 - re-raised after the C call
                callbacks.pending = e
                return nan

        fn = _lib.MOTOR_FN(motor)
        self._check(self._cdll.dose_set_motor(self._handle, fn, None), "dose_set_motor")
        self._motor, self._motor_fn = f, fn
        self._motor_table = None  # the hook replaced the table

    def set_cam(self, f):
        """Replace the cam law (cam drive only): ``f(phi) -> (s, ds/dphi, d2s/dphi2)`` for phi
        in [0, 2*pi), s in m. Sets cam.law to "user"; None removes the hook and restores the law
        that was set before.

        Exceptions inside f are re-raised as for set_motor."""
        if not DRIVES.reports(self._drive) & _lib.REPORTS_CAM:
            raise ValueError("set_cam: a cam hook needs drive='cam' (this model is %s)" % self.drive)
        self._refuse_inside("set_cam()")
        if f is None:
            self._check(self._cdll.dose_set_cam(self._handle, _lib.CAM_FN(), None), "dose_set_cam")
            self._cam = self._cam_fn = None
            if self["cam.law"] == "user":
                self["cam.law"] = self._law_before_cam_hook or "poly7"
            self._law_before_cam_hook = None
            return
        if not callable(f):
            raise TypeError("set_cam: %r is not callable" % (f,))
        callbacks = self._cb

        def cam(phi, s, user):
            if callbacks.pending is not None:
                return 1
            try:
                s0, s1, s2 = f(phi)
                s[0] = float(s0)
                s[1] = float(s1)
                s[2] = float(s2)
                return 0
            except BaseException as e:  # noqa: B902 - re-raised after the C call
                callbacks.pending = e
                return 1

        fn = _lib.CAM_FN(cam)
        self._check(self._cdll.dose_set_cam(self._handle, fn, None), "dose_set_cam")
        law = self["cam.law"]
        if law != "user":
            try:
                self["cam.law"] = "user"  # evaluates the new hook when the model is at its start
            except BaseException:
                # the hook failed: the model goes back to its law and hook as before the call
                self._cdll.dose_set_cam(self._handle, self._cam_fn or _lib.CAM_FN(), None)
                self._cdll.dose_set_string(self._handle, b"cam.law", law.encode())
                raise
            self._law_before_cam_hook = law
        self._cam, self._cam_fn = f, fn

    # -- tabulated laws --

    def set_motor_table(self, omega_motor, torque=None):
        """The motor's torque from a measured curve: ``omega_motor`` (rad/s at the motor shaft,
        increasing) and ``torque`` (N*m), lists or numpy arrays of the same length (at least 2).
        Between the rows a monotone cubic (PCHIP), beyond them the end torques held; the rows
        must cover 0 .. motor.sync_speed (checked when a run starts). Replaces a motor hook;
        ``None`` removes it (the Kloss law). The values are copied into the model object."""
        self._refuse_inside("set_motor_table()")
        if omega_motor is None:
            self._check(self._cdll.dose_set_motor_table(self._handle, None, None, 0), "dose_set_motor_table")
            self._motor_table = None
            return
        w, m = _table_columns("set_motor_table", omega_motor, torque, "omega_motor", "torque")
        self._check(self._cdll.dose_set_motor_table(self._handle, w, m, len(w)), "dose_set_motor_table")
        self._motor_table = (w, m)
        self._motor = self._motor_fn = None  # the table replaced the hook

    @property
    def motor_table(self):
        """The motor table set (``(omega_motor, torque)`` as lists), or None."""
        return None if self._motor_table is None else (list(self._motor_table[0]), list(self._motor_table[1]))

    def set_cam_table(self, phi, lift=None):
        """The cam law from a table (cam drive only): ``phi`` (rad, increasing from 0 to 2*pi, the
        last row repeating the first) and ``lift`` (m), lists or numpy arrays (at least 5 rows).
        A periodic cubic spline through the rows; the rise runs from the lowest row to the
        highest. Sets cam.law to "table"; ``None`` removes the table and restores the law set
        before. The values are copied into the model object."""
        if not DRIVES.reports(self._drive) & _lib.REPORTS_CAM:
            raise ValueError("set_cam_table: a cam table needs drive='cam' (this model is %s)" % self.drive)
        self._refuse_inside("set_cam_table()")
        if phi is None:
            self._check(self._native("dose_set_cam_table", None, None, 0, None, 0), "dose_set_cam_table")
            self._cam_table = None
            if self["cam.law"] == "table":
                self["cam.law"] = self._law_before_cam_table or "poly7"
            self._law_before_cam_table = None
            return
        p, s = _table_columns("set_cam_table", phi, lift, "phi", "lift")
        need = self._cdll.dose_cam_table_work_size(len(p))
        work = (ctypes.c_double * max(need, 1))()
        self._check(self._native("dose_set_cam_table", p, s, len(p), work, need), "dose_set_cam_table")
        self._cam_table = (p, s, work)
        law = self["cam.law"]
        if law != "table":
            self["cam.law"] = "table"
            self._law_before_cam_table = law

    @property
    def cam_table(self):
        """The cam table set (``(phi, lift)`` as lists), or None."""
        return None if self._cam_table is None else (list(self._cam_table[0]), list(self._cam_table[1]))

    def set_observer(self, f, interval=0.0):
        """Call ``f(sample)`` (a :class:`Sample`) every ``interval`` seconds of model time (0:
        every accepted step), at every event and at the start of every run. A true return value
        stops the run (CallbackError); an exception stops it and is re-raised. None removes it.
        For recording, :meth:`simulate` is much faster."""
        self._refuse_inside("set_observer()")
        if f is None:
            self._observer = self._observer_fn = None
            self._observer_interval = 0.0
            self._install_observer(None, 0.0)
            return
        if not callable(f):
            raise TypeError("set_observer: %r is not callable" % (f,))
        callbacks = self._cb
        from_address = _lib.Sample.from_address
        make = Sample._from_c

        def observer(address, user):
            if callbacks.pending is not None:
                return 1
            try:
                return 1 if f(make(from_address(address))) else 0
            except BaseException as e:  # noqa: B902 - re-raised after the C call
                callbacks.pending = e
                return 1

        fn = _lib.OBSERVER_FN(observer)
        self._install_observer(fn, float(interval))
        self._observer, self._observer_fn, self._observer_interval = f, fn, float(interval)

    def _install_observer(self, fn, interval):
        if fn is None:
            fn = _lib.OBSERVER_FN()  # NULL: no observer
        self._check(self._cdll.dose_set_observer(self._handle, fn, None, interval), "dose_set_observer")
        self._installed_observer = fn  # keep whatever the library holds alive


def _table_columns(function, xs, ys, xname, yname):
    """Two columns of a table as ctypes arrays the library may keep pointing into: sequences
    or numpy arrays of numbers, of one length."""
    if ys is None:
        raise TypeError("%s: give both %s and %s" % (function, xname, yname))
    try:
        x = [float(v) for v in xs]
        y = [float(v) for v in ys]
    except (TypeError, ValueError):
        raise TypeError("%s: %s and %s must be sequences of numbers" % (function, xname, yname)) from None
    if len(x) != len(y):
        raise ValueError("%s: %d values of %s but %d of %s: one of each per row"
                         % (function, len(x), xname, len(y), yname))
    return (ctypes.c_double * len(x))(*x), (ctypes.c_double * len(y))(*y)


class ParamsView(Mapping):
    """``m.params``: name -> :class:`Parameter` for the parameters of the model's drive, in the
    library's table order; values read live from the model."""

    def __init__(self, model):
        self._model = model
        self._infos = parameters(model.drive)
        self._names = {p.name: p for p in self._infos}

    def __getitem__(self, name):
        info = self._names.get(name)
        if info is None:
            if name in _param_infos()[1]:
                raise KeyError("%s is not a parameter of the %s drive" % (name, self._model.drive))
            raise KeyError(name)
        raw = ctypes.c_double()
        m = self._model
        rc = m._cdll.dose_get(m._handle, _c_string(name, "a parameter name"), ctypes.byref(raw))
        if rc < 0:
            raise m._error(rc, "dose_get")
        return Parameter(name=name, value=_typed(info, raw.value), raw=raw.value,
                         default=info.default(m.drive), unit=info.unit, doc=info.doc,
                         kind=info.kind, labels=info.labels, min=info.min, max=info.max,
                         min_open=info.min_open, max_open=info.max_open, drives=info.drives)

    def __iter__(self):
        return iter(self._names)

    def __len__(self):
        return len(self._names)

    def __contains__(self, name):
        return name in self._names

    def table(self):
        """The parameters as a text table: name, value, unit, default, bounds, description."""
        rows = [("name", "value", "unit", "default", "bounds", "description")]
        for name in self._names:
            p = self[name]
            rows.append((name, "%g" % p.value if not isinstance(p.value, str) else p.value,
                         p.unit, "%g" % p.default if not isinstance(p.default, str) else p.default,
                         " | ".join(p.labels) if p.labels else p.bounds, p.doc))
        widths = [max(len(r[i]) for r in rows) for i in range(5)]
        return "\n".join("  ".join(c.ljust(w) for c, w in zip(r[:5], widths)) + "  " + r[5]
                         for r in rows)

    def __repr__(self):
        return "<params of a %s model: %d parameters; .table() lists them>" % (self._model.drive, len(self))
