"""Configuration files that cannot be read whole, bytes a terminal would act on, and a long run's
figure in bounded memory, with every extreme kept."""
import csv
import math
import os
import re
import resource
import subprocess
import unittest

from cli_support import DOSESIM, TempDirTestCase

MiB = 1 << 20


def limit_address_space(nbytes):
    def apply():
        resource.setrlimit(resource.RLIMIT_AS, (nbytes, nbytes))
    return apply


class ConfigReading(TempDirTestCase):
    def run_limited(self, limit, *args, timeout=300):
        return subprocess.run([DOSESIM, *args], cwd=self.dir, capture_output=True, text=True, timeout=timeout,
                              preexec_fn=limit_address_space(limit))

    def test_a_read_that_fails_is_not_the_end_of_the_file(self):
        # A 256 MiB line (a sparse file: no disk used) that getline cannot hold in 64 MiB of
        # address space: the read fails with ENOMEM, which must not run the defaults.
        path = self.write("pump.ini", "drive = cam\n")
        with open(path, "r+b") as f:
            f.truncate(256 * MiB)
        r = self.run_limited(64 * MiB, "run", "--config", "pump.ini", "--cycles", "1")
        self.assertEqual(r.returncode, 2, r.stdout[:200])
        self.assertEqual(r.stderr, "dosesim: cannot read 'pump.ini': Cannot allocate memory\n")
        self.assertEqual(r.stdout, "")

    def test_a_directory_named_as_config(self):
        os.mkdir(self.path("conf"))
        r = self.dosesim("run", "--config", "conf")
        self.assertEqual((r.returncode, r.stderr), (2, "dosesim: cannot read 'conf': Is a directory\n"))

    def test_a_nul_byte_in_a_line_is_an_error_at_its_line(self):
        self.write("pump.ini", "[dispenser]\nbore = 0.02\0 rod = 0.5\n")
        r = self.dosesim("run", "--config", "pump.ini", "--cycles", "1")
        self.assertEqual(r.returncode, 2)
        self.assertEqual(r.stderr, "pump.ini:2: a NUL byte in the line (not a text file?)\n")
        self.assertEqual(r.stdout, "")

    def test_control_bytes_from_a_config_are_escaped_in_messages(self):
        self.write("pump.ini", "[dispenser]\nbore = \x1b[2J\x1b]0;owned\x07\n")
        r = self.dosesim("run", "--config", "pump.ini")
        self.assertEqual(r.returncode, 2)
        self.assertEqual(r.stderr, "pump.ini:2: dispenser.bore = '\\x1b[2J\\x1b]0;owned\\x07': not a number\n")
        self.write("cam.ini", "drive = cam\n[cam]\nlaw = poly\r7\n")
        r = self.dosesim("run", "--config", "cam.ini")
        self.assertEqual(r.returncode, 2)
        self.assertTrue(r.stderr.startswith("cam.ini:3: cam.law = 'poly\\x0d7': unknown label"), r.stderr)
        self.assertNotRegex(r.stderr[:-1], "[\x00-\x1f\x7f]")


class FigureMemory(TempDirTestCase):
    """600 hydraulic cycles are about 1.8 million samples: 190 MB kept whole, and twice that
    while the buffer doubles. Thinned as the run goes, the figure fits in 100 MB of address
    space with room to spare, and still shows every cycle."""

    def test_a_long_run_figure_and_report_fit_in_bounded_memory(self):
        r = subprocess.run([DOSESIM, "run", "--cycles", "600", "--svg", "run.svg", "--report", "run.html", "--json"],
                           cwd=self.dir, capture_output=True, text=True, timeout=600,
                           preexec_fn=limit_address_space(100 * MiB))
        self.assertEqual(r.returncode, 0, r.stderr)
        for name in ("run.svg", "run.html"):
            with open(self.path(name)) as f:
                text = f.read()
            self.assertIn("</svg>", text)
            self.assertLess(len(text), 4 * MiB)
        with open(self.path("run.svg")) as f:
            svg = f.read()
        self.assertIn("600 cycles", svg)
        self.assertIn("start of a cycle", svg)

    def test_the_thinned_figure_keeps_every_extreme(self):
        # 300 cycles at DT = 2 ms: about 230 000 samples, thinned as the run goes. Each curve's
        # highest and lowest point in the figure is where the CSV's extremes fall on the panel's
        # value axis (read off the axis' own tick labels), to the 0.1 px the path is written in.
        r = self.dosesim("run", "--cycles", "300", "--sample", "0.002", "--svg", "run.svg", "--csv", "run.csv")
        self.assertEqual(r.returncode, 0, r.stderr)
        columns = {"omega": ("omega (rad/s)", 1.0), "x": ("x (m)", 1e3), "v": ("v (m/s)", 1e3),
                   "p_pow": ("p_pow (Pa)", 1e-6), "p_disp": ("p_disp (Pa)", 1e-6),
                   "flows": ("Q1 (m^3/s)", 1e6), "flows2": ("Q2 (m^3/s)", 1e6),
                   "motor_torque": ("motor_torque (N*m)", 1.0)}
        with open(self.path("run.csv")) as f:
            rows = sum(1 for _ in f) - 1
        self.assertGreater(rows, 65536)  # more than the series holds (SERIES_FIGURE_LIMIT): thinned
        # the extremes the figure must show: those of every accepted step (--sample 0), which the
        # samples' envelopes hold, not only those of the grid's samples
        r = self.dosesim("run", "--cycles", "300", "--sample", "0", "--csv", "steps.csv")
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(self.path("steps.csv")) as f:
            reader = csv.reader(f)
            header = next(reader)
            index = {name: header.index(col) for name, (col, _) in columns.items()}
            lo = {name: math.inf for name in columns}
            hi = {name: -math.inf for name in columns}
            for row in reader:
                for name, k in index.items():
                    v = float(row[k])
                    lo[name], hi[name] = min(lo[name], v), max(hi[name], v)
        with open(self.path("run.svg")) as f:
            svg = f.read()
        # a panel runs to the next one (it holds groups of its own, such as the cycle labels)
        for panel_id, body in re.findall(r'<g class="panel" id="panel-([a-z_]+)">(.*?)(?=<g class="panel"|</svg>)',
                                         svg, re.S):
            ticks = [(float(y) - 4.0, float(v)) for y, v in
                     re.findall(r'<text x="63.0" y="([-\d.]+)" text-anchor="end"[^>]*>([-\d.]+)</text>', body)]
            (y0, v0), (y1, v1) = ticks[0], ticks[-1]
            paths = re.findall(r'<path fill="none"[^>]* d="([^"]+)"', body)
            names = [panel_id] if panel_id != "flows" else ["flows", "flows2"]
            self.assertEqual(len(paths), len(names), panel_id)
            for name, d in zip(names, paths):
                ys = [float(y) for y in re.findall(r'[ML]([-\d.]+) ([-\d.]+)', d) for y in y[1:]]
                self.assertLess(len(ys), 4 * 870, name)  # at most four points per pixel column
                scale = columns[name][1]
                def y_of(v):
                    return y0 + (v * scale - v0) / (v1 - v0) * (y1 - y0)
                self.assertAlmostEqual(min(ys), y_of(hi[name]), delta=0.11, msg=name)
                self.assertAlmostEqual(max(ys), y_of(lo[name]), delta=0.11, msg=name)


if __name__ == "__main__":
    unittest.main()
