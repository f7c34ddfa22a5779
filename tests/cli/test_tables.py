"""Tabulated laws in configs: cam.table = FILE.csv and motor.table = FILE.csv (cli/law_table.c),
the examples that use them, and their errors at FILE:LINE."""
import json
import math
import os
import shutil
import unittest

from cli_support import EXAMPLES, TempDirTestCase


def poly5(tau):
    return tau ** 3 * (10 - 15 * tau + 6 * tau * tau)


def poly5_rows(step_deg=5, unit="deg", lift_unit="mm"):
    """The built-in poly5 (rise pi, return pi, stroke 20 mm) as a table, in the units asked."""
    rows = []
    for deg in range(0, 361, step_deg):
        phi = math.radians(deg)
        s = poly5(phi / math.pi) if phi <= math.pi else 1 - poly5((phi - math.pi) / math.pi)
        rows.append((deg if unit == "deg" else phi, 0.020 * s * (1000 if lift_unit == "mm" else 1)))
    rows[-1] = (rows[-1][0], rows[0][1])
    return rows


def csv_text(header, rows):
    return header + "\n" + "".join("%.17g, %.17g\n" % r for r in rows)


def kloss(w):
    w0, mk, sk = 157.08, 5.7, 0.36
    lag, a = w0 - w, sk * w0
    return 2 * mk * lag * a / (lag * lag + a * a)


class Tables(TempDirTestCase):
    def cycles(self, *args):
        r = self.dosesim("run", "--cycles", "2", "--json", *args)
        self.assertEqual(r.returncode, 0, r.stderr)
        return json.loads(r.stdout)["cycles"]

    def assert_cycles_close(self, got, want, rtol):
        for a, b in zip(got, want):
            for key in ("duration", "forward_duration", "v_delivered", "p_disp_max", "e_motor", "omega_min"):
                self.assertAlmostEqual(a[key] / b[key], 1.0, delta=rtol, msg=key)

    def test_the_examples_run_from_anywhere(self):
        # the CSV is found beside the config, whatever the working directory
        for ini in ("cam_table.ini", "motor_table.ini"):
            with self.subTest(ini=ini):
                cycles = self.cycles("--config", os.path.join(EXAMPLES, ini))
                self.assertEqual(len(cycles), 2)
                for c in cycles:
                    self.assertGreater(c["volumetric_efficiency"], 0.95)
                    self.assertLess(c["volumetric_efficiency"], 1.0)
                    self.assertEqual(c["flags"], [])

    def test_a_poly5_table_reproduces_the_built_in_poly5(self):
        self.write("lift.csv", csv_text("angle [deg], lift [mm]", poly5_rows()))
        self.write("lift_si.csv", csv_text("phi (rad), lift (m)", poly5_rows(unit="rad", lift_unit="m")))
        want = self.cycles("--drive", "cam", "--set", "cam.law=poly5")
        for name in ("lift.csv", "lift_si.csv"):
            with self.subTest(file=name):
                self.assert_cycles_close(self.cycles("--drive", "cam", "--set", "cam.table=" + name), want, 1e-4)
        # in a config file, relative to the file's directory
        os.mkdir(self.path("sub"))
        shutil.move(self.path("lift.csv"), self.path("sub/lift.csv"))
        self.write("sub/design.ini", "drive = cam\n[cam]\ntable = lift.csv\n")
        self.assert_cycles_close(self.cycles("--config", "sub/design.ini"), want, 1e-4)

    def test_a_kloss_table_reproduces_the_kloss_motor(self):
        rows = [(n, kloss(n * math.pi / 30)) for n in range(0, 1561, 10)]
        self.write("motor.csv", csv_text("speed [rpm], torque [N*m]", rows))
        for drive in ("hydraulic", "cam"):
            with self.subTest(drive=drive):
                want = self.cycles("--drive", drive)
                got = self.cycles("--drive", drive, "--set", "motor.table=motor.csv")
                self.assert_cycles_close(got, want, 1e-4)

    def test_write_config_keeps_the_tables(self):
        # the written design names the tables by absolute path: it runs from another directory
        want = self.cycles("--config", os.path.join(EXAMPLES, "cam_table.ini"), "--set",
                           "motor.table=" + os.path.join(EXAMPLES, "motor_curve.csv"), "--write-config", "full.ini")
        with open(self.path("full.ini")) as f:
            text = f.read()
        self.assertIn("cam.table = " + os.path.join(EXAMPLES, "cam_lift.csv"), text)
        os.mkdir(self.path("elsewhere"))
        shutil.move(self.path("full.ini"), self.path("elsewhere/full.ini"))
        self.assertEqual(self.cycles("--config", "elsewhere/full.ini"), want)

    def test_a_sweep_of_a_table_design_runs_in_threads(self):
        r = self.dosesim("sweep", "--config", os.path.join(EXAMPLES, "cam_table.ini"), "--vary",
                         "dispenser.bore=0.016:0.024:4", "--cycles", "1", "--jobs", "2", "--out", "sweep.csv")
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(self.path("sweep.csv")) as f:
            rows = f.read().splitlines()[1:]
        self.assertEqual(len(rows), 4)
        for row in rows:
            self.assertIn(",ok,", row)

    def expect_error(self, text, *args, lines=()):
        r = self.dosesim("run", "--cycles", "1", *args)
        self.assertEqual(r.returncode, 2, r.stdout + r.stderr)
        self.assertIn(text, r.stderr)
        for line in lines:
            self.assertIn(line, r.stderr)
        return r.stderr

    def test_errors_name_the_file_and_line(self):
        good = poly5_rows()
        # no unit in the header, an angle in mm, a word for a number: every bad line, each at its place
        self.write("nounit.csv", csv_text("angle, lift [mm]", good))
        self.expect_error("nounit.csv:1: column 1 'angle': the header names each column with its unit",
                          "--drive", "cam", "--set", "cam.table=nounit.csv")
        self.write("wrong.csv", csv_text("angle [mm], lift [deg]", good))
        err = self.expect_error("wrong.csv:1: column 1 (the angle): unit 'mm'", "--drive", "cam",
                                "--set", "cam.table=wrong.csv")
        self.assertIn("wrong.csv:1: column 2 (the lift): unit 'deg'", err)
        text = csv_text("# a comment\nangle [deg], lift [mm]", good).replace("10, ", "ten, ", 1)
        text = text.replace("\n20, ", "\n20; ", 1)
        self.write("bad.csv", text)
        err = self.expect_error("bad.csv:5: angle 'ten' is not a number", "--drive", "cam", "--set",
                                "cam.table=bad.csv")
        self.assertIn("bad.csv:7: expected two values separated by a comma", err)
        # the library's rules on the rows, put back on the row's line
        rows = list(good)
        rows[9] = (rows[8][0], rows[9][1])  # row 10 repeats row 9's angle: on line 11
        self.write("rows.csv", csv_text("angle [deg], lift [mm]", rows))
        self.expect_error("rows.csv:11: cam table row 10: angle", "--drive", "cam", "--set", "cam.table=rows.csv")
        rows = list(good)
        rows[15] = (rows[15][0], 0.1)  # a dip in the rise
        self.write("dip.csv", csv_text("angle [deg], lift [mm]", rows))
        self.expect_error("dip.csv:17: cam table row 16 (phi = ", "--drive", "cam", "--set", "cam.table=dip.csv")
        # a lift in the wrong unit: its range is not the stroke (a rule across parameters)
        self.write("metres.csv", csv_text("angle [deg], lift [m]", good))
        self.expect_error("cam table: its lift spans 20 m", "--drive", "cam", "--set", "cam.table=metres.csv")
        # a file that is not there, named with the setting
        self.write("d.ini", "drive = cam\n[cam]\ntable = missing.csv\n")
        self.expect_error("d.ini:3: cam.table = missing.csv: cannot read '", "--config", "d.ini")
        # a motor curve that stops short of the synchronous speed
        self.write("short.csv", csv_text("speed [rad/s], torque [N*m]", [(0, 5), (100, 3), (150, 0)]))
        self.expect_error("they must cover 0 .. motor.sync_speed = 157.08 rad/s", "--set", "motor.table=short.csv")

    def test_a_table_the_drive_has_no_use_for_is_a_warning(self):
        self.write("lift.csv", csv_text("angle [deg], lift [mm]", poly5_rows()))
        r = self.dosesim("run", "--cycles", "1", "--drive", "hydraulic", "--set", "cam.table=lift.csv")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("warning: cam.table is used only by the cam drive, not by the hydraulic drive", r.stderr)
        r = self.dosesim("run", "--cycles", "1", "--strict", "--drive", "hydraulic", "--set", "cam.table=lift.csv")
        self.assertEqual(r.returncode, 2)


if __name__ == "__main__":
    unittest.main()
