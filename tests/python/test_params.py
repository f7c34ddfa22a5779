"""Parameters: defaults, round trips, labels, the mapping view, and the library's refusals."""

import math
import unittest

import support
import dosing
from dosing import errors


def raw_message(drive, name, value):
    """What the C library itself says to dose_set / dose_set_string of a fresh model."""
    lib = support.lib()
    h = lib.dose_model_new(dosing.DRIVES[drive])
    try:
        if isinstance(value, str):
            rc = lib.dose_set_string(h, name.encode(), value.encode())
        else:
            rc = lib.dose_set(h, name.encode(), value)
        return rc, lib.dose_last_error(h).decode()
    finally:
        lib.dose_model_free(h)


def another_value(p, current):
    """A valid value different from the current one."""
    if p.kind == "enum":
        return p.labels[(p.labels.index(current) + 1) % len(p.labels)]
    if p.kind == "integer":
        return current + 1 if current + 1 <= p.max else current - 1
    for candidate in (current * 1.25, current + 1.0, (p.min + p.max) / 2.0, p.min * 2.0):
        ok_low = candidate > p.min if p.min_open else candidate >= p.min
        ok_high = candidate < p.max if p.max_open else candidate <= p.max
        if math.isfinite(candidate) and candidate != current and ok_low and ok_high:
            return candidate
    raise AssertionError("no other value for %s" % p.name)


class DefaultsTest(unittest.TestCase):
    def test_every_parameter_starts_at_its_documented_default(self):
        for drive in dosing.DRIVES:
            m = dosing.Model(drive)
            names = set()
            for p in dosing.parameters(drive):
                names.add(p.name)
                self.assertIn(drive, p.drives)
                self.assertEqual(m[p.name], p.default(drive), p.name)
                self.assertEqual(m.params[p.name].value, p.default(drive), p.name)
            self.assertEqual(set(m.params), names)

    def test_table_agrees_with_the_c_lookup(self):
        lib = support.lib()
        infos = dosing.parameters()
        self.assertEqual(len(infos), lib.dose_param_count())
        for p in infos:
            self.assertEqual(lib.dose_param_find(p.name.encode()), p.index)
        self.assertEqual(lib.dose_param_find(b"no.such"), errors.EUNKNOWN)

    def test_model_md_names_and_units(self):
        expected = {"dispenser.bore": "m", "motor.sync_speed": "rad/s", "spring.rate": "N/m",
                    "power.dead_volume": "m^3", "line.delivery_pressure": "Pa",
                    "cam.rise": "rad", "cycle.t_max": "s"}
        for name, unit in expected.items():
            self.assertEqual(dosing.param_info(name).unit, unit, name)
        self.assertEqual(dosing.param_info("pump.type").labels, ("vane", "gear"))
        self.assertEqual(dosing.param_info("cam.law").labels[:4], ("poly7", "poly5", "cycloidal", "harmonic"))
        self.assertEqual(dosing.param_info("solver.method").labels[0], "dopri5")
        self.assertEqual(dosing.param_info("pump.gear_teeth").kind, "integer")
        self.assertEqual(dosing.Model("hydraulic")["pump.gear_teeth"], 10)
        self.assertIsInstance(dosing.Model("hydraulic")["pump.gear_teeth"], int)
        self.assertEqual(dosing.Model("cam")["gear.ratio"], 15.0)
        self.assertEqual(dosing.Model("hydraulic")["gear.ratio"], 1.0)


class RoundTripTest(unittest.TestCase):
    def test_every_parameter_round_trips(self):
        for drive in dosing.DRIVES:
            m = dosing.Model(drive)
            for p in dosing.parameters(drive):
                value = another_value(p, m[p.name])
                m[p.name] = value
                self.assertEqual(m[p.name], value, p.name)
                self.assertEqual(m.params[p.name].value, value, p.name)

    def test_labels_and_indices(self):
        m = dosing.Model("cam")
        for index, label in enumerate(dosing.param_info("cam.law").labels):
            m["cam.law"] = label
            self.assertEqual(m["cam.law"], label)
            self.assertEqual(m.params["cam.law"].raw, float(index))
            m["cam.law"] = "poly7"
            m["cam.law"] = index
            self.assertEqual(m["cam.law"], label)
        m = dosing.Model("hydraulic", pump__type="vane")
        self.assertEqual(m["pump.type"], "vane")
        m["pump.type"] = 1
        self.assertEqual(m["pump.type"], "gear")

    def test_numbers_as_text_are_parsed_by_the_library(self):
        m = dosing.Model("hydraulic")
        m["dispenser.bore"] = "0.025"
        self.assertEqual(m["dispenser.bore"], 0.025)

    def test_constructor_forms(self):
        m = dosing.Model("cam", params={"dispenser.bore": 0.03, "cam.law": "poly5"},
                         dispenser__rod=0.01, cam__law="cycloidal")
        self.assertEqual(m.drive, "cam")
        self.assertEqual(m["dispenser.bore"], 0.03)
        self.assertEqual(m["dispenser.rod"], 0.01)
        self.assertEqual(m["cam.law"], "cycloidal")  # keywords after params
        m.update({"plunger.mass": 0.5}, spring__rate=1234.0)
        self.assertEqual((m["plunger.mass"], m["spring.rate"]), (0.5, 1234.0))
        with self.assertRaises(ValueError):
            dosing.Model("pneumatic")
        self.assertEqual(dosing.Model(dosing.DRIVES["cam"]).drive, "cam")

    def test_a_design_survives_as_a_dict(self):
        m = dosing.Model("hydraulic", pump__type="vane", line__delivery_pressure=7e6, plunger__stroke=0.015)
        design = m.as_dict()
        self.assertEqual(design["pump.type"], "vane")
        again = dosing.Model("hydraulic", params=design)
        self.assertEqual(again.as_dict(), design)

    def test_changing_a_parameter_moves_the_default_initial_state(self):
        m = dosing.Model("hydraulic")
        m["line.supply_pressure"] = 2e5
        self.assertEqual(m.state.p_disp, 2e5)


class ParamsViewTest(unittest.TestCase):
    def test_view_has_units_docs_bounds_defaults(self):
        m = dosing.Model("hydraulic")
        view = m.params
        self.assertIn("power.bore", view)
        self.assertNotIn("cam.rise", view)
        self.assertNotIn("cam.rise", dosing.Model("hydraulic").params)
        self.assertIn("cam.rise", dosing.Model("cam").params)
        self.assertNotIn("power.bore", dosing.Model("cam").params)
        bore = view["dispenser.bore"]
        self.assertEqual((bore.value, bore.default, bore.unit, bore.kind), (0.02, 0.02, "m", "real"))
        self.assertTrue(bore.doc)
        self.assertEqual((bore.min, bore.min_open, bore.max), (1e-4, False, 10.0))
        self.assertEqual(bore.bounds, "[0.0001, 10]")
        m["dispenser.bore"] = 0.03
        self.assertEqual(view["dispenser.bore"].value, 0.03)  # a live view
        self.assertEqual(view["dispenser.bore"].default, 0.02)
        self.assertEqual(view["pump.type"].labels, ("vane", "gear"))
        self.assertEqual(view["solver.rtol"].bounds, "[1e-12, 0.1]")
        with self.assertRaises(KeyError):
            view["cam.rise"]
        with self.assertRaises(KeyError):
            view["no.such"]
        table = view.table()
        self.assertEqual(len(table.splitlines()), len(view) + 1)
        self.assertIn("dispenser.bore", table)
        self.assertEqual(list(view)[0], dosing.parameters("hydraulic")[0].name)


class RefusalTest(unittest.TestCase):
    def assert_refused(self, drive, name, value, cls, code):
        m = dosing.Model(drive)
        before = m.get(name)
        with self.assertRaises(cls) as cm:
            m[name] = value
        err = cm.exception
        rc, message = raw_message(drive, name, value)
        self.assertEqual(err.code, code)
        self.assertEqual(rc, code)
        self.assertEqual(str(err), message)
        self.assertEqual(err.message, message)
        self.assertIn(name, message)
        self.assertEqual(err.parameter, name)
        self.assertIsInstance(err, errors.DoseError)
        self.assertEqual(m.get(name), before)  # a failed call changes nothing
        return message

    def test_out_of_bounds(self):
        message = self.assert_refused("hydraulic", "dispenser.bore", -1.0, dosing.InvalidParameterError,
                                      errors.ERANGE)
        self.assertIn("must be in [0.0001, 10]", message)
        self.assert_refused("hydraulic", "gear.ratio", 1e-310, dosing.InvalidParameterError, errors.ERANGE)
        self.assert_refused("cam", "cam.friction", 1.0, dosing.InvalidParameterError, errors.ERANGE)
        self.assert_refused("hydraulic", "solver.rtol", 0.5, ValueError, errors.ERANGE)

    def test_not_finite(self):
        message = self.assert_refused("hydraulic", "spring.rate", math.nan, dosing.InvalidParameterError,
                                      errors.EINVAL)
        self.assertIn("finite", message)
        self.assert_refused("hydraulic", "spring.rate", math.inf, dosing.InvalidParameterError, errors.EINVAL)

    def test_not_whole_and_bad_index(self):
        self.assertIn("whole", self.assert_refused("hydraulic", "pump.gear_teeth", 10.5,
                                                   dosing.InvalidParameterError, errors.ERANGE))
        message = self.assert_refused("hydraulic", "pump.type", 5, dosing.InvalidParameterError, errors.ERANGE)
        self.assertIn("vane", message)

    def test_unknown_label_and_name(self):
        message = self.assert_refused("cam", "cam.law", "spline", dosing.UnknownParameterError, errors.EUNKNOWN)
        self.assertIn("poly7", message)
        self.assert_refused("hydraulic", "dispenser.bore", "wide", dosing.InvalidParameterError, errors.EINVAL)
        m = dosing.Model("hydraulic")
        with self.assertRaises(dosing.UnknownParameterError) as cm:
            m["dispenser.boar"] = 0.02
        self.assertIsInstance(cm.exception, KeyError)
        self.assertEqual(str(cm.exception), raw_message("hydraulic", "dispenser.boar", 0.02)[1])
        self.assertIn("dispenser.boar", str(cm.exception))
        with self.assertRaises(KeyError):
            m["dispenser.boar"]
        self.assertIsNone(m.get("dispenser.boar"))
        with self.assertRaises(dosing.UnknownParameterError):
            dosing.Model("hydraulic", dispenser__boar=1.0)
        with self.assertRaises(TypeError):
            m["dispenser.bore"] = object()

    def test_inconsistent_parameters_are_named(self):
        m = dosing.Model("hydraulic")
        m["dispenser.rod"] = 0.03  # valid alone, not with bore = 0.02
        with self.assertRaises(dosing.InconsistentParametersError) as cm:
            m.validate()
        message = str(cm.exception)
        self.assertIn("dispenser.rod", message)
        self.assertIn("dispenser.bore", message)
        self.assertEqual(cm.exception.code, errors.EINCONSISTENT)
        with self.assertRaises(dosing.InconsistentParametersError) as cm:
            m.run_cycle()
        self.assertEqual(str(cm.exception), message)
        m["dispenser.bore"] = 0.04
        m.validate()

    def test_cam_phases_must_close(self):
        m = dosing.Model("cam", cam__rise=3.0)
        with self.assertRaises(dosing.InconsistentParametersError) as cm:
            m.run_cycle()
        for name in ("cam.rise", "cam.dwell_top", "cam.return", "cam.dwell_bottom"):
            self.assertIn(name, str(cm.exception))


class StringsAndTypes(unittest.TestCase):
    """What cannot reach C as the caller meant it is refused before it gets there."""

    def test_a_nul_in_a_name_is_a_value_error_and_sets_nothing(self):
        m = dosing.Model("hydraulic")
        before = m["dispenser.bore"]
        with self.assertRaises(ValueError) as cm:
            m["dispenser.bore\0x"] = 0.03
        self.assertIn("NUL", str(cm.exception))
        self.assertEqual(m["dispenser.bore"], before)
        with self.assertRaises(ValueError):
            m["dispenser.bore\0"]

    def test_a_nul_in_a_label_is_a_value_error_and_sets_nothing(self):
        m = dosing.Model("cam")
        with self.assertRaises(ValueError) as cm:
            m["cam.law"] = "poly5\0junk"
        self.assertIn("NUL", str(cm.exception))
        self.assertEqual(m["cam.law"], "poly7")
        with self.assertRaises(ValueError):
            m["dispenser.bore"] = "0.03\0"
        self.assertEqual(m["dispenser.bore"], 0.02)

    def test_a_name_that_is_not_a_string_is_a_type_error(self):
        m = dosing.Model("hydraulic")
        for name in (5, None, b"dispenser.bore", 2.5):
            with self.assertRaises(TypeError, msg=repr(name)):
                m[name] = 1
            with self.assertRaises(TypeError, msg=repr(name)):
                m[name]


if __name__ == "__main__":
    unittest.main()
