"""Python hooks through CFUNCTYPE: motor and cam laws, observers, exceptions, lifetimes."""

import gc
import math
import unittest
import weakref

import support  # noqa: F401
import dosing
from dosing import errors


def kloss_of(m):
    w0, mk, sk = m["motor.sync_speed"], m["motor.breakdown_torque"], m["motor.critical_slip"]
    return lambda omega_motor: dosing.kloss(omega_motor, w0, mk, sk)


def poly7_cam(stroke, rise=math.pi):
    """The built-in poly7 law with rise = return = pi and no dwells, in Python."""

    def lift(tau):
        return (tau ** 4 * (35 - 84 * tau + 70 * tau ** 2 - 20 * tau ** 3),
                tau ** 3 * (140 - 420 * tau + 420 * tau ** 2 - 140 * tau ** 3),
                tau ** 2 * (420 - 1680 * tau + 2100 * tau ** 2 - 840 * tau ** 3))

    def cam(phi):
        if phi < rise:
            f, f1, f2 = lift(phi / rise)
            return stroke * f, stroke * f1 / rise, stroke * f2 / rise ** 2
        f, f1, f2 = lift((phi - rise) / (2 * math.pi - rise))
        beta = 2 * math.pi - rise
        return stroke * (1 - f), -stroke * f1 / beta, -stroke * f2 / beta ** 2

    return cam


class Boom(Exception):
    pass


class MotorHookTest(unittest.TestCase):
    def test_kloss_in_python_reproduces_the_built_in_motor(self):
        # bit for bit with DOPRI5; the stiff method differentiates a hook numerically where it
        # differentiates the built-in Kloss law exactly, so there the figures agree to rtol
        for drive in dosing.DRIVES:
            built_in = dosing.Model(drive, solver__method="dopri5").run_cycle()
            m = dosing.Model(drive, solver__method="dopri5")
            m.set_motor(kloss_of(m))  # the only reference to the lambda is the model's
            gc.collect()
            self.assertEqual(m.run_cycle(), built_in, drive)
            stiff_built_in = dosing.Model(drive).run_cycle()
            stiff = dosing.Model(drive)
            stiff.set_motor(kloss_of(stiff))
            hooked = stiff.run_cycle()
            # two solutions within the tolerance (rtol 1e-6) of one another: integrals to a few
            # rtol, an extreme, sampled on the steps, to ten
            for name, rel in (("duration", 3e-6), ("v_delivered", 3e-6), ("v_intake", 3e-6),
                              ("e_motor", 3e-6), ("motor_torque_max", 1e-5)):
                self.assertAlmostEqual(getattr(hooked, name) / getattr(stiff_built_in, name), 1.0,
                                       delta=rel, msg=(drive, name))

    def test_another_characteristic_changes_the_cycle(self):
        m = dosing.Model("hydraulic")
        kloss = kloss_of(m)
        m.set_motor(lambda w: 0.5 * kloss(w))
        weak = m.run_cycle()
        strong = dosing.Model("hydraulic").run_cycle()
        self.assertGreater(weak.forward_duration, strong.forward_duration)
        m.set_motor(None)  # back to the built-in law
        m.reset()
        self.assertEqual(m.run_cycle(), strong)

    def test_an_exception_in_the_hook_surfaces(self):
        for drive in dosing.DRIVES:
            m = dosing.Model(drive)
            kloss = kloss_of(m)
            calls = [0]

            def motor(w):
                calls[0] += 1
                if calls[0] == 500:
                    raise Boom("motor burnt out at %g rad/s" % w)
                return kloss(w)

            m.set_motor(motor)
            with self.assertRaises(Boom) as cm:
                m.run_cycle()
            self.assertIn("motor burnt out", str(cm.exception))
            self.assertEqual(calls[0], 500)  # not called again once it failed
            if hasattr(cm.exception, "__notes__"):
                self.assertIn("libdose", cm.exception.__notes__[-1])
            # the model is usable: the error was not left pending
            m.set_motor(None)
            m.reset()
            self.assertEqual(m.run_cycle(), dosing.Model(drive).run_cycle())

    def test_a_wrong_return_type_surfaces_as_its_exception(self):
        m = dosing.Model("hydraulic")
        m.set_motor(lambda w: "strong")
        with self.assertRaises(ValueError):
            m.step(1e-3, 1.0)
        m.set_motor(lambda w: None)
        with self.assertRaises(TypeError):
            m.step(1e-3, 1.0)

    def test_a_non_finite_torque_is_a_callback_error(self):
        m = dosing.Model("hydraulic")
        m.set_motor(lambda w: math.nan)
        with self.assertRaises(dosing.CallbackError) as cm:
            m.run_cycle()
        self.assertEqual(cm.exception.code, errors.ECALLBACK)
        self.assertIn("motor hook", str(cm.exception))
        self.assertIn("non-finite", str(cm.exception))

    def test_not_callable(self):
        with self.assertRaises(TypeError):
            dosing.Model("hydraulic").set_motor(3.0)

    def test_the_model_is_collected_with_its_hooks(self):
        m = dosing.Model("hydraulic")
        m.set_motor(kloss_of(m))
        m.set_observer(lambda s: None)
        ref = weakref.ref(m)
        del m
        gc.collect()
        self.assertIsNone(ref())


class CamHookTest(unittest.TestCase):
    def test_python_poly7_matches_the_built_in_law(self):
        built_in = dosing.Model("cam").run_cycle()
        m = dosing.Model("cam")
        m.set_cam(poly7_cam(m["plunger.stroke"]))
        self.assertEqual(m["cam.law"], "user")
        c = m.run_cycle()
        for field in ("duration", "forward_duration", "v_delivered", "v_intake", "omega_min",
                      "p_disp_max", "motor_torque_max", "e_motor"):
            a, b = getattr(c, field), getattr(built_in, field)
            self.assertLess(abs(a - b), 1e-4 * abs(b), "%s: %r != %r" % (field, a, b))
        m.set_cam(None)
        self.assertEqual(m["cam.law"], "poly7")

    def test_set_cam_restores_the_previous_law(self):
        m = dosing.Model("cam", cam__law="harmonic")
        m.set_cam(poly7_cam(m["plunger.stroke"]))
        m.set_cam(None)
        self.assertEqual(m["cam.law"], "harmonic")

    def test_an_exception_in_the_cam_hook_surfaces(self):
        m = dosing.Model("cam")
        law = poly7_cam(m["plunger.stroke"])

        def cam(phi):
            if phi > 2.0:
                raise ZeroDivisionError("cam broke at phi = %g" % phi)
            return law(phi)

        m.set_cam(cam)
        with self.assertRaises(ZeroDivisionError) as cm:
            m.run_cycle()
        self.assertIn("cam broke", str(cm.exception))
        self.assertGreater(m.state.phi, 1.9)
        m.set_cam(lambda phi: (0.0, 0.0))  # two values instead of three
        with self.assertRaises(ValueError):
            m.run_cycle()

    def test_a_cam_hook_that_fails_when_set_is_reported_truly_and_changes_nothing(self):
        # Setting cam.law = user on a model at its start places the plunger on the new law: a
        # broken hook fails there, inside a dose_set_string that itself succeeds.
        m = dosing.Model("cam", cam__law="harmonic")
        before = m.state
        with self.assertRaises(ValueError) as cm:
            m.set_cam(lambda phi: (0.0, 0.0))  # two values instead of three
        notes = " ".join(getattr(cm.exception, "__notes__", []))
        self.assertNotIn("success", notes)
        self.assertIn("dose_set_string(cam.law)", notes)
        self.assertEqual(m["cam.law"], "harmonic")
        self.assertEqual(m.state, before)
        self.assertGreater(m.run_cycle().v_delivered, 0.0)  # the harmonic law, no hook

    def test_cam_hook_needs_the_cam_drive(self):
        with self.assertRaises(ValueError):
            dosing.Model("hydraulic").set_cam(lambda phi: (0.0, 0.0, 0.0))

    def test_user_law_without_a_hook_is_inconsistent(self):
        m = dosing.Model("cam", cam__law="user")
        with self.assertRaises(dosing.InconsistentParametersError) as cm:
            m.run_cycle()
        self.assertIn("cam.law", str(cm.exception))


class ObserverTest(unittest.TestCase):
    def test_observer_sees_samples(self):
        m = dosing.Model("hydraulic")
        seen = []
        m.set_observer(seen.append, interval=1e-2)
        m.step(0.1, 1.0)
        self.assertIsInstance(seen[0], dosing.Sample)
        self.assertEqual(seen[0].t, 0.0)
        times = [s.t for s in seen]
        self.assertEqual(times, sorted(times))
        on_grid = [t for t in times if abs(t / 1e-2 - round(t / 1e-2)) < 1e-9]
        self.assertEqual(len(on_grid), 11)  # 0, 0.01, ..., 0.1
        for k, t in enumerate(on_grid):
            self.assertAlmostEqual(t, k * 1e-2, delta=1e-12)
        # the others are events: here the plunger breaking away from the bottom stop (the event
        # and the state after it), the supply valve closing as the stroke starts (at most: the
        # plunger starts where p_disp sits within round-off of p_supply) and the delivery valve
        # opening
        self.assertEqual(seen[0].mode, dosing.Mode.AT_BOTTOM)
        self.assertEqual(seen[-1].mode, dosing.Mode.SLIDE_FWD)
        self.assertLessEqual(len(times) - len(on_grid), 4)
        # simulate suspends it and puts it back
        n = len(seen)
        m.simulate(duration=0.01, sample=1e-3)
        self.assertEqual(len(seen), n)
        m.step(0.02, 1.0)
        self.assertGreater(len(seen), n)
        m.set_observer(None)
        n = len(seen)
        m.step(0.02, 1.0)
        self.assertEqual(len(seen), n)

    def test_observer_can_stop_the_run(self):
        m = dosing.Model("cam")
        m.set_observer(lambda s: s.x > 0.01, interval=1e-3)
        with self.assertRaises(dosing.CallbackError) as cm:
            m.run_cycle()
        self.assertIn("observer", str(cm.exception))
        self.assertGreater(m.state.x, 0.009)

    def test_an_exception_in_the_observer_surfaces(self):
        m = dosing.Model("hydraulic")

        def observer(s):
            if s.t > 0.05:
                raise KeyError("enough")

        m.set_observer(observer, interval=1e-3)
        with self.assertRaises(KeyError):
            m.step(0.1, 1.0)
        self.assertAlmostEqual(m.state.t, 0.05, delta=2e-3)


if __name__ == "__main__":
    unittest.main()
