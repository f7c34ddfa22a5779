"""dosing.expr on the cases of tests/expr_cases.txt, the very cases the command line's reader is tested on
(tests/test_cli_expr.c): the same values, the same errors at the same columns."""
import math
import os
import unittest

from support import ROOT

from dosing import expr

NAMES = {"a": 2.0, "b": 3.0, "c": -4.0, "v_delivered": 6e-6, "duration": 0.5, "p_disp_max": 12e6,
         "dose_error": 0.01, "first.v_delivered": 5e-6}


def cases():
    with open(os.path.join(ROOT, "tests", "expr_cases.txt"), encoding="utf-8") as f:
        for number, line in enumerate(f, 1):
            line = line.rstrip("\n")
            if line and not line.startswith("#"):
                yield number, line.split("\t")


class SharedCases(unittest.TestCase):
    def test_every_case(self):
        checked = 0
        for number, (kind, text, *expect) in cases():
            with self.subTest(line=number, text=text):
                if kind == "value":
                    got = expr.parse(text, NAMES)(NAMES)
                    want = float(expect[0])
                    if math.isinf(want):
                        self.assertEqual(got, want)
                    else:
                        self.assertAlmostEqual(got, want, delta=1e-15 * max(abs(want), 1e-300))
                elif kind in ("error", "cerror"):
                    read = expr.parse if kind == "error" else expr.parse_constraint
                    with self.assertRaises(expr.ExpressionError) as caught:
                        read(text, NAMES)
                    message = str(caught.exception)
                    self.assertTrue(message.startswith("column %s: " % expect[0]), message)
                    self.assertIn(expect[1], message)
                    self.assertEqual(caught.exception.column, int(expect[0]))
                elif kind == "met":
                    c = expr.parse_constraint(text, NAMES)
                    margin = c.margin(NAMES)
                    self.assertAlmostEqual(margin, float(expect[0]), delta=1e-15 * max(abs(float(expect[0])), 1e-300))
                    self.assertEqual(c.met(margin), expect[1] == "1")
                else:
                    self.fail("line %d: not a case" % number)
                checked += 1
        self.assertGreater(checked, 50)

    def test_uses_names_the_first_column(self):
        e = expr.parse("1 + b*a + a", NAMES)
        self.assertEqual((e.uses("a"), e.uses("b"), e.uses("c")), (7, 5, 0))

    def test_nan_is_never_met_and_wins_min(self):
        values = dict(NAMES, a=math.nan)
        self.assertTrue(math.isnan(expr.parse("min(b, a)", NAMES)(values)))
        c = expr.parse_constraint("a <= 1e300", NAMES)
        self.assertFalse(c.met(c.margin(values)))

    def test_deep_nesting_is_refused(self):
        with self.assertRaisesRegex(expr.ExpressionError, "nests more than 64"):
            expr.parse("(" * 100 + "a" + ")" * 100, NAMES)
        self.assertEqual(expr.parse("+".join(["a"] * 120 + ["b"]), NAMES)(NAMES), 243.0)


if __name__ == "__main__":
    unittest.main()
