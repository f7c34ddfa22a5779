"""Shared helpers of the dosesim tests: running the program, and libdose through ctypes.

`make check` sets DOSESIM (the program) and DOSE_LIBRARY (the shared library); run by hand:
    DOSESIM=build/dosesim DOSE_LIBRARY=build/libdose.so.1 python3 -m unittest discover -s tests/cli -t tests/cli
"""
import ctypes
import os
import shutil
import subprocess
import tempfile
import unittest

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
DOSESIM = os.path.abspath(os.environ.get("DOSESIM", os.path.join(ROOT, "build", "dosesim")))
DOSE_LIBRARY = os.path.abspath(os.environ.get("DOSE_LIBRARY", os.path.join(ROOT, "build", "libdose.so.1")))
EXAMPLES = os.path.join(ROOT, "examples")

DRIVE_CAM, DRIVE_HYDRAULIC = 0, 1
FLAG_STALLED, FLAG_CAVITATION, FLAG_STIFF = 1, 2, 4
ESTALL = -10


def run_dosesim(*args, cwd=None, timeout=600):
    """Run dosesim with args; returns the CompletedProcess (text, both streams captured)."""
    return subprocess.run([DOSESIM, *args], cwd=cwd, capture_output=True, text=True, timeout=timeout)


class TempDirTestCase(unittest.TestCase):
    """A test with its own working directory, removed afterwards."""

    def setUp(self):
        self.dir = tempfile.mkdtemp(prefix="dosesim-test-")
        self.addCleanup(shutil.rmtree, self.dir, ignore_errors=True)

    def path(self, name):
        return os.path.join(self.dir, name)

    def write(self, name, text):
        with open(self.path(name), "w", encoding="utf-8") as f:
            f.write(text)
        return self.path(name)

    def dosesim(self, *args, timeout=600):
        return run_dosesim(*args, cwd=self.dir, timeout=timeout)


# ---- libdose through ctypes ---------------------------------------------------------------------

class Cycle(ctypes.Structure):
    """dose_cycle_t of include/dose.h."""
    _fields_ = [("size", ctypes.c_uint32), ("flags", ctypes.c_int)] + [
        (name, ctypes.c_double) for name in (
            "t_start", "duration", "forward_duration", "v_delivered", "v_intake", "v_geometric",
            "volumetric_efficiency", "p_disp_max", "p_disp_min", "p_pow_max", "omega_min", "omega_max",
            "motor_torque_max", "e_motor", "mean_power", "pressure_angle_max")
    ] + [(name, ctypes.c_uint64) for name in ("nsteps", "nrejected", "nfev", "nevents", "njac", "ndecomp")]


CYCLE_REALS = [name for name, kind in Cycle._fields_ if kind is ctypes.c_double]
CYCLE_COUNTS = [name for name, kind in Cycle._fields_ if kind is ctypes.c_uint64]


class ParamInfo(ctypes.Structure):
    """dose_param_info_t of include/dose.h."""
    _fields_ = [("size", ctypes.c_uint32), ("flags", ctypes.c_int), ("drives", ctypes.c_int),
                ("nlabels", ctypes.c_int), ("name", ctypes.c_char_p), ("unit", ctypes.c_char_p),
                ("doc", ctypes.c_char_p), ("labels", ctypes.POINTER(ctypes.c_char_p)),
                ("default_cam", ctypes.c_double), ("default_hydraulic", ctypes.c_double),
                ("min", ctypes.c_double), ("max", ctypes.c_double)]


_lib = None


def lib():
    """The shared library, loaded once, with the prototypes the tests use."""
    global _lib
    if _lib is None:
        so = ctypes.CDLL(DOSE_LIBRARY)
        so.dose_model_new.restype = ctypes.c_void_p
        so.dose_model_new.argtypes = [ctypes.c_int]
        so.dose_model_free.argtypes = [ctypes.c_void_p]
        so.dose_set_string.argtypes = [ctypes.c_void_p, ctypes.c_char_p, ctypes.c_char_p]
        so.dose_run_cycle.argtypes = [ctypes.c_void_p, ctypes.POINTER(Cycle)]
        so.dose_last_error.restype = ctypes.c_char_p
        so.dose_last_error.argtypes = [ctypes.c_void_p]
        so.dose_version_string.restype = ctypes.c_char_p
        so.dose_param_info.argtypes = [ctypes.c_int, ctypes.POINTER(ParamInfo)]
        _lib = so
    return _lib


def library_version():
    return lib().dose_version_string().decode()


def params():
    """Every parameter of the library's table as a ParamInfo."""
    out = []
    for i in range(lib().dose_param_count()):
        info = ParamInfo()
        info.size = ctypes.sizeof(ParamInfo)
        assert lib().dose_param_info(i, ctypes.byref(info)) == 0
        out.append(info)
    return out


def run_cycles_directly(drive, ncycles, settings=()):
    """dose_run_cycle called ncycles times on a new model; returns (list of Cycle, last return code)."""
    so = lib()
    m = so.dose_model_new(drive)
    assert m, "dose_model_new failed"
    try:
        for name, value in settings:
            rc = so.dose_set_string(m, name.encode(), str(value).encode())
            assert rc == 0, so.dose_last_error(m).decode()
        cycles, rc = [], 0
        for _ in range(ncycles):
            c = Cycle()
            c.size = ctypes.sizeof(Cycle)
            rc = so.dose_run_cycle(m, ctypes.byref(c))
            cycles.append(c)
            if rc < 0:
                break
        return cycles, rc
    finally:
        so.dose_model_free(m)


# ---- CSV ----------------------------------------------------------------------------------------

CSV_COLUMNS = ["t (s)", "phi (rad)", "omega (rad/s)", "x (m)", "v (m/s)", "p_pow (Pa)", "p_disp (Pa)",
               "Q1 (m^3/s)", "Q2 (m^3/s)", "drive_torque (N*m)", "motor_torque (N*m)", "u (1)", "mode"]
