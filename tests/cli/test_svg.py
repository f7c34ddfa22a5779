"""dosesim --svg: well-formed SVG 1.1 with the paper's Figure 7 panels, axes, units and a legend."""
import os
import re
import unittest
import xml.etree.ElementTree as ET

from cli_support import TempDirTestCase

SVG = "{http://www.w3.org/2000/svg}"
HYDRAULIC_PANELS = ["omega", "x", "v", "p_pow", "p_disp", "flows", "motor_torque"]
UNITS = {"omega": "rad/s", "x": "mm", "v": "mm/s", "p_pow": "MPa", "p_disp": "MPa", "flows": "mL/s",
         "motor_torque": "N·m"}
NUMBER = re.compile(r"^-?\d+(\.\d+)?$")


def texts(element):
    return ["".join(t.itertext()) for t in element.iter(SVG + "text")]


def panels(root):
    return [g for g in root.iter(SVG + "g") if g.get("class") == "panel"]


def path_points(path):
    return len(re.findall(r"[ML]", path.get("d")))


class SvgFigure(TempDirTestCase):
    def figure(self, *args):
        r = self.dosesim("run", "--svg", "fig.svg", *args)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(self.path("fig.svg"), encoding="utf-8") as f:
            first_line = f.readline()
        self.assertTrue(first_line.startswith("<?xml version=\"1.0\" encoding=\"UTF-8\""), first_line)
        return ET.parse(self.path("fig.svg")).getroot()  # raises if not well-formed

    def check_panels(self, root, expected):
        found = panels(root)
        self.assertEqual([g.get("id") for g in found], ["panel-" + p for p in expected])
        for g, name in zip(found, expected):
            words = " ".join(texts(g))
            self.assertIn(UNITS[name], words, f"panel {name} names its unit")
            curves = [p for p in g.iter(SVG + "path") if p.get("d")]
            self.assertGreaterEqual(len(curves), 2 if name == "flows" else 1, f"panel {name} has its curve(s)")
            self.assertTrue(all(path_points(p) > 10 for p in curves), f"panel {name}: curves with points")
            ticks = [t for t in texts(g) if NUMBER.match(t)]
            self.assertGreaterEqual(len(ticks), 3, f"panel {name} has value ticks")

    def test_hydraulic_figure(self):
        root = self.figure("--cycles", "2")
        self.assertEqual(root.tag, SVG + "svg")
        self.assertEqual(root.get("version"), "1.1")
        self.assertTrue(root.get("viewBox"))
        self.check_panels(root, HYDRAULIC_PANELS)
        all_text = texts(root)
        self.assertIn("time t, s", all_text)
        legend = [g for g in root.iter(SVG + "g") if g.get("class") == "legend"]
        self.assertEqual(len(legend), 1)
        self.assertTrue(any("Q₁" in t for t in texts(legend[0])) and any("Q₂" in t for t in texts(legend[0])))
        self.assertIn("cycle 2", all_text)  # the marker of the second cycle
        # time ticks under the last panel are nice numbers
        last = panels(root)[-1]
        self.assertIn("0.0", texts(last))
        self.assertIn("1.0", texts(last))

    def test_cam_figure_has_no_power_cylinder_panel(self):
        root = self.figure("--drive", "cam", "--cycles", "1")
        self.check_panels(root, [p for p in HYDRAULIC_PANELS if p != "p_pow"])

    def test_long_runs_stay_small(self):
        # thinning to the pixel columns: about 4 points per column whatever the number of samples
        root = self.figure("--cycles", "8", "--sample", "1e-4")
        width = float(root.get("width"))
        for path in root.iter(SVG + "path"):
            self.assertLessEqual(path_points(path), 4 * width)
        self.assertLess(os.path.getsize(self.path("fig.svg")), 1_500_000)

    def test_compare_figure(self):
        r = self.dosesim("compare", "--cycles", "1", "--svg", "cmp.svg")
        self.assertEqual(r.returncode, 0, r.stderr)
        root = ET.parse(self.path("cmp.svg")).getroot()
        self.check_panels(root, HYDRAULIC_PANELS)
        legend = [g for g in root.iter(SVG + "g") if g.get("class") == "legend"][0]
        self.assertIn("hydraulic", texts(legend))
        self.assertIn("cam", texts(legend))
        # both designs are drawn in the shared panels, the power cylinder only for the hydraulic one
        by_id = {g.get("id"): g for g in panels(root)}
        strokes = lambda g: {p.get("stroke") for p in g.iter(SVG + "path")}
        self.assertEqual(len(strokes(by_id["panel-x"])), 2)
        self.assertEqual(len(strokes(by_id["panel-p_pow"])), 1)
        # each design's last cycle starts at the left edge: its start sample is kept
        starts = {p.get("d").split()[0] for p in by_id["panel-x"].iter(SVG + "path")}
        self.assertEqual(len(starts), 1, starts)

    def test_compare_of_several_cycles_starts_each_trace_at_zero(self):
        r = self.dosesim("compare", "--cycles", "2", "--svg", "cmp.svg")
        self.assertEqual(r.returncode, 0, r.stderr)
        root = ET.parse(self.path("cmp.svg")).getroot()
        panel = next(g for g in panels(root) if g.get("id") == "panel-x")
        frame = next(e for e in panel.iter(SVG + "rect") if e.get("fill") == "none")
        for path in panel.iter(SVG + "path"):
            self.assertEqual(float(path.get("d").split()[0][1:]), float(frame.get("x")))
        self.assertIn("Motor speed i·ω", " ".join(texts(root)))


if __name__ == "__main__":
    unittest.main()
