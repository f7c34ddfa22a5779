"""dosesim sweep and merge, and dosesim-mpi sweep (issue 16): the same rows, bit for bit, whatever
--jobs, --shard, interruption or MPI; every row equal to `dosesim run --set ... --json` of that design;
invalid, stalled and capped designs as rows; the journal, resume and merge refusals; the designs of
grids, Latin hypercubes and CSV files."""
import concurrent.futures
import csv
import json
import math
import os
import pty
import shutil
import signal
import subprocess
import time
import unittest

from cli_support import DOSESIM, TempDirTestCase, run_dosesim

DOSESIM_MPI = os.environ.get("DOSESIM_MPI", "")
MPIRUN = shutil.which("mpirun")

# The study of the "Done when": 1000 designs, 3 parameters, 2 cycles each.
STUDY = ["--vary", "dispenser.bore=0.016:0.024:10", "--vary", "line.delivery_pressure=3e6:8e6:10",
         "--vary", "motor.critical_slip=0.2:0.5:10", "--cycles", "2"]
VARIED = ["dispenser.bore", "line.delivery_pressure", "motor.critical_slip"]


def read_rows(path):
    with open(path, newline="", encoding="utf-8") as f:
        return list(csv.DictReader(f))


def read_bytes(path):
    with open(path, "rb") as f:
        return f.read()


def mpi_skip_reason():
    if not DOSESIM_MPI or not os.path.exists(DOSESIM_MPI):
        return "dosesim-mpi was not built (make builds it when mpicc is found: apt-get install libopenmpi-dev openmpi-bin)"
    if MPIRUN is None:
        return "mpirun not found (apt-get install openmpi-bin)"
    return None


def mpirun(ranks, *args, cwd):
    return subprocess.run([MPIRUN, "-np", str(ranks), "--oversubscribe", "--allow-run-as-root", DOSESIM_MPI, *args],
                          cwd=cwd, capture_output=True, text=True, timeout=600,
                          env=dict(os.environ, OMPI_MCA_rmaps_base_oversubscribe="1"))


class Identity(TempDirTestCase):
    """The 1000-design study: --jobs 1, --jobs 2, two shards merged, killed and resumed, mpirun -np 3."""

    def sweep(self, out, *extra):
        r = self.dosesim("sweep", *STUDY, "--out", out, *extra)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(r.stderr, "", "nothing on stderr when it is not a terminal")
        return read_bytes(self.path(out)), read_bytes(self.path(out + ".meta.json"))

    def kill_and_resume(self):
        out = "resumed.csv"
        p = subprocess.Popen([DOSESIM, "sweep", *STUDY, "--out", out, "--jobs", "2"], cwd=self.dir,
                             stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        journal = self.path(out + ".journal")
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline and p.poll() is None:
            if os.path.exists(journal) and read_bytes(journal).count(b"\n") > 150:
                break
            time.sleep(0.02)
        p.send_signal(signal.SIGKILL)
        p.wait()
        self.assertFalse(os.path.exists(self.path(out)), "killed before the end: no file yet")
        lines = read_bytes(journal).count(b"\n") - 1
        self.assertGreater(lines, 0)
        self.assertLess(lines, 1000, "the kill came too late to test a resume")
        # a crash in the middle of a line: the torn line is dropped and its design computed again
        with open(journal, "ab") as f:
            f.write(b"999 0badf00d 999,0.024,8e6,0.5,ok,,2,0")
        got = self.sweep(out, "--resume", "--jobs", "2")
        self.assertFalse(os.path.exists(journal), "the journal goes once the file is in place")
        return got

    def test_thousand_designs_are_the_same_file_every_way(self):
        start = time.monotonic()
        want = self.sweep("jobs1.csv", "--jobs", "1")
        self.assertEqual(self.sweep("jobs2.csv", "--jobs", "2"), want)
        self.sweep("part1.csv", "--shard", "1/2")
        self.sweep("part2.csv", "--shard", "2/2")
        r = self.dosesim("merge", "part2.csv", "part1.csv", "--out", "merged.csv")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual((read_bytes(self.path("merged.csv")), read_bytes(self.path("merged.csv.meta.json"))), want)
        self.assertEqual(self.kill_and_resume(), want)
        skip = mpi_skip_reason()
        if skip is None:
            r = mpirun(3, "sweep", *STUDY, "--out", "mpi.csv", cwd=self.dir)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertEqual((read_bytes(self.path("mpi.csv")), read_bytes(self.path("mpi.csv.meta.json"))), want)
        else:
            print("\nskipping the MPI part of the identity test: " + skip)
        rows = read_rows(self.path("jobs1.csv"))
        self.assertEqual([int(r["index"]) for r in rows], list(range(1000)))
        self.assertEqual(len({tuple(r[n] for n in VARIED) for r in rows}), 1000)
        self.assertTrue(all(r["status"] == "ok" for r in rows), [r for r in rows if r["status"] != "ok"][:1])
        self.each_row_equals_dosesim_run(rows)
        print("\n1000-design identity test: %.1f s" % (time.monotonic() - start))

    def each_row_equals_dosesim_run(self, rows):
        def run(row):
            sets = [a for n in VARIED for a in ("--set", "%s=%s" % (n, row[n]))]
            r = run_dosesim("run", *sets, "--cycles", "2", "--json")
            self.assertEqual(r.returncode, 0, r.stderr)
            return row, json.loads(r.stdout)["cycles"]

        with concurrent.futures.ThreadPoolExecutor(2) as pool:
            for row, cycles in pool.map(run, rows):
                for prefix, cycle in (("", cycles[-1]), ("first.", cycles[0])):
                    self.assertEqual(int(row[prefix + "flags"]), cycle["flag_bits"])
                    for key, value in cycle.items():
                        if key in ("cycle", "flags", "flag_bits"):
                            continue
                        # run --json writes null for a figure the drive does not have; the row
                        # keeps the library's 0 there
                        self.assertEqual(float(row[prefix + key]), 0.0 if value is None else float(value),
                                         "design %s, %s%s" % (row["index"], prefix, key))


class FailingDesigns(TempDirTestCase):
    def test_invalid_inconsistent_stalled_and_capped_designs_are_rows(self):
        r = self.dosesim("sweep", "--vary", "dispenser.rod=0.012,0.03,-1", "--vary", "friction.static=20,3000",
                         "--cycles", "2", "--out", "f.csv", "--quiet")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(r.stderr, "")
        rows = read_rows(self.path("f.csv"))
        by = {(row["dispenser.rod"], row["friction.static"]): row for row in rows}
        ok = by[("0.012", "20")]
        self.assertEqual((ok["status"], ok["message"], ok["cycles"]), ("ok", "", "2"))
        stalled = by[("0.012", "3000")]
        self.assertEqual(stalled["status"], "stalled")
        self.assertIn("cycle.t_max", stalled["message"])
        self.assertEqual(int(stalled["flags"]) & 1, 1)
        self.assertGreater(float(stalled["v_delivered"]), 0.0, "what was computed is kept")
        inconsistent = by[("0.03", "20")]
        self.assertEqual(inconsistent["status"], "invalid")
        self.assertIn("dispenser.rod", inconsistent["message"])
        self.assertEqual(inconsistent["duration"], "")
        bad = by[("-1", "20")]
        self.assertEqual(bad["status"], "invalid")
        self.assertIn("dispenser.rod", bad["message"])
        self.assertEqual(len(rows), 6)

    def test_the_step_cap_stops_a_design_and_says_so(self):
        r = self.dosesim("sweep", "--vary", "dispenser.bore=0.02", "--cycles", "3", "--max-steps", "900",
                         "--out", "cap.jsonl")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("1 of 1 designs did not run to the end", r.stderr)
        with open(self.path("cap.jsonl")) as f:
            row = json.loads(f.readline())
        self.assertEqual(row["status"], "step_cap")
        self.assertIn("step cap of 900 steps", row["message"])
        self.assertEqual(row["cycles"], 1, "the first cycle takes some 600 steps, the second hits the cap")
        attempted = row["first.nsteps"] + row["first.nrejected"] + row["nsteps"] + row["nrejected"]
        self.assertLessEqual(attempted, 900)
        self.assertGreater(attempted, 850, "the second cycle ran until the cap")


class Journal(TempDirTestCase):
    def interrupted(self, out, args):
        """A journal of the study with two rows done, as a kill would leave it."""
        r = self.dosesim("sweep", *args, "--out", "full.csv", "--quiet")
        self.assertEqual(r.returncode, 0, r.stderr)
        # the journal of the same study: run it and stop it at once with SIGINT
        p = subprocess.Popen([DOSESIM, "sweep", *args, "--out", out, "--jobs", "1"], cwd=self.dir,
                             stderr=subprocess.DEVNULL)
        journal = self.path(out + ".journal")
        while p.poll() is None and not (os.path.exists(journal) and read_bytes(journal).count(b"\n") >= 3):
            time.sleep(0.005)
        p.send_signal(signal.SIGINT)
        p.wait()
        return journal

    ARGS = ["--vary", "dispenser.bore=0.016:0.024:200", "--cycles", "1"]

    def test_sigint_then_resume_gives_the_uninterrupted_file(self):
        journal = self.interrupted("s.csv", self.ARGS)
        if not os.path.exists(journal):
            self.skipTest("the sweep ended before the signal")
        self.assertFalse(os.path.exists(self.path("s.csv")))
        r = self.dosesim("sweep", *self.ARGS, "--out", "s.csv")
        self.assertEqual(r.returncode, 2)
        self.assertIn("--resume", r.stderr)
        # a row garbled on the disk fails its checksum: dropped, and its design computed again
        with open(journal, "rb") as f:
            lines = f.readlines()
        lines[1] = lines[1].replace(b",ok,", b",OK,")
        self.assertNotEqual(lines[1], read_bytes(journal).splitlines(True)[1])
        with open(journal, "wb") as f:
            f.writelines(lines)
        r = self.dosesim("sweep", *self.ARGS, "--out", "s.csv", "--resume")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(read_bytes(self.path("s.csv")), read_bytes(self.path("full.csv")))

    def test_resume_against_another_study_is_refused(self):
        journal = self.interrupted("s.csv", self.ARGS)
        if not os.path.exists(journal):
            self.skipTest("the sweep ended before the signal")
        before = read_bytes(journal)
        for other in (["--vary", "dispenser.bore=0.016:0.025:200", "--cycles", "1"],
                      self.ARGS + ["--set", "line.delivery_pressure=7e6"],
                      ["--vary", "dispenser.bore=0.016:0.024:200", "--cycles", "2"]):
            r = self.dosesim("sweep", *other, "--out", "s.csv", "--resume")
            self.assertEqual(r.returncode, 2, other)
            self.assertIn("journal of a different study", r.stderr)
            self.assertEqual(read_bytes(journal), before, "a refused resume leaves the journal alone")
        self.assertFalse(os.path.exists(self.path("s.csv")))

    def test_resume_of_a_finished_sweep_does_nothing(self):
        self.assertEqual(self.dosesim("sweep", *self.ARGS, "--out", "done.csv", "--quiet").returncode, 0)
        before = os.stat(self.path("done.csv")).st_mtime_ns
        r = self.dosesim("sweep", *self.ARGS, "--out", "done.csv", "--resume")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("holds this study complete already; nothing to do", r.stderr)
        self.assertEqual(os.stat(self.path("done.csv")).st_mtime_ns, before)
        self.assertEqual(sorted(os.listdir(self.dir)), ["done.csv", "done.csv.meta.json"])
        r = self.dosesim("sweep", *self.ARGS[:-1], "2", "--out", "done.csv", "--resume", "--quiet")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertNotEqual(os.stat(self.path("done.csv")).st_mtime_ns, before, "another study is computed")

    def test_a_foreign_file_in_the_journals_place_is_not_touched(self):
        self.write("x.csv.journal", "my notes\n")
        r = self.dosesim("sweep", *self.ARGS, "--out", "x.csv", "--resume")
        self.assertEqual(r.returncode, 2)
        self.assertIn("not the journal of a dosesim sweep", r.stderr)
        with open(self.path("x.csv.journal")) as f:
            self.assertEqual(f.read(), "my notes\n")


class Merge(TempDirTestCase):
    ARGS = ["--vary", "dispenser.bore=0.016:0.024:7", "--cycles", "1", "--quiet"]

    def shards(self, m, *extra):
        for k in range(1, m + 1):
            r = self.dosesim("sweep", *self.ARGS, *extra, "--shard", "%d/%d" % (k, m), "--out", "p%d.jsonl" % k)
            self.assertEqual(r.returncode, 0, r.stderr)

    def test_three_shards_merge_into_the_whole_study(self):
        self.shards(3)
        self.assertEqual(self.dosesim("sweep", *self.ARGS, "--out", "all.jsonl").returncode, 0)
        r = self.dosesim("merge", "p3.jsonl", "p1.jsonl", "p2.jsonl", "--out", "m.jsonl")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(read_bytes(self.path("m.jsonl")), read_bytes(self.path("all.jsonl")))
        self.assertEqual(read_bytes(self.path("m.jsonl.meta.json")), read_bytes(self.path("all.jsonl.meta.json")))
        with open(self.path("p2.jsonl")) as f:
            self.assertEqual([json.loads(line)["index"] for line in f], [1, 4])

    def test_a_missing_shard_or_another_study_is_refused(self):
        self.shards(3)
        r = self.dosesim("merge", "p1.jsonl", "p2.jsonl", "--out", "m.jsonl")
        self.assertEqual(r.returncode, 2)
        self.assertIn("lack 2 of the study's 7 designs (the first: design 2)", r.stderr)
        os.rename(self.path("p3.jsonl"), self.path("keep.jsonl"))
        os.rename(self.path("p3.jsonl.meta.json"), self.path("keep.jsonl.meta.json"))
        self.shards(3, "--set", "line.delivery_pressure=7e6")
        r = self.dosesim("merge", "p1.jsonl", "p2.jsonl", "keep.jsonl", "--out", "m.jsonl")
        self.assertEqual(r.returncode, 2)
        self.assertIn("belongs to another study", r.stderr)
        self.assertFalse(os.path.exists(self.path("m.jsonl")))

    def test_a_part_cut_short_is_refused(self):
        self.shards(2)
        with open(self.path("p1.jsonl"), "rb") as f:
            lines = f.readlines()
        with open(self.path("p1.jsonl"), "wb") as f:
            f.writelines(lines[:-1])
        r = self.dosesim("merge", "p1.jsonl", "p2.jsonl", "--out", "m.jsonl")
        self.assertEqual(r.returncode, 2)
        self.assertIn("the part is damaged", r.stderr)


class Designs(TempDirTestCase):
    def test_grid_values_order_and_log_axis(self):
        r = self.dosesim("sweep", "--vary", "dispenser.bore=0.01:0.03:3", "--vary",
                         "line.delivery_pressure=1e6:1e8:3:log", "--cycles", "1", "--out", "g.csv")
        self.assertEqual(r.returncode, 0, r.stderr)
        rows = read_rows(self.path("g.csv"))
        got = [(float(row["dispenser.bore"]), float(row["line.delivery_pressure"])) for row in rows]
        want = [(b, p) for b in (0.01, 0.02, 0.03) for p in (1e6, 1e7, 1e8)]
        for (gb, gp), (wb, wp) in zip(got, want):
            self.assertEqual(gb, wb)
            self.assertAlmostEqual(gp / wp, 1.0, places=14)

    def test_latin_hypercube_fills_every_stratum_once(self):
        args = ["--lhs", "50", "--seed", "7", "--vary", "dispenser.bore=0.016:0.024",
                "--vary", "line.delivery_pressure=1e6:1e7:log", "--cycles", "1", "--quiet"]
        self.assertEqual(self.dosesim("sweep", *args, "--out", "a.csv").returncode, 0)
        self.assertEqual(self.dosesim("sweep", *args, "--out", "b.csv").returncode, 0)
        self.assertEqual(read_bytes(self.path("a.csv")), read_bytes(self.path("b.csv")))
        rows = read_rows(self.path("a.csv"))
        self.assertEqual(len(rows), 50)
        bore = sorted(int((float(r["dispenser.bore"]) - 0.016) / 0.008 * 50) for r in rows)
        self.assertEqual(bore, list(range(50)))
        pressure = sorted(int(math.log(float(r["line.delivery_pressure"]) / 1e6) / math.log(10) * 50) for r in rows)
        self.assertEqual(pressure, list(range(50)))
        other = args[:3] + ["8"] + args[4:]
        self.assertEqual(self.dosesim("sweep", *other, "--out", "c.csv").returncode, 0)
        self.assertNotEqual(read_rows(self.path("c.csv")), rows)

    def test_designs_from_a_spreadsheet_export(self):
        self.write("d.csv", "\ufeff\r\n\r\ndispenser.bore;\"pump.type\"\r\n0.018;vane\r\n\r\n 0.02 ;\"gear\"\r\n")
        r = self.dosesim("sweep", "--designs", "d.csv", "--cycles", "1", "--out", "o.csv")
        self.assertEqual(r.returncode, 0, r.stderr)
        rows = read_rows(self.path("o.csv"))
        self.assertEqual([(row["dispenser.bore"], row["pump.type"], row["status"]) for row in rows],
                         [("0.018", "vane", "ok"), ("0.02", "gear", "ok")])
        run = run_dosesim("run", "--set", "dispenser.bore=0.018", "--set", "pump.type=vane", "--cycles", "1", "--json")
        self.assertEqual(float(rows[0]["v_delivered"]), json.loads(run.stdout)["cycles"][0]["v_delivered"])

    def test_design_file_errors_name_the_place(self):
        cases = [("\nnosuch.param\n1\n", "d.csv:2: unknown parameter 'nosuch.param'"),
                 ("dispenser.bore,\n1,2\n", "d.csv:1: unknown parameter ''"),
                 ("dispenser.bore,dispenser.rod\n0.02\n", "d.csv:2: 1 fields, the header has 2 columns"),
                 ("dispenser.bore\n\"0.02\n", "a quoted field is not closed"),
                 ("dispenser.bore\n", "no designs under the header"),
                 ("power.bore\n0.04\n", "not a parameter of the cam drive")]
        for text, message in cases:
            self.write("d.csv", text)
            r = self.dosesim("sweep", "--drive", "cam", "--designs", "d.csv", "--out", "o.csv")
            self.assertEqual(r.returncode, 2, text)
            self.assertIn(message, r.stderr)
            self.assertEqual(len(r.stderr.strip().splitlines()), 1)
            self.assertFalse(os.path.exists(self.path("o.csv")))

    def test_usage_errors(self):
        cases = [(["--vary", "dispenser.bore=0.01:0.02", "--out", "o.csv"], "needs N points"),
                 (["--vary", "dispenser.bore=a:0.02:3", "--out", "o.csv"], "'a' is not a number"),
                 (["--vary", "dispenser.bore=0:0.02:3:log", "--out", "o.csv"], "needs LO > 0"),
                 (["--vary", "dispenser.bore=0.01,0.02", "--out", "o.txt"], "must end in .csv or .jsonl"),
                 (["--vary", "dispenser.bore=0.01,0.02"], "needs --out"),
                 (["--out", "o.csv"], "sweep needs designs"),
                 (["--lhs", "5", "--vary", "dispenser.bore=1,2", "--out", "o.csv"], "--lhs takes ranges"),
                 (["--vary", "nosuch=1,2", "--out", "o.csv"], "unknown parameter 'nosuch'"),
                 (["--vary", "dispenser.bore=1,2", "--shard", "3/2", "--out", "o.csv"], "1 <= K <= M"),
                 (["--vary", "dispenser.bore=1,2", "--shard", "3/3", "--out", "o.csv"], "none in this part"),
                 (["--vary", "dispenser.bore=1,2", "--jobs", "0", "--out", "o.csv"], "--jobs '0'")]
        for args, message in cases:
            r = self.dosesim("sweep", *args)
            self.assertEqual(r.returncode, 2, args)
            self.assertIn(message, r.stderr, args)
            self.assertEqual(os.listdir(self.dir), [], "nothing written")


class Output(TempDirTestCase):
    def test_units_in_the_side_file_and_jsonl_matches_csv(self):
        args = ["--vary", "dispenser.bore=0.018,0.02", "--cycles", "2", "--quiet"]
        self.assertEqual(self.dosesim("sweep", *args, "--out", "o.csv").returncode, 0)
        self.assertEqual(self.dosesim("sweep", *args, "--out", "o.jsonl").returncode, 0)
        with open(self.path("o.csv.meta.json")) as f:
            meta = json.load(f)
        units = {c["name"]: c["unit"] for c in meta["columns"]}
        self.assertEqual((units["dispenser.bore"], units["duration"], units["first.v_delivered"],
                          units["p_disp_max"], units["volumetric_efficiency"], units["motor_torque_max"]),
                         ("m", "s", "m^3", "Pa", "1", "N*m"))
        rows = read_rows(self.path("o.csv"))
        self.assertEqual(list(rows[0].keys()), [c["name"] for c in meta["columns"]])
        self.assertEqual((meta["designs"], meta["shard"], meta["rows"], meta["cycles"]), (2, "1/1", 2, 2))
        with open(self.path("o.jsonl")) as f:
            lines = [json.loads(line) for line in f]
        for row, obj in zip(rows, lines):
            self.assertEqual(list(obj.keys()), list(row.keys()))
            for key, value in obj.items():
                if isinstance(value, (int, float)):
                    self.assertEqual(float(row[key]), float(value), key)

    def test_progress_on_a_terminal_only(self):
        args = [DOSESIM, "sweep", "--vary", "dispenser.bore=0.016:0.024:12", "--cycles", "1", "--out",
                os.path.join(self.dir, "o.csv")]
        try:
            master, slave = pty.openpty()
        except OSError as e:  # a chroot or container without /dev/pts: no terminal to test on
            self.skipTest("no pseudo-terminal here (%s)" % e)
        p = subprocess.Popen(args, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL, stderr=slave)
        os.close(slave)
        seen = b""
        while True:
            try:
                chunk = os.read(master, 4096)
            except OSError:
                break
            if not chunk:
                break
            seen += chunk
        p.wait()
        os.close(master)
        self.assertEqual(p.returncode, 0)
        self.assertIn(b"12/12 designs", seen)
        self.assertIn(b"/s, 0 failed", seen)
        r = self.dosesim("sweep", "--vary", "dispenser.bore=0.016:0.024:12", "--cycles", "1", "--out", "o2.csv")
        self.assertEqual(r.stderr, "")


@unittest.skipIf(mpi_skip_reason() is not None, mpi_skip_reason() or "")
class Mpi(TempDirTestCase):
    def test_one_two_and_three_ranks_and_failing_designs(self):
        args = ["--vary", "dispenser.rod=0.012,0.03", "--vary", "friction.static=20,3000", "--vary",
                "dispenser.bore=0.018:0.022:5", "--cycles", "1", "--quiet"]
        self.assertEqual(self.dosesim("sweep", *args, "--out", "t.csv").returncode, 0)
        want = read_bytes(self.path("t.csv"))
        for ranks in (1, 2, 3):
            r = mpirun(ranks, "sweep", *args, "--out", "m%d.csv" % ranks, cwd=self.dir)
            self.assertEqual(r.returncode, 0, r.stderr)
            self.assertEqual(read_bytes(self.path("m%d.csv" % ranks)), want, ranks)

    def test_usage_error_said_once(self):
        r = mpirun(3, "sweep", "--vary", "nosuch=1,2", "--out", "x.csv", cwd=self.dir)
        self.assertNotEqual(r.returncode, 0)
        self.assertEqual(r.stderr.count("unknown parameter 'nosuch'"), 1, r.stderr)


class Requirements(TempDirTestCase):
    """sweep --require: a margin column per requirement and feasible, as optimize's log and
    run --require judge a design; --report writes the study's report."""

    def test_margins_and_verdict_agree_with_run_require(self):
        self.write("req.txt", "duration <= 1.6\np_disp_max <= 7e6\ndose_spread <= 0.01  # between the cycles\n")
        r = self.dosesim("sweep", "--vary", "line.delivery_pressure=4e6:9e6:3", "--cycles", "2", "--out", "s.csv",
                         "--require", "req.txt", "--report", "s.html", "--quiet")
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(self.path("s.csv"), newline="") as f:
            rows = list(csv.DictReader(f))
        self.assertEqual(list(rows[0])[-4:], ["duration <= 1.6", "p_disp_max <= 7e6", "dose_spread <= 0.01", "feasible"])
        for row in rows:
            self.assertAlmostEqual(float(row["duration <= 1.6"]), 1.6 - float(row["duration"]), delta=1e-12)
            self.assertAlmostEqual(float(row["p_disp_max <= 7e6"]), 7e6 - float(row["p_disp_max"]), delta=1e-6)
            met = all(float(row[k]) >= 0 for k in ("duration <= 1.6", "p_disp_max <= 7e6", "dose_spread <= 0.01"))
            self.assertEqual(row["feasible"], "1" if met and row["status"] == "ok" else "0")
        # the 9 MPa design exceeds the pressure limit: it is infeasible, the 4 MPa one is not
        self.assertEqual([row["feasible"] for row in rows][0], "1")
        self.assertEqual([row["feasible"] for row in rows][2], "0")
        # the same verdict as run --require gives for that design
        r = self.dosesim("run", "--cycles", "2", "--set", "line.delivery_pressure=9e6", "--require", "req.txt")
        self.assertEqual(r.returncode, 4)
        with open(self.path("s.html"), encoding="utf-8") as f:
            html = f.read()
        self.assertIn('id="heatmap"', html)
        self.assertIn("line.delivery_pressure", html)

    def test_report_needs_a_csv_and_requirements_change_the_study(self):
        self.write("req.txt", "duration <= 1.6\n")
        r = self.dosesim("sweep", "--vary", "dispenser.bore=0.018,0.02", "--out", "s.jsonl", "--report", "s.html")
        self.assertEqual(r.returncode, 2)
        self.assertIn("--report needs --out FILE.csv", r.stderr)
        fingerprints = []
        for extra in ([], ["--require", "req.txt"]):
            r = self.dosesim("sweep", "--vary", "dispenser.bore=0.018,0.02", "--cycles", "1", "--out", "s.csv",
                             "--quiet", *extra)
            self.assertEqual(r.returncode, 0, r.stderr)
            with open(self.path("s.csv.meta.json")) as f:
                fingerprints.append(json.load(f)["study"])
        # the requirements make columns: a resume or merge must not mix rows with and without them
        self.assertNotEqual(fingerprints[0], fingerprints[1])

if __name__ == "__main__":
    unittest.main()
