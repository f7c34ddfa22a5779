"""Models in distinct threads: the same results as one after the other."""

import threading
import unittest

import numpy as np

import support  # noqa: F401
import dosing

JOBS = {
    "hydraulic": ("hydraulic", {"pump.type": "vane", "line.delivery_pressure": 5e6}),
    "cam": ("cam", {"cam.law": "cycloidal"}),
}


def job(name, hook=False):
    drive, params = JOBS[name]
    m = dosing.Model(drive, params=params)
    if hook:
        w0, mk, sk = m["motor.sync_speed"], m["motor.breakdown_torque"], m["motor.critical_slip"]
        m.set_motor(lambda w: dosing.kloss(w, w0, mk, sk))
    traj = m.simulate(cycles=1, sample=1e-3)
    return traj.cycles, traj.p_disp, m.state


def in_threads(names, hook=False):
    barrier = threading.Barrier(len(names))
    results, failures = {}, []

    def worker(name):
        try:
            barrier.wait()
            results[name] = job(name, hook)
        except BaseException as e:  # reported by the test
            failures.append((name, e))

    threads = [threading.Thread(target=worker, args=(name,)) for name in names]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    return results, failures


class ThreadsTest(unittest.TestCase):
    def check(self, hook):
        serial = {name: job(name, hook) for name in JOBS}
        parallel, failures = in_threads(list(JOBS), hook)
        self.assertEqual(failures, [])
        for name in JOBS:
            cycles, p_disp, state = parallel[name]
            self.assertEqual(cycles, serial[name][0], name)
            self.assertTrue(np.array_equal(p_disp, serial[name][1]), name)
            self.assertEqual(state, serial[name][2], name)
        self.assertNotEqual(parallel["hydraulic"][0], parallel["cam"][0])

    def test_two_models_in_two_threads(self):
        self.check(hook=False)

    def test_two_models_with_python_hooks_in_two_threads(self):
        self.check(hook=True)

    def test_the_same_design_in_two_threads(self):
        barrier = threading.Barrier(2)
        out = [None, None]

        def worker(k):
            barrier.wait()
            out[k] = dosing.Model("cam").run(cycles=2)

        threads = [threading.Thread(target=worker, args=(k,)) for k in range(2)]
        for t in threads:
            t.start()
        for t in threads:
            t.join()
        self.assertEqual(out[0], out[1])
        self.assertEqual(out[0], dosing.Model("cam").run(cycles=2))


if __name__ == "__main__":
    unittest.main()
