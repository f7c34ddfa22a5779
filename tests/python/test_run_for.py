"""Model.run_for: the built-in controller advanced by dt (dose_run_for), against run_cycle, and a
saved run resumed exactly."""

import dataclasses
import unittest

import support  # noqa: F401  (puts the package on the path)
import dosing
from dosing import errors


class RunForTest(unittest.TestCase):
    def test_one_step_of_t_max_is_run_cycle(self):
        for drive, t_max in (("hydraulic", 2.0), ("cam", 1.0)):
            a = dosing.Model(drive, params={"cycle.t_max": t_max})
            b = dosing.Model(drive, params={"cycle.t_max": t_max})
            expected = a.run_cycle()
            current, ended = b.run_for(t_max)
            self.assertEqual(len(ended), 1)
            self.assertEqual(dataclasses.asdict(ended[0]), dataclasses.asdict(expected))
            self.assertAlmostEqual(current.t_start, expected.duration, places=12)

    def test_small_steps_end_the_cycle_where_run_cycle_does(self):
        a, b = dosing.Model("cam"), dosing.Model("cam")
        expected = a.run_cycle()
        ended = []
        while not ended:
            current, ended = b.run_for(0.01)
            self.assertGreaterEqual(current.duration, 0.0)
        self.assertAlmostEqual(ended[0].duration, expected.duration, delta=1e-5 * expected.duration)
        self.assertAlmostEqual(ended[0].v_delivered, expected.v_delivered, delta=1e-5 * expected.v_delivered)

    def test_saved_run_resumes_exactly(self):
        m = dosing.Model("hydraulic")
        m.run_for(0.7)
        state, run = m.state, m.cycle_run
        first = m.run_for(1.0)
        after = m.state
        m.state, m.cycle_run = state, run
        self.assertEqual(m.run_for(1.0), first)
        self.assertEqual(m.state, after)

    def test_refusals(self):
        m = dosing.Model("cam")
        with self.assertRaises(errors.DoseError) as cm:
            m.run_for(0.0)
        self.assertIn("dt = 0", str(cm.exception))
        with self.assertRaises(ValueError):
            m.cycle_run = b"short"
        m.cycle_run = None  # begins a new cycle at the next run_for
        self.assertIsNone(m.cycle_run)
        current, _ = m.run_for(0.01)
        self.assertEqual(current.t_start, 0.0)


if __name__ == "__main__":
    unittest.main()
