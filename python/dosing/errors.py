"""Exceptions of the dosing binding.

Every negative return code of libdose becomes a :class:`DoseError` (or a subclass of it) that
carries the code, its ``DOSE_E*`` name, the C function that failed and the message of
``dose_last_error`` -- the library's own words, e.g.
``dispenser.bore = -1: must be > 0``.

The subclasses also derive from the closest built-in exception, so that ordinary Python code
that catches ``ValueError`` or ``KeyError`` keeps working.
"""

# The codes of include/dose.h (enum DOSE_E*); the binding never guesses them at run time.
OK = 0
ROOT = 1
EINVAL = -1
ENOMEM = -2
ESTEP = -3
EMAXSTEPS = -4
ECALLBACK = -5
ENONFINITE = -6
EUNKNOWN = -7
ERANGE = -8
EINCONSISTENT = -9
ESTALL = -10
ESTATE = -11
ESINGULAR = -12
EMISUSE = -13
EINTERRUPTED = -14
FULL = 2

CODE_NAMES = {
    OK: "DOSE_OK",
    ROOT: "DOSE_ROOT",
    EINVAL: "DOSE_EINVAL",
    ENOMEM: "DOSE_ENOMEM",
    ESTEP: "DOSE_ESTEP",
    EMAXSTEPS: "DOSE_EMAXSTEPS",
    ECALLBACK: "DOSE_ECALLBACK",
    ENONFINITE: "DOSE_ENONFINITE",
    EUNKNOWN: "DOSE_EUNKNOWN",
    ERANGE: "DOSE_ERANGE",
    EINCONSISTENT: "DOSE_EINCONSISTENT",
    ESTALL: "DOSE_ESTALL",
    ESTATE: "DOSE_ESTATE",
    ESINGULAR: "DOSE_ESINGULAR",
    EMISUSE: "DOSE_EMISUSE",
    EINTERRUPTED: "DOSE_EINTERRUPTED",
    FULL: "DOSE_FULL",
}


class LibraryError(ImportError):
    """libdose could not be found or loaded, or its version is not the one the binding expects."""


class DoseError(Exception):
    """A libdose call failed.

    Attributes:
        code:      the negative DOSE_E* code the C function returned
        code_name: its name, e.g. ``"DOSE_ERANGE"``
        message:   what ``dose_last_error`` said (or ``dose_strerror`` when the model said nothing)
        function:  the C function that failed, e.g. ``"dose_set"``
    """

    def __init__(self, message, code=None, function=None):
        super().__init__(message)
        self.message = message
        self.code = code
        self.code_name = CODE_NAMES.get(code, str(code)) if code is not None else None
        self.function = function

    def __str__(self):
        return self.message


class InvalidArgumentError(DoseError, ValueError):
    """DOSE_EINVAL: a NaN, a bad step size, a state that does not fit, ..."""


class OutOfRangeError(InvalidArgumentError):
    """DOSE_ERANGE: a value outside its documented bounds (a control input u outside [0, 1], a
    plunger position outside the stroke, ...)."""


class InvalidParameterError(InvalidArgumentError):
    """A parameter value that dose_set refused by itself: not finite (DOSE_EINVAL), outside its
    bounds, not whole, not a valid index (DOSE_ERANGE). ``parameter`` names the parameter; the
    message says which rule was broken."""

    parameter = None


class UnknownParameterError(DoseError, KeyError):
    """DOSE_EUNKNOWN: no parameter of that name, or no such enumeration label."""

    parameter = None


class InconsistentParametersError(DoseError, ValueError):
    """DOSE_EINCONSISTENT: values valid alone that contradict each other (rod >= bore, ...).

    The message names every parameter involved."""


class IntegrationError(DoseError, ArithmeticError):
    """The integrator could not go on: DOSE_ESTEP, DOSE_EMAXSTEPS, DOSE_ENONFINITE,
    DOSE_ESINGULAR."""


class CallbackError(DoseError):
    """DOSE_ECALLBACK: a hook or observer failed without a Python exception to re-raise (a motor
    hook that returned NaN, a cam hook that returned a non-finite lift, ...)."""


class StallError(DoseError):
    """DOSE_ESTALL: a cycle did not end within ``cycle.t_max``.

    Nothing is lost: ``cycle`` holds the figures of the stalled cycle so far (its ``stalled``
    flag set), ``cycles`` the cycles of the same ``run()`` call completed before it, and the
    model stays usable."""

    cycle = None
    cycles = ()


class StateError(DoseError):
    """DOSE_ESTATE: a call out of order."""


class OutOfMemoryError(DoseError, MemoryError):
    """DOSE_ENOMEM."""


class MisuseError(DoseError, RuntimeError):
    """DOSE_EMISUSE: a call that changes or runs a model made from inside one of its own hooks or
    observer (reset(), a parameter, step(), run_cycle(), a hook setter...). Nothing was changed;
    the running call goes on. (close() inside is not an error: it is done when the call returns.)"""


class InterruptedRunError(DoseError):
    """DOSE_EINTERRUPTED: Model.interrupt() (from another thread) or a progress callback stopped a
    run at a step boundary; the model holds that point and goes on from it. Ctrl-C raises
    KeyboardInterrupt instead, the model just as usable."""


_BY_CODE = {
    EINVAL: InvalidArgumentError,
    ENOMEM: OutOfMemoryError,
    ESTEP: IntegrationError,
    EMAXSTEPS: IntegrationError,
    ECALLBACK: CallbackError,
    ENONFINITE: IntegrationError,
    EUNKNOWN: UnknownParameterError,
    ERANGE: OutOfRangeError,
    EINCONSISTENT: InconsistentParametersError,
    ESTALL: StallError,
    ESTATE: StateError,
    ESINGULAR: IntegrationError,
    EMISUSE: MisuseError,
    EINTERRUPTED: InterruptedRunError,
}


def error_class(code):
    """The DoseError subclass for a negative return code."""
    return _BY_CODE.get(code, DoseError)
