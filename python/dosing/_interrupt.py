"""Ctrl-C during a long libdose call: SIGINT becomes dose_interrupt, KeyboardInterrupt follows.

While a C call runs, Python's SIGINT handler cannot run: the interpreter runs signal handlers
between bytecodes of the main thread, which is inside the C call. So the KeyboardInterrupt came
only when a 17 s dose_step returned, and inside a Python hook it was raised in the ctypes
callback, where ctypes prints "Exception ignored on calling ctypes callback" and drops it.

Here, a call from the main thread (:func:`sigint_interrupts`) has SIGINT handled by
:func:`_on_sigint`, which asks the models in such calls to stop (``dose_interrupt``) instead of
raising. It runs whenever Python code runs during the call: inside a Python hook or observer, and
in the progress callback every model of the binding has (model.py: every PROGRESS_STEPS steps and
at every event), so also in a call with no Python code of the user's. The run stops at its next
step boundary with DOSE_EINTERRUPTED, the model consistent and usable, and the caller raises
KeyboardInterrupt.

The handler is installed once, at the first such call, in place of Python's default handler, and
stays: installing and restoring it around every call costs 46 us (two signal.signal calls,
measured), which would make a 1 kHz dose_step loop (18 us a call) three times slower. Outside a
call it does exactly what the default does (raise KeyboardInterrupt). A program that installed a
SIGINT handler of its own, or ignores SIGINT, keeps it: then nothing is mapped.
"""

import signal
import threading

# (cdll, handle, Interruption) of the calls in progress on the main thread, innermost last (a
# hook of one model may run another).
_calls = []


class Interruption:
    """What happened during one call: ``sigint`` is true once Ctrl-C came."""
    __slots__ = ("sigint",)

    def __init__(self):
        self.sigint = False


def _on_sigint(signum, frame):
    if not _calls:
        signal.default_int_handler(signum, frame)  # raises KeyboardInterrupt, as without us
        return
    for cdll, handle, seen in _calls:
        seen.sigint = True
        cdll.dose_interrupt(handle)


_MAIN_THREAD = threading.main_thread().ident
_installed = False


def begin(cdll, handle):
    """Map SIGINT to dose_interrupt(handle) from now until :func:`end` (main thread with Python's
    default SIGINT handling only; elsewhere nothing is mapped and None is returned). Returns the
    call's :class:`Interruption`. (Two plain functions rather than a context manager: this runs
    around every dose_step of a controller loop.)"""
    global _installed
    if threading.get_ident() != _MAIN_THREAD:
        return None
    if not _installed:
        # (signal.getsignal costs 12 us: asked until the handler is ours, not at every call; a
        # handler the program installs later replaces ours, and _calls is then never read)
        if signal.getsignal(signal.SIGINT) is not signal.default_int_handler:
            return None
        signal.signal(signal.SIGINT, _on_sigint)
        _installed = True
    seen = Interruption()
    _calls.append((cdll, handle, seen))
    return seen


def end(seen):
    """The call of :func:`begin` returned: True if Ctrl-C came during it."""
    if seen is None:
        return False
    _calls.pop()
    return seen.sigint
