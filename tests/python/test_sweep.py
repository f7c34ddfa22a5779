"""dosing.sweep: the same designs and numbers as `dosesim sweep`, threads and executors (a Dask
LocalCluster among them), hooks in sweeps, failing designs as rows, numpy without pandas."""
import concurrent.futures
import csv
import math
import os
import pickle
import subprocess
import sys
import tempfile
import unittest

from support import ROOT, dosing  # noqa: F401 (support puts the package on the path)

from dosing import study

DOSESIM = os.environ.get("DOSESIM", os.path.join(ROOT, "build", "dosesim"))

try:
    import pandas
except ImportError:
    pandas = None


def builtin_kloss(omega_motor):
    """The built-in motor written in Python (module level: it pickles)."""
    return dosing.kloss(omega_motor, 157.07963267948966, 5.7, 0.36)


def column(table, name):
    return list(table[name])


def cli_rows(*args):
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "s.csv")
        r = subprocess.run([DOSESIM, "sweep", *args, "--out", out, "--quiet"], capture_output=True, text=True)
        if r.returncode != 0:
            raise AssertionError(r.stderr)
        with open(out, newline="") as f:
            return list(csv.DictReader(f))


class AgreesWithTheCommandLine(unittest.TestCase):
    @unittest.skipUnless(os.path.exists(DOSESIM), "dosesim not built")
    def test_latin_hypercube_and_grid_give_the_cli_rows(self):
        cases = [
            (dict(vary={"dispenser.bore": (0.016, 0.024), "line.delivery_pressure": (1e6, 1e7, "log")},
                  lhs=12, seed=5, cycles=2),
             ["--lhs", "12", "--seed", "5", "--vary", "dispenser.bore=0.016:0.024",
              "--vary", "line.delivery_pressure=1e6:1e7:log", "--cycles", "2"]),
            (dict(vary={"pump.type": ["vane", "gear"], "dispenser.rod": [0.012, 0.03],
                        "motor.critical_slip": (0.2, 0.5, 3)}, cycles=1),
             ["--vary", "pump.type=vane,gear", "--vary", "dispenser.rod=0.012,0.03",
              "--vary", "motor.critical_slip=0.2:0.5:3", "--cycles", "1"]),
        ]
        for kwargs, args in cases:
            table = dosing.sweep("hydraulic", jobs=2, **kwargs)
            rows = cli_rows(*args)
            self.assertEqual(list(rows[0].keys()), study.columns(list(kwargs["vary"])))
            self.assertEqual(len(rows), len(table["index"]))
            for k, row in enumerate(rows):
                for name, text in row.items():
                    got = column(table, name)[k]
                    if name in ("status", "message") or isinstance(got, str):
                        self.assertEqual(got, text, (k, name))
                    elif text == "":
                        self.assertTrue(math.isnan(got), (k, name))
                    else:
                        self.assertEqual(float(got), float(text), (k, name))
            self.assertIn("invalid", column(table, "status")) if "dispenser.rod" in kwargs["vary"] else None


class Running(unittest.TestCase):
    VARY = {"dispenser.bore": (0.018, 0.022, 3), "friction.static": [20, 3000]}

    def test_threads_give_the_rows_of_one_thread(self):
        one = dosing.sweep("hydraulic", vary=self.VARY, cycles=1, jobs=1)
        two = dosing.sweep("hydraulic", vary=self.VARY, cycles=1, jobs=2, chunk=1)
        for name in study.columns(list(self.VARY)):
            a, b = column(one, name), column(two, name)
            self.assertEqual([repr(x) for x in a], [repr(x) for x in b], name)
        statuses = column(one, "status")
        self.assertEqual(statuses, ["ok", "stalled"] * 3)
        self.assertIn("cycle.t_max", column(one, "message")[1])
        self.assertGreater(column(one, "v_delivered")[1], 0.0, "a stalled design keeps what it computed")

    def test_a_python_hook_works_in_a_sweep(self):
        m = dosing.Model("hydraulic")
        m.set_motor(builtin_kloss)
        hooked = dosing.sweep(m, vary={"dispenser.bore": [0.018, 0.02]}, cycles=2, jobs=2)
        self.assertEqual(column(hooked, "status"), ["ok", "ok"])
        for k, bore in enumerate((0.018, 0.02)):  # the same as the hooked model run by hand
            alone = dosing.Model("hydraulic", dispenser__bore=bore)
            alone.set_motor(builtin_kloss)
            first, last = alone.run(2)
            self.assertEqual(column(hooked, "v_delivered")[k], last.v_delivered)
            self.assertEqual(column(hooked, "first.motor_torque_max")[k], first.motor_torque_max)

        def broken(omega):
            raise RuntimeError("no motor today")
        m.set_motor(broken)
        failed = dosing.sweep(m, vary={"dispenser.bore": [0.02]}, cycles=1)
        self.assertEqual(column(failed, "status"), ["failed"])
        self.assertIn("no motor today", column(failed, "message")[0])

    def test_a_python_cam_hook_works_in_a_sweep(self):
        from test_hooks import poly7_cam
        m = dosing.Model("cam")
        m.set_cam(poly7_cam(m["plunger.stroke"]))
        table = dosing.sweep(m, vary={"cam.friction": [0.02, 0.08]}, cycles=1, jobs=2)
        self.assertEqual(column(table, "status"), ["ok", "ok"])
        for k, friction in enumerate((0.02, 0.08)):
            alone = dosing.Model("cam", cam__friction=friction)
            alone.set_cam(poly7_cam(alone["plunger.stroke"]))
            self.assertEqual(column(table, "e_motor")[k], alone.run_cycle().e_motor)

    def test_base_dict_designs_list_and_the_step_cap(self):
        table = dosing.sweep({"drive": "cam", "cam.law": "cycloidal"},
                             designs=[{"dispenser.bore": 0.02}, {"dispenser.bore": -1.0}], cycles=2,
                             max_steps=300)
        # the first cycle attempts about 170 steps, the two about 380: the cap ends the second
        self.assertEqual(column(table, "status"), ["step_cap", "invalid"])
        self.assertIn("step cap of 300 steps", column(table, "message")[0])
        self.assertIn("dispenser.bore", column(table, "message")[1])
        self.assertEqual(column(table, "cycles"), [1, 0])

    def test_usage_errors(self):
        with self.assertRaises(ValueError):
            dosing.sweep("hydraulic")
        with self.assertRaises(ValueError):
            dosing.sweep("hydraulic", vary={"dispenser.bore": [0.02]}, lhs=4)
        with self.assertRaises(ValueError):
            dosing.sweep("hydraulic", vary={"dispenser.bore": (0.0, 1.0, 3, "log")})
        with self.assertRaises(TypeError):
            dosing.sweep(42, vary={"dispenser.bore": [0.02]})

    def test_numpy_arrays_without_pandas(self):
        saved = sys.modules.get("pandas")
        sys.modules["pandas"] = None  # import pandas now raises ImportError
        try:
            table = dosing.sweep("hydraulic", vary={"dispenser.bore": [0.018, 0.02]}, cycles=1)
        finally:
            if saved is None:
                del sys.modules["pandas"]
            else:
                sys.modules["pandas"] = saved
        self.assertIsInstance(table, dict)
        self.assertEqual(table["index"].tolist(), [0, 1])
        self.assertEqual(table["v_delivered"].dtype.kind, "f")

    @unittest.skipIf(pandas is None, "pandas not installed (apt-get install python3-pandas)")
    def test_a_dataframe_with_units(self):
        df = dosing.sweep("hydraulic", vary={"dispenser.bore": [0.02]}, cycles=1)
        self.assertIsInstance(df, pandas.DataFrame)
        self.assertEqual(df.attrs["units"]["dispenser.bore"], "m")
        self.assertEqual(df.attrs["units"]["first.duration"], "s")
        self.assertEqual(df["status"].tolist(), ["ok"])


class WorkedExample(unittest.TestCase):
    def test_the_efficiency_loss_is_the_chambers_compression(self):
        """examples/sweep_hydraulic.py: the fitted loss of volumetric efficiency per MPa against
        the compressibility estimate (1 + V_dead/V_geo)/K, for each bore."""
        script = os.path.join(ROOT, "examples", "sweep_hydraulic.py")
        r = subprocess.run([sys.executable, script], capture_output=True, text=True, timeout=600)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("112 designs, 112 ran all their cycles", r.stdout)
        rows = [line.split() for line in r.stdout.splitlines() if line.startswith("      ") and "e-04" in line]
        self.assertEqual(len(rows), 4, r.stdout)
        for bore, _, _, fitted, estimate, r2 in rows:
            self.assertAlmostEqual(float(fitted) / float(estimate), 1.0, delta=0.01, msg=bore)
            self.assertGreater(float(r2), 0.9999)
        self.assertGreater(float(rows[0][3]), float(rows[-1][3]), "a small bore loses more")


class Executors(unittest.TestCase):
    VARY = {"dispenser.bore": (0.018, 0.022, 4)}

    def test_any_executor_and_the_task_pickles(self):
        want = dosing.sweep("hydraulic", vary=self.VARY, cycles=1, jobs=1)
        with concurrent.futures.ThreadPoolExecutor(3) as pool:
            got = dosing.sweep("hydraulic", vary=self.VARY, cycles=1, executor=pool, chunk=1)
        self.assertEqual(column(got, "v_delivered"), column(want, "v_delivered"))
        m = dosing.Model("hydraulic")
        m.set_motor(builtin_kloss)
        task = pickle.loads(pickle.dumps((study._run_chunk, study._base_of(m))))
        rows = task[0](task[1], ["dispenser.bore"], [(0, (0.018,))], 1, 10000)
        names = study.columns(["dispenser.bore"])
        self.assertEqual(rows[0][names.index("status")], "ok")
        hooked = dosing.sweep(m, vary={"dispenser.bore": [0.018]}, cycles=1)
        self.assertEqual(rows[0][names.index("v_delivered")], column(hooked, "v_delivered")[0])

    def test_a_dask_local_cluster(self):
        try:
            from distributed import Client, LocalCluster
        except ImportError:
            self.skipTest("dask distributed not installed (apt-get install python3-distributed)")
        want = dosing.sweep("hydraulic", vary=self.VARY, cycles=1, jobs=1)
        # In-process workers: the test stays within seconds; the task pickles (test above) for
        # workers in other processes.
        with LocalCluster(n_workers=2, threads_per_worker=1, processes=False, dashboard_address=None) as cluster, \
                Client(cluster, timeout=30) as client:
            got = dosing.sweep("hydraulic", vary=self.VARY, cycles=1, executor=client.get_executor(), chunk=1)
        self.assertEqual(column(got, "v_delivered"), column(want, "v_delivered"))
        self.assertEqual(column(got, "index"), [0, 1, 2, 3])


if __name__ == "__main__":
    unittest.main()
