"""dosing.optimize and dosing.sensitivity: the known optimum (the bore that delivers 6 mL), requirements kept,
nothing feasible said, the reader's errors, and the sensitivities of a study checked against powers of the
parameters and against `dosesim report` on the same file."""
import math
import os
import re
import shutil
import subprocess
import tempfile
import unittest
import xml.etree.ElementTree as ET

from support import ROOT

import dosing

try:
    import pandas
    import scipy.optimize  # noqa: F401
except ImportError:  # Debian: python3-scipy, python3-pandas
    pandas = None

DOSESIM = os.environ.get("DOSESIM", os.path.join(ROOT, "build", "dosesim"))
TARGET = 6e-6


def bore_for_target(cycles):
    lo, hi = 0.015, 0.03
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        with dosing.Model("cam", dispenser__bore=mid) as m:
            for _ in range(cycles):
                c = m.run_cycle()
        lo, hi = (mid, hi) if c.v_delivered < TARGET else (lo, mid)
    return 0.5 * (lo + hi)


@unittest.skipIf(pandas is None, "dosing.optimize needs scipy and pandas (python3-scipy, python3-pandas)")
class Optimize(unittest.TestCase):
    def test_known_optimum(self):
        r = dosing.optimize("cam", vary={"dispenser.bore": (0.015, 0.03)}, minimize="dose_error", target_dose=TARGET,
                            cycles=2, budget=60, seed=3)
        exact = bore_for_target(2)
        self.assertTrue(r.feasible, r.message)
        self.assertLess(abs(r.params["dispenser.bore"] - exact) / exact, 1e-4)
        self.assertLessEqual(r.nevals, 60)
        self.assertEqual(len(r.log), r.nevals)
        # the best parameters reproduce the returned cycle exactly
        with dosing.Model("cam", params=r.params) as m:
            cycles = [m.run_cycle() for _ in range(2)]
        self.assertEqual(cycles[-1], r.cycle)
        self.assertEqual(r.criterion, abs(r.cycle.v_delivered - TARGET) / TARGET)
        best = r.log[r.log.feasible == 1].criterion.min()
        self.assertEqual(best, r.criterion)

    def test_requirements_are_kept_and_infeasible_designs_never_win(self):
        r = dosing.optimize({"drive": "cam"}, vary={"dispenser.bore": (0.0105, 0.04)}, minimize="-v_delivered",
                            subject_to=["p_disp_max <= 7e6"], cycles=1, budget=40)
        self.assertTrue(r.feasible)
        log = r.log
        self.assertIn("invalid", set(log.status))  # bores below the 12 mm rod
        feasible = log[log.feasible == 1]
        self.assertTrue((feasible["p_disp_max"] <= 7e6).all())
        self.assertTrue((feasible["flags"].astype(int) & 3 == 0).all())
        self.assertTrue((log[log.feasible == 0]["v_delivered"].dropna() > r.cycle.v_delivered).any())
        self.assertEqual(list(log.columns[-2:]), ["p_disp_max <= 7e6", "feasible"])

    def test_nothing_feasible(self):
        r = dosing.optimize("cam", vary={"dispenser.bore": (0.015, 0.03)}, minimize="e_motor",
                            subject_to=["duration <= 0.1"], cycles=1, budget=12)
        self.assertFalse(r.feasible)
        self.assertIn("no feasible design", r.message)

    def test_errors_name_the_figure_and_its_column(self):
        with self.assertRaisesRegex(dosing.expr.ExpressionError,
                                    r"^column 5: unknown figure 'dose_eror' \(did you mean 'dose_error'\?\)$"):
            dosing.optimize("cam", vary={"dispenser.bore": (0.015, 0.03)}, minimize="1.0*dose_eror", budget=10)
        with self.assertRaisesRegex(ValueError, "column 1: dose_error needs target_dose"):
            dosing.optimize("cam", vary={"dispenser.bore": (0.015, 0.03)}, minimize="dose_error", budget=10)
        with self.assertRaisesRegex(ValueError, "optimize varies real parameters only"):
            dosing.optimize("cam", vary={"cam.law": (0, 3)}, minimize="duration", budget=10)


@unittest.skipIf(pandas is None, "dosing.sensitivity needs pandas (python3-pandas)")
class Sensitivity(unittest.TestCase):
    def grid(self):
        rows = []
        for i in range(5):
            for j in range(5):
                bore, stroke = 0.02 * (1 + 1e-4 * (i - 2)), 0.02 * (1 + 1e-4 * (j - 2))
                rows.append({"dispenser.bore": bore, "plunger.stroke": stroke,
                             "v_delivered": math.pi / 4 * bore ** 2 * stroke, "duration": 0.01 / stroke,
                             "e_motor": 40 + 1e3 * bore, "status": "ok"})
        return pandas.DataFrame(rows)

    def test_powers_of_the_parameters(self):
        s = dosing.sensitivity(self.grid())
        self.assertAlmostEqual(s.loc["v_delivered", ("elasticity", "dispenser.bore")], 2.0, places=3)
        self.assertAlmostEqual(s.loc["v_delivered", ("elasticity", "plunger.stroke")], 1.0, places=3)
        self.assertAlmostEqual(s.loc["duration", ("elasticity", "plunger.stroke")], -1.0, places=3)
        self.assertAlmostEqual(s.loc["duration", ("rank", "plunger.stroke")], -1.0, places=9)
        self.assertAlmostEqual(s.loc["duration", ("rank", "dispenser.bore")], 0.0, places=9)

    @unittest.skipUnless(os.path.exists(DOSESIM), "dosesim is not built")
    def test_same_numbers_as_dosesim_report(self):
        # a scattered study (not a grid): the local regression on the nearest quarter, in both implementations
        import random
        rng = random.Random(5)
        rows = []
        for _ in range(40):
            bore, stroke = rng.uniform(0.015, 0.03), rng.uniform(0.01, 0.03)
            rows.append({"dispenser.bore": bore, "plunger.stroke": stroke,
                         "v_delivered": math.pi / 4 * bore ** 2 * stroke * (1 + 0.1 * rng.random()),
                         "duration": 0.01 / stroke + bore, "e_motor": 40 + 1e3 * bore * stroke, "status": "ok"})
        df = pandas.DataFrame(rows)
        d = tempfile.mkdtemp()
        self.addCleanup(shutil.rmtree, d, ignore_errors=True)
        df.to_csv(os.path.join(d, "s.csv"), index=False, float_format="%.17g")
        r = subprocess.run([DOSESIM, "report", "s.csv", "--out", "r.html"], cwd=d, capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        root = ET.parse(os.path.join(d, "r.html")).getroot()
        ns = {"h": "http://www.w3.org/1999/xhtml"}
        table = root.find(".//h:table[@id='sensitivity']", ns)
        heads = [" ".join("".join(th.itertext()).split()) for th in table.iter("{%s}th" % ns["h"])]
        s = dosing.sensitivity(pandas.read_csv(os.path.join(d, "s.csv")))
        checked = 0
        for tr in table.find("h:tbody", ns).findall("h:tr", ns):
            cells = ["".join(td.itertext()) for td in tr.findall("h:td", ns)]
            for head, cell in zip(heads[2:], cells[2:]):
                kind, param = head.split(": ")
                column = ("elasticity" if kind == "E" else "rank", param)
                self.assertAlmostEqual(s.loc[cells[0], column], float(cell), delta=6e-4, msg=(cells[0], head))
                checked += 1
        self.assertGreaterEqual(checked, 12)


if __name__ == "__main__":
    unittest.main()
