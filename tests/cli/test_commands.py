"""--help, --version, params, compare, and progress on a terminal only."""
import json
import os
import pty
import subprocess
import unittest

from cli_support import (DOSESIM, DRIVE_CAM, DRIVE_HYDRAULIC, EXAMPLES, TempDirTestCase, library_version, params,
                         run_cycles_directly, run_dosesim)


class HelpAndVersion(unittest.TestCase):
    def test_help(self):
        for args, first in ((["--help"], "usage: dosesim COMMAND"), (["help"], "usage: dosesim COMMAND"),
                            (["run", "--help"], "usage: dosesim run"), (["help", "run"], "usage: dosesim run"),
                            (["compare", "--help"], "usage: dosesim compare"),
                            (["params", "-h"], "usage: dosesim params"),
                            (["optimize", "--help"], "usage: dosesim optimize"),
                            (["help", "report"], "usage: dosesim report")):
            r = run_dosesim(*args)
            self.assertEqual(r.returncode, 0, args)
            self.assertTrue(r.stdout.startswith(first), (args, r.stdout[:40]))
            self.assertEqual(r.stderr, "")
        run_help = run_dosesim("run", "--help").stdout
        for option in ("--drive", "--config", "--set", "--cycles", "--rtol", "--method", "--csv", "--sample",
                       "--svg", "--report", "--json"):
            self.assertIn(option, run_help)

    def test_version_is_the_library_version(self):
        r = run_dosesim("--version")
        self.assertEqual(r.returncode, 0)
        self.assertEqual(r.stdout, f"dosesim {library_version()} (libdose {library_version()})\n")


class Params(unittest.TestCase):
    def test_json_lists_every_parameter_of_the_library(self):
        r = run_dosesim("params", "--json")
        self.assertEqual(r.returncode, 0, r.stderr)
        listed = {p["name"]: p for p in json.loads(r.stdout)["parameters"]}
        table = params()
        self.assertEqual(set(listed), {p.name.decode() for p in table})
        for p in table:
            entry = listed[p.name.decode()]
            self.assertEqual(entry["unit"], p.unit.decode())
            self.assertEqual(entry["default"]["hydraulic"], p.default_hydraulic)
            self.assertEqual(entry["default"]["cam"], p.default_cam)
            self.assertEqual(entry["description"], p.doc.decode())
        self.assertEqual(listed["cam.law"]["labels"], ["poly7", "poly5", "cycloidal", "harmonic", "user", "table"])
        self.assertEqual((listed["dispenser.bore"]["min"], listed["dispenser.bore"]["max"]), (1e-4, 10))  # bounded

    def test_drive_selects_its_parameters(self):
        r = run_dosesim("params", "--drive", "cam")
        self.assertEqual(r.returncode, 0, r.stderr)
        names = [line.split()[0] for line in r.stdout.splitlines()[1:]]
        expected = [p.name.decode() for p in params() if p.drives & (1 << DRIVE_CAM)]
        self.assertEqual(names, expected)
        self.assertNotIn("power.bore", names)
        self.assertIn("m³", r.stdout)  # units as people read them, not "m^3"

    def test_table_shows_both_defaults(self):
        r = run_dosesim("params")
        line = next(l for l in r.stdout.splitlines() if l.startswith("gear.ratio "))
        self.assertEqual(line.split()[1:3], ["1", "15"])


class Compare(TempDirTestCase):
    def test_both_drives_side_by_side(self):
        r = self.dosesim("compare", "--cycles", "2", "--json")
        self.assertEqual(r.returncode, 0, r.stderr)
        doc = json.loads(r.stdout)
        self.assertEqual([d["label"] for d in doc["designs"]], ["hydraulic", "cam"])
        for design, drive in zip(doc["designs"], (DRIVE_HYDRAULIC, DRIVE_CAM)):
            direct, _ = run_cycles_directly(drive, 2)
            self.assertEqual(len(design["cycles"]), 2)
            self.assertAlmostEqual(design["cycles"][-1]["duration"], direct[-1].duration, places=12)
            self.assertEqual(design["cycles"][-1]["nsteps"], direct[-1].nsteps)

    def test_table_of_configs(self):
        r = self.dosesim("compare", "--cycles", "1", "--config", os.path.join(EXAMPLES, "hydraulic.ini"),
                         "--config", os.path.join(EXAMPLES, "cam.ini"), "--set", "line.delivery_pressure=5e6")
        self.assertEqual(r.returncode, 0, r.stderr)
        lines = r.stdout.splitlines()
        head = next(l for l in lines if l.startswith("figure"))
        self.assertEqual(head.split()[-2:], ["hydraulic", "cam"])
        power = next(l for l in lines if l.startswith("Power-cylinder pressure"))
        self.assertEqual(power.split()[-1], "-")  # not a cam figure
        angle = next(l for l in lines if l.startswith("Cam pressure angle"))
        self.assertEqual(angle.split()[-2], "-")


class Progress(TempDirTestCase):
    def run_with_stderr_on_a_terminal(self, *args):
        try:
            master, slave = pty.openpty()
        except OSError as e:  # e.g. a chroot without /dev/pts: no terminal to test with
            self.skipTest(f"no pseudo-terminal available ({e})")
        try:
            p = subprocess.run([DOSESIM, *args], stdout=subprocess.PIPE, stderr=slave, cwd=self.dir, timeout=600)
            os.close(slave)
            slave = None
            chunks = []
            while True:
                try:
                    data = os.read(master, 65536)
                except OSError:  # EIO: the terminal's other end is closed
                    break
                if not data:
                    break
                chunks.append(data)
            return p, b"".join(chunks).decode()
        finally:
            if slave is not None:
                os.close(slave)
            os.close(master)

    def test_progress_on_a_terminal_only(self):
        p, err = self.run_with_stderr_on_a_terminal("run", "--drive", "cam", "--cycles", "2")
        self.assertEqual(p.returncode, 0)
        self.assertIn("cycle 1 of 2", err)
        self.assertIn("cycle 2 of 2", err)
        piped = self.dosesim("run", "--drive", "cam", "--cycles", "2")
        self.assertEqual(piped.stderr, "")


if __name__ == "__main__":
    unittest.main()
