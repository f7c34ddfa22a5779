"""The binding as Python users install and use it: pip into a virtual environment (offline,
shipping the built library), the standard library alone without numpy, and to_pandas()."""
import os
import shutil
import subprocess
import sys
import tempfile
import unittest

from support import ROOT, dosing

SYSTEM_PYTHON = "/usr/bin/python3"


def run_python(python, code, env=None, cwd=None):
    return subprocess.run([python, "-c", code], capture_output=True, text=True, timeout=300, env=env, cwd=cwd)


def clean_env(**more):
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "DOSE_LIBRARY")}
    env.update(more)
    return env


class WithoutNumpy(unittest.TestCase):
    BLOCK = "import sys; sys.modules['numpy'] = None; sys.modules['pandas'] = None\n"

    def test_everything_but_trajectories_runs_on_the_standard_library(self):
        code = self.BLOCK + (
            "import dosing\n"
            "m = dosing.Model('cam', cam__law='poly5')\n"
            "c = m.run_cycle()\n"
            "assert c.v_delivered > 5e-6\n"
            "assert len(m.run(2)) == 2 and m.state.t > 0\n"
            "assert dosing.param_info('dispenser.bore').unit == 'm'\n"
            "try:\n"
            "    m.simulate(cycles=1)\n"
            "except ImportError as e:\n"
            "    print(e)\n")
        r = run_python(sys.executable, code, env=dict(os.environ, PYTHONPATH=os.path.join(ROOT, "python")))
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("trajectories (Model.simulate) need numpy", r.stdout)


@unittest.skipUnless(os.path.exists(SYSTEM_PYTHON), "needs the system Python")
class PipInstall(unittest.TestCase):
    def test_pip_install_into_a_venv_ships_the_library(self):
        probe = run_python(SYSTEM_PYTHON, "import setuptools, venv, ensurepip")
        if probe.returncode != 0:
            self.skipTest("the system Python lacks setuptools or venv (python3-setuptools, python3-venv)")
        library = os.path.join(ROOT, "build", "libdose.so.1")
        if not os.path.exists(library):
            self.skipTest("build/libdose.so.1 is not built")
        tmp = tempfile.mkdtemp(prefix="dosing-venv-")
        self.addCleanup(shutil.rmtree, tmp, True)
        venv = os.path.join(tmp, "venv")
        r = subprocess.run([SYSTEM_PYTHON, "-m", "venv", "--system-site-packages", venv], capture_output=True,
                           text=True, timeout=300)
        self.assertEqual(r.returncode, 0, r.stderr)
        # a copy of the package source, so that the build leaves nothing in the tree
        source = os.path.join(tmp, "python")
        shutil.copytree(os.path.join(ROOT, "python"), source, ignore=shutil.ignore_patterns("__pycache__", "build",
                                                                                           "*.egg-info"))
        pip = [os.path.join(venv, "bin", "python"), "-m", "pip", "install", "--no-build-isolation", "--no-index",
               "--no-deps", "--disable-pip-version-check", "-q", source]
        r = subprocess.run(pip, capture_output=True, text=True, timeout=600, env=clean_env(DOSE_LIBRARY=library))
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        code = ("import dosing, os\n"
                "print(dosing.__version__, dosing.library_path())\n"
                "print(dosing.Model('hydraulic').run_cycle().v_delivered)\n")
        r = run_python(os.path.join(venv, "bin", "python"), code, env=clean_env(), cwd=tmp)
        self.assertEqual(r.returncode, 0, r.stderr)
        version, path = r.stdout.split()[:2]
        self.assertEqual(version, dosing.__version__)
        self.assertTrue(path.startswith(venv) and path.endswith("libdose.so.1"), path)
        self.assertGreater(float(r.stdout.split()[2]), 5e-6)


class ToPandas(unittest.TestCase):
    def setUp(self):
        try:
            import pandas  # noqa: F401
        except ImportError:
            self.skipTest("pandas is not installed")

    def test_trajectory_to_pandas(self):
        traj = dosing.Model("hydraulic").simulate(cycles=1, sample=1e-3)
        frame = traj.to_pandas()
        self.assertEqual(list(frame.columns), list(dosing.COLUMNS))
        self.assertEqual(len(frame), traj.n)
        self.assertTrue((frame["Q1"].to_numpy() == traj.Q1).all())
        self.assertEqual(frame.attrs["units"]["p_disp"], "Pa")
        everything = traj.to_pandas(all_fields=True)
        self.assertIn("e_motor", everything.columns)
        self.assertTrue((everything["q_delivery"].to_numpy() == traj.Q1).all())

    def test_cycle_table_to_pandas(self):
        cycles = dosing.Model("cam").run(3)
        self.assertIsInstance(cycles, dosing.CycleTable)
        frame = cycles.to_pandas()
        self.assertEqual(list(frame.index), [1, 2, 3])
        self.assertEqual(frame.loc[2, "v_delivered"], cycles[1].v_delivered)
        self.assertEqual(frame.loc[3, "nsteps"], cycles[2].nsteps)
        self.assertFalse(frame["stalled"].any())


if __name__ == "__main__":
    unittest.main()
