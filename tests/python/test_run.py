"""Running the model: cycle figures against the C library's own, simulate's arrays, step, state,
stalls."""

import dataclasses
import math
import unittest

import numpy as np

import support
import dosing
from dosing import errors

# Designs each drive is checked with: the defaults, and one with other values and labels.
DESIGNS = {
    "hydraulic": [{}, {"pump.type": "vane", "line.delivery_pressure": 4e6, "dispenser.bore": 0.018}],
    "cam": [{}, {"cam.law": "poly5", "cam.rise": 2.5, "cam.dwell_top": 0.5, "cam.return": 2.5,
                 "cam.dwell_bottom": 2 * math.pi - 5.5, "line.delivery_pressure": 3e6}],
}


def trapezoid(y, x):
    return float(np.sum((y[1:] + y[:-1]) * np.diff(x)) / 2.0)


class AgainstCTest(unittest.TestCase):
    """The binding's figures are the C library's, to the last bit (same code, same inputs)."""

    def check(self, drive, params, n=2):
        expected, state = support.reference_cycles(drive, n, params)
        m = dosing.Model(drive, params=params)
        got = m.run(cycles=n)
        self.assertEqual(len(got), len(expected))
        for k, (cycle, (rc, figures)) in enumerate(zip(got, expected)):
            self.assertEqual(rc, 0)
            self.assertEqual(dataclasses.asdict(cycle), figures, "%s %s cycle %d" % (drive, params, k))
        s = dataclasses.asdict(m.state)
        for name, value in state.items():
            self.assertEqual(s[name], value, name)

    def test_hydraulic(self):
        for k, params in enumerate(DESIGNS["hydraulic"]):
            self.check("hydraulic", params, n=2 if k == 0 else 1)

    def test_cam(self):
        for k, params in enumerate(DESIGNS["cam"]):
            self.check("cam", params, n=2 if k == 0 else 1)

    def test_defaults_do_what_model_md_says(self):
        h = dosing.Model("hydraulic").run_cycle()
        self.assertAlmostEqual(h.duration, 1.53, delta=0.03)
        self.assertAlmostEqual(h.forward_duration, 0.80, delta=0.02)
        self.assertAlmostEqual(h.v_delivered * 1e6, 6.26, delta=0.03)
        self.assertAlmostEqual(h.v_geometric * 1e6, 6.283, delta=0.001)
        c = dosing.Model("cam").run_cycle()
        self.assertAlmostEqual(c.duration, 0.61, delta=0.02)
        self.assertFalse(h.stalled or c.stalled)


class CycleTest(unittest.TestCase):
    def test_cycles_follow_each_other(self):
        m = dosing.Model("cam")
        cycles = m.run(cycles=3)
        self.assertEqual(len(cycles), 3)
        for a, b in zip(cycles, cycles[1:]):
            self.assertEqual(b.t_start, a.t_start + a.duration)
        self.assertAlmostEqual(m.state.t, cycles[-1].t_start + cycles[-1].duration, delta=1e-12)
        self.assertIsInstance(cycles[0], dosing.Cycle)
        self.assertFalse(cycles[0].stalled)
        self.assertGreater(m.stats["naccept"], sum(c.nsteps for c in cycles) - 1)

    def test_stall_keeps_the_partial_figures(self):
        m = dosing.Model("hydraulic", cycle__t_max=0.2)
        with self.assertRaises(dosing.StallError) as cm:
            m.run(cycles=3)
        err = cm.exception
        self.assertEqual(err.code, errors.ESTALL)
        self.assertEqual(err.code_name, "DOSE_ESTALL")
        self.assertEqual(err.function, "dose_run_cycle")
        self.assertIn("cycle.t_max", str(err))
        self.assertEqual(err.cycles, [])
        self.assertTrue(err.cycle.stalled)
        self.assertAlmostEqual(err.cycle.duration, 0.2, delta=1e-9)
        self.assertGreater(err.cycle.v_delivered, 0.0)  # delivery was under way
        self.assertGreater(err.cycle.nsteps, 0)
        self.assertAlmostEqual(m.state.t, 0.2, delta=1e-9)
        # the model is still usable
        m["cycle.t_max"] = 10.0
        m.reset()
        self.assertEqual(m.run_cycle(), dosing.Model("hydraulic").run_cycle())

    def test_stall_in_a_later_cycle_returns_the_earlier_ones(self):
        """The second cycle stalls: run() raises with the first cycle kept."""
        first, second = dosing.Model("hydraulic").run(cycles=2)
        m = dosing.Model("hydraulic")
        if second.duration > first.duration + 1e-6:
            # the second cycle starts from a slower pump shaft and lasts a little longer
            t_max = (first.duration + second.duration) / 2.0
        else:
            # make the motor fail in the second cycle (slower: a Python hook)
            t_max = first.duration * 1.1
            p = [m[name] for name in ("motor.sync_speed", "motor.breakdown_torque", "motor.critical_slip")]
            failed = []
            m.set_motor(lambda w: 0.0 if failed else dosing.kloss(w, *p))
            m.set_observer(lambda s: failed.append(s.t) if s.t > t_max and not failed else None,
                           interval=0.01)
        m["cycle.t_max"] = t_max
        with self.assertRaises(dosing.StallError) as cm:
            m.run(cycles=3)
        err = cm.exception
        self.assertEqual(len(err.cycles), 1)
        self.assertFalse(err.cycles[0].stalled)
        self.assertTrue(err.cycle.stalled)
        self.assertEqual(err.cycle.t_start, err.cycles[0].duration)
        self.assertAlmostEqual(err.cycle.duration, t_max, delta=1e-9)

    def test_simulate_keeps_what_it_recorded_on_a_stall(self):
        m = dosing.Model("cam", cycle__t_max=0.3)
        with self.assertRaises(dosing.StallError) as cm:
            m.simulate(cycles=2, sample=1e-3)
        err = cm.exception
        self.assertEqual(err.cycles, [])
        traj = err.trajectory
        self.assertAlmostEqual(traj.t[-1], 0.3, delta=1e-9)
        self.assertEqual(traj.cycles, [err.cycle])
        self.assertTrue(traj.cycles[0].stalled)
        self.assertGreaterEqual(traj.n, 300)


class SimulateTest(unittest.TestCase):
    def test_columns_are_the_csv_columns(self):
        m = dosing.Model("hydraulic")
        traj = m.simulate(cycles=1, sample=1e-3)
        self.assertEqual(tuple(traj), ("t", "phi", "omega", "x", "v", "p_pow", "p_disp", "Q1", "Q2",
                                       "drive_torque", "motor_torque", "u", "mode"))
        self.assertEqual(tuple(traj.keys()), dosing.COLUMNS)
        n = traj.n
        for name in traj:
            self.assertEqual(traj[name].shape, (n,), name)
            self.assertIs(getattr(traj, name), traj[name])
        self.assertTrue(np.all(np.diff(traj.t) >= 0.0))
        self.assertEqual(traj.t[0], 0.0)
        cycle = traj.cycles[0]
        self.assertAlmostEqual(traj.t[-1], cycle.duration, delta=1e-12)
        # every 1 ms grid point is there, plus the events
        grid = np.arange(0.0, cycle.duration, 1e-3)
        self.assertGreaterEqual(n, len(grid))
        self.assertTrue(np.all(np.isin(np.round(grid / 1e-3), np.round(traj.t / 1e-3))))
        self.assertTrue(set(np.unique(traj.mode)) <= set(int(mode) for mode in dosing.Mode))
        # the top stop, to the root finder's few ulps (the sample at the impact is taken where
        # the integrator located it, an ulp or two past the stop, before x is set to L)
        self.assertAlmostEqual(traj.x.max(), m["plunger.stroke"], delta=1e-15)
        self.assertEqual(traj.samples.dtype.names[:3], ("size", "mode", "t"))
        self.assertTrue(np.all(traj.samples["q_delivery"] == traj.Q1))
        # the u schedule of the built-in controller: on until the top, then off
        top = np.argmax(traj.x >= m["plunger.stroke"])
        self.assertTrue(np.all(traj.u[:top] == 1.0))
        self.assertTrue(np.all(traj.u[top + 2:] == 0.0))

    def test_volumes_integrate_to_the_cycle_figures(self):
        for drive in dosing.DRIVES:
            m = dosing.Model(drive)
            traj = m.simulate(cycles=1, sample=2e-5)
            cycle = traj.cycles[0]
            delivered = trapezoid(traj.Q1, traj.t)
            drawn = trapezoid(traj.Q2, traj.t)
            self.assertLess(abs(delivered / cycle.v_delivered - 1.0), 0.01, drive)
            self.assertLess(abs(drawn / cycle.v_intake - 1.0), 0.01, drive)
            # the integral states agree too
            self.assertAlmostEqual(traj.samples["v_out"][-1] - traj.samples["v_out"][0],
                                   cycle.v_delivered, delta=1e-15)

    def test_every_step_sampling_sees_the_cycle_extremes(self):
        """A second, independent path to the figures: with DOPRI5 the maxima and minima of the
        samples of every accepted step are exactly the cycle's. (The stiff method also takes its
        extremes inside its long steps, see test_stiff_extremes_include_the_steps.)"""
        for drive in dosing.DRIVES:
            m = dosing.Model(drive, solver__method="dopri5")
            traj = m.simulate(cycles=1, sample=0)
            c = traj.cycles[0]
            self.assertEqual(traj.p_disp.max(), c.p_disp_max, drive)
            self.assertEqual(traj.p_disp.min(), c.p_disp_min, drive)
            self.assertEqual(traj.omega.max(), c.omega_max, drive)
            self.assertEqual(traj.omega.min(), c.omega_min, drive)
            self.assertEqual(traj.motor_torque.max(), c.motor_torque_max, drive)
            if drive == "hydraulic":
                self.assertEqual(traj.p_pow.max(), c.p_pow_max)
            else:
                self.assertEqual(np.abs(traj.samples["pressure_angle"]).max(), c.pressure_angle_max)
            self.assertGreaterEqual(traj.n, c.nsteps)
            e = traj.samples["e_motor"]
            self.assertAlmostEqual(e[-1] - e[0], c.e_motor, delta=1e-9 * c.e_motor)

    def test_stiff_extremes_include_the_steps(self):
        """The stiff default (Rodas5P) looks inside its steps for the extremes: they bound the
        step-end samples and exceed them by little (the cam's pressure peak falls inside a step:
        1.01e-4 above the step ends, where DOPRI5 at rtol 1e-10 puts it 1.04e-4 above them)."""
        for drive in dosing.DRIVES:
            m = dosing.Model(drive)
            traj = m.simulate(cycles=1, sample=0)
            c = traj.cycles[0]
            self.assertGreaterEqual(c.p_disp_max, traj.p_disp.max(), drive)
            self.assertLessEqual(c.p_disp_min, traj.p_disp.min(), drive)
            self.assertLess(c.p_disp_max / traj.p_disp.max() - 1.0, 1e-3, drive)
            self.assertGreaterEqual(c.motor_torque_max, traj.motor_torque.max(), drive)

    def test_simulation_does_not_change_the_figures(self):
        for drive, n in (("hydraulic", 1), ("cam", 2)):
            plain = dosing.Model(drive).run(cycles=n)
            traj = dosing.Model(drive).simulate(cycles=n, sample=1e-4)
            self.assertEqual(traj.cycles, plain, drive)

    def test_recorded_samples_are_an_observers(self):
        """simulate() records in C (dose_set_recorder) what a Python observer of the same interval
        is given, bit for bit, also across the arrays it grows when they are full (DOSE_FULL)."""
        for drive, n in (("hydraulic", 2), ("cam", 3)):
            seen = []
            watched = dosing.Model(drive)
            watched.set_observer(lambda s: seen.append(s), interval=1e-4)
            watched.run(cycles=n)
            traj = dosing.Model(drive).simulate(cycles=n, sample=1e-4)
            self.assertGreater(traj.n, 16384, drive)  # more than the first array holds
            self.assertEqual(traj.n, len(seen), drive)
            for name in ("t", "x", "p_disp", "q_supply", "mode"):
                self.assertTrue(np.array_equal(traj.samples[name], np.array([getattr(s, name) for s in seen])),
                                (drive, name))
            self.assertTrue(np.all(np.diff(traj.t) >= 0.0), drive)

    def test_held_input(self):
        m = dosing.Model("hydraulic")
        traj = m.simulate(duration=0.25, u=1.0, sample=1e-3)
        self.assertEqual(traj.cycles, [])
        self.assertAlmostEqual(traj.t[-1], 0.25, delta=1e-12)
        self.assertTrue(np.all(traj.u == 1.0))
        self.assertEqual(m.state.t, 0.25)


class StepAndStateTest(unittest.TestCase):
    def test_step_advances_exactly(self):
        m = dosing.Model("hydraulic")
        s = m.step(1e-3, 1.0)
        self.assertIsInstance(s, dosing.State)
        self.assertEqual(s.t, 1e-3)
        self.assertEqual(s.u, 1.0)
        s = m.step(2e-3, 0.5)
        self.assertAlmostEqual(s.t, 3e-3, delta=1e-15)
        self.assertEqual(s.u, 0.5)

    def test_limit_switch_controller_reproduces_the_cycle(self):
        """The built-in controller's u schedule, run from Python with a 1 ms tick."""
        reference = dosing.Model("hydraulic").run_cycle()
        m = dosing.Model("hydraulic")
        tick, u, reached_top = 1e-3, 1.0, False
        s = m.state
        while s.t < 5.0:
            s = m.step(tick, u)
            if not reached_top and s.mode == dosing.Mode.AT_TOP:
                reached_top, u, t_top = True, 0.0, s.t
            elif reached_top and s.mode == dosing.Mode.AT_BOTTOM:
                break
        self.assertTrue(reached_top)
        self.assertLess(abs(t_top - reference.forward_duration), 2 * tick)
        self.assertLess(abs(s.t - reference.duration), 3 * tick)
        self.assertLess(abs(s.v_out / reference.v_delivered - 1.0), 0.01)

    def test_step_refusals_carry_the_library_message(self):
        m = dosing.Model("hydraulic")
        with self.assertRaises(dosing.InvalidArgumentError) as cm:
            m.step(0.0, 1.0)
        self.assertEqual(cm.exception.code, errors.EINVAL)
        self.assertIn("dt = 0", str(cm.exception))
        with self.assertRaises(dosing.OutOfRangeError) as cm:
            m.step(1e-3, 1.5)
        self.assertIn("u = 1.5", str(cm.exception))
        self.assertIsInstance(cm.exception, ValueError)
        self.assertEqual(m.state.t, 0.0)

    def test_state_round_trips_and_resumes_identically(self):
        # a state set restarts the next step (docs/api.md, "Ticks"): two models given the same
        # state go on identically; the one the state came from would carry its integration on
        for drive in dosing.DRIVES:
            a = dosing.Model(drive)
            a.step(0.3, 1.0)
            s = a.state
            self.assertIsInstance(s.mode, dosing.Mode)
            b = dosing.Model(drive)
            b.state = s
            self.assertEqual(b.state, s, drive)
            a.state = s
            self.assertEqual(a.step(0.05, 1.0), b.step(0.05, 1.0), drive)

    def test_snapshot_resumes_bit_for_bit(self):
        for drive in dosing.DRIVES:
            a = dosing.Model(drive)
            for _ in range(300):
                a.step(1e-3, 1.0)
            saved = a.snapshot()
            ahead = [a.step(1e-3, 1.0) for _ in range(200)]
            a.restore(saved)
            self.assertEqual([a.step(1e-3, 1.0) for _ in range(200)], ahead, drive)
            b = dosing.Model(drive)
            b.restore(saved)
            self.assertEqual([b.step(1e-3, 1.0) for _ in range(200)], ahead, drive)
            other = dosing.Model("cam" if drive != "cam" else "hydraulic")
            with self.assertRaises(dosing.InvalidArgumentError) as cm:
                other.restore(saved)
            self.assertIn("drive", str(cm.exception))
            with self.assertRaises(dosing.InvalidArgumentError):
                b.restore(saved[:-1])

    def test_state_is_checked(self):
        m = dosing.Model("hydraulic")
        s = m.state
        with self.assertRaises(dosing.OutOfRangeError) as cm:
            m.state = dataclasses.replace(s, x=-1.0)
        self.assertIn("x = -1", str(cm.exception))
        with self.assertRaises(dosing.InvalidArgumentError) as cm:
            m.state = dataclasses.replace(s, x=0.01)  # AT_BOTTOM needs x = 0
        self.assertIn("AT_BOTTOM", str(cm.exception))
        m.state = dataclasses.replace(s, x=0.01, mode=dosing.Mode.STUCK, p_disp=3e5)
        self.assertEqual((m.state.x, m.state.mode, m.state.p_disp), (0.01, dosing.Mode.STUCK, 3e5))
        m.reset()
        self.assertEqual(m.state, s)

    def test_instantaneous_sample(self):
        m = dosing.Model("hydraulic")
        s = m.get_sample()
        self.assertEqual(s.p_disp, m["line.supply_pressure"])
        self.assertEqual((s.q_delivery, s.q_supply), (0.0, 0.0))
        self.assertEqual(s.mode, dosing.Mode.AT_BOTTOM)
        m.step(0.1, 1.0)
        s = m.get_sample()
        w = m["gear.ratio"] * s.omega
        self.assertEqual(s.motor_torque, dosing.kloss(w, m["motor.sync_speed"], m["motor.breakdown_torque"],
                                                      m["motor.critical_slip"]))
        self.assertGreater(s.q_delivery, 0.0)

    def test_relief_valve(self):
        m = dosing.Model("hydraulic", params={"power.relief_pressure": 1.85e6})
        c = m.run_cycle()
        self.assertTrue(c.relief)
        self.assertFalse(dosing.Model("hydraulic").run_cycle().relief)
        # the failed limit switch: held u = 1 on the top stop, the valve passes the pump's delivery
        m = dosing.Model("hydraulic", params={"power.relief_pressure": 10e6})
        m.state = dataclasses.replace(m.state, x=m["plunger.stroke"], mode=dosing.Mode.AT_TOP)
        m.step(1.0, 1.0)
        s = m.get_sample()
        g2 = m["pump.gear_width"] * m["pump.gear_module"] ** 2 * m["pump.gear_teeth"] * m["pump.efficiency"]
        self.assertAlmostEqual(s.q_relief / (g2 * s.omega), 1.0, delta=1e-3)
        self.assertGreater(s.p_pow, 10e6)

    def test_step_budget_is_an_integration_error(self):
        m = dosing.Model("hydraulic", solver__max_steps=50)
        with self.assertRaises(dosing.IntegrationError) as cm:
            m.run_cycle()
        self.assertEqual(cm.exception.code, errors.EMAXSTEPS)
        self.assertIn("solver.max_steps", str(cm.exception))
        self.assertGreater(m.state.t, 0.0)  # the last good point is kept

    def test_closed_model(self):
        with dosing.Model("cam") as m:
            m.run_cycle
        with self.assertRaises(ValueError):
            m["dispenser.bore"]
        self.assertIn("closed", repr(m))


if __name__ == "__main__":
    unittest.main()
