"""Helpers shared by the binding's tests: where things are, and the C reference program.

The reference program (reference.c) is compiled with the C compiler against include/dose.h and
the static library next to the shared one under test; tests that need it skip when there is no
compiler or no static library.
"""

import atexit
import os
import shutil
import subprocess
import sys
import tempfile
import threading
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, os.pardir, os.pardir))
INCLUDE = os.path.join(ROOT, "include")

# `make check` sets PYTHONPATH; a bare `python3 -m unittest` from the tree finds the package too.
try:
    import dosing
except ImportError:
    sys.path.insert(0, os.path.join(ROOT, "python"))
    import dosing
from dosing import _lib  # noqa: E402

_tmp = None
_lock = threading.Lock()
_built = {}


def tmpdir():
    """A scratch directory for the whole test run (removed at exit)."""
    global _tmp
    with _lock:
        if _tmp is None:
            _tmp = tempfile.mkdtemp(prefix="dosing-tests-")
            atexit.register(shutil.rmtree, _tmp, True)
    return _tmp


def compiler():
    cc = os.environ.get("CC", "cc")
    return shutil.which(cc)


def static_library():
    """libdose.a beside the shared library under test, else the build tree's."""
    candidates = []
    loaded = dosing.library_path()
    if os.path.sep in loaded:
        candidates.append(os.path.join(os.path.dirname(os.path.realpath(loaded)), "libdose.a"))
        candidates.append(os.path.join(os.path.dirname(os.path.abspath(loaded)), "libdose.a"))
    candidates.append(os.path.join(ROOT, "build", "libdose.a"))
    for path in candidates:
        if os.path.exists(path):
            return path
    return None


def compile_c(name, source, *, shared=False, link_static=True):
    """Compile a C source (a path or text) into the scratch directory; cached by name."""
    with _lock:
        if name in _built:
            return _built[name]
    cc = compiler()
    if cc is None:
        raise unittest.SkipTest("no C compiler")
    out = os.path.join(tmpdir(), name)
    if not os.path.exists(source):
        path = out + ".c"
        with open(path, "w") as f:
            f.write(source)
        source = path
    cmd = [cc, "-std=c99", "-O2", "-I" + INCLUDE, "-o", out, source]
    if shared:
        cmd[1:1] = ["-shared", "-fPIC"]
    elif link_static:
        lib = static_library()
        if lib is None:
            raise unittest.SkipTest("no static libdose.a to link the C reference with")
        cmd += [lib, "-lm"]
    result = subprocess.run(cmd, capture_output=True, text=True)
    if result.returncode != 0:
        raise AssertionError("compiling %s failed:\n%s\n%s" % (name, " ".join(cmd), result.stderr))
    with _lock:
        _built[name] = out
    return out


def reference(*args):
    """Run the C reference program; its standard output."""
    exe = compile_c("reference", os.path.join(HERE, "reference.c"))
    result = subprocess.run([exe] + [str(a) for a in args], capture_output=True, text=True)
    if result.returncode != 0:
        raise AssertionError("reference %s failed (%d): %s" % (" ".join(map(str, args)),
                                                              result.returncode, result.stderr))
    return result.stdout


def _value(text):
    try:
        return int(text)
    except ValueError:
        return float(text)


def reference_cycles(drive, n, params=None):
    """The C library's own figures for n cycles: (list of (rc, {field: value}), {state field: value})."""
    sets = ["%s=%s" % (k, v if isinstance(v, str) else repr(float(v))) for k, v in (params or {}).items()]
    out = reference("cycles", dosing.DRIVES[drive], n, *sets)
    cycles, state = [], None
    for line in out.splitlines():
        words = line.split()
        if words[0] == "cycle":
            cycles.append((int(words[1]), {k: _value(v) for k, v in (w.split("=", 1) for w in words[2:])}))
        elif words[0] == "state":
            state = {k: _value(v) for k, v in (w.split("=", 1) for w in words[1:])}
    return cycles, state


def reference_layout():
    """{struct: (sizeof, [(member, offset, size), ...])} as the C compiler sees dose.h."""
    layout = {}
    for line in reference("layout").splitlines():
        words = line.split()
        if words[0] == "sizeof":
            layout[words[1]] = (int(words[2]), [])
        elif words[0] == "member":
            layout[words[1]][1].append((words[2], int(words[3]), int(words[4])))
    return layout


def model_handle(m):
    """The dose_model_t * of a Model, for tests that call the C API directly."""
    return m._handle


def lib():
    return _lib.lib()
