"""dosesim run --csv: the time series parses, has the declared columns and is sampled as asked."""
import csv
import json
import math
import os
import unittest

from cli_support import CSV_COLUMNS, TempDirTestCase


def read_csv(path):
    with open(path, newline="", encoding="ascii") as f:
        rows = list(csv.reader(f))
    return rows[0], [[float(v) for v in row] for row in rows[1:]]


class CsvSampling(TempDirTestCase):
    def run_csv(self, *args):
        r = self.dosesim("run", "--csv", "series.csv", "--json", *args)
        self.assertEqual(r.returncode, 0, r.stderr)
        header, rows = read_csv(self.path("series.csv"))
        return json.loads(r.stdout), header, rows

    def check_grid(self, doc, rows, dt):
        """Every multiple of dt in the run is a row; the other rows are events (mode/valve changes)."""
        t = [row[0] for row in rows]
        self.assertEqual(t, sorted(t), "time must not go back")
        end = sum(c["duration"] for c in doc["cycles"])
        self.assertAlmostEqual(t[-1], end, delta=1e-9)
        self.assertEqual(t[0], 0.0)
        on_grid = set()
        events = 0
        for ti in t:
            k = round(ti / dt)
            if abs(ti - k * dt) <= 1e-9 * max(1.0, ti):
                on_grid.add(k)
            else:
                events += 1
        self.assertEqual(on_grid, set(range(0, math.floor(end / dt + 1e-9) + 1)),
                         "a grid sample is missing or extra")
        # events: the library's mode changes and valve switchings, a handful per cycle
        self.assertGreater(events, 0)
        self.assertLess(events, 0.1 * len(on_grid))

    def test_header_declares_named_columns_with_units(self):
        _, header, rows = self.run_csv("--cycles", "1")
        self.assertEqual(header, CSV_COLUMNS)
        self.assertTrue(all(len(row) == len(CSV_COLUMNS) for row in rows))

    def test_default_sampling_is_half_a_millisecond_plus_events(self):
        doc, _, rows = self.run_csv("--cycles", "2")
        self.check_grid(doc, rows, 0.5e-3)

    def test_sample_option(self):
        doc, _, rows = self.run_csv("--cycles", "1", "--drive", "cam", "--sample", "0.002")
        self.check_grid(doc, rows, 0.002)

    def test_values_are_physical(self):
        doc, _, rows = self.run_csv("--cycles", "1")
        stroke = 0.020
        cols = {name.split(" ")[0]: i for i, name in enumerate(CSV_COLUMNS)}
        for row in rows:
            self.assertGreaterEqual(row[cols["x"]], -1e-12)
            self.assertLessEqual(row[cols["x"]], stroke + 1e-12)
            self.assertIn(row[cols["mode"]], (0.0, 1.0, 2.0, 3.0, 4.0))
            self.assertIn(row[cols["u"]], (0.0, 1.0))
            self.assertGreaterEqual(row[cols["Q1"]], 0.0)
            self.assertGreaterEqual(row[cols["Q2"]], 0.0)
        # the plunger reaches the top stop (mode 4) and the delivered volume integrates Q1
        self.assertIn(4.0, [row[cols["mode"]] for row in rows])
        self.assertAlmostEqual(max(row[cols["x"]] for row in rows), stroke, places=9)
        delivered = sum(0.5 * (a[cols["Q1"]] + b[cols["Q1"]]) * (b[0] - a[0]) for a, b in zip(rows, rows[1:]))
        self.assertAlmostEqual(delivered / doc["cycles"][0]["v_delivered"], 1.0, delta=0.01)

    def test_numbers_are_the_shortest_text_of_the_exact_double(self):
        def significant(text):
            mantissa = text.lower().lstrip("-").split("e")[0].replace(".", "")
            return mantissa.strip("0") or "0"

        self.run_csv("--cycles", "1", "--sample", "0")
        with open(self.path("series.csv")) as f:
            rows = [line.split(",")[:-1] for line in f.read().splitlines()[1:]]
        self.assertGreater(len(rows), 100)
        for row in rows:
            for text in row:
                # Python's repr is the shortest text that reads back as the same double
                self.assertEqual(significant(text), significant(repr(float(text))), text)

    def test_no_temporary_file_is_left(self):
        self.run_csv("--cycles", "1")
        self.assertEqual(sorted(os.listdir(self.dir)), ["series.csv"])


if __name__ == "__main__":
    unittest.main()
