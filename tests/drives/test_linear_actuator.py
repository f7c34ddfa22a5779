"""The third drive (linear_actuator.c) through dosesim and the Python binding, unchanged: the
test build of `make check-drive` links it into the library they use (DOSESIM, DOSE_LIBRARY)."""
import json
import math
import os
import subprocess
import unittest

import dosing

DOSESIM = os.environ["DOSESIM"]


def dosesim(*args):
    result = subprocess.run([DOSESIM, *args], capture_output=True, text=True, timeout=600)
    if result.returncode != 0:
        raise AssertionError("dosesim %s: exit %d: %s" % (" ".join(args), result.returncode, result.stderr))
    return result.stdout


class PythonSeesTheDrive(unittest.TestCase):
    def test_listed_after_the_built_in_pair(self):
        self.assertEqual(list(dosing.DRIVES), ["cam", "hydraulic", "linear"])
        self.assertEqual(dosing.DRIVES["linear"], 2)

    def test_its_parameters_and_defaults(self):
        names = [p.name for p in dosing.parameters("linear")]
        self.assertIn("actuator.force", names)
        self.assertNotIn("motor.sync_speed", names)
        self.assertNotIn("pump.type", names)
        self.assertEqual(dosing.param_info("actuator.force").default("linear"), 2500.0)
        self.assertEqual(dosing.param_info("spring.rate").default("linear"), 1000.0)
        self.assertEqual(dosing.param_info("spring.rate").default("hydraulic"), 5000.0)

    def test_a_cycle_equals_the_command_lines(self):
        m = dosing.Model("linear")
        self.assertEqual(m.drive, "linear")
        cycles = [m.run_cycle() for _ in range(2)]
        doc = json.loads(dosesim("run", "--drive", "linear", "--cycles", "2", "--json"))
        self.assertEqual(doc["drive"], "linear")
        for got, want in zip(doc["cycles"], cycles):
            for name in ("duration", "forward_duration", "v_delivered", "v_intake", "e_motor", "p_disp_max"):
                self.assertTrue(math.isclose(got[name], getattr(want, name), rel_tol=1e-12),
                                "%s: %r vs %r" % (name, got[name], getattr(want, name)))
        # the actuator's work over the stroke: force * stroke
        self.assertTrue(math.isclose(cycles[0].e_motor, 2500.0 * 0.020, rel_tol=1e-9))


class CommandLineSeesTheDrive(unittest.TestCase):
    def test_params_has_its_column_and_parameter(self):
        text = dosesim("params")
        header = text.splitlines()[0].split()
        self.assertEqual(header[2:5], ["hydraulic", "cam", "linear"])
        self.assertIn("actuator.force", text)
        only = dosesim("params", "--drive", "linear")
        self.assertIn("actuator.force", only)
        self.assertNotIn("motor.sync_speed", only)
        doc = json.loads(dosesim("params", "--json"))
        force = [p for p in doc["parameters"] if p["name"] == "actuator.force"][0]
        self.assertEqual(force["drives"], ["linear"])
        self.assertEqual(force["default"]["linear"], 2500.0)

    def test_compare_runs_every_drive(self):
        doc = json.loads(dosesim("compare", "--json"))
        self.assertEqual([d["drive"] for d in doc["designs"]], ["hydraulic", "cam", "linear"])
        text = dosesim("compare")
        self.assertIn("linear", text.splitlines()[2])


if __name__ == "__main__":
    unittest.main()
