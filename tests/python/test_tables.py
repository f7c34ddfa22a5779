"""Tabulated laws from Python (Model.set_cam_table, set_motor_table; lists or numpy arrays), and
a hook's failure reported where the integrator asked it."""

import math
import re
import unittest

import support  # noqa: F401
import dosing

try:
    import numpy as np
except ImportError:  # the binding works without numpy; so do these tests, but for the arrays
    np = None


def poly5_table(n=73, stroke=0.02):
    def f(tau):
        return tau ** 3 * (10 - 15 * tau + 6 * tau * tau)

    phi = [2 * math.pi * k / (n - 1) for k in range(n)]
    lift = [stroke * (f(p / math.pi) if p <= math.pi else 1 - f((p - math.pi) / math.pi)) for p in phi]
    lift[-1] = lift[0]
    return phi, lift


def figures(c):
    return [c.duration, c.forward_duration, c.v_delivered, c.p_disp_max, c.e_motor, c.omega_min]


class Tables(unittest.TestCase):
    def assert_close(self, got, want, rtol):
        for a, b in zip(figures(got), figures(want)):
            self.assertAlmostEqual(a / b, 1.0, delta=rtol)

    def test_a_cam_table_from_lists_and_arrays_reproduces_poly5(self):
        want = dosing.Model("cam", cam__law="poly5").run(2)
        phi, lift = poly5_table()
        m = dosing.Model("cam", cam_table=(phi, lift))
        self.assertEqual(m["cam.law"], "table")
        for got, ref in zip(m.run(2), want):
            self.assert_close(got, ref, 1e-4)
        self.assertEqual(m.cam_table, (phi, lift))
        if np is not None:
            a = dosing.Model("cam", cam__law="harmonic")
            a.set_cam_table(np.array(phi), np.array(lift))
            self.assert_close(a.run_cycle(), want[0], 1e-4)
            a.set_cam_table(None)  # back to the law set before
            self.assertEqual(a["cam.law"], "harmonic")
            self.assertIsNone(a.cam_table)

    def test_a_refused_table_names_its_row_and_changes_nothing(self):
        phi, lift = poly5_table()
        m = dosing.Model("cam", cam__law="poly5")
        bad = list(lift)
        bad[20] = 0.0  # a dip within the rise
        with self.assertRaises(dosing.DoseError) as cm:
            m.set_cam_table(phi, bad)
        self.assertIn("cam table row 21 (phi = ", str(cm.exception))
        self.assertEqual(m["cam.law"], "poly5")
        with self.assertRaises(ValueError):
            m.set_cam_table(phi, lift[:-1])  # columns of different lengths
        with self.assertRaises(ValueError):
            dosing.Model("hydraulic").set_cam_table(phi, lift)

    def test_a_motor_table_equals_the_same_torque_as_a_hook(self):
        for drive in dosing.DRIVES:
            a = dosing.Model(drive, motor_table=([0, 100, 200], [4.0, 4.0, 4.0]))
            b = dosing.Model(drive)
            b.set_motor(lambda w: 4.0)
            self.assertEqual(figures(a.run_cycle()), figures(b.run_cycle()))
            a.set_motor(None)  # the Kloss law again
            self.assertIsNone(a.motor_table)

    def test_a_kloss_table_reproduces_kloss(self):
        w = [157.08 * 1.05 * k / 300 for k in range(301)]
        m = dosing.Model("hydraulic")
        kloss = [dosing.kloss(x, 157.08, 5.7, 0.36) for x in w]
        m.set_motor_table(np.array(w) if np is not None else w, kloss)
        self.assert_close(m.run_cycle(), dosing.Model("hydraulic").run_cycle(), 1e-4)


class HookErrors(unittest.TestCase):
    def test_a_hook_error_says_where_the_integrator_asked(self):
        # Kloss to 200 rad/s, an exception beyond: only the stiff method's trial stages go there
        # (the shaft never turns faster than 157 rad/s on the default hydraulic design)
        m = dosing.Model("hydraulic")
        seen = []

        def motor(w):
            seen.append(w)
            if w > 200:
                raise ValueError("boom")
            return dosing.kloss(w, 157.08, 5.7, 0.36)

        m.set_motor(motor)
        with self.assertRaises(ValueError) as cm:
            m.run(3)
        self.assertEqual(str(cm.exception), "boom")
        notes = " ".join(getattr(cm.exception, "__notes__", []))
        if hasattr(cm.exception, "add_note"):
            match = re.search(r"motor hook raised ValueError\('boom'\) at motor speed ([0-9.e+-]+) rad/s, "
                              r"t = ([0-9.e+-]+) s: a trial stage of the integrator", notes)
            self.assertIsNotNone(match, notes)
            self.assertAlmostEqual(float(match.group(1)), seen[-1], delta=1e-3 * seen[-1])
            self.assertGreater(float(match.group(2)), 0.0)
            self.assertIn("during dose_run_cycle", notes)
        self.assertGreater(seen[-1], 200)

    def test_a_non_finite_torque_is_reported_with_time_and_place(self):
        m = dosing.Model("cam")
        m.set_motor(lambda w: math.nan if w > 157.5 else dosing.kloss(w, 157.08, 5.7, 0.36))
        with self.assertRaises(dosing.CallbackError) as cm:
            m.run(3)
        self.assertRegex(str(cm.exception), r"motor hook returned a non-finite torque at motor speed [0-9.]+ rad/s, "
                                            r"t = [0-9.e+-]+ s: (a trial stage of the integrator|the integrator's)")


if __name__ == "__main__":
    unittest.main()
