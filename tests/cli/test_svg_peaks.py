"""dosesim --svg keeps every peak: the figure's per-cycle peaks, read back from the SVG's pixels,
are those of the record of every accepted step (--sample 0) at any --sample, none lost (the grid
of samples alone misses the supply flow's peak) and none invented."""
import csv
import json
import re
import unittest
import xml.etree.ElementTree as ET

from cli_support import TempDirTestCase

SVG = "{http://www.w3.org/2000/svg}"
NUMBER = re.compile(r"^-?\d+(\.\d+)?$")


def panel(root, name):
    return next(g for g in root.iter(SVG + "g") if g.get("id") == "panel-" + name)


def value_of_pixel(g):
    """The panel's value axis from its tick labels: px -> value (a straight line through them)."""
    ticks = [(float(t.get("y")) - 4.0, float(t.text)) for t in g.iter(SVG + "text")
             if t.text and NUMBER.match(t.text) and t.get("text-anchor") == "end"]
    (y0, v0), (y1, v1) = ticks[0], ticks[-1]
    return lambda y: v0 + (y - y0) * (v1 - v0) / (y1 - y0)


def curve(g, dashed):
    """The points (x, y px) of the panel's solid (Q1) or dashed (Q2) curve."""
    path = next(p for p in g.iter(SVG + "path")
                if p.get("d") and (p.get("stroke-dasharray") == "5 3") == dashed)
    return [tuple(map(float, xy)) for xy in re.findall(r"[ML](-?[\d.]+) (-?[\d.]+)", path.get("d"))]


def cycle_edges(g):
    """The x px of the cycle markers (dashed lines over the panel), the first cycle's start before."""
    return sorted(float(line.get("x1")) for line in g.iter(SVG + "line") if line.get("stroke-dasharray") == "4 3")


def per_cycle_peaks(points, edges, to_value):
    bounds = [float("-inf")] + edges + [float("inf")]
    return [to_value(min(y for x, y in points if a < x < b)) for a, b in zip(bounds, bounds[1:])]


class FigurePeaks(TempDirTestCase):
    def figure_peaks(self, *args):
        r = self.dosesim("run", "--svg", "fig.svg", *args)
        self.assertEqual(r.returncode, 0, r.stderr)
        g = panel(ET.parse(self.path("fig.svg")).getroot(), "flows")
        to_value, edges = value_of_pixel(g), cycle_edges(g)
        return [per_cycle_peaks(curve(g, dashed), edges, to_value) for dashed in (False, True)]

    def true_peaks(self, *args):
        """Per cycle, the largest Q1 and Q2 of every accepted step and event, in mL/s."""
        r = self.dosesim("run", "--json", "--sample", "0", "--csv", "all.csv", *args)
        self.assertEqual(r.returncode, 0, r.stderr)
        cycles = json.loads(r.stdout)["cycles"]
        with open(self.path("all.csv"), newline="") as f:
            rows = list(csv.reader(f))
        head = rows[0]
        data = [dict(zip(head, map(float, row[:-1]))) for row in rows[1:]]
        peaks = []
        for column in ("Q1 (m^3/s)", "Q2 (m^3/s)"):
            peaks.append([1e6 * max(p[column] for p in data if c["t_start"] <= p["t (s)"] <= c["t_start"] + c["duration"])
                          for c in cycles])
        return peaks, data, cycles

    def check(self, drive, ncycles):
        args = ("--drive", drive, "--cycles", str(ncycles))
        truth, data, cycles = self.true_peaks(*args)
        self.assertEqual(len(truth[1]), ncycles)
        for sample in ("0", "5e-4", "2e-3", "1e-2"):
            drawn = self.figure_peaks(*args, "--sample", sample)
            for q, name in enumerate(("Q1", "Q2")):
                self.assertEqual(len(drawn[q]), ncycles, (drive, sample, name))
                span = max(truth[q])
                for k, (fig, true) in enumerate(zip(drawn[q], truth[q])):
                    # to the figure's resolution: its coordinates are rounded to 0.1 px of 118
                    self.assertAlmostEqual(fig, true, delta=0.004 * span,
                                           msg="%s --sample %s cycle %d %s: drawn %.3f, true %.3f mL/s"
                                           % (drive, sample, k + 1, name, fig, true))

    def test_hydraulic_figure_keeps_the_supply_flows_peak(self):
        self.check("hydraulic", 5)
        # the grid's own samples miss that peak (what the figure showed before its envelope)
        r = self.dosesim("run", "--cycles", "1", "--csv", "grid.csv")
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(self.path("grid.csv"), newline="") as f:
            rows = list(csv.reader(f))
        q2 = max(float(row[8]) for row in rows[1:])
        self.assertLess(q2, 0.9 * max(p["Q2 (m^3/s)"] for p in self.true_peaks("--cycles", "1")[1]))

    def test_cam_figure_keeps_every_peak(self):
        self.check("cam", 3)


if __name__ == "__main__":
    unittest.main()
