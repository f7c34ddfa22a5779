"""dosesim --report: one well-formed, self-contained HTML file with everything a designer needs."""
import re
import unittest
import xml.etree.ElementTree as ET

from cli_support import DRIVE_HYDRAULIC, TempDirTestCase, library_version, params


def all_text(element):
    return " ".join("".join(element.itertext()).split())


class Report(TempDirTestCase):
    def report(self, *args, expect=0):
        r = self.dosesim(*args, "--report", "report.html")
        self.assertEqual(r.returncode, expect, r.stderr)
        with open(self.path("report.html"), encoding="utf-8") as f:
            html = f.read()
        return html, ET.fromstring(html)  # raises if not well-formed

    def assert_self_contained(self, html, root):
        self.assertNotIn("http:", html)
        self.assertNotIn("https:", html)
        # one inline script at most: the run's mechanism animation, with no source outside the page
        self.assertLessEqual(html.count("<script"), 1)
        self.assertNotRegex(html, r"<script[^>]*src")
        self.assertNotIn("<link", html)
        self.assertNotIn("@import", html)
        self.assertNotRegex(html, r"url\(")
        for e in root.iter():
            self.assertIsNone(e.get("src"), f"<{e.tag} src=...>")
            href = e.get("href")
            self.assertTrue(href is None or href.startswith("#"), f"<{e.tag} href={href}>")

    def test_run_report(self):
        html, root = self.report("run", "--cycles", "2")
        self.assertTrue(html.startswith("<!DOCTYPE html>"))
        self.assert_self_contained(html, root)
        self.assertEqual(root.tag, "html")
        text = all_text(root)
        self.assertIn(library_version(), text)
        for heading in ("Warnings", "Cycle figures", "Time histories", "Parameters"):
            self.assertIn(heading, [all_text(h) for h in root.iter("h2")])
        # the figure is inline, with its panels; the mechanism's animation is the other drawing
        svgs = list(root.iter("svg"))
        self.assertEqual(len(svgs), 2)
        self.assertEqual([s.get("id") for s in svgs], ["mechanism", None])
        self.assertEqual(len([g for g in svgs[1].iter("g") if g.get("class") == "panel"]), 7)
        self.assertEqual({e.get("id") for e in svgs[0].iter() if e.get("id", "").startswith("valve-")},
                         {"valve-supply", "valve-delivery"})
        # the parameter table: every parameter of the hydraulic drive, with its unit
        table = next(t for t in root.iter("table") if t.get("class") == "parameters")
        rows = {all_text(tr.find("td")): [all_text(td) for td in tr.findall("td")] for tr in table.iter("tr")
                if tr.find("td") is not None}
        for p in params():
            if p.drives & (1 << DRIVE_HYDRAULIC):
                self.assertIn(p.name.decode(), rows)
        # engineering units, the SI value beside: [name, unit, value, SI, default, set in, description]
        self.assertEqual(rows["dispenser.bore"][1:5], ["mm", "20", "0.02 m", "20"])
        self.assertEqual(rows["line.delivery_pressure"][1:4], ["MPa", "6", "6e+06 Pa"])
        self.assertEqual(rows["motor.sync_speed"][1:3], ["rpm", "1500"])
        self.assertEqual(rows["dispenser.dead_volume"][1:4], ["mL", "2", "2e-06 m³"])
        self.assertEqual(rows["dispenser.wall_modulus"][1:3], ["GPa", "200"])
        self.assertEqual(rows["motor.breakdown_torque"][1:4], ["N·m", "5.7", ""])  # already SI: no second value
        self.assertEqual(rows["valve.supply_conductance"][1], "m⁴/(s·√N)")
        self.assertEqual(rows["pump.type"][1:4], ["", "gear", ""])
        # the cycle figures: one column per cycle, rows with units
        figures = next(t for t in root.iter("table") if t.get("class") == "figures")
        head = [all_text(th) for th in figures.iter("th")]
        self.assertEqual(head[2:], ["cycle 1", "cycle 2"])
        units = {all_text(tr.findall("td")[0]): all_text(tr.findall("td")[1]) for tr in figures.iter("tr")
                 if tr.find("td") is not None}
        self.assertEqual(units["Cycle duration"], "ms")
        self.assertEqual(units["Volume delivered V_out"], "mL")
        self.assertEqual(units["Dispenser pressure, max"], "MPa")
        self.assertNotIn("Stiffness", text)  # the default stiff method trips no stiffness warning
        # DOPRI5 on the default design is stiff (docs/model.md section 9): the report says so
        _, explicit = self.report("run", "--cycles", "1", "--method", "dopri5")
        self.assertIn("Stiffness", all_text(explicit))

    def test_set_parameters_say_where_they_came_from(self):
        cfg = self.write("pump.ini", "[line]\ndelivery_pressure = 5e6\n")
        _, root = self.report("run", "--cycles", "1", "--config", cfg, "--set", "plunger.mass=2")
        table = next(t for t in root.iter("table") if t.get("class") == "parameters")
        rows = {all_text(tr.find("td")): tr for tr in table.iter("tr") if tr.find("td") is not None}
        self.assertEqual(rows["line.delivery_pressure"].get("class"), "changed")
        self.assertIn(cfg + ":2", all_text(rows["line.delivery_pressure"]))
        self.assertIn("--set", all_text(rows["plunger.mass"]))
        self.assertIsNone(rows["dispenser.bore"].get("class"))

    def test_pressure_angle_warning(self):
        # a small base circle makes the cam steep: the pressure angle goes over 30 degrees
        _, root = self.report("run", "--drive", "cam", "--cycles", "1", "--set", "cam.base_radius=0.005")
        items = [li for li in root.iter("li")]
        angle = [li for li in items if li.get("class") == "pressure_angle"]
        self.assertEqual(len(angle), 1, [all_text(li) for li in items])
        self.assertRegex(all_text(angle[0]), r"max \|α\| = \d+\.\d\d° is over 30°")

    def test_many_cycles_show_the_first_and_last_five(self):
        _, root = self.report("run", "--drive", "cam", "--cycles", "12", "--sample", "0.005")
        figures = next(t for t in root.iter("table") if t.get("class") == "figures")
        head = [all_text(th) for th in figures.iter("th")][2:]
        self.assertEqual(head, [f"cycle {i}" for i in range(1, 6)] + ["…"] + [f"cycle {i}" for i in range(8, 13)])
        self.assertIn("Cycles 6 to 7 are left out", all_text(root))

    def test_compare_report(self):
        html, root = self.report("compare", "--cycles", "1")
        self.assert_self_contained(html, root)
        figures = next(t for t in root.iter("table") if t.get("class") == "figures")
        self.assertEqual([all_text(th) for th in figures.iter("th")][2:], ["hydraulic", "cam"])
        # the time histories, and the cam design's last cycle over the cam angle
        self.assertEqual([s.get("id") for s in root.iter("svg")], [None, "cam-figure"])


if __name__ == "__main__":
    unittest.main()
