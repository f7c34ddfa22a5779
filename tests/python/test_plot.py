"""dosing.plot and examples/figure7.py (skipped when matplotlib is not installed)."""

import os
import subprocess
import sys
import unittest

import support
import dosing

try:
    import matplotlib  # noqa: F401
    HAVE_MATPLOTLIB = True
except ImportError:
    HAVE_MATPLOTLIB = False

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


@unittest.skipUnless(HAVE_MATPLOTLIB, "matplotlib is not installed")
class PlotTest(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.hydraulic = dosing.Model("hydraulic").simulate(cycles=1, sample=1e-3)
        cls.cam = dosing.Model("cam").simulate(cycles=2, sample=1e-3)

    def panels(self, fig):
        return [ax for ax in fig.axes if ax.get_title(loc="left")[:3] in ("(%s)" % c for c in "abcdefg")]

    def test_figure_has_the_figure_7_panels_on_one_time_axis(self):
        from matplotlib.figure import Figure
        fig = dosing.plot(self.hydraulic)
        self.assertIsInstance(fig, Figure)
        panels = self.panels(fig)
        titles = [ax.get_title(loc="left") for ax in panels]
        self.assertEqual(len(panels), 7, titles)
        for word in ("shaft speed", "displacement", "plunger speed", "power-cylinder pressure",
                     "dispenser pressure", "flows", "motor torque"):
            self.assertTrue(any(word in t for t in titles), word)
        for ax in panels[1:]:
            self.assertTrue(ax.get_shared_x_axes().joined(panels[0], ax))
        self.assertEqual(panels[0].get_xlim(), (0.0, self.hydraulic.t[-1]))
        # each panel draws the data it names, scaled to its unit
        x_panel = next(ax for ax in panels if "displacement" in ax.get_title(loc="left"))
        self.assertAlmostEqual(max(x_panel.lines[0].get_ydata()), 20.0, places=9)  # mm
        flows = next(ax for ax in panels if "flows" in ax.get_title(loc="left"))
        self.assertEqual(len(flows.lines), 2)  # Q1 and Q2
        self.assertTrue(any("cycle 1" in t.get_text() for ax in fig.axes for t in ax.texts))

    def test_several_results_and_a_png(self):
        fig = dosing.plot({"pump": self.hydraulic, "cam": self.cam})
        panels = self.panels(fig)
        p_pow = next(ax for ax in panels if "power-cylinder" in ax.get_title(loc="left"))
        self.assertEqual(len(p_pow.lines), 1)  # the cam drive has no power cylinder
        motor = next(ax for ax in panels if "motor torque" in ax.get_title(loc="left"))
        self.assertEqual(len(motor.lines), 2)
        self.assertEqual(panels[0].get_xlim()[1], max(self.hydraulic.t[-1], self.cam.t[-1]))
        path = os.path.join(support.tmpdir(), "plot.png")
        fig.savefig(path, dpi=60)
        with open(path, "rb") as f:
            data = f.read()
        self.assertEqual(data[:8], PNG_SIGNATURE)
        self.assertGreater(len(data), 20000)
        dosing.plot([self.hydraulic, self.cam], labels=["a", "b"])
        with self.assertRaises(ValueError):
            dosing.plot([self.hydraulic, self.cam], labels=["a"])
        with self.assertRaises(TypeError):
            dosing.plot([1, 2, 3])

    def test_example_writes_figure_7(self):
        path = os.path.join(support.tmpdir(), "figure7.png")
        script = os.path.join(support.ROOT, "examples", "figure7.py")
        result = subprocess.run([sys.executable, script, path, "--sample", "1e-3"],
                                capture_output=True, text=True, timeout=300)
        self.assertEqual(result.returncode, 0, result.stderr)
        self.assertIn("wrote", result.stdout)
        with open(path, "rb") as f:
            self.assertEqual(f.read(8), PNG_SIGNATURE)


if __name__ == "__main__":
    unittest.main()
