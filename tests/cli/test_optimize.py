"""dosesim optimize, --require and --write-config: the expression reader's errors on the command line,
the requirements' verdict, the complete design as INI, a problem whose optimum is known, and a constrained
cam problem against a Latin hypercube of the same space."""
import csv
import ctypes
import json
import math
import os
import random
import re
import unittest

from cli_support import DRIVE_CAM, FLAG_CAVITATION, FLAG_STALLED, Cycle, TempDirTestCase, lib, run_dosesim

HAVE_OPTIMIZE = "without NLopt" not in run_dosesim("optimize").stderr
TARGET = 6e-6


def run_design(drive, settings, ncycles):
    """(cycles, ok) of a design run through the library directly; ok is False when it is invalid or fails."""
    so = lib()
    so.dose_validate.argtypes = [ctypes.c_void_p]
    m = so.dose_model_new(drive)
    try:
        for name, value in settings:
            text = value if isinstance(value, str) else repr(float(value))  # repr: the double exactly
            if so.dose_set_string(m, name.encode(), text.encode()) != 0:
                return [], False
        if so.dose_validate(m) != 0:
            return [], False
        cycles = []
        for _ in range(ncycles):
            c = Cycle()
            c.size = ctypes.sizeof(Cycle)
            rc = so.dose_run_cycle(m, ctypes.byref(c))
            cycles.append(c)
            if rc < 0:
                return cycles, False
        return cycles, True
    finally:
        so.dose_model_free(m)


def read_log(path):
    with open(path, newline="", encoding="utf-8") as f:
        return list(csv.DictReader(f))


class ExpressionErrors(TempDirTestCase):
    """The reader's errors as the user sees them: exit 2, one line naming the figure and its column."""

    def refused(self, *args):
        r = self.dosesim(*args)
        self.assertEqual(r.returncode, 2, r.stdout + r.stderr)
        self.assertEqual(r.stdout, "")
        self.assertEqual(len(r.stderr.splitlines()), 1, r.stderr)
        self.assertEqual(os.listdir(self.dir), [])
        return r.stderr.strip()

    @unittest.skipUnless(HAVE_OPTIMIZE, "dosesim was built without NLopt")
    def test_unknown_figure_in_the_criterion(self):
        msg = self.refused("optimize", "--vary", "dispenser.bore=0.015:0.03", "--minimize", "1.0*dose_eror + duration",
                           "--target-dose", "6e-6", "--log", "log.csv")
        self.assertEqual(msg, "dosesim: --minimize '1.0*dose_eror + duration': column 5: unknown figure 'dose_eror' "
                              "(did you mean 'dose_error'?)")

    @unittest.skipUnless(HAVE_OPTIMIZE, "dosesim was built without NLopt")
    def test_derived_figures_need_their_options(self):
        msg = self.refused("optimize", "--vary", "dispenser.bore=0.015:0.03", "--minimize", "duration + dose_error")
        self.assertEqual(msg, "dosesim: --minimize 'duration + dose_error': column 12: dose_error needs --target-dose V "
                              "(the dose aimed at, m^3)")
        msg = self.refused("optimize", "--cycles", "1", "--vary", "dispenser.bore=0.015:0.03", "--minimize",
                           "dose_spread")
        self.assertIn("column 1: dose_spread needs --cycles 2 or more", msg)

    @unittest.skipUnless(HAVE_OPTIMIZE, "dosesim was built without NLopt")
    def test_constraint_errors(self):
        base = ["optimize", "--vary", "dispenser.bore=0.015:0.03", "--minimize", "duration"]
        self.assertEqual(self.refused(*base, "--subject-to", "p_disp_max = 12e6"),
                         "dosesim: --subject-to 'p_disp_max = 12e6': column 12: a constraint compares with <=, >=, < "
                         "or > (an equality is two of them, or a criterion such as abs(a - b))")
        self.assertIn("column 1: unknown figure 'pmax' (figures: t_start, duration,",
                      self.refused(*base, "--subject-to", "pmax <= 1"))
        self.assertIn("a comparison ('<=') belongs in a constraint",
                      self.refused("optimize", "--vary", "dispenser.bore=0.015:0.03", "--minimize", "duration <= 1"))

    @unittest.skipUnless(HAVE_OPTIMIZE, "dosesim was built without NLopt")
    def test_vary_errors(self):
        base = ["optimize", "--minimize", "duration"]
        self.assertEqual(self.refused(*base, "--vary", "dispenser.bor=0.01:0.02"),
                         "dosesim: --vary 'dispenser.bor=0.01:0.02': unknown parameter 'dispenser.bor' "
                         "(see 'dosesim params')")
        self.assertIn("LO must be below HI", self.refused(*base, "--vary", "dispenser.bore=0.03:0.02"))
        self.assertIn("optimize varies real parameters only", self.refused(*base, "--vary", "cam.law=0:3",
                                                                             "--drive", "cam"))
        self.assertIn("the range leaves the bounds of gear.efficiency",
                      self.refused(*base, "--vary", "gear.efficiency=0.5:1.5"))
        self.assertIn("a logarithmic range needs LO > 0",
                      self.refused(*base, "--drive", "cam", "--vary", "cam.eccentricity=-0.01:0.01:log"))
        self.assertIn("the hydraulic drive does not use cam.base_radius",
                      self.refused(*base, "--vary", "cam.base_radius=0.03:0.05"))
        self.assertIn("optimize needs --vary", self.refused(*base))

    def test_require_file_errors_name_the_line(self):
        self.write("req.txt", "# limits\nduration <= 1.6\n\np_disp_maxx <= 12e6\n")
        r = self.dosesim("run", "--require", "req.txt")
        self.assertEqual(r.returncode, 2)
        self.assertEqual(r.stderr, "req.txt:4: 'p_disp_maxx <= 12e6': column 1: unknown figure 'p_disp_maxx' "
                                   "(did you mean 'p_disp_max'?)\n")
        self.assertEqual(r.stdout, "")


class Requirements(TempDirTestCase):
    def test_run_gives_a_verdict_with_margins(self):
        self.write("req.txt", "duration <= 1.6   # s\np_disp_max <= 6e6\ndose_spread <= 0.005\n"
                              "abs(v_delivered - 6e-6) / 6e-6 <= 0.1\n")
        r = self.dosesim("run", "--cycles", "3", "--require", "req.txt")
        self.assertEqual(r.returncode, 4, r.stderr)  # p_disp_max is 6.04 MPa: not met
        rows = {line.split("  ")[0].strip(): line.split() for line in r.stdout.splitlines()
                if re.match(r"^(duration|p_disp_max|dose_spread|abs)", line)}
        self.assertEqual(rows["duration <= 1.6"][-1], "pass")
        self.assertEqual(rows["p_disp_max <= 6e6"][-1], "FAIL")
        self.assertEqual(rows["dose_spread <= 0.005"][-1], "pass")
        # the margin is limit - value, in SI units
        value, limit, margin = (float(x) for x in rows["duration <= 1.6"][-4:-1])
        self.assertAlmostEqual(margin, limit - value, places=5)
        self.assertLess(float(rows["p_disp_max <= 6e6"][-2]), 0)
        self.assertIn("requirements NOT met", r.stdout)
        self.write("ok.txt", "duration <= 1.6\n")
        r = self.dosesim("run", "--cycles", "1", "--require", "ok.txt")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("all requirements met", r.stdout)

    def test_run_json_carries_the_verdict(self):
        self.write("req.txt", "duration <= 1.6\np_disp_max <= 6e6\n")
        r = self.dosesim("run", "--cycles", "1", "--require", "req.txt", "--json")
        self.assertEqual(r.returncode, 4, r.stderr)
        out = json.loads(r.stdout)
        self.assertFalse(out["requirements_met"])
        duration, pressure = out["requirements"]
        self.assertEqual(duration["requirement"], "duration <= 1.6")
        self.assertEqual(duration["value"], out["cycles"][-1]["duration"])
        self.assertEqual(duration["margin"], 1.6 - out["cycles"][-1]["duration"])
        self.assertTrue(duration["met"])
        self.assertFalse(pressure["met"])

    def test_compare_names_the_designs_meeting_every_requirement_best_first(self):
        self.write("a.ini", "drive = cam\n[dispenser]\nbore = 0.0196\n")
        self.write("b.ini", "drive = cam\n[dispenser]\nbore = 0.0197\n[gear]\nratio = 12\n")
        self.write("c.ini", "drive = hydraulic\n")
        self.write("req.txt", "dose_error <= 0.02\nduration <= 1\n")
        args = ["compare", "--config", "a.ini", "--config", "b.ini", "--config", "c.ini", "--cycles", "1",
                "--require", "req.txt", "--target-dose", "6e-6"]
        r = self.dosesim(*args, "--minimize", "duration")
        self.assertEqual(r.returncode, 0, r.stderr)
        # b turns faster (a smaller gear ratio): both cam designs meet the requirements, b first; the
        # hydraulic drive's 1.5 s cycle does not
        line = r.stdout.strip().splitlines()[-1]
        self.assertRegex(line, r"^meeting every requirement, best first by duration: b \([\d.]+\), a \([\d.]+\)$")
        r = self.dosesim(*args, "--minimize", "-duration")
        self.assertRegex(r.stdout.strip().splitlines()[-1], r": a \(-[\d.]+\), b \(-[\d.]+\)$")
        self.write("hard.txt", "duration <= 0.1\n")
        r = self.dosesim("compare", "--cycles", "1", "--require", "hard.txt")
        self.assertEqual(r.returncode, 4)
        self.assertIn("no design meets every requirement", r.stdout)

    def test_write_config_reproduces_the_run_exactly(self):
        r = self.dosesim("run", "--drive", "cam", "--set", "cam.law=cycloidal", "--set", "dispenser.bore=0.0211",
                         "--set", "gear.ratio=13.7", "--cycles", "2", "--json", "--write-config", "full.ini")
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(self.path("full.ini"), encoding="utf-8") as f:
            text = f.read()
        self.assertIn("law = cycloidal", text)
        self.assertIn("bore = 0.021100000000000001", text)  # 17 significant digits
        # every parameter the cam drive uses is written, not only the three that were set
        written = set(re.findall(r"^(\w+) = ", text, re.M))
        self.assertIn("base_radius", written)
        self.assertIn("vapor_pressure", written)
        again = self.dosesim("run", "--config", "full.ini", "--cycles", "2", "--json")
        self.assertEqual(again.returncode, 0, again.stderr)
        self.assertEqual(json.loads(r.stdout)["cycles"], json.loads(again.stdout)["cycles"])


@unittest.skipUnless(HAVE_OPTIMIZE, "dosesim was built without NLopt")
class Optimize(TempDirTestCase):
    def optimize(self, *args, expect=0):
        r = self.dosesim("optimize", *args)
        self.assertEqual(r.returncode, expect, r.stdout + r.stderr)
        return r

    def bore_for_target(self, ncycles):
        """The bore whose last cycle delivers TARGET, by bisection (the dose rises with the bore)."""
        lo, hi = 0.015, 0.03
        for _ in range(60):
            mid = 0.5 * (lo + hi)
            cycles, ok = run_design(DRIVE_CAM, [("dispenser.bore", mid)], ncycles)
            self.assertTrue(ok)
            lo, hi = (mid, hi) if cycles[-1].v_delivered < TARGET else (lo, mid)
        return 0.5 * (lo + hi)

    def test_known_optimum_is_found_and_the_best_ini_reproduces_it(self):
        exact = self.bore_for_target(2)
        r = self.optimize("--drive", "cam", "--cycles", "2", "--vary", "dispenser.bore=0.015:0.03", "--minimize",
                          "dose_error", "--target-dose", "6e-6", "--budget", "60", "--seed", "3", "--log", "log.csv",
                          "--best", "best.ini")
        found = float(re.search(r"dispenser\.bore = (\S+)", r.stdout).group(1))
        self.assertLess(abs(found - exact) / exact, 1e-4, (found, exact))
        log = read_log(self.path("log.csv"))
        self.assertLessEqual(len(log), 60)
        best = min((row for row in log if row["feasible"] == "1"), key=lambda row: float(row["criterion"]))
        self.assertEqual(float(best["dispenser.bore"]), found)
        # the INI reproduces the printed figures exactly: the same table rows, the same doubles
        run = self.dosesim("run", "--config", "best.ini", "--cycles", "2")
        self.assertEqual(run.returncode, 0, run.stderr)
        rows = [line for line in r.stdout.splitlines() if re.match(r"^\s+[12]\s+\d", line)]
        run_rows = [line for line in run.stdout.splitlines() if re.match(r"^\s+[12]\s+\d", line)]
        self.assertEqual(len(rows), 2)
        self.assertEqual(rows, run_rows)
        run_json = json.loads(self.dosesim("run", "--config", "best.ini", "--cycles", "2", "--json").stdout)
        last = run_json["cycles"][-1]
        for key in ("duration", "v_delivered", "p_disp_max", "e_motor", "nsteps"):
            self.assertEqual(float(best[key]), float(last[key]), key)
        self.assertEqual(float(best["dose_error"]), abs(last["v_delivered"] - TARGET) / TARGET)

    def test_same_study_whatever_the_threads(self):
        args = ["--drive", "cam", "--cycles", "1", "--vary", "gear.ratio=8:20", "--vary", "dispenser.bore=0.016:0.03",
                "--minimize", "duration + 10*dose_error", "--target-dose", "6e-6", "--budget", "40"]
        self.optimize(*args, "--jobs", "1", "--log", "one.csv")
        self.optimize(*args, "--jobs", "3", "--log", "three.csv")
        with open(self.path("one.csv")) as a, open(self.path("three.csv")) as b:
            self.assertEqual(a.read(), b.read())

    def test_nothing_feasible_is_said_and_nothing_written_as_best(self):
        r = self.optimize("--drive", "cam", "--cycles", "1", "--vary", "dispenser.bore=0.015:0.03", "--minimize",
                          "e_motor", "--subject-to", "duration <= 0.1", "--budget", "12", "--best", "best.ini",
                          expect=4)
        self.assertRegex(r.stdout, r"no feasible design in (\d|1[012]) evaluations")
        self.assertIn("duration <= 0.1", r.stdout)
        self.assertIn("FAIL", r.stdout)
        self.assertIn("--best best.ini not written: no feasible design", r.stderr)
        self.assertFalse(os.path.exists(self.path("best.ini")))

    def test_an_optimum_on_a_bound_is_reported(self):
        r = self.optimize("--drive", "cam", "--cycles", "1", "--vary", "dispenser.bore=0.015:0.018", "--minimize",
                          "dose_error", "--target-dose", "6e-6", "--budget", "30")
        self.assertIn("note: dispenser.bore sits on the upper bound of its range (0.018)", r.stdout)
        # on the bound as cmd_optimize.c counts it (ON_BOUND: within 1e-6 of the range), not to the
        # last bit: where the search stops there depends on the cycle's figures in their last digits
        bore = float(re.search(r"dispenser\.bore = (\S+)", r.stdout).group(1))
        self.assertLessEqual(bore, 0.018)
        self.assertLessEqual(0.018 - bore, 1e-6 * (0.018 - 0.015))

    def test_infeasible_designs_are_logged_but_never_best(self):
        # a wide bore range: the smallest bores are invalid (the rod is 12 mm), large ones cavitate
        r = self.optimize("--drive", "cam", "--cycles", "1", "--vary", "dispenser.bore=0.0105:0.04", "--minimize",
                          "-v_delivered", "--subject-to", "p_disp_max <= 7e6", "--budget", "40", "--log", "log.csv")
        log = read_log(self.path("log.csv"))
        self.assertTrue(any(row["status"] == "invalid" for row in log))
        self.assertTrue(any(int(row["flags"] or 0) & FLAG_CAVITATION for row in log))
        for row in log:
            if row["feasible"] == "1":
                self.assertEqual(row["status"], "ok")
                self.assertEqual(int(row["flags"]) & (FLAG_CAVITATION | FLAG_STALLED), 0)
                self.assertLessEqual(float(row["p_disp_max"]), 7e6)
        feasible = [row for row in log if row["feasible"] == "1"]
        best = min(feasible, key=lambda row: float(row["criterion"]))
        self.assertIn("dispenser.bore = %s " % best["dispenser.bore"], r.stdout)
        # a larger dose was on offer only from designs that break a requirement
        self.assertTrue(any(float(row["v_delivered"] or 0) > float(best["v_delivered"]) for row in log
                            if row["feasible"] == "0"))


CAM_SPACE = [("gear.ratio", 5.0, 30.0), ("plunger.stroke", 0.01, 0.035), ("dispenser.bore", 0.015, 0.035)]
CAM_LIMIT = 7.5e6
CAM_DOSE_TOLERANCE = 0.02  # a hypercube of 500 finds a few designs inside 2 %, none inside 0.5 %


def cam_feasible_duration(values, law, ncycles):
    """The duration of the design's last cycle if it is feasible for the cam problem, else None."""
    cycles, ok = run_design(DRIVE_CAM, [("cam.law", law)] + list(zip([n for n, _, _ in CAM_SPACE], values)), ncycles)
    if not ok or any(c.flags & (FLAG_CAVITATION | FLAG_STALLED) for c in cycles):
        return None
    last = cycles[-1]
    if abs(last.v_delivered - TARGET) / TARGET > CAM_DOSE_TOLERANCE or last.p_disp_max > CAM_LIMIT:
        return None
    return last.duration


@unittest.skipUnless(HAVE_OPTIMIZE, "dosesim was built without NLopt")
class CamProblem(TempDirTestCase):
    def test_constrained_cam_problem_beats_a_500_design_latin_hypercube_in_fewer_evaluations(self):
        law, ncycles, budget = "harmonic", 2, 300
        r = self.dosesim("optimize", "--drive", "cam", "--set", "cam.law=" + law, "--cycles", str(ncycles),
                         *sum((["--vary", f"{n}={lo}:{hi}"] for n, lo, hi in CAM_SPACE), []),
                         "--minimize", "duration", "--target-dose", "6e-6",
                         "--subject-to", f"dose_error <= {CAM_DOSE_TOLERANCE}",
                         "--subject-to", f"p_disp_max <= {CAM_LIMIT}", "--budget", str(budget), "--log", "log.csv")
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        log = read_log(self.path("log.csv"))
        self.assertLessEqual(len(log), budget)
        best = min((row for row in log if row["feasible"] == "1"), key=lambda row: float(row["criterion"]))
        found = [float(best[n]) for n, _, _ in CAM_SPACE]
        # feasible when checked independently, through the library
        self.assertEqual(cam_feasible_duration(found, law, ncycles), float(best["duration"]))
        # a Latin hypercube of 500 designs over the same box
        rng = random.Random(20261217)
        columns = []
        for _, lo, hi in CAM_SPACE:
            cells = list(range(500))
            rng.shuffle(cells)
            columns.append([lo + (c + rng.random()) / 500 * (hi - lo) for c in cells])
        durations = [cam_feasible_duration(values, law, ncycles) for values in zip(*columns)]
        feasible = [d for d in durations if d is not None]
        self.assertGreater(len(feasible), 0, "the hypercube found no feasible design at all")
        self.assertLess(float(best["duration"]), min(feasible), (len(feasible), found))


@unittest.skipUnless(HAVE_OPTIMIZE, "dosesim was built without NLopt")
class WorkedExample(TempDirTestCase):
    def test_cam_design_example_runs_for_each_law(self):
        import subprocess
        from cli_support import DOSESIM, EXAMPLES
        r = subprocess.run(["sh", os.path.join(EXAMPLES, "cam_design.sh"), "out"], cwd=self.dir, capture_output=True,
                           text=True, env=dict(os.environ, DOSESIM=DOSESIM, BUDGET="40"), timeout=600)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        lines = r.stdout.splitlines()
        self.assertEqual([line.split()[0] for line in lines[1:5]], ["poly7", "poly5", "cycloidal", "harmonic"])
        for law in ("poly7", "poly5", "cycloidal", "harmonic"):
            for ext in ("csv", "ini", "html", "json"):
                self.assertTrue(os.path.exists(self.path(f"out/{law}.{ext}")), (law, ext))
        for line in lines[1:5]:
            self.assertLessEqual(float(line.split()[-2]), 7.5)  # p_disp_max, MPa, under the limit


if __name__ == "__main__":
    unittest.main()
