"""Loading, the version check, the function table and the struct layouts against the C side."""

import ctypes
import ctypes.util
import os
import re
import shutil
import subprocess
import sys
import unittest

import support  # noqa: F401  (finds the package)
import dosing
from dosing import _lib
from dosing.errors import LibraryError


def header_text():
    with open(os.path.join(support.INCLUDE, "dose.h")) as f:
        return f.read()


def header_functions():
    """{name: (return type, [parameter texts])} of every DOSE_API function in dose.h."""
    text = re.sub(r"/\*.*?\*/", " ", header_text(), flags=re.S)
    functions = {}
    for ret, name, params in re.findall(r"DOSE_API\s+([^;()]*?)\b(dose_\w+)\s*\(([^)]*)\)\s*;", text):
        params = [p.strip() for p in params.split(",")]
        if params == ["void"]:
            params = []
        functions[name] = (" ".join(ret.split()), params)
    return functions


class LoadingTest(unittest.TestCase):
    def test_loaded_library_is_the_expected_version(self):
        number = dosing.version_number()
        self.assertEqual(number // 10000, dosing.EXPECTED_VERSION // 10000)
        self.assertGreaterEqual(number // 100 % 100, dosing.EXPECTED_VERSION // 100 % 100)
        self.assertEqual(dosing.version(), _lib.version_text(number))
        # the binding was written for the header in this tree
        header = {part: int(re.search(r"#define DOSE_VERSION_%s (\d+)" % part, header_text()).group(1))
                  for part in ("MAJOR", "MINOR", "PATCH")}
        self.assertEqual(dosing.EXPECTED_VERSION,
                         header["MAJOR"] * 10000 + header["MINOR"] * 100 + header["PATCH"])

    def test_dose_library_variable_is_obeyed_without_fallback(self):
        missing = os.path.join(support.tmpdir(), "no-such-dir", "libdose.so.1")
        with self.assertRaises(LibraryError) as cm:
            _lib.load_library({"DOSE_LIBRARY": missing})
        self.assertIn("DOSE_LIBRARY=" + missing, str(cm.exception))
        self.assertIsInstance(cm.exception, ImportError)

    def test_explicit_library_is_loaded(self):
        path = dosing.library_path()
        cdll, where = _lib.load_library({"DOSE_LIBRARY": path})
        self.assertEqual(where, path)
        self.assertEqual(cdll.dose_version(), dosing.version_number())

    def test_build_tree_is_the_fallback(self):
        if not os.path.exists(_lib.BUILD_TREE_LIBRARY):
            self.skipTest("no build tree library")
        self.assertEqual(_lib.BUILD_TREE_LIBRARY, os.path.join(support.ROOT, "build", "libdose.so.1"))
        cdll, where = _lib.load_library({})
        self.assertEqual(where, _lib.BUILD_TREE_LIBRARY)
        self.assertEqual(cdll.dose_version(), dosing.version_number())

    def test_the_system_library_is_the_last_resort(self):
        """With DOSE_LIBRARY unset and no build tree, the loader's search path is used."""
        lib_dir = os.path.join(support.tmpdir(), "system-lib")
        os.makedirs(lib_dir, exist_ok=True)
        shutil.copy(os.path.realpath(dosing.library_path()), os.path.join(lib_dir, "libdose.so.1"))
        code = ("import dosing._lib as L\n"
                "L.BUILD_TREE_LIBRARY = %r\n"
                "try:\n"
                "    cdll, path = L.load_library({})\n"
                "    print('loaded', path, cdll.dose_version())\n"
                "except L.LibraryError as e:\n"
                "    print('error', e)\n" % os.path.join(lib_dir, "no-build-tree", "libdose.so.1"))
        env = {k: v for k, v in os.environ.items() if k not in ("DOSE_LIBRARY", "LD_LIBRARY_PATH")}
        env["PYTHONPATH"] = os.path.dirname(os.path.dirname(dosing.__file__))
        found = subprocess.run([sys.executable, "-c", code], env=dict(env, LD_LIBRARY_PATH=lib_dir),
                               capture_output=True, text=True)
        self.assertEqual(found.stdout.strip(), "loaded libdose.so.1 %d" % dosing.version_number(),
                         found.stderr)
        missing = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True)
        if missing.stdout.startswith("loaded"):
            self.skipTest("a libdose.so.1 is installed on this system")
        message = missing.stdout
        self.assertIn("libdose not found", message)
        self.assertIn("DOSE_LIBRARY (not set)", message)
        self.assertIn("no-build-tree", message)
        self.assertIn("system's library path", message)

    def test_a_library_of_another_version_is_refused_clearly(self):
        for number, text in ((20000, "2.0.0"), (905, "0.9.5")):
            fake = support.compile_c("libfake%d.so" % number,
                                     "int dose_version(void) { return %d; }\n" % number, shared=True)
            with self.assertRaises(LibraryError) as cm:
                _lib.load_library({"DOSE_LIBRARY": fake})
            message = str(cm.exception)
            self.assertIn(fake, message)
            self.assertIn("is libdose %s" % text, message)
            self.assertIn("needs libdose 1.x", message)

    def test_a_library_that_is_not_libdose_is_refused(self):
        libm = ctypes.util.find_library("m")
        if libm is None:
            self.skipTest("no libm to try")
        with self.assertRaises(LibraryError) as cm:
            _lib.load_library({"DOSE_LIBRARY": libm})
        self.assertIn("not libdose", str(cm.exception))

    def test_strerror(self):
        self.assertEqual(dosing.strerror(dosing.errors.ERANGE), "value out of range")
        self.assertEqual(dosing.strerror(0), "success")


class FunctionTableTest(unittest.TestCase):
    def test_every_header_function_is_declared_once_with_its_arity(self):
        functions = header_functions()
        self.assertGreater(len(functions), 40)
        self.assertEqual(sorted(functions), sorted(_lib.FUNCTIONS))
        for name, (ret, params) in functions.items():
            restype, argtypes = _lib.FUNCTIONS[name]
            self.assertEqual(len(argtypes), len(params), "%s: %s" % (name, params))
            self.assertEqual(restype is None, ret == "void", "%s returns %s" % (name, ret))
            fn = getattr(support.lib(), name)
            self.assertEqual(tuple(fn.argtypes or ()), tuple(argtypes))
            self.assertIs(fn.restype, restype)

    def test_declared_types_match_the_header_words(self):
        """Each parameter's C type maps to the ctypes type in the table."""
        scalar = {"int": ctypes.c_int, "double": ctypes.c_double, "size_t": ctypes.c_size_t,
                  "uint64_t": ctypes.c_uint64, "unsigned": ctypes.c_uint}
        for name, (ret, params) in header_functions().items():
            _, argtypes = _lib.FUNCTIONS[name]
            for text, argtype in zip(params, argtypes):
                words = text.replace("*", " * ").split()
                type_words = [w for w in words[:-1] if w != "const"]
                if "*" in type_words:
                    self.assertTrue(argtype in (ctypes.c_void_p, ctypes.c_char_p)
                                    or hasattr(argtype, "_type_"), "%s: %s" % (name, text))
                elif type_words[0] in scalar:
                    self.assertIs(argtype, scalar[type_words[0]], "%s: %s" % (name, text))
                elif type_words[0].endswith("_fn"):
                    self.assertTrue(issubclass(argtype, ctypes._CFuncPtr), "%s: %s" % (name, text))


class StructLayoutTest(unittest.TestCase):
    def _with_spare_room(self, struct_type):
        """A struct of the binding's type in a buffer twice its size, its size member saying so:
        the library writes back min(that, its own sizeof)."""
        room = 2 * ctypes.sizeof(struct_type) + 64
        buf = (ctypes.c_char * room)()
        s = struct_type.from_buffer(buf)
        s.size = room
        return buf, s

    def test_library_sizeof_matches_the_binding(self):
        lib = support.lib()
        m = dosing.Model("hydraulic", cycle__t_max=2e-3)
        h = support.model_handle(m)

        _, state = self._with_spare_room(_lib.State)
        self.assertEqual(lib.dose_get_state(h, ctypes.byref(state)), 0)
        self.assertEqual(state.size, ctypes.sizeof(_lib.State))

        _, info = self._with_spare_room(_lib.ParamInfo)
        self.assertEqual(lib.dose_param_info(0, ctypes.byref(info)), 0)
        self.assertEqual(info.size, ctypes.sizeof(_lib.ParamInfo))

        _, cycle = self._with_spare_room(_lib.Cycle)
        rc = lib.dose_run_cycle(h, ctypes.byref(cycle))  # stalls at 2 ms, figures filled
        self.assertEqual(rc, dosing.errors.ESTALL)
        self.assertEqual(cycle.size, ctypes.sizeof(_lib.Cycle))

        _, stats = self._with_spare_room(_lib.OdeStats)
        self.assertEqual(lib.dose_get_stats(h, ctypes.byref(stats)), 0)
        self.assertEqual(stats.size, ctypes.sizeof(_lib.OdeStats))

        sizes = []

        def observer(address, user):
            sizes.append(ctypes.c_uint32.from_address(address).value)
            return 0

        fn = _lib.OBSERVER_FN(observer)
        self.assertEqual(lib.dose_set_observer(h, fn, None, 0.0), 0)
        self.assertEqual(lib.dose_step(h, 1e-4, 1.0), 0)
        self.assertEqual(lib.dose_set_observer(h, _lib.OBSERVER_FN(), None, 0.0), 0)
        self.assertTrue(sizes)
        self.assertEqual(set(sizes), {ctypes.sizeof(_lib.Sample)})

    def test_smaller_caller_struct_gets_its_prefix_only(self):
        lib = support.lib()
        m = dosing.Model("cam")
        buf = (ctypes.c_char * ctypes.sizeof(_lib.State))(*([b"\xab"] * ctypes.sizeof(_lib.State)))
        s = _lib.State.from_buffer(buf)
        s.size = _lib.State.t.offset  # size and mode only
        self.assertEqual(lib.dose_get_state(support.model_handle(m), ctypes.byref(s)), 0)
        self.assertEqual(s.size, _lib.State.t.offset)
        self.assertEqual(s.mode, int(m.state.mode))
        self.assertEqual(bytes(buf[_lib.State.t.offset:]), b"\xab" * (len(buf) - _lib.State.t.offset))

    def test_member_offsets_match_the_c_compiler(self):
        layout = support.reference_layout()
        self.assertEqual(sorted(layout), sorted(_lib.STRUCTS))
        for cname, struct_type in _lib.STRUCTS.items():
            size, members = layout[cname]
            self.assertEqual(ctypes.sizeof(struct_type), size, cname)
            self.assertEqual([m[0] for m in members], [f[0] for f in struct_type._fields_], cname)
            for member, offset, msize in members:
                field = getattr(struct_type, member)
                self.assertEqual((field.offset, field.size), (offset, msize), "%s.%s" % (cname, member))

    def test_members_are_those_of_the_header_in_order(self):
        """Without a compiler too: the member names of each typedef struct in dose.h."""
        text = re.sub(r"/\*.*?\*/", " ", header_text(), flags=re.S)
        blocks = dict((name, body) for body, name in
                      re.findall(r"typedef struct \w+ \{(.*?)\} (dose_\w+_t);", text, flags=re.S))
        self.assertEqual(sorted(blocks), sorted(_lib.STRUCTS))
        for cname, body in blocks.items():
            members = []
            for declaration in body.split(";"):
                declaration = declaration.strip()
                if not declaration:
                    continue
                # "double t, phi, omega", "const char *const *labels", "double min, max"
                declaration = re.sub(r"\[\w*\]", "", declaration)  # "double kept[64]"
                first, *rest = [part.strip() for part in declaration.split(",")]
                members.append(re.findall(r"\w+", first)[-1])
                members.extend(re.findall(r"\w+", part)[-1] for part in rest)
            self.assertEqual(members, [f[0] for f in _lib.STRUCTS[cname]._fields_], cname)

    def test_numpy_view_of_the_sample_is_the_struct(self):
        dtype = dosing.model.SAMPLE_DTYPE
        self.assertEqual(dtype.itemsize, ctypes.sizeof(_lib.Sample))
        for name, _ in _lib.Sample._fields_:
            self.assertEqual(dtype.fields[name][1], getattr(_lib.Sample, name).offset, name)


if __name__ == "__main__":
    unittest.main()
