"""The report's headline (dose, flows, rates, spread, peaks, energy) in --json and --report, its
title and subtitle naming the design run, and the figure's cycle labels and value axes."""
import csv
import json
import math
import re
import unittest
import xml.etree.ElementTree as ET

from cli_support import TempDirTestCase

SVG = "{http://www.w3.org/2000/svg}"


def all_text(element):
    return " ".join("".join(element.itertext()).split())


class Headline(TempDirTestCase):
    def run_json(self, *args):
        r = self.dosesim("run", "--json", *args)
        self.assertEqual(r.returncode, 0, r.stderr)
        return json.loads(r.stdout)

    def csv_rows(self, name):
        with open(self.path(name), newline="") as f:
            rows = list(csv.reader(f))
        head = rows[0]
        return [dict(zip(head, map(float, row[:-1]))) for row in rows[1:]]

    def test_json_headline_is_the_last_cycle_and_the_spread_of_all(self):
        d = self.run_json("--cycles", "4")
        h, cycles = d["headline"], d["cycles"]
        last = cycles[-1]
        self.assertEqual((h["cycle"], h["dose_spread_cycles"]), (4, 4))
        self.assertEqual(h["dose"], last["v_delivered"])
        self.assertEqual(h["cycle_time"], last["duration"])
        self.assertAlmostEqual(h["flow"], last["v_delivered"] / last["duration"], delta=1e-15)
        self.assertAlmostEqual(h["stroke_rate"], 1 / last["duration"], places=12)
        doses = [c["v_delivered"] for c in cycles]
        self.assertAlmostEqual(h["dose_spread"], (max(doses) - min(doses)) / (sum(doses) / 4), places=12)
        self.assertAlmostEqual(h["q_supply_mean"], last["v_intake"] / last["duration"], delta=1e-15)
        self.assertEqual((h["energy_per_dose"], h["mean_power"]), (last["e_motor"], last["mean_power"]))
        for q in ("q_delivery", "q_supply"):
            self.assertAlmostEqual(h[q + "_pulsation"], (h[q + "_peak"] - h[q + "_mean"]) / h[q + "_mean"], places=12)
            self.assertGreater(h[q + "_peak"], h[q + "_mean"])  # a pulsing flow

    def test_one_cycle_has_no_spread(self):
        h = self.run_json("--cycles", "1")["headline"]
        self.assertIsNone(h["dose_spread"])
        self.assertEqual(h["dose_spread_cycles"], 1)

    def test_peaks_are_those_of_every_step_whatever_the_sampling(self):
        # the truth: every accepted step and event (--sample 0), over the last cycle's time span
        truth = self.run_json("--sample", "0", "--csv", "all.csv")
        last = truth["cycles"][-1]
        lo, hi = last["t_start"], last["t_start"] + last["duration"]
        steps = [p for p in self.csv_rows("all.csv") if lo <= p["t (s)"] <= hi]
        true_q1 = max(p["Q1 (m^3/s)"] for p in steps)
        true_q2 = max(p["Q2 (m^3/s)"] for p in steps)
        # --json alone, and with samples on the default grid (the twin model of cli/simulate.c)
        for args in ((), ("--csv", "grid.csv")):
            h = self.run_json(*args)["headline"]
            self.assertAlmostEqual(h["q_delivery_peak"], true_q1, delta=1e-10 * true_q1, msg=args)
            self.assertAlmostEqual(h["q_supply_peak"], true_q2, delta=1e-10 * true_q2, msg=args)
        # the grid's samples alone miss the supply flow's peak: the headline must not use them
        grid = [p for p in self.csv_rows("grid.csv") if lo <= p["t (s)"] <= hi]
        self.assertLess(max(p["Q2 (m^3/s)"] for p in grid), 0.95 * true_q2)
        self.assertEqual(self.run_json("--sample", "0")["headline"], truth["headline"])

    def report(self, *args):
        r = self.dosesim(*args, "--report", "report.html")
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(self.path("report.html"), encoding="utf-8") as f:
            return ET.fromstring(f.read())

    def tiles(self, section):
        out = {}
        for div in section.iter("div"):
            if div.get("class") == "tile":
                name, value, detail = (all_text(d) for d in div.findall("div"))
                out[name] = (value, detail)
        return out

    def test_report_headline_box(self):
        h = self.run_json("--cycles", "3")["headline"]
        root = self.report("run", "--cycles", "3")
        h2 = [all_text(e) for e in root.iter("h2")]
        self.assertEqual(h2[0], "Headline")  # before the warnings and the tables
        sections = [s for s in root.iter("section") if s.get("class") == "headline"]
        self.assertEqual(len(sections), 1)
        tiles = self.tiles(sections[0])

        def number(text, unit):
            m = re.fullmatch(r"(-?[\d.]+) " + re.escape(unit), text)
            self.assertIsNotNone(m, (text, unit))
            return float(m.group(1))

        self.assertAlmostEqual(number(tiles["Dose"][0], "mL"), h["dose"] * 1e6, delta=1e-3)
        self.assertEqual(tiles["Dose"][1], "delivered in cycle 3 of 3")
        self.assertAlmostEqual(number(tiles["Flow"][0], "mL/min"), h["flow"] * 6e7, delta=0.1)
        self.assertAlmostEqual(number(tiles["Flow"][1], "L/h"), h["flow"] * 3.6e6, delta=0.01)
        self.assertAlmostEqual(number(tiles["Stroke rate"][0], "strokes/min"), h["stroke_rate"] * 60, delta=0.01)
        self.assertIn("cycle time", tiles["Stroke rate"][1])
        self.assertIn("over 3 cycles", tiles["Dose spread"][1])
        self.assertAlmostEqual(number(tiles["Dose spread"][0], "%"), h["dose_spread"] * 100, delta=1e-6)
        self.assertAlmostEqual(number(tiles["Delivery flow Q₁, peak"][0], "mL/s"), h["q_delivery_peak"] * 1e6,
                               delta=0.01)
        self.assertAlmostEqual(number(tiles["Supply flow Q₂, peak"][0], "mL/s"), h["q_supply_peak"] * 1e6, delta=0.01)
        self.assertRegex(tiles["Supply flow Q₂, peak"][1], r"^mean [\d.]+ mL/s · pulsation [\d.]+ %$")
        self.assertAlmostEqual(number(tiles["Motor energy per dose"][0], "J"), h["energy_per_dose"], delta=0.01)
        self.assertAlmostEqual(number(tiles["Mean motor power"][0], "W"), h["mean_power"], delta=0.01)

    def test_compare_report_has_a_headline_per_design(self):
        root = self.report("compare", "--cycles", "1")
        sections = [s for s in root.iter("section") if s.get("class") == "headline"]
        self.assertEqual([all_text(s.find("h3")) for s in sections], ["hydraulic", "cam"])
        for s in sections:
            self.assertIn("needs two complete cycles", self.tiles(s)["Dose spread"][1])
        r = self.dosesim("compare", "--cycles", "1", "--json")
        designs = json.loads(r.stdout)["designs"]
        self.assertTrue(all(d["headline"]["q_supply_peak"] > 0 for d in designs))

    def test_title_and_subtitle_name_the_design_run(self):
        root = self.report("run", "--cycles", "1", "--set", "plunger.mass=2", "--set", "plunger.stroke=25mm")
        meta = [all_text(p) for p in root.iter("p") if (p.get("class") or "").startswith("meta design")]
        self.assertEqual(meta, ["design: the built-in defaults of the hydraulic drive, then plunger.mass = 2 (--set), "
                                "plunger.stroke = 25mm (--set)"])
        cfg = self.write("hydraulic.ini", "drive = hydraulic\n[line]\ndelivery_pressure = 5 MPa\n")
        root = self.report("run", "--cycles", "1", "--config", cfg, "--rtol", "1e-7")
        title = all_text(root.find("body/h1"))
        self.assertEqual(title, "Dosing system, hydraulic drive")  # the file's name is the drive's: said once
        meta = [all_text(p) for p in root.iter("p") if (p.get("class") or "").startswith("meta design")]
        self.assertEqual(meta, [f"design: {cfg} (1 setting), then solver.rtol = 1e-7 (--rtol)"])
        other = self.write("pump-a.ini", "drive = cam\n")
        root = self.report("run", "--cycles", "1", "--config", other)
        self.assertEqual(all_text(root.find("body/h1")), "Dosing system pump-a, cam drive")


class FigureLabelsAndRanges(TempDirTestCase):
    def figure(self, *args):
        r = self.dosesim("run", "--svg", "fig.svg", *args)
        self.assertEqual(r.returncode, 0, r.stderr)
        return ET.parse(self.path("fig.svg")).getroot()

    def frame(self, panel):
        rect = next(r for r in panel.iter(SVG + "rect") if r.get("fill") == "none")
        return (float(rect.get("x")), float(rect.get("y")), float(rect.get("width")), float(rect.get("height")))

    def test_cycle_labels_never_collide_or_vanish(self):
        for n in (5, 10, 12, 50):
            root = self.figure("--cycles", str(n), "--sample", "0.005")
            groups = [g for g in root.iter(SVG + "g") if g.get("class") == "cycle-labels"]
            self.assertEqual(len(groups), 1, n)
            g = groups[0]
            size, every = float(g.get("font-size")), int(g.get("data-every"))
            labels = [t for t in g.iter(SVG + "text") if t.get("class") == "cycle"]
            numbers = [int(re.search(r"\d+", t.text).group(0)) for t in labels]
            self.assertEqual(numbers, list(range(1, n + 1, every)), n)  # the rule: every `every`-th from 1
            if n <= 12:
                self.assertEqual(every, 1, f"{n} cycles: every label drawn")
            else:
                self.assertLessEqual(every, 5, f"{n} cycles: thinned no more than needed")
            left, _, width, _ = self.frame(next(p for p in root.iter(SVG + "g") if p.get("class") == "panel"))
            spans = []
            for t in labels:  # centred text, about 0.64 em per character of DejaVu Sans
                x, w = float(t.get("x")), 0.64 * size * len(t.text)
                spans.append((x - w / 2, x + w / 2))
                self.assertTrue(left <= x <= left + width, (n, t.text, x))
            for (_, end), (start, _) in zip(spans, spans[1:]):
                self.assertLess(end, start, f"{n} cycles: labels overlap")

    def axis_range(self, panel):
        """The value at the frame's bottom and top, from the tick labels' positions."""
        _, top, _, height = self.frame(panel)
        ticks = [(float(t.text), float(t.get("y")) - 4) for t in panel.iter(SVG + "text")
                 if t.get("text-anchor") == "end" and re.fullmatch(r"-?\d+(\.\d+)?", t.text or "")]
        self.assertGreaterEqual(len(ticks), 3)
        (v1, y1), (v2, y2) = ticks[0], ticks[-1]
        per_px = (v2 - v1) / (y2 - y1)
        return v1 + (top + height - y1) * per_px, v1 + (top - y1) * per_px

    def test_value_axes_fit_the_data_with_a_small_margin(self):
        root = self.figure("--cycles", "3")
        # the data the figure draws: the samples' envelopes, whose extremes are those of every
        # accepted step (--sample 0), not of the grid's samples alone
        r = self.dosesim("run", "--cycles", "3", "--sample", "0", "--csv", "run.csv")
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(self.path("run.csv"), newline="") as f:
            rows = list(csv.reader(f))
        col = {name: [float(r[i]) for r in rows[1:]] for i, name in enumerate(rows[0])}
        data = {"x": [v * 1e3 for v in col["x (m)"]], "p_disp": [v * 1e-6 for v in col["p_disp (Pa)"]],
                "omega": col["omega (rad/s)"], "v": [v * 1e3 for v in col["v (m/s)"]]}
        for name, values in data.items():
            panel = next(g for g in root.iter(SVG + "g") if g.get("id") == "panel-" + name)
            lo, hi = self.axis_range(panel)
            dmin, dmax = min(values), max(values)
            span = dmax - dmin
            self.assertLessEqual(lo, dmin + 1e-9 * span, name)
            self.assertGreaterEqual(hi, dmax - 1e-9 * span, name)
            self.assertGreaterEqual(lo, dmin - 0.06 * span, f"{name}: {lo}..{hi} for data {dmin}..{dmax}")
            self.assertLessEqual(hi, dmax + 0.06 * span, f"{name}: {lo}..{hi} for data {dmin}..{dmax}")
        # 0 … 20 mm of plunger travel: an axis from 0 (not below) to about 21 mm
        lo, hi = self.axis_range(next(g for g in root.iter(SVG + "g") if g.get("id") == "panel-x"))
        self.assertAlmostEqual(lo, 0.0, delta=0.05)
        self.assertTrue(20.0 < hi < 21.5, hi)


class CamPanels(TempDirTestCase):
    def cam_figure(self, *args):
        r = self.dosesim("run", "--drive", "cam", "--cycles", "2", "--report", "cam.html", *args)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(self.path("cam.html"), encoding="utf-8") as f:
            root = ET.fromstring(f.read())
        figs = [s for s in root.iter("svg") if s.get("id") == "cam-figure"]
        self.assertEqual(len(figs), 1)
        return {g.get("id"): g for g in figs[0].iter("g") if g.get("class") == "panel"}

    def curve_values(self, panel):
        """The curve's points as (angle in degrees, value), through the axes' tick labels."""
        ticks = [(float(t.text), float(t.get("y")) - 4) for t in panel.iter("text")
                 if t.get("text-anchor") == "end" and re.fullmatch(r"-?\d+(\.\d+)?", t.text or "")]
        (v1, y1), (v2, y2) = ticks[0], ticks[-1]
        rect = next(r for r in panel.iter("rect") if r.get("fill") == "none")
        left, width = float(rect.get("x")), float(rect.get("width"))
        path = next(p for p in panel.iter("path") if p.get("d"))
        pts = [tuple(map(float, m)) for m in re.findall(r"[ML]([\d.]+) ([\d.-]+)", path.get("d"))]
        return [((x - left) / width * 360, v1 + (y - y1) * (v2 - v1) / (y2 - y1)) for x, y in pts]

    def test_lift_pressure_angle_and_follower_force_over_the_cam_angle(self):
        panels = self.cam_figure("--set", "cam.base_radius=0.012")
        self.assertEqual(list(panels), ["panel-cam-lift", "panel-cam-alpha", "panel-cam-force"])
        d = json.loads(self.dosesim("run", "--drive", "cam", "--cycles", "2", "--json", "--set",
                                    "cam.base_radius=0.012").stdout)
        last = d["cycles"][-1]
        lift = self.curve_values(panels["panel-cam-lift"])
        self.assertAlmostEqual(max(v for _, v in lift), 20.0, delta=0.3)  # the stroke, mm, at 180°
        self.assertAlmostEqual(max(lift, key=lambda p: p[1])[0], 180.0, delta=10)
        alpha = self.curve_values(panels["panel-cam-alpha"])
        alpha_max = math.degrees(last["pressure_angle_max"])
        self.assertGreater(alpha_max, 30)  # a small base circle: the 30° line is drawn
        self.assertAlmostEqual(max(abs(v) for _, v in alpha), alpha_max, delta=0.02 * alpha_max)
        self.assertEqual(len([l for l in panels["panel-cam-alpha"].iter("line") if l.get("class") == "limit"]), 2)
        # the follower force in the rise: mostly the dispenser pressure on the plunger, A2·p_disp
        # (docs/model.md, "Cam drive"), plus spring, friction and inertia of a few per cent
        force = self.curve_values(panels["panel-cam-force"])
        pressure_force = math.pi / 4 * 0.02 ** 2 * last["p_disp_max"]
        rise = [v for a, v in force if 45 <= a <= 135]
        self.assertTrue(rise)
        self.assertTrue(0.95 * pressure_force < max(rise) < 1.25 * pressure_force, (max(rise), pressure_force))

    def test_hydraulic_report_has_no_cam_panels(self):
        r = self.dosesim("run", "--cycles", "1", "--report", "h.html")
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(self.path("h.html"), encoding="utf-8") as f:
            self.assertNotIn("cam-figure", f.read())


if __name__ == "__main__":
    unittest.main()
