"""A design that stalls: exit status 3, the table so far, files with what was computed, the reason."""
import csv
import json
import os
import unittest
import xml.etree.ElementTree as ET

from cli_support import CSV_COLUMNS, DRIVE_HYDRAULIC, ESTALL, FLAG_STALLED, TempDirTestCase, run_cycles_directly

# A consumer pressure of 60 MPa: the pump pushes the plunger far too slowly to end a cycle in 0.5 s.
STALL = ("--set", "line.delivery_pressure=6e7", "--set", "cycle.t_max=0.5")


class StalledDesign(TempDirTestCase):
    def test_exit_3_with_partial_table_and_files(self):
        r = self.dosesim("run", *STALL, "--csv", "s.csv", "--svg", "s.svg", "--report", "s.html")
        self.assertEqual(r.returncode, 3, r.stderr)
        # the reason, on stderr, in one line
        self.assertRegex(r.stderr, r"^dosesim: cycle 1: cycle stalled: not finished after cycle.t_max = 0.5 s")
        self.assertEqual(len(r.stderr.splitlines()), 1)
        # the table so far: the stalled cycle's row, flagged
        rows = [line.split() for line in r.stdout.splitlines() if line.split()[:1] == ["1"]]
        self.assertEqual(len(rows), 1)
        self.assertEqual(rows[0][-1], "stalled")
        self.assertIn("Cycle 1 stalled", r.stdout)
        # the files hold what was computed: 0.5 s of samples
        with open(self.path("s.csv"), newline="") as f:
            data = list(csv.reader(f))
        self.assertEqual(data[0], CSV_COLUMNS)
        self.assertAlmostEqual(float(data[-1][0]), 0.5, places=9)
        self.assertGreater(len(data), 1000)
        ET.parse(self.path("s.svg"))
        report = ET.parse(self.path("s.html")).getroot()
        stalled = [li for li in report.iter("li") if li.get("class") == "stalled"]
        self.assertEqual(len(stalled), 1)
        self.assertEqual(sorted(os.listdir(self.dir)), ["s.csv", "s.html", "s.svg"])

    def test_json_says_stalled_with_the_partial_figures(self):
        r = self.dosesim("run", *STALL, "--json")
        self.assertEqual(r.returncode, 3)
        doc = json.loads(r.stdout)
        self.assertEqual(doc["status"], "stalled")
        self.assertIn("cycle.t_max", doc["error"])
        self.assertEqual(len(doc["cycles"]), 1)
        got = doc["cycles"][0]
        self.assertIn("stalled", got["flags"])
        direct, rc = run_cycles_directly(DRIVE_HYDRAULIC, 3, [("line.delivery_pressure", "6e7"), ("cycle.t_max", "0.5")])
        self.assertEqual(rc, ESTALL)
        self.assertEqual(len(direct), 1)
        self.assertTrue(direct[0].flags & FLAG_STALLED)
        self.assertAlmostEqual(got["duration"], direct[0].duration, places=12)
        self.assertAlmostEqual(got["v_delivered"], direct[0].v_delivered, places=15)
        self.assertEqual(got["nsteps"], direct[0].nsteps)
        self.assertEqual([w["kind"] for w in doc["warnings"]][0], "stalled")

    def test_compare_goes_on_after_a_stalled_design(self):
        r = self.dosesim("compare", "--cycles", "1", *STALL, "--json")
        self.assertEqual(r.returncode, 3)
        doc = json.loads(r.stdout)
        self.assertEqual([d["status"] for d in doc["designs"]], ["stalled", "stalled"])
        self.assertEqual(len(r.stderr.splitlines()), 2)
        self.assertTrue(r.stderr.startswith("dosesim: hydraulic: cycle 1: cycle stalled"))


if __name__ == "__main__":
    unittest.main()
