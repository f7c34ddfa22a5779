"""dosesim report: the sensitivities, the heat map and the Pareto front of a study, checked on a study whose
answers are known (a synthetic grid of figures that are powers of the parameters), errors in study files,
and the report of an optimisation rendered in headless Chromium."""
import math
import os
import re
import shutil
import subprocess
import tempfile
import unittest
import xml.etree.ElementTree as ET

from cli_support import TempDirTestCase, run_dosesim
from test_render import CHROMIUM, read_png

NS = {"h": "http://www.w3.org/1999/xhtml", "s": "http://www.w3.org/2000/svg"}
HAVE_OPTIMIZE = "without NLopt" not in run_dosesim("optimize").stderr


def text(e):
    return " ".join("".join(e.itertext()).split())


def sensitivity_rows(root):
    """{figure: {column heading: value}} of the sensitivity table."""
    table = root.find(".//h:table[@id='sensitivity']", NS)
    heads = [text(th) for th in table.find("h:thead", NS).iter("{%s}th" % NS["h"])]
    rows = {}
    for tr in table.find("h:tbody", NS).findall("h:tr", NS):
        cells = [text(td) for td in tr.findall("h:td", NS)]
        rows[cells[0]] = {h: (float(c) if re.match(r"^-?[\d.]+(e[-+]?\d+)?$", c) else None)
                          for h, c in zip(heads, cells)}
    return rows


class StudyReport(TempDirTestCase):
    def grid_study(self, name="grid.csv"):
        """A 5 x 5 grid close around (bore 0.02, stroke 0.02): v_delivered = pi/4 bore^2 stroke has
        elasticities 2 and 1, duration = 0.01 / stroke has -1 and 0, e_motor = 40 + 1e3 bore rises with the bore."""
        lines = ["index,dispenser.bore,plunger.stroke,v_delivered,duration,e_motor,status"]
        k = 0
        for i in range(5):
            for j in range(5):
                bore, stroke = 0.02 * (1 + 1e-4 * (i - 2)), 0.02 * (1 + 1e-4 * (j - 2))
                lines.append(f"{k},{bore!r},{stroke!r},{math.pi / 4 * bore**2 * stroke!r},{0.01 / stroke!r},"
                             f"{40 + 1e3 * bore!r},ok")
                k += 1
        self.write(name, "\n".join(lines) + "\n")

    def report(self, study):
        r = self.dosesim("report", study, "--out", "report.html")
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(self.path("report.html"), encoding="utf-8") as f:
            html = f.read()
        self.assertNotIn("http:", html.replace('xmlns="http://www.w3.org/', ""))
        return html, ET.fromstring(html)

    def test_elasticities_and_rank_correlations_of_a_grid(self):
        self.grid_study()
        _, root = self.report("grid.csv")
        rows = sensitivity_rows(root)
        self.assertAlmostEqual(rows["v_delivered"]["E: dispenser.bore"], 2.0, places=3)
        self.assertAlmostEqual(rows["v_delivered"]["E: plunger.stroke"], 1.0, places=3)
        self.assertAlmostEqual(rows["duration"]["E: plunger.stroke"], -1.0, places=3)
        self.assertAlmostEqual(rows["duration"]["E: dispenser.bore"], 0.0, places=3)
        # over a full grid, a figure of the stroke alone has no rank correlation with the bore
        self.assertAlmostEqual(rows["duration"]["ρ: plunger.stroke"], -1.0, places=3)
        self.assertAlmostEqual(rows["duration"]["ρ: dispenser.bore"], 0.0, places=3)
        self.assertAlmostEqual(rows["e_motor"]["ρ: dispenser.bore"], 1.0, places=3)
        self.assertIn("the grid's centre point and its neighbours", text(root))
        heat = root.find(".//s:svg[@id='heatmap']", NS)
        self.assertIsNotNone(heat)
        self.assertEqual(len(heat.findall(".//s:rect[@class='cell']", NS)), 2 * len(rows))
        # the cell of v_delivered / bore is red (positive), that of duration / stroke blue (negative)
        scatter = root.findall(".//s:svg[@class='scatter']", NS)
        self.assertGreaterEqual(len(scatter), 2 * len(rows))

    def test_pareto_front_of_a_known_set(self):
        # productivity = v_delivered / duration; design 0 dominates 1; 2 and 3 trade accuracy for energy
        self.write("s.csv", "dispenser.bore,v_delivered,duration,e_motor,dose_error,status,feasible\n"
                            "0.020,6e-6,1.0,40,0.010,ok,1\n"
                            "0.021,6e-6,1.2,45,0.020,ok,1\n"
                            "0.022,6e-6,1.0,50,0.001,ok,1\n"
                            "0.023,6e-6,0.5,30,0.001,ok,0\n"
                            "0.024,6e-6,0.8,39,0.030,ok,1\n"
                            "0.025,,,,,failed,0\n")
        _, root = self.report("s.csv")
        table = root.find(".//h:table[@id='pareto']", NS)
        self.assertIsNotNone(table)
        bores = sorted(float(text(tr.findall("h:td", NS)[1])) for tr in table.find("h:tbody", NS).findall("h:tr", NS))
        self.assertEqual(bores, [0.020, 0.022, 0.024])  # 0.021 is dominated, 0.023 infeasible, 0.025 failed

    def test_enumerations_by_label_and_sweep_columns(self):
        # a sweep's row: labels for an enumeration, first-cycle columns and a message, which the report ignores
        self.write("sweep.csv", "index,cam.law,dispenser.bore,status,message,cycles,flags,duration,v_delivered,"
                                "e_motor,first.duration\n"
                                "0,poly7,0.02,ok,,2,0,0.61,6.26e-6,46.2,0.61\n"
                                "1,cycloidal,0.02,ok,,2,0,0.61,6.25e-6,46.0,0.61\n"
                                "2,poly7,0.022,ok,,2,0,0.62,7.5e-6,55.0,0.62\n"
                                "3,cycloidal,0.022,stalled,\"cycle 1: stalled, at x = 0.01\",0,1,nan,nan,nan,nan\n")
        _, root = self.report("sweep.csv")
        rows = sensitivity_rows(root)
        self.assertIn("E: cam.law", [h for h in next(iter(rows.values()))])
        self.assertGreater(rows["v_delivered"]["ρ: dispenser.bore"], 0.5)
        self.assertIn("4 designs, 3 ran every cycle", text(root))

    def test_study_file_errors(self):
        self.write("no.csv", "a,b\n1,2\n")
        r = self.dosesim("report", "no.csv", "--out", "r.html")
        self.assertEqual(r.returncode, 2)
        self.assertIn("no column is named by a parameter", r.stderr)
        self.write("bad.csv", "dispenser.bore,duration\n0.02,1\n0.03,fast\n")
        r = self.dosesim("report", "bad.csv", "--out", "r.html")
        self.assertEqual((r.returncode, r.stderr), (2, "bad.csv:3: duration = 'fast': not a number\n"))
        self.write("short.csv", "dispenser.bore,duration\n0.02,1\n0.03\n")
        r = self.dosesim("report", "short.csv", "--out", "r.html")
        self.assertEqual((r.returncode, r.stderr), (2, "short.csv:3: 1 fields where the header has 2\n"))
        r = self.dosesim("report", "short.csv")
        self.assertEqual(r.returncode, 2)
        self.assertIn("--out", r.stderr)
        self.assertFalse(os.path.exists(self.path("r.html")))


def chromium(page, *extra):
    profile = tempfile.mkdtemp(prefix="dosesim-chromium-")
    try:
        return subprocess.run([CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--no-first-run",
                               "--disable-background-networking", "--disable-component-update", "--disable-sync",
                               "--hide-scrollbars", "--enable-logging=stderr", "--v=0", f"--user-data-dir={profile}",
                               *extra, "file://" + page], capture_output=True, text=True, timeout=180)
    finally:
        shutil.rmtree(profile, ignore_errors=True)


def console_errors(stderr):
    return [line for line in stderr.splitlines() if "CONSOLE" in line or "Uncaught" in line]


@unittest.skipIf(CHROMIUM is None, "headless Chromium is not installed (Debian: apt-get install chromium)")
@unittest.skipUnless(HAVE_OPTIMIZE, "dosesim was built without NLopt")
class StudyReportInBrowser(TempDirTestCase):
    def test_optimisation_report_renders(self):
        r = self.dosesim("optimize", "--drive", "cam", "--cycles", "1", "--vary", "gear.ratio=8:25", "--vary",
                         "dispenser.bore=0.016:0.03", "--minimize", "duration", "--target-dose", "6e-6",
                         "--subject-to", "dose_error <= 0.05", "--budget", "60", "--report", "study.html")
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        page = self.path("study.html")
        png = self.path("study.png")
        shot = chromium(page, f"--screenshot={png}", "--window-size=1200,1600")
        self.assertTrue(os.path.exists(png), shot.stderr)
        self.assertEqual(console_errors(shot.stderr), [])
        width, height, rows = read_png(png)
        pixels = [p for row in rows[::4] for p in row[::4]]
        self.assertGreater(len(set(pixels)), 100, "the page looks blank")
        # the heat map's full red and blue cells are on the first screen
        self.assertTrue(any(p[0] > 150 and p[1] < 80 and p[2] < 80 for p in pixels), "no red cell")
        self.assertTrue(any(p[2] > 130 and p[0] < 80 for p in pixels), "no blue cell")
        dom = chromium(page, "--dump-dom")
        self.assertEqual(console_errors(dom.stderr), [])
        self.assertIn('id="heatmap"', dom.stdout)
        self.assertIn('id="pareto"', dom.stdout)
        self.assertRegex(dom.stdout, r'<tr class="front">')


if __name__ == "__main__":
    unittest.main()
