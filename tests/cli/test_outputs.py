"""Output files that are not plain files: FIFOs, devices and symbolic links are written, never
replaced; a directory is a usage error; a full disk and a failed stdout are said with the system's
reason and exit status 1. The special files are made in the test's own directory (mkfifo, mknod:
the device tests need root and are skipped without it), never the system's /dev nodes."""
import os
import shutil
import stat
import subprocess
import threading
import unittest

from cli_support import DOSESIM, TempDirTestCase, CSV_COLUMNS

CSV_HEADER = ",".join(CSV_COLUMNS)
MEM_NULL, MEM_FULL = os.makedev(1, 3), os.makedev(1, 7)  # the kernel's null and full devices


class SpecialTargets(TempDirTestCase):
    def device(self, name, dev):
        path = self.path(name)
        try:
            os.mknod(path, 0o666 | stat.S_IFCHR, dev)
        except PermissionError:
            self.skipTest("mknod needs root")
        return path

    def assert_device(self, path, dev):
        st = os.lstat(path)
        self.assertTrue(stat.S_ISCHR(st.st_mode), "%s is no longer a character device" % path)
        self.assertEqual(st.st_rdev, dev)

    def assert_no_temporaries(self, directory=None):
        left = [n for n in os.listdir(directory or self.dir) if n.startswith(".")]
        self.assertEqual(left, [])

    def test_a_fifo_is_written_not_replaced(self):
        fifo = self.path("plot.fifo")
        os.mkfifo(fifo)
        received = {}

        def read():  # the reader a plotter would be
            with open(fifo, "rb") as f:
                received["data"] = f.read()

        reader = threading.Thread(target=read, daemon=True)
        reader.start()
        r = self.dosesim("run", "--cycles", "1", "--csv", "plot.fifo", timeout=120)
        if reader.is_alive():  # the FIFO was replaced: open it so the reader sees an end
            try:
                fd = os.open(fifo, os.O_WRONLY | os.O_NONBLOCK)
                os.close(fd)
            except OSError:
                pass
        reader.join(10)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertTrue(stat.S_ISFIFO(os.lstat(fifo).st_mode), "the FIFO was replaced by a file")
        self.assertTrue(received.get("data", b"").decode().startswith(CSV_HEADER + "\n"))
        self.assertGreater(received["data"].count(b"\n"), 100)
        self.assert_no_temporaries()

    def test_a_character_device_is_written_not_replaced(self):
        null = self.device("null", MEM_NULL)
        r = self.dosesim("run", "--cycles", "1", "--csv", "null", "--svg", "null2", "--report", "null3")
        # only one device: the other two outputs are new regular files beside it
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assert_device(null, MEM_NULL)
        self.assertEqual(os.path.getsize(null), 0)
        self.assertTrue(os.path.getsize(self.path("null2")) > 0)
        self.assert_no_temporaries()

    def test_every_output_to_devices(self):
        for name in ("a", "b", "c"):
            self.device(name, MEM_NULL)
        r = self.dosesim("run", "--cycles", "1", "--csv", "a", "--svg", "b", "--report", "c")
        self.assertEqual(r.returncode, 0, r.stderr)
        for name in ("a", "b", "c"):
            self.assert_device(self.path(name), MEM_NULL)
        self.assert_no_temporaries()

    def test_a_full_device_says_no_space_and_exits_1(self):
        full = self.device("full", MEM_FULL)
        for option in ("--csv", "--svg", "--report"):
            r = self.dosesim("run", "--cycles", "1", option, "full")
            self.assertEqual(r.returncode, 1, (option, r.stderr))
            self.assertIn("dosesim: cannot write 'full': No space left on device\n", r.stderr)
            self.assert_device(full, MEM_FULL)
            self.assert_no_temporaries()

    def test_a_symbolic_link_is_followed_to_its_target(self):
        os.mkdir(self.path("data"))
        self.write("data/target.csv", "the old contents\n")
        os.chmod(self.path("data/target.csv"), 0o604)
        os.symlink(os.path.join("data", "target.csv"), self.path("link.csv"))
        r = self.dosesim("run", "--cycles", "1", "--csv", "link.csv")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertTrue(os.path.islink(self.path("link.csv")), "the link was replaced")
        self.assertEqual(os.readlink(self.path("link.csv")), os.path.join("data", "target.csv"))
        with open(self.path("data/target.csv")) as f:
            self.assertTrue(f.read().startswith(CSV_HEADER + "\n"))
        self.assertEqual(stat.S_IMODE(os.stat(self.path("data/target.csv")).st_mode), 0o604)
        self.assert_no_temporaries()
        self.assert_no_temporaries(self.path("data"))

    def test_a_link_to_the_standard_output_writes_to_it(self):
        # --csv /dev/stdout with stdout redirected to a file, through a link of the test's own
        os.symlink("/proc/self/fd/1", self.path("to-stdout"))
        with open(self.path("captured.txt"), "w") as out:
            r = subprocess.run([DOSESIM, "run", "--cycles", "1", "--csv", "to-stdout"], cwd=self.dir, stdout=out,
                               stderr=subprocess.PIPE, text=True, timeout=120)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(os.readlink(self.path("to-stdout")), "/proc/self/fd/1")
        with open(self.path("captured.txt")) as f:
            text = f.read()
        self.assertIn(CSV_HEADER + "\n", text)  # the CSV and the table, both in the file
        self.assertIn("hydraulic drive", text)
        self.assertGreater(text.count("\n"), 1000)
        self.assert_no_temporaries()

    def test_two_outputs_that_are_one_file_are_refused(self):
        self.write("out.svg", "old\n")
        os.symlink("out.svg", self.path("link.html"))
        r = self.dosesim("run", "--svg", "out.svg", "--report", "link.html")
        self.assertEqual(r.returncode, 2)
        self.assertEqual(r.stderr, "dosesim: --svg 'out.svg' and --report 'link.html' are the same file\n")
        self.assertEqual(sorted(os.listdir(self.dir)), ["link.html", "out.svg"])
        with open(self.path("out.svg")) as f:
            self.assertEqual(f.read(), "old\n")
        r = self.dosesim("run", "--csv", "out.csv", "--svg", "./out.csv")  # new, by two paths
        self.assertEqual(r.returncode, 2)
        self.assertEqual(r.stderr, "dosesim: --csv 'out.csv' and --svg './out.csv' are the same file\n")
        null = self.device("null", MEM_NULL)  # one device for two outputs is fine
        r = self.dosesim("run", "--cycles", "1", "--csv", "null", "--svg", "./null")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assert_device(null, MEM_NULL)

    def test_a_link_to_nothing_is_refused(self):
        os.symlink("missing.csv", self.path("link.csv"))
        r = self.dosesim("run", "--csv", "link.csv")
        self.assertEqual(r.returncode, 2)
        self.assertEqual(r.stderr, "dosesim: cannot write 'link.csv': a symbolic link to a file that does not exist\n")
        self.assertEqual(r.stdout, "")
        self.assertEqual(sorted(os.listdir(self.dir)), ["link.csv"])
        self.assertEqual(os.readlink(self.path("link.csv")), "missing.csv")

    def test_a_replaced_file_keeps_its_permissions(self):
        self.write("out.svg", "old\n")
        os.chmod(self.path("out.svg"), 0o640)
        r = self.dosesim("run", "--cycles", "1", "--svg", "out.svg")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(stat.S_IMODE(os.stat(self.path("out.svg")).st_mode), 0o640)

    def test_a_directory_is_a_usage_error(self):
        os.mkdir(self.path("outdir"))
        for option in ("--csv", "--svg", "--report"):
            r = self.dosesim("run", option, "outdir")
            self.assertEqual(r.returncode, 2, r.stderr)
            self.assertEqual(r.stderr, "dosesim: cannot write 'outdir': is a directory\n")
            self.assertEqual(r.stdout, "")
            self.assertEqual(os.listdir(self.dir), ["outdir"])
        os.symlink("outdir", self.path("dirlink"))
        r = self.dosesim("run", "--csv", "dirlink")
        self.assertEqual((r.returncode, r.stderr), (2, "dosesim: cannot write 'dirlink': is a directory\n"))


class FullDisk(TempDirTestCase):
    """A 64 KiB tmpfs, mounted for the test (root only): the temporary cannot be completed."""

    def setUp(self):
        super().setUp()
        self.mnt = self.path("small")
        os.mkdir(self.mnt)
        if os.geteuid() != 0 or not shutil.which("mount"):
            self.skipTest("mounting a tmpfs needs root")
        r = subprocess.run(["mount", "-t", "tmpfs", "-o", "size=64k", "tmpfs", self.mnt], capture_output=True)
        if r.returncode != 0:
            self.skipTest("cannot mount a tmpfs here: %s" % r.stderr.decode().strip())
        self.addCleanup(subprocess.run, ["umount", self.mnt], capture_output=True)

    def test_disk_full_says_no_space_left_exits_1_and_keeps_the_old_file(self):
        with open(os.path.join(self.mnt, "out.csv"), "w") as f:
            f.write("the good old file\n")
        for option in ("--csv", "--svg", "--report"):
            r = self.dosesim("run", "--cycles", "2", option, "small/out.csv")
            self.assertEqual(r.returncode, 1, (option, r.stderr))
            self.assertEqual(r.stderr.splitlines()[-1], "dosesim: cannot write 'small/out.csv': No space left on device")
            self.assertEqual(os.listdir(self.mnt), ["out.csv"])
            with open(os.path.join(self.mnt, "out.csv")) as f:
                self.assertEqual(f.read(), "the good old file\n")

    def test_the_other_outputs_are_still_written(self):
        r = self.dosesim("run", "--cycles", "2", "--csv", "small/out.csv", "--svg", "out.svg")
        self.assertEqual(r.returncode, 1, r.stderr)
        self.assertIn("No space left on device", r.stderr)
        with open(self.path("out.svg")) as f:
            self.assertIn("</svg>", f.read())


class Stdout(TempDirTestCase):
    def run_to(self, stdout, *args):
        return subprocess.run([DOSESIM, *args], cwd=self.dir, stdout=stdout, stderr=subprocess.PIPE, text=True,
                              timeout=300)

    def test_a_full_stdout_is_reported(self):
        path = self.path("full")
        try:
            os.mknod(path, 0o666 | stat.S_IFCHR, MEM_FULL)
        except PermissionError:
            self.skipTest("mknod needs root")
        for args in (("run", "--cycles", "1"), ("run", "--cycles", "1", "--json"), ("params",), ("--help",),
                     ("compare", "--cycles", "1")):
            with open(path, "w") as full:
                r = self.run_to(full, *args)
            self.assertEqual(r.returncode, 1, args)
            self.assertEqual(r.stderr, "dosesim: cannot write the standard output: No space left on device\n", args)

    def test_a_closed_stdout_is_reported(self):
        r = subprocess.run([DOSESIM, "params"], cwd=self.dir, stderr=subprocess.PIPE, text=True, timeout=60,
                           preexec_fn=lambda: os.close(1))
        self.assertEqual(r.returncode, 1)
        self.assertEqual(r.stderr, "dosesim: cannot write the standard output: Bad file descriptor\n")


if __name__ == "__main__":
    unittest.main()
