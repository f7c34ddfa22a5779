"""The ctypes face of libdose: loading, the struct declarations and the one table of functions.

Everything here mirrors include/dose.h and nothing else: the structs are declared once, member
for member and in order as in the header (their first member is ``uint32_t size``), and every
function the header declares is given its ``argtypes``/``restype`` in :data:`FUNCTIONS`. The rest
of the package reaches the C library only through :func:`lib`.

Where the library comes from, in this order:

1. the ``DOSE_LIBRARY`` environment variable (a path to the shared library; if it is set and does
   not load, that is an error -- no silent fallback to another copy);
2. the build tree: ``build/libdose.so.1`` two directories above this package (``make`` puts it
   there);
3. the copy shipped inside the package (``pip install python/`` after ``make`` puts one there);
4. the system's ``libdose.so.1`` (the dynamic loader's search path, e.g. after ``make install``).

The library's ``dose_version()`` must have the major version the binding was written for and at
least its minor version (a newer minor version only adds functions and grows structs at their
end, which the ``size`` members make safe).
"""

import ctypes
import os
import threading
from ctypes import (CFUNCTYPE, POINTER, Structure, c_char_p, c_double, c_int, c_size_t, c_uint,
                    c_uint32, c_uint64, c_void_p)

from .errors import LibraryError

#: The version of include/dose.h this binding was written for (DOSE_VERSION_NUMBER).
EXPECTED_VERSION = 10200
SONAME = "libdose.so.1"

# ---- enumerations of dose.h ------------------------------------------------------------------

DRIVE_CAM = 0
DRIVE_HYDRAULIC = 1

MODE_STUCK = 0
MODE_SLIDE_FWD = 1
MODE_SLIDE_BWD = 2
MODE_AT_BOTTOM = 3
MODE_AT_TOP = 4

FLAG_STALLED = 1
FLAG_CAVITATION = 2
FLAG_STIFF = 4
FLAG_RELIEF = 8

PARAM_REAL = 0
PARAM_INTEGER = 1
PARAM_ENUM = 2
PARAM_KIND_MASK = 3
PARAM_MIN_OPEN = 4
PARAM_MAX_OPEN = 8

USED_BY_CAM = 1 << DRIVE_CAM
USED_BY_HYDRAULIC = 1 << DRIVE_HYDRAULIC

REPORTS_SHAFT = 1
REPORTS_POWER_CHAMBER = 2
REPORTS_CAM = 4

METHOD_DOPRI5 = 0
METHOD_RK4 = 1
METHOD_RODAS4 = 2
METHOD_RODAS5P = 3

ODE_MAX_ROOTS = 32

# ---- structs (exactly as in dose.h) ----------------------------------------------------------


class OdeStats(Structure):
    """dose_ode_stats_t"""
    _fields_ = [
        ("size", c_uint32),
        ("nfev", c_uint64),
        ("nsteps", c_uint64),
        ("naccept", c_uint64),
        ("nreject", c_uint64),
        ("nroots", c_uint64),
        ("stiff", c_int),
        ("h_last", c_double),
        ("njac", c_uint64),
        ("ndecomp", c_uint64),
    ]


class ParamInfo(Structure):
    """dose_param_info_t"""
    _fields_ = [
        ("size", c_uint32),
        ("flags", c_int),
        ("drives", c_int),
        ("nlabels", c_int),
        ("name", c_char_p),
        ("unit", c_char_p),
        ("doc", c_char_p),
        ("labels", POINTER(c_char_p)),
        ("default_cam", c_double),
        ("default_hydraulic", c_double),
        ("min", c_double),
        ("max", c_double),
    ]


class State(Structure):
    """dose_state_t"""
    _fields_ = [
        ("size", c_uint32),
        ("mode", c_int),
        ("t", c_double),
        ("phi", c_double),
        ("omega", c_double),
        ("x", c_double),
        ("v", c_double),
        ("p_pow", c_double),
        ("p_disp", c_double),
        ("p7", c_double),
        ("p8", c_double),
        ("v_out", c_double),
        ("v_in", c_double),
        ("e_motor", c_double),
        ("u", c_double),
    ]


class Sample(Structure):
    """dose_sample_t"""
    _fields_ = [
        ("size", c_uint32),
        ("mode", c_int),
        ("t", c_double),
        ("phi", c_double),
        ("omega", c_double),
        ("x", c_double),
        ("v", c_double),
        ("p_pow", c_double),
        ("p_disp", c_double),
        ("p7", c_double),
        ("p8", c_double),
        ("v_out", c_double),
        ("v_in", c_double),
        ("e_motor", c_double),
        ("u", c_double),
        ("q_delivery", c_double),
        ("q_supply", c_double),
        ("q_unload", c_double),
        ("motor_torque", c_double),
        ("drive_torque", c_double),
        ("load_torque", c_double),
        ("pressure_angle", c_double),
        ("q_relief", c_double),
    ]


class Cycle(Structure):
    """dose_cycle_t"""
    _fields_ = [
        ("size", c_uint32),
        ("flags", c_int),
        ("t_start", c_double),
        ("duration", c_double),
        ("forward_duration", c_double),
        ("v_delivered", c_double),
        ("v_intake", c_double),
        ("v_geometric", c_double),
        ("volumetric_efficiency", c_double),
        ("p_disp_max", c_double),
        ("p_disp_min", c_double),
        ("p_pow_max", c_double),
        ("omega_min", c_double),
        ("omega_max", c_double),
        ("motor_torque_max", c_double),
        ("e_motor", c_double),
        ("mean_power", c_double),
        ("pressure_angle_max", c_double),
        ("nsteps", c_uint64),
        ("nrejected", c_uint64),
        ("nfev", c_uint64),
        ("nevents", c_uint64),
        ("njac", c_uint64),
        ("ndecomp", c_uint64),
    ]


class CycleRun(Structure):
    """dose_cycle_run_t (since 1.2)"""
    _fields_ = [
        ("size", c_uint32),
        ("kept", c_double * 64),
    ]


class Recorder(Structure):
    """dose_recorder_t (since 1.2): arrays of dose_sample_t the library writes into"""
    _fields_ = [
        ("size", c_uint32),
        ("sample_size", c_uint32),
        ("interval", c_double),
        ("samples", c_void_p),
        ("lo", c_void_p),
        ("hi", c_void_p),
        ("capacity", c_size_t),
        ("count", c_size_t),
        ("total", c_uint64),
    ]


#: The structs by their C names (the struct-layout tests walk this).
class OdeMethodInfo(Structure):
    """dose_ode_method_info_t"""
    _fields_ = [
        ("size", c_uint32),
        ("name", c_char_p),
        ("order", c_int),
        ("error_order", c_int),
        ("dense_order", c_int),
        ("uses_jacobian", c_int),
        ("fixed_step", c_int),
        ("long_steps", c_int),
    ]


class DriveInfo(Structure):
    """dose_drive_info_t"""
    _fields_ = [
        ("size", c_uint32),
        ("name", c_char_p),
        ("description", c_char_p),
        ("reports", c_int),
    ]


STRUCTS = {
    "dose_ode_stats_t": OdeStats,
    "dose_ode_method_info_t": OdeMethodInfo,
    "dose_drive_info_t": DriveInfo,
    "dose_param_info_t": ParamInfo,
    "dose_state_t": State,
    "dose_sample_t": Sample,
    "dose_cycle_t": Cycle,
    "dose_cycle_run_t": CycleRun,
    "dose_recorder_t": Recorder,
}


def new(struct_type):
    """A zeroed struct with its ``size`` member set, as the API wants it."""
    s = struct_type()
    s.size = ctypes.sizeof(struct_type)
    return s


# ---- callback types --------------------------------------------------------------------------

# The sample pointer of the observer is received as a plain address (c_void_p): the recorder of
# Model.simulate copies the struct from there with one memmove, without building a pointer object.
RHS_FN = CFUNCTYPE(c_int, c_double, POINTER(c_double), POINTER(c_double), c_void_p)
ROOT_FN = CFUNCTYPE(c_int, c_double, POINTER(c_double), POINTER(c_double), c_void_p)
JAC_FN = CFUNCTYPE(c_int, c_double, POINTER(c_double), POINTER(c_double), POINTER(c_double), c_void_p)
MOTOR_FN = CFUNCTYPE(c_double, c_double, c_void_p)
CAM_FN = CFUNCTYPE(c_int, c_double, POINTER(c_double), c_void_p)
OBSERVER_FN = CFUNCTYPE(c_int, c_void_p, c_void_p)  # (const dose_sample_t *, void *)
PROGRESS_FN = CFUNCTYPE(c_int, c_double, c_uint64, c_void_p)

# ---- the one table of functions: name -> (restype, argtypes) ---------------------------------

_ode = c_void_p    # dose_ode_t *
_model = c_void_p  # dose_model_t *
_pdouble = POINTER(c_double)

FUNCTIONS = {
    # 1. versions and errors
    "dose_version": (c_int, []),
    "dose_version_string": (c_char_p, []),
    "dose_strerror": (c_char_p, [c_int]),
    # 2. the ODE integrator
    "dose_ode_new": (_ode, [c_size_t, RHS_FN, c_void_p]),
    "dose_ode_free": (None, [_ode]),
    "dose_ode_size": (c_size_t, [c_size_t]),
    "dose_ode_init_in": (_ode, [c_void_p, c_size_t, c_size_t, RHS_FN, c_void_p]),
    "dose_ode_set_method": (c_int, [_ode, c_int]),
    "dose_ode_set_tolerances": (c_int, [_ode, c_double, c_double]),
    "dose_ode_set_tolerances_v": (c_int, [_ode, c_double, _pdouble]),
    "dose_ode_set_max_steps": (c_int, [_ode, c_uint64]),
    "dose_ode_set_max_step_size": (c_int, [_ode, c_double]),
    "dose_ode_set_initial_step": (c_int, [_ode, c_double]),
    "dose_ode_set_roots": (c_int, [_ode, c_size_t, ROOT_FN, POINTER(c_int)]),
    "dose_ode_set_root_samples": (c_int, [_ode, c_uint]),
    "dose_ode_set_jacobian": (c_int, [_ode, JAC_FN]),
    "dose_ode_set_autonomous": (c_int, [_ode, c_int]),
    "dose_ode_init": (c_int, [_ode, c_double, _pdouble]),
    "dose_ode_advance": (c_int, [_ode, c_double, _pdouble, _pdouble]),
    "dose_ode_step": (c_int, [_ode, c_double, _pdouble, _pdouble]),
    "dose_ode_root_info": (c_int, [_ode, POINTER(c_int)]),
    "dose_ode_dense": (c_int, [_ode, c_double, _pdouble]),
    "dose_ode_get_stats": (c_int, [_ode, POINTER(OdeStats)]),
    "dose_ode_reset_stats": (c_int, [_ode]),
    "dose_ode_method_info": (c_int, [c_int, POINTER(OdeMethodInfo)]),
    # 3. the dosing model
    "dose_model_new": (_model, [c_int]),
    "dose_model_free": (None, [_model]),
    "dose_model_size": (c_size_t, []),
    "dose_model_init_in": (_model, [c_void_p, c_size_t, c_int]),
    "dose_model_drive": (c_int, [_model]),
    "dose_set": (c_int, [_model, c_char_p, c_double]),
    "dose_set_string": (c_int, [_model, c_char_p, c_char_p]),
    "dose_get": (c_int, [_model, c_char_p, _pdouble]),
    "dose_last_error": (c_char_p, [_model]),
    "dose_validate": (c_int, [_model]),
    "dose_param_count": (c_int, []),
    "dose_param_info": (c_int, [c_int, POINTER(ParamInfo)]),
    "dose_param_find": (c_int, [c_char_p]),
    "dose_set_motor": (c_int, [_model, MOTOR_FN, c_void_p]),
    "dose_set_cam": (c_int, [_model, CAM_FN, c_void_p]),
    "dose_reset": (c_int, [_model]),
    "dose_get_state": (c_int, [_model, POINTER(State)]),
    "dose_set_state": (c_int, [_model, POINTER(State)]),
    "dose_step": (c_int, [_model, c_double, c_double]),
    "dose_run_cycle": (c_int, [_model, POINTER(Cycle)]),
    "dose_set_observer": (c_int, [_model, OBSERVER_FN, c_void_p, c_double]),
    "dose_get_sample": (c_int, [_model, POINTER(Sample)]),
    "dose_get_stats": (c_int, [_model, POINTER(OdeStats)]),
    "dose_drive_count": (c_int, []),
    "dose_drive_info": (c_int, [c_int, POINTER(DriveInfo)]),
    "dose_drive_find": (c_int, [c_char_p]),
    "dose_param_default": (c_int, [c_int, c_int, _pdouble]),
    "dose_interrupt": (None, [_model]),
    "dose_set_progress": (c_int, [_model, PROGRESS_FN, c_void_p, c_uint64]),
    "dose_run_for": (c_int, [_model, c_double, POINTER(CycleRun), POINTER(Cycle), POINTER(Cycle)]),
    "dose_set_recorder": (c_int, [_model, POINTER(Recorder)]),
    "dose_set_motor_table": (c_int, [_model, _pdouble, _pdouble, c_size_t]),
    "dose_cam_table_work_size": (c_size_t, [c_size_t]),
    "dose_set_cam_table": (c_int, [_model, _pdouble, _pdouble, c_size_t, _pdouble, c_size_t]),
    "dose_snapshot_size": (c_size_t, []),
    "dose_snapshot_save": (c_int, [_model, c_void_p, c_size_t]),
    "dose_snapshot_restore": (c_int, [_model, c_void_p, c_size_t]),
}

# ---- loading ---------------------------------------------------------------------------------

_PACKAGE_DIR = os.path.dirname(os.path.abspath(__file__))
#: The build tree's library, relative to this package (python/dosing -> build/).
BUILD_TREE_LIBRARY = os.path.normpath(os.path.join(_PACKAGE_DIR, os.pardir, os.pardir, "build", SONAME))
#: The copy a pip-installed package ships beside its modules (python/setup.py puts it there).
SHIPPED_LIBRARY = os.path.join(_PACKAGE_DIR, SONAME)


def version_text(number):
    """10203 -> '1.2.3'."""
    return "%d.%d.%d" % (number // 10000, number // 100 % 100, number % 100)


def _declare(cdll, where):
    for name, (restype, argtypes) in FUNCTIONS.items():
        try:
            fn = getattr(cdll, name)
        except AttributeError:
            raise LibraryError("%s does not export %s: not libdose %s, or a broken build"
                               % (where, name, version_text(EXPECTED_VERSION))) from None
        fn.restype = restype
        fn.argtypes = argtypes


def _check_version(cdll, where):
    try:
        number = cdll.dose_version()
    except AttributeError:
        raise LibraryError("%s is not libdose (it has no dose_version)" % where) from None
    major, minor = number // 10000, number // 100 % 100
    want_major, want_minor = EXPECTED_VERSION // 10000, EXPECTED_VERSION // 100 % 100
    if major != want_major or minor < want_minor:
        raise LibraryError(
            "%s is libdose %s, but this binding (dosing) needs libdose %d.x with x >= %d "
            "(it was written for %s); rebuild the library (make) or point DOSE_LIBRARY at a "
            "matching one" % (where, version_text(number), want_major, want_minor,
                              version_text(EXPECTED_VERSION)))
    return number


def load_library(environ=None):
    """Find, load, check and declare libdose; returns ``(cdll, path)``.

    Does not cache: :func:`lib` does. ``environ`` defaults to ``os.environ`` (tests pass their own).
    """
    environ = os.environ if environ is None else environ
    tried = []
    explicit = environ.get("DOSE_LIBRARY")
    if explicit:
        try:
            cdll = ctypes.CDLL(explicit)
        except OSError as e:
            raise LibraryError("DOSE_LIBRARY=%s: cannot load it: %s" % (explicit, e)) from None
        path = explicit
    else:
        cdll = path = None
        tried.append("DOSE_LIBRARY (not set)")
        for candidate in (BUILD_TREE_LIBRARY, SHIPPED_LIBRARY):
            if cdll is not None:
                break
            if not os.path.exists(candidate):
                tried.append("%s (no such file)" % candidate)
                continue
            try:
                cdll = ctypes.CDLL(candidate)
                path = candidate
            except OSError as e:
                tried.append("%s (%s)" % (candidate, e))
        if cdll is None:
            try:
                cdll = ctypes.CDLL(SONAME)
                path = SONAME
            except OSError as e:
                tried.append("%s on the system's library path (%s)" % (SONAME, e))
        if cdll is None:
            raise LibraryError("libdose not found; tried: %s. Build it with `make`, install it "
                               "(`make install`), or set DOSE_LIBRARY to its path" % "; ".join(tried))
    _check_version(cdll, path)
    _declare(cdll, path)
    return cdll, path


_lock = threading.Lock()
_loaded = None


def lib():
    """The loaded, checked and declared library (loaded on first use; thread-safe)."""
    global _loaded
    if _loaded is None:
        with _lock:
            if _loaded is None:
                _loaded = load_library()
    return _loaded[0]


def library_path():
    """The path (or soname) the library was loaded from."""
    lib()
    return _loaded[1]


def strerror(code):
    return lib().dose_strerror(code).decode()
