"""dosing -- libdose, the dynamics of volumetric liquid dosing systems, from Python.

A ctypes binding of libdose's public API (include/dose.h), on the standard library alone; numpy
for the time series, pandas for ``to_pandas()``, matplotlib for the paper's Figure 7 (all three
optional, imported when first needed)::

    import dosing
    m = dosing.Model("hydraulic", line__delivery_pressure=8e6)
    m["dispenser.bore"] = 0.022
    cycle = m.run_cycle()                    # a Cycle: duration, v_delivered, p_disp_max, ...
    traj = m.simulate(cycles=1, sample=1e-4) # numpy arrays: traj.t, traj.x, traj.Q1, ...
    dosing.plot(traj).savefig("figure7.png")

The library is found through DOSE_LIBRARY, else the build tree (build/libdose.so.1), else the
system's libdose.so.1, when it is first needed (the first Model, dosing.version(), ...).
docs/python.md has the whole story.
"""

from . import errors
from ._lib import EXPECTED_VERSION, load_library
from .errors import (CallbackError, DoseError, InconsistentParametersError, IntegrationError,
                     InvalidArgumentError, InvalidParameterError, LibraryError, OutOfMemoryError,
                     OutOfRangeError,
                     StallError, StateError, UnknownParameterError)
from .model import (COLUMNS, DRIVES, Cycle, CycleTable, Mode, Model, Parameter, ParamInfo, Sample, State,
                    Trajectory, kloss, library_path, param_info, parameters, strerror, version,
                    version_number)


from .plotting import plot  # matplotlib itself is imported when a figure is drawn
from .study import sweep
from . import expr
from .optimization import OptimizeResult, optimize, sensitivity  # scipy and pandas imported when called


__version__ = "1.3.0"

__all__ = [
    "Model", "Mode", "Cycle", "CycleTable", "State", "Sample", "Trajectory", "Parameter", "ParamInfo",
    "COLUMNS", "DRIVES", "parameters", "param_info", "version", "version_number", "library_path",
    "strerror", "kloss", "plot", "sweep", "load_library", "EXPECTED_VERSION", "errors",
    "DoseError", "InvalidArgumentError", "InvalidParameterError", "UnknownParameterError",
    "InconsistentParametersError", "StallError", "IntegrationError", "CallbackError",
    "StateError", "OutOfMemoryError", "OutOfRangeError", "LibraryError",
    "optimize", "sensitivity", "OptimizeResult", "expr",
]
