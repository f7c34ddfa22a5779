"""The busy guard and Ctrl-C in the binding (#14 items 2 and 4).

Inside a hook or observer, a call that changes or runs the same model raises MisuseError and
changes nothing, and close() is deferred to the end of the running call (it freed the model under
the integrator: SIGSEGV). Ctrl-C during a long native call stops it at the next step boundary
and raises KeyboardInterrupt with the model usable, also while a Python hook runs. The Ctrl-C
tests run a child interpreter that sends SIGINT to itself after 0.5 s of a call that would
otherwise last for hours, with a generous bound (60 s) on the whole child.
"""

import os
import subprocess
import sys
import textwrap
import unittest

import support  # noqa: F401
import dosing
from dosing import errors


def kloss_of(m):
    w0, mk, sk = m["motor.sync_speed"], m["motor.breakdown_torque"], m["motor.critical_slip"]
    return lambda omega_motor: dosing.kloss(omega_motor, w0, mk, sk)


class CloseInsideTest(unittest.TestCase):
    def run_child(self, code):
        """In a child interpreter: a crash there must not take the test run with it."""
        env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path))
        return subprocess.run([sys.executable, "-c", textwrap.dedent(code)], capture_output=True, text=True,
                              timeout=120, env=env)

    def test_close_from_a_motor_hook_during_run_cycle_is_deferred(self):
        child = self.run_child("""
            import dosing
            m = dosing.Model("hydraulic")
            w0, mk, sk = m["motor.sync_speed"], m["motor.breakdown_torque"], m["motor.critical_slip"]
            def motor(omega):
                m.close()
                return dosing.kloss(omega, w0, mk, sk)
            m.set_motor(motor)
            c = m.run_cycle()
            print("duration", c.duration > 0, "closed", m._h is None)
        """)
        self.assertEqual(child.returncode, 0, child.stderr)
        self.assertIn("duration True closed True", child.stdout)

    def test_close_from_an_observer_is_deferred(self):
        for drive in ("cam", "hydraulic"):
            m = dosing.Model(drive)
            m.set_observer(lambda s: m.close())
            c = m.run_cycle()
            self.assertGreater(c.v_delivered, 0.0)
            with self.assertRaises(ValueError):  # closed once the cycle returned
                m.step(1e-3)


class MisuseTest(unittest.TestCase):
    CALLS = {
        "reset": lambda m: m.reset(),
        "set a parameter": lambda m: m.__setitem__("plunger.stroke", 0.01),
        "set the state": lambda m: setattr(m, "state", m.state),
        "step": lambda m: m.step(1e-3),
        "run_cycle": lambda m: m.run_cycle(),
        "set_motor": lambda m: m.set_motor(None),
        "set_observer": lambda m: m.set_observer(None),
        "simulate": lambda m: m.simulate(duration=1e-3),
    }

    def test_every_changing_call_inside_an_observer_raises_and_changes_nothing(self):
        for name, call in self.CALLS.items():
            with self.subTest(call=name):
                m = dosing.Model("hydraulic")
                seen = {}

                def observer(sample):
                    if sample.t > 0 and not seen:
                        before = m.state
                        try:
                            call(m)
                        except dosing.MisuseError as e:
                            seen["error"] = e
                        seen["unchanged"] = m.state == before and m["plunger.stroke"] == stroke
                stroke = m["plunger.stroke"]
                m.set_observer(observer)
                m.step(2e-3)
                self.assertIn("error", seen)
                self.assertEqual(seen["error"].code, errors.EMISUSE)
                self.assertIn("from inside a hook or observer of this model", str(seen["error"]))
                self.assertTrue(seen["unchanged"])
                self.assertAlmostEqual(m.state.t, 2e-3, delta=1e-12)
                m.close()

    def test_an_uncaught_misuse_in_a_motor_hook_is_raised_from_the_call(self):
        m = dosing.Model("cam")
        kloss = kloss_of(m)

        def motor(omega):
            m.reset()
            return kloss(omega)
        m.set_motor(motor)
        with self.assertRaises(dosing.MisuseError):
            m.step(1e-3)
        m.set_motor(None)
        m.step(1e-3)  # usable

    def test_the_library_refuses_too(self):
        """The C guard, below the binding's: a raw dose_reset from inside returns DOSE_EMISUSE."""
        m = dosing.Model("hydraulic")
        codes = []

        def observer(sample):
            codes.append(m._cdll.dose_reset(m._h))
        m.set_observer(observer)
        m.step(1e-3)
        self.assertTrue(codes)
        self.assertTrue(all(code == errors.EMISUSE for code in codes))


CTRL_C_CHILD = """
import os, signal, threading, time
import dosing
m = dosing.Model({drive!r})
m["solver.max_steps_per_tick"] = 1e12
{hook}
threading.Timer(0.5, os.kill, (os.getpid(), signal.SIGINT)).start()
start = time.monotonic()
try:
    m.step(1e300, 1.0)
    print("not interrupted")
except KeyboardInterrupt:
    print("KeyboardInterrupt after %.1f s at t = %g" % (time.monotonic() - start, m.state.t))
m.set_motor(None)
m.step(1e-3)
print("usable", m.state.t > 0)
"""

MOTOR_HOOK = """
w0, mk, sk = m["motor.sync_speed"], m["motor.breakdown_torque"], m["motor.critical_slip"]
m.set_motor(lambda omega: dosing.kloss(omega, w0, mk, sk))
"""


class CtrlCTest(unittest.TestCase):
    def ctrl_c(self, drive, hook=""):
        env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path))
        code = CTRL_C_CHILD.format(drive=drive, hook=hook)
        child = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60, env=env)
        self.assertEqual(child.returncode, 0, child.stderr)
        self.assertIn("KeyboardInterrupt after", child.stdout)
        self.assertIn("usable True", child.stdout)
        self.assertNotIn("Exception ignored", child.stderr)

    def test_ctrl_c_stops_a_native_call(self):
        for drive in ("cam", "hydraulic"):
            with self.subTest(drive=drive):
                self.ctrl_c(drive)

    def test_ctrl_c_stops_a_call_with_a_python_hook(self):
        self.ctrl_c("hydraulic", MOTOR_HOOK)

    def test_ctrl_c_outside_a_call_is_a_keyboard_interrupt_as_before(self):
        env = dict(os.environ, PYTHONPATH=os.pathsep.join(sys.path))
        code = textwrap.dedent("""
            import os, signal, time
            import dosing
            m = dosing.Model("cam")
            m.step(1e-3)  # the binding's handler is in place from here on
            try:
                os.kill(os.getpid(), signal.SIGINT)
                time.sleep(5)
                print("no KeyboardInterrupt")
            except KeyboardInterrupt:
                print("KeyboardInterrupt")
        """)
        child = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60, env=env)
        self.assertEqual(child.stdout.strip(), "KeyboardInterrupt", child.stderr)


class InterruptTest(unittest.TestCase):
    def test_interrupt_from_another_thread(self):
        import threading
        m = dosing.Model("hydraulic")
        m["solver.max_steps_per_tick"] = 1e12
        timer = threading.Timer(0.3, m.interrupt)
        timer.start()
        with self.assertRaises(dosing.InterruptedRunError) as caught:
            m.step(1e300)
        timer.join()
        self.assertEqual(caught.exception.code, errors.EINTERRUPTED)
        t = m.state.t
        m.step(1e-3)
        self.assertAlmostEqual(m.state.t, t + 1e-3, delta=1e-9)

    def test_the_step_budget(self):
        m = dosing.Model("cam")
        self.assertEqual(m["solver.max_steps_per_tick"], 100000)
        m["solver.max_steps_per_tick"] = 500
        with self.assertRaises(dosing.IntegrationError) as caught:
            m.step(1e300)
        self.assertIn("solver.max_steps_per_tick = 500 reached", str(caught.exception))
        m.step(1e-3)


if __name__ == "__main__":
    unittest.main()
