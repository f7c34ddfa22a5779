"""Usage and configuration errors: exit status 2, the exact one-line message, nothing written."""
import os
import unittest

from cli_support import TempDirTestCase

OUTPUTS = ("--csv", "out.csv", "--svg", "out.svg", "--report", "out.html")


class ConfigErrors(TempDirTestCase):
    def assert_refused(self, args, message, files=("pump.ini",)):
        """dosesim ARGS fails with exit 2 and exactly `message` on stderr, and writes nothing."""
        r = self.dosesim(*args, *OUTPUTS)
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertEqual(r.stderr, message + "\n")
        self.assertEqual(r.stdout, "")
        self.assertEqual(sorted(os.listdir(self.dir)), sorted(files))

    def config(self, text):
        self.write("pump.ini", text)
        return ["run", "--config", "pump.ini"]

    def test_rule_across_parameters_is_placed_on_the_line_of_the_first_parameter_it_names(self):
        args = self.config("# a pump\ndrive = hydraulic\n\n[dispenser]\nbore = 0.02\nrod = 0.03\n")
        self.assert_refused(args, "pump.ini:6: dispenser.rod = 0.03: must be smaller than dispenser.bore (0.02)")

    def test_rule_placed_on_the_parameter_that_was_set(self):
        # the rule names dispenser.rod first; only dispenser.bore was set, in the file
        args = self.config("[dispenser]\nbore = 0.01\n")
        self.assert_refused(args, "pump.ini:2: dispenser.rod = 0.012: must be smaller than dispenser.bore (0.01)")

    def test_each_broken_rule_gets_its_own_line(self):
        args = self.config("drive = cam\n[cam]\nrise = 3\neccentricity = 0.05\n")
        r = self.dosesim(*args)
        self.assertEqual(r.returncode, 2)
        self.assertEqual(r.stderr.splitlines(), [
            "pump.ini:3: cam.rise + cam.dwell_top + cam.return + cam.dwell_bottom = 6.14159265359: must be 2*pi to within 0.000628319 "
            "(3 + 0 + 3.14159 + 0)",
            "pump.ini:4: cam.eccentricity = 0.05: its magnitude must be smaller than cam.base_radius (0.04)"])

    def test_value_errors(self):
        self.assert_refused(self.config("[dispenser]\nbore = -0.02\n"), "pump.ini:2: dispenser.bore = -0.02: must be in [0.0001, 10]")
        self.assert_refused(self.config("[dispenser]\nbore = abc\n"), "pump.ini:2: dispenser.bore = 'abc': not a number")
        self.assert_refused(self.config("drive = cam\n[cam]\nlaw = square\n"),
                            "pump.ini:3: cam.law = 'square': unknown label; expected poly7, poly5, cycloidal, "
                            "harmonic, user, table")

    def test_unknown_key(self):
        self.assert_refused(self.config("\n[dispenser]\nboer = 0.02\n"), "pump.ini:3: unknown parameter 'dispenser.boer'; did you mean 'dispenser.bore'?")

    def test_syntax_errors(self):
        self.assert_refused(self.config("[dispenser\n"), "pump.ini:1: expected '[section]'")
        self.assert_refused(self.config("[dispenser]\nbore 0.02\n"),
                            "pump.ini:2: expected 'key = value', '[section]' or a comment")
        self.assert_refused(self.config("[dispenser]\nbore = 0.02\nbore = 0.03\n"),
                            "pump.ini:3: dispenser.bore given twice (first on pump.ini:2)")
        self.assert_refused(self.config("drive = steam\n"), "pump.ini:1: drive = 'steam': expected hydraulic or cam")

    def test_comments_labels_and_dotted_names_are_accepted(self):
        args = self.config("; a cam design\ndrive = cam   # top level\n[cam]\nlaw = poly5 ; inline\n"
                           "\n  [ dispenser ]  \n  bore = 0.021\ncycle.t_max = 5\n")
        r = self.dosesim(*args, "--cycles", "1")
        self.assertEqual(r.returncode, 0, r.stderr)

    def test_missing_config_file(self):
        self.assert_refused(["run", "--config", "none.ini"], "dosesim: cannot read 'none.ini': No such file or directory",
                            files=())

    def test_a_failed_run_leaves_the_previous_outputs_alone(self):
        self.write("out.csv", "the good old file\n")
        self.config("[dispenser]\nrod = 0.5\n")
        r = self.dosesim("run", "--config", "pump.ini", "--csv", "out.csv")
        self.assertEqual(r.returncode, 2)
        with open(self.path("out.csv")) as f:
            self.assertEqual(f.read(), "the good old file\n")
        self.assertEqual(sorted(os.listdir(self.dir)), ["out.csv", "pump.ini"])


class CommandLineErrors(TempDirTestCase):
    def assert_usage_error(self, args, message, outputs=True):
        r = self.dosesim(*args, *(OUTPUTS if outputs else ()))
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertEqual(r.stderr, message + "\n")
        self.assertEqual(r.stdout, "")
        self.assertEqual(os.listdir(self.dir), [])

    def test_set_of_an_unknown_name_is_refused_by_name(self):
        self.assert_usage_error(["run", "--set", "dispenser.boer=0.02"], "dosesim: --set: unknown parameter 'dispenser.boer'; did you mean 'dispenser.bore'?")

    def test_set_errors(self):
        self.assert_usage_error(["run", "--set", "dispenser.bore"],
                                "dosesim: --set 'dispenser.bore': expected NAME=VALUE (e.g. --set dispenser.bore=0.025)")
        self.assert_usage_error(["run", "--set", "dispenser.bore=0"], "dosesim: --set: dispenser.bore = 0: must be in [0.0001, 10]")
        self.assert_usage_error(["run", "--set", "dispenser.rod=0.03"],
                                "dosesim: --set: dispenser.rod = 0.03: must be smaller than dispenser.bore (0.02)")
        self.assert_usage_error(["run", "--rtol", "1"], "dosesim: --rtol: solver.rtol = 1: must be in [1e-12, 0.1]")
        self.assert_usage_error(["run", "--method", "euler"],
                                "dosesim: --method: solver.method = 'euler': unknown label; expected dopri5, rk4, rodas4, rodas5p")

    def test_options(self):
        self.assert_usage_error(["run", "--cycle", "3"], "dosesim: run: unknown option '--cycle' (see 'dosesim run --help')")
        self.assert_usage_error(["run", "--cycles", "x"], "dosesim: --cycles 'x': expected a whole number from 1 to 1000000000")
        self.assert_usage_error(["run", "--sample", "-1"], "dosesim: --sample '-1': expected a time in seconds >= 0 (e.g. 0.0005)")
        self.assert_usage_error(["run", "--drive", "steam"], "dosesim: --drive 'steam': expected hydraulic or cam")
        self.assert_usage_error(["run", "--config"], "dosesim: --config needs a value")
        self.assert_usage_error(["run", "--config", "a.ini", "--config", "b.ini"],
                                "dosesim: run takes one --config (compare takes several)")
        self.assert_usage_error(["compare", "--drive", "cam"],
                                "dosesim: compare does not take --drive (see 'dosesim compare --help')")
        self.assert_usage_error(["run", "extra"], "dosesim: run: unexpected argument 'extra' (see 'dosesim run --help')")
        commands = "run, compare, params, sweep, merge, optimize or report"
        self.assert_usage_error(["frobnicate"],
                                f"dosesim: unknown command 'frobnicate' ({commands}; see 'dosesim --help')")
        self.assert_usage_error([], f"dosesim: no command given ({commands}; see 'dosesim --help')", outputs=False)
        self.assert_usage_error(["--csv", "x"], f"dosesim: unknown command '--csv' ({commands}; see 'dosesim --help')",
                                outputs=False)

    def test_outputs_to_one_file(self):
        r = self.dosesim("run", "--svg", "same", "--report", "same")
        self.assertEqual(r.returncode, 2)
        self.assertEqual(r.stderr, "dosesim: --svg and --report name the same file 'same'\n")

    def test_unwritable_output(self):
        r = self.dosesim("run", "--csv", "no/such/dir/out.csv")
        self.assertEqual(r.returncode, 2)
        self.assertEqual(r.stderr, "dosesim: cannot write 'no/such/dir/out.csv': No such file or directory\n")
        self.assertEqual(r.stdout, "")

    def test_compare_stops_before_running_when_one_config_is_wrong(self):
        self.write("good.ini", "drive = cam\n")
        self.write("bad.ini", "[dispenser]\nrod = 0.5\n")
        r = self.dosesim("compare", "--config", "good.ini", "--config", "bad.ini", "--svg", "cmp.svg")
        self.assertEqual(r.returncode, 2)
        self.assertEqual(r.stderr, "bad.ini:2: dispenser.rod = 0.5: must be smaller than dispenser.bore (0.02)\n")
        self.assertEqual(r.stdout, "")
        self.assertEqual(sorted(os.listdir(self.dir)), ["bad.ini", "good.ini"])


if __name__ == "__main__":
    unittest.main()
