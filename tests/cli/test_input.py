"""Input that catches mistakes: values with units, "did you mean", every error of a file at once,
parameters the drive does not use, and results no real pump gives."""
import json
import math
import unittest

import os

from cli_support import DRIVE_CAM, DRIVE_HYDRAULIC, EXAMPLES, TempDirTestCase, params


def cycles_of(result):
    return json.loads(result.stdout)["cycles"]


class ValuesWithUnits(TempDirTestCase):
    def run_json(self, *settings, drive="hydraulic"):
        args = ["run", "--drive", drive, "--cycles", "1", "--json"]
        for s in settings:
            args += ["--set", s]
        r = self.dosesim(*args)
        self.assertEqual(r.returncode, 0, r.stderr)
        return cycles_of(r)

    def test_a_value_with_a_unit_equals_the_same_value_in_si(self):
        si = self.run_json("line.delivery_pressure=8e6", "dispenser.bore=0.022")
        for pressure in ("8MPa", "8 MPa", "80bar", "8000 kPa"):
            for bore in ("22mm", "2.2 cm", "0.022 m"):
                with self.subTest(pressure=pressure, bore=bore):
                    self.assertEqual(self.run_json("line.delivery_pressure=" + pressure, "dispenser.bore=" + bore), si)

    def test_speeds_angles_volumes_and_percent(self):
        si = self.run_json("motor.sync_speed=%r" % (1400 * 2 * math.pi / 60), "pump.efficiency=0.9",
                           "pump.displacement=%r" % 8e-6, "plunger.mass=0.5")
        typed = self.run_json("motor.sync_speed=1400rpm", "pump.efficiency=90%", "pump.displacement=8 mL/rev",
                              "plunger.mass=500 g")
        # rpm and degrees are converted by a multiplication that may round otherwise than Python's
        # in the last bit, and that changes the step sequence: agreement to the tolerance (rtol 1e-6)
        for a, b in zip(si, typed):
            for key in ("duration", "v_delivered", "p_disp_max", "e_motor"):
                self.assertAlmostEqual(a[key] / b[key], 1.0, delta=1e-5)
        cam_si = self.run_json("cam.rise=%r" % (math.pi * 0.9), "cam.return=%r" % (math.pi * 1.1), drive="cam")
        cam_deg = self.run_json("cam.rise=162deg", "cam.return=198°", drive="cam")
        self.assertAlmostEqual(cam_deg[0]["duration"] / cam_si[0]["duration"], 1.0, delta=1e-5)

    def test_every_parameter_accepts_its_own_si_unit(self):
        # each parameter's default written with the unit the table gives it reads as the bare number
        for drive, name, column in (("hydraulic", DRIVE_HYDRAULIC, "default_hydraulic"), ("cam", DRIVE_CAM, "default_cam")):
            infos = [p for p in params() if p.drives & (1 << name) and p.unit.decode() not in ("", "1")]
            self.assertGreater(len(infos), 20)
            settings = ["%s=%r %s" % (p.name.decode(), getattr(p, column), p.unit.decode()) for p in infos]
            self.assertEqual(self.run_json(*settings, drive=drive), self.run_json(drive=drive), drive)

    def test_a_unit_of_the_wrong_dimension_names_both(self):
        r = self.dosesim("run", "--set", "dispenser.bore=8MPa")
        self.assertEqual(r.returncode, 2)
        self.assertEqual(r.stderr, "dosesim: --set: dispenser.bore = '8MPa': MPa is a pressure, but the parameter "
                                   "is a length (m)\n")
        r = self.dosesim("run", "--set", "gear.ratio=3deg")
        self.assertEqual(r.stderr, "dosesim: --set: gear.ratio = '3deg': deg is an angle, but the parameter is "
                                   "dimensionless (no unit)\n")
        r = self.dosesim("run", "--set", "motor.sync_speed=1500 Hz")
        self.assertEqual(r.returncode, 2)
        self.assertIn("unknown unit 'Hz'", r.stderr)

    def test_unknown_units_and_bad_exponents_are_refused(self):
        for value, why in (("3 furlong", "unknown unit 'furlong'"), ("2 m^x", "an exponent must be"),
                           ("2 (m", "a '(' is not closed"), ("2 m)", "a ')' without its '('")):
            with self.subTest(value=value):
                r = self.dosesim("run", "--set", "dispenser.bore=" + value)
                self.assertEqual(r.returncode, 2)
                self.assertIn(why, r.stderr)
                self.assertEqual(r.stdout, "")

    def test_units_in_a_config_file(self):
        self.write("p.ini", "[line]\ndelivery_pressure = 8 MPa   # absolute\n[dispenser]\nbore = 22 mm\n")
        r = self.dosesim("run", "--config", "p.ini", "--cycles", "1", "--json")
        self.assertEqual(cycles_of(r), self.run_json("line.delivery_pressure=8e6", "dispenser.bore=0.022"))


class Suggestions(TempDirTestCase):
    def test_did_you_mean(self):
        for typed, meant in (("dispenser.bor", "dispenser.bore"), ("delivery_pressure", "line.delivery_pressure"),
                             ("motor.sync_sped", "motor.sync_speed"),
                             # the command line's own settings, and one true edit before another section's key
                             ("cam.tabel", "cam.table"), ("moter.table", "motor.table")):
            r = self.dosesim("run", "--set", typed + "=1")
            self.assertEqual(r.stderr, "dosesim: --set: unknown parameter '%s'; did you mean '%s'?\n" % (typed, meant))

    def test_no_suggestion_for_a_name_far_from_all(self):
        r = self.dosesim("run", "--set", "zzzzzzzzzz=1")
        self.assertEqual(r.stderr, "dosesim: --set: unknown parameter 'zzzzzzzzzz' (dosesim params lists them)\n")


class EveryErrorAtOnce(TempDirTestCase):
    def test_a_file_with_four_errors_reports_four(self):
        self.write("p.ini", "[dispenser]\nbore = -1\nrod = abc\n[motor\nwhat ever\n[line]\ndelivery_pressure = 8 kg\n")
        r = self.dosesim("run", "--config", "p.ini")
        self.assertEqual(r.returncode, 2)
        lines = r.stderr.splitlines()
        self.assertEqual([l.split(":")[1] for l in lines], ["4", "5", "2", "3", "7"], r.stderr)
        self.assertTrue(all(l.startswith("p.ini:") for l in lines))
        self.assertEqual(r.stdout, "")


class UnusedParameters(TempDirTestCase):
    def test_a_parameter_of_the_other_drive_is_a_warning_and_under_strict_an_error(self):
        r = self.dosesim("run", "--cycles", "1", "--set", "cam.law=poly5")
        self.assertEqual(r.returncode, 0)
        self.assertIn("dosesim: --set: warning: cam.law is used only by the cam drive, not by the hydraulic "
                      "drive: it has no effect", r.stderr)
        r = self.dosesim("run", "--cycles", "1", "--strict", "--set", "cam.law=poly5")
        self.assertEqual(r.returncode, 2)
        self.assertEqual(r.stdout, "")

    def test_a_file_without_drive_that_sets_cam_parameters_gets_a_hint(self):
        self.write("c.ini", "[cam]\nrise = 3.14159265358979\nreturn = 3.14159265358979\n")
        r = self.dosesim("run", "--cycles", "1", "--config", "c.ini")
        self.assertIn("c.ini:2: warning: cam.rise is used only by the cam drive, not by the hydraulic drive: it has "
                      "no effect (the file sets no drive; did you mean 'drive = cam'?)", r.stderr)

    def test_the_other_drives_config_warns_for_each_unused_line(self):
        r = self.dosesim("run", "--cycles", "1", "--drive", "cam", "--config", os.path.join(EXAMPLES, "hydraulic.ini"))
        warned = [l for l in r.stderr.splitlines() if "not by the cam drive" in l]
        self.assertTrue(any("pump." in l for l in warned) and any("power." in l for l in warned), r.stderr)

    def test_compare_shares_its_overrides_between_the_drives(self):
        r = self.dosesim("compare", "--cycles", "1", "--set", "cam.law=poly5", "--set", "pump.type=gear")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertNotIn("warning", r.stderr)


class ImplausibleResults(TempDirTestCase):
    def test_a_pressure_in_mpa_typed_as_pa_is_caught(self):
        r = self.dosesim("run", "--cycles", "1", "--json", "--set", "line.delivery_pressure=8")
        self.assertEqual(r.returncode, 0)
        kinds = [w["kind"] for w in json.loads(r.stdout)["warnings"]]
        self.assertIn("siphon", kinds)
        self.assertIn("efficiency", kinds)
        r = self.dosesim("run", "--cycles", "1", "--strict", "--set", "line.delivery_pressure=8")
        self.assertEqual(r.returncode, 3)
        self.assertIn("--strict", r.stderr)
        self.assertIn("V_out", r.stdout)  # what was computed is still shown

    def test_a_negative_absolute_pressure_is_flagged(self):
        r = self.dosesim("run", "--cycles", "1", "--json", "--set", "line.supply_pressure=1.5")
        kinds = [w["kind"] for w in json.loads(r.stdout)["warnings"]]
        self.assertIn("negative_pressure", kinds)

    def test_the_default_design_has_none_of_these_warnings(self):
        for drive in ("hydraulic", "cam"):
            r = self.dosesim("run", "--drive", drive, "--cycles", "2", "--json", "--strict")
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertEqual(json.loads(r.stdout)["warnings"], [])


if __name__ == "__main__":
    unittest.main()
