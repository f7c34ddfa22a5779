"""dosesim run: the table and the JSON agree with dose_run_cycle called directly."""
import json
import math
import os
import unittest

from cli_support import (CYCLE_COUNTS, CYCLE_REALS, DRIVE_CAM, DRIVE_HYDRAULIC, EXAMPLES, TempDirTestCase,
                         library_version, run_cycles_directly, run_dosesim)


def assert_cycle_equal(test, got, want, where):
    for name in CYCLE_REALS:
        if got[name] is None:  # a figure the drive does not have: the library reports 0
            test.assertIn(name, ("p_pow_max", "pressure_angle_max"), where)
            test.assertEqual(getattr(want, name), 0.0, f"{where}: {name}")
            continue
        test.assertTrue(math.isclose(got[name], getattr(want, name), rel_tol=1e-12, abs_tol=1e-300),
                        f"{where}: {name} = {got[name]!r}, dose_run_cycle gives {getattr(want, name)!r}")
    for name in CYCLE_COUNTS:
        test.assertEqual(got[name], getattr(want, name), f"{where}: {name}")
    test.assertEqual(got["flag_bits"], want.flags, f"{where}: flags")


class DefaultRun(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.text = run_dosesim("run")
        cls.json = run_dosesim("run", "--json")
        cls.direct, cls.direct_rc = run_cycles_directly(DRIVE_HYDRAULIC, 3)

    def test_exit_status_and_quiet_stderr(self):
        self.assertEqual(self.text.returncode, 0, self.text.stderr)
        self.assertEqual(self.json.returncode, 0, self.json.stderr)
        # stderr is not a terminal here: no progress, and nothing went wrong
        self.assertEqual(self.text.stderr, "")
        self.assertEqual(self.json.stderr, "")

    def test_json_agrees_with_dose_run_cycle(self):
        doc = json.loads(self.json.stdout)
        self.assertEqual(doc["status"], "ok")
        self.assertEqual(doc["drive"], "hydraulic")
        self.assertEqual(doc["version"], library_version())
        self.assertEqual(len(doc["cycles"]), 3)
        self.assertEqual(self.direct_rc, 0)
        for i, (got, want) in enumerate(zip(doc["cycles"], self.direct)):
            self.assertEqual(got["cycle"], i + 1)
            assert_cycle_equal(self, got, want, f"cycle {i + 1}")

    def test_model_md_reference_figures(self):
        # docs/model.md section 9: a hydraulic cycle lasts about 1.53 s and delivers about 6.26 mL
        first = json.loads(self.json.stdout)["cycles"][0]
        self.assertAlmostEqual(first["duration"], 1.53, delta=0.03)
        self.assertAlmostEqual(first["v_delivered"] * 1e6, 6.26, delta=0.05)
        self.assertAlmostEqual(first["v_geometric"] * 1e6, 6.2832, places=3)

    def _rows(self):
        lines = self.text.stdout.splitlines()
        header = next(i for i, line in enumerate(lines) if line.split()[:1] == ["cycle"])
        rows = []
        for line in lines[header + 2:]:
            if not line.strip():
                break
            rows.append(line.split())
        return lines[header].split(), lines[header + 1].split(), rows

    def test_table_has_one_row_per_cycle_with_units(self):
        _, units, rows = self._rows()
        self.assertEqual([r[0] for r in rows], ["1", "2", "3"])
        for unit in ("ms", "mL", "%", "MPa", "rad/s", "N·m", "J", "W"):
            self.assertIn(unit, units)
        self.assertNotIn("°", units)  # the pressure angle is a cam figure
        self.assertEqual(rows[0][-1], "-")  # no flags: the stiff method does not trip DOPRI5's test

    def test_table_numbers_agree_with_dose_run_cycle(self):
        # columns: cycle start duration delivery V_out V_in V_geo eta p_disp_max p_disp_min p_pow_max
        #          omega_min omega_max M_max E P steps rejected rhs events flags
        _, _, rows = self._rows()
        for row, c in zip(rows, self.direct):
            shown = [float(v) for v in row[1:16]]
            expected = [c.t_start * 1e3, c.duration * 1e3, c.forward_duration * 1e3, c.v_delivered * 1e6,
                        c.v_intake * 1e6, c.v_geometric * 1e6, c.volumetric_efficiency * 100,
                        c.p_disp_max * 1e-6, c.p_disp_min * 1e-6, c.p_pow_max * 1e-6, c.omega_min, c.omega_max,
                        c.motor_torque_max, c.e_motor, c.mean_power]
            decimals = [1, 1, 1, 4, 4, 4, 2, 3, 4, 3, 2, 2, 3, 2, 2]
            for got, want, d in zip(shown, expected, decimals):
                self.assertAlmostEqual(got, want, delta=0.51 * 10 ** -d)
            self.assertEqual([int(v) for v in row[16:20]], [c.nsteps, c.nrejected, c.nfev, c.nevents])


class RunOptions(TempDirTestCase):
    def test_cam_drive_agrees_with_dose_run_cycle(self):
        r = self.dosesim("run", "--drive", "cam", "--cycles", "2", "--json")
        self.assertEqual(r.returncode, 0, r.stderr)
        doc = json.loads(r.stdout)
        self.assertEqual(doc["drive"], "cam")
        direct, rc = run_cycles_directly(DRIVE_CAM, 2)
        self.assertEqual(rc, 0)
        for i, (got, want) in enumerate(zip(doc["cycles"], direct)):
            assert_cycle_equal(self, got, want, f"cam cycle {i + 1}")
        self.assertGreater(doc["cycles"][0]["pressure_angle_max"], 0.0)

    def test_cam_table_shows_the_pressure_angle_not_the_power_cylinder(self):
        r = self.dosesim("run", "--drive", "cam", "--cycles", "1")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("α max", r.stdout)
        self.assertNotIn("p_pow", r.stdout)

    def test_set_rtol_and_method_are_applied(self):
        settings = [("line.delivery_pressure", "4e6"), ("solver.rtol", "1e-5"), ("solver.method", "rodas4")]
        r = self.dosesim("run", "--cycles", "1", "--json", "--set", "line.delivery_pressure=4e6",
                         "--rtol", "1e-5", "--method", "rodas4")
        self.assertEqual(r.returncode, 0, r.stderr)
        doc = json.loads(r.stdout)
        direct, _ = run_cycles_directly(DRIVE_HYDRAULIC, 1, settings)
        assert_cycle_equal(self, doc["cycles"][0], direct[0], "rodas4 cycle")
        # value: the number the model holds; text: as written; an enumeration also has its label
        self.assertEqual([(s["name"], s["value"], s["text"], s["where"]) for s in doc["settings"]],
                         [("line.delivery_pressure", 4e6, "4e6", "--set"), ("solver.rtol", 1e-5, "1e-5", "--rtol"),
                          ("solver.method", 2, "rodas4", "--method")])
        self.assertEqual(doc["settings"][2]["label"], "rodas4")
        self.assertNotIn("label", doc["settings"][0])

    def test_figures_a_drive_does_not_have_are_null(self):
        for drive, absent, present in (("cam", "p_pow_max", "pressure_angle_max"),
                                       ("hydraulic", "pressure_angle_max", "p_pow_max")):
            r = self.dosesim("run", "--drive", drive, "--cycles", "1", "--json")
            cycle = json.loads(r.stdout)["cycles"][0]
            self.assertIsNone(cycle[absent], drive)
            self.assertGreater(cycle[present], 0.0, drive)

    def test_config_file_then_set_overrides(self):
        cfg = self.write("pump.ini", "drive = cam\n[line]\ndelivery_pressure = 5e6\n[cam]\nlaw = poly5\n")
        r = self.dosesim("run", "--config", cfg, "--cycles", "1", "--json", "--set", "line.delivery_pressure=4e6")
        self.assertEqual(r.returncode, 0, r.stderr)
        doc = json.loads(r.stdout)
        self.assertEqual(doc["drive"], "cam")
        direct, _ = run_cycles_directly(DRIVE_CAM, 1, [("line.delivery_pressure", "4e6"), ("cam.law", "1")])
        assert_cycle_equal(self, doc["cycles"][0], direct[0], "config + --set")
        self.assertEqual(doc["settings"][0]["where"], cfg + ":3")

    def test_drive_option_overrides_the_file(self):
        cfg = self.write("pump.ini", "drive = cam\n")
        r = self.dosesim("run", "--config", cfg, "--drive", "hydraulic", "--cycles", "1", "--json")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(json.loads(r.stdout)["drive"], "hydraulic")

    def test_examples_are_the_reference_designs(self):
        for drive, name in ((DRIVE_HYDRAULIC, "hydraulic"), (DRIVE_CAM, "cam")):
            r = self.dosesim("run", "--config", os.path.join(EXAMPLES, name + ".ini"), "--cycles", "1", "--json")
            self.assertEqual(r.returncode, 0, r.stderr)
            doc = json.loads(r.stdout)
            self.assertEqual(doc["drive"], name)
            direct, _ = run_cycles_directly(drive, 1)
            assert_cycle_equal(self, doc["cycles"][0], direct[0], f"examples/{name}.ini")

    def test_relief_valve_opening_is_flagged_and_warned(self):
        # 1.85 MPa: just below the default cycle's peak power-chamber pressure (docs/model.md section 4)
        r = self.dosesim("run", "--set", "power.relief_pressure=1.85e6", "--cycles", "1", "--json")
        self.assertEqual(r.returncode, 0, r.stderr)
        doc = json.loads(r.stdout)
        self.assertEqual(doc["cycles"][0]["flags"], ["relief"])
        self.assertEqual(doc["cycles"][0]["flag_bits"], 8)
        kinds = {w["kind"]: w for w in doc["warnings"]}
        self.assertIn("relief", kinds)
        self.assertEqual(kinds["relief"]["cycles"], [1])
        self.assertIn("power.relief_pressure (1.85 MPa)", kinds["relief"]["message"])
        table = self.dosesim("run", "--set", "power.relief_pressure=1.85e6", "--cycles", "1")
        self.assertIn("warning: Relief valve open in cycle 1", table.stdout + table.stderr)
        report = self.path("relief.html")
        self.assertEqual(self.dosesim("run", "--set", "power.relief_pressure=1.85e6", "--cycles", "1",
                                      "--report", report).returncode, 0)
        with open(report, encoding="utf-8") as f:
            self.assertIn("Relief valve open in cycle 1", f.read())
        # the default design never reaches 25 MPa
        default = json.loads(self.dosesim("run", "--cycles", "1", "--json").stdout)
        self.assertEqual(default["cycles"][0]["flags"], [])
        self.assertNotIn("relief", [w["kind"] for w in default["warnings"]])


if __name__ == "__main__":
    unittest.main()
