"""The test set-up (tools/check-deps.sh): apt-get's own words when it fails, and one retry."""
import os
import stat
import subprocess
import unittest

from cli_support import ROOT, TempDirTestCase

FAKE_APT = """#!/bin/sh
# counts its calls; fails the first FAIL_TIMES installs with apt's kind of message
calls=$(cat "$COUNTER" 2>/dev/null || echo 0)
[ "$1" = update ] && exit 0
calls=$((calls + 1)); echo $calls > "$COUNTER"
if [ $calls -le $FAIL_TIMES ]; then echo "E: Unable to fetch some archives, maybe run apt-get update"; exit 100; fi
exit 0
"""


@unittest.skipUnless(hasattr(os, "geteuid") and os.geteuid() == 0, "check-deps installs only as root")
class CheckDeps(TempDirTestCase):
    def check_deps(self, fail_times):
        fake = self.write("apt-get", FAKE_APT)
        os.chmod(fake, os.stat(fake).st_mode | stat.S_IEXEC)
        env = dict(os.environ, PATH=self.dir + ":" + os.environ["PATH"], PYTHON="/bin/false",
                   COUNTER=self.path("calls"), FAIL_TIMES=str(fail_times), CHECK_DEPS_RETRY_DELAY="0")
        r = subprocess.run(["sh", os.path.join(ROOT, "tools", "check-deps.sh")], capture_output=True, text=True,
                           env=env, timeout=60)
        with open(self.path("calls")) as f:
            return r, int(f.read())

    def test_a_passing_failure_is_retried_once(self):
        r, calls = self.check_deps(fail_times=1)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        self.assertEqual(calls, 2)
        self.assertIn("trying once more", r.stdout)

    def test_a_lasting_failure_shows_apts_words(self):
        r, calls = self.check_deps(fail_times=5)
        self.assertEqual(r.returncode, 1)
        self.assertEqual(calls, 2)
        self.assertIn("apt: E: Unable to fetch some archives", r.stdout)
        self.assertIn("could not install", r.stdout)


if __name__ == "__main__":
    unittest.main()
