"""What users see: the report and the SVG opened in headless Chromium, the screenshot checked.

Needs Debian's `chromium` package; the test is skipped (and says so) where it is missing.
"""
import os
import shutil
import struct
import subprocess
import tempfile
import unittest
import zlib

from cli_support import TempDirTestCase

CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
WINDOW = (1200, 2600)  # tall enough for the report's headline, tables and its figure

# Colours the figure draws with (cli/svg.c): the run's curves, the supply flow, the motor-on band.
RUN_BLUE = (0x0B, 0x53, 0x94)
SUPPLY_ORANGE = (0xD5, 0x5E, 0x00)
MOTOR_ON = (0xFD, 0xF3, 0xD6)


def read_png(path):
    """(width, height, rows of RGB tuples) of an 8-bit RGB or RGBA PNG, with zlib only."""
    with open(path, "rb") as f:
        data = f.read()
    assert data[:8] == b"\x89PNG\r\n\x1a\n", "not a PNG"
    pos, idat, header = 8, [], None
    while pos < len(data):
        length, kind = struct.unpack(">I4s", data[pos:pos + 8])
        body = data[pos + 8:pos + 8 + length]
        if kind == b"IHDR":
            header = struct.unpack(">IIBBBBB", body)
        elif kind == b"IDAT":
            idat.append(body)
        elif kind == b"IEND":
            break
        pos += 12 + length
    width, height, depth, color_type, _, _, interlace = header
    assert depth == 8 and color_type in (2, 6) and interlace == 0, header
    channels = 3 if color_type == 2 else 4
    raw = zlib.decompress(b"".join(idat))
    stride = width * channels
    rows, previous = [], bytearray(stride)
    for y in range(height):
        start = y * (stride + 1)
        kind, line = raw[start], bytearray(raw[start + 1:start + 1 + stride])
        if kind == 1:
            for i in range(channels, stride):
                line[i] = (line[i] + line[i - channels]) & 0xFF
        elif kind == 2:
            for i in range(stride):
                line[i] = (line[i] + previous[i]) & 0xFF
        elif kind == 3:
            for i in range(stride):
                left = line[i - channels] if i >= channels else 0
                line[i] = (line[i] + ((left + previous[i]) >> 1)) & 0xFF
        elif kind == 4:
            for i in range(stride):
                a = line[i - channels] if i >= channels else 0
                b = previous[i]
                c = previous[i - channels] if i >= channels else 0
                p = a + b - c
                pa, pb, pc = abs(p - a), abs(p - b), abs(p - c)
                line[i] = (line[i] + (a if pa <= pb and pa <= pc else b if pb <= pc else c)) & 0xFF
        rows.append([tuple(line[i:i + 3]) for i in range(0, stride, channels)])
        previous = line
    return width, height, rows


def near(color, target, tolerance=24):
    return all(abs(a - b) <= tolerance for a, b in zip(color, target))


@unittest.skipIf(CHROMIUM is None, "headless Chromium is not installed (Debian: apt-get install chromium)")
class Rendering(TempDirTestCase):
    def screenshot(self, page, window=WINDOW):
        png = self.path(os.path.basename(page) + ".png")
        profile = tempfile.mkdtemp(prefix="dosesim-chromium-")
        self.addCleanup(shutil.rmtree, profile, ignore_errors=True)
        subprocess.run([CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                        "--disable-background-networking", "--disable-component-update", "--disable-sync",
                        "--hide-scrollbars", f"--user-data-dir={profile}", f"--screenshot={png}",
                        f"--window-size={window[0]},{window[1]}", "file://" + page],
                       capture_output=True, timeout=180)
        self.assertTrue(os.path.exists(png), "Chromium wrote no screenshot")
        if os.environ.get("DOSESIM_KEEP_SCREENSHOTS"):  # to look at them: a directory to copy them to
            shutil.copy(png, os.environ["DOSESIM_KEEP_SCREENSHOTS"])
        return read_png(png)

    def assert_drawn(self, image, min_colors, colors):
        width, height, rows = image
        self.assertEqual((width, height), WINDOW)
        pixels = [p for row in rows[::2] for p in row[::2]]  # every fourth pixel is plenty
        distinct = set(pixels)
        non_white = sum(1 for p in pixels if p != (255, 255, 255))
        self.assertGreater(len(distinct), min_colors, "the page looks blank")
        self.assertGreater(non_white / len(pixels), 0.03, "the page is nearly all white")
        for name, target in colors.items():
            count = sum(1 for p in pixels if near(p, target))
            self.assertGreater(count, 60, f"no {name} on the page")  # a thin dashed line is ~100 here
        return rows

    def test_svg_renders(self):
        r = self.dosesim("run", "--svg", "fig.svg")
        self.assertEqual(r.returncode, 0, r.stderr)
        rows = self.assert_drawn(self.screenshot(self.path("fig.svg")), 50,
                                 {"curves": RUN_BLUE, "supply flow": SUPPLY_ORANGE, "motor-on bands": MOTOR_ON})
        # the figure fills its 960 px width: curves in its right part too
        right = [p for row in rows[100:1150] for p in row[700:940]]
        self.assertGreater(sum(1 for p in right if near(p, RUN_BLUE)), 200)

    def test_report_renders(self):
        r = self.dosesim("run", "--cycles", "2", "--report", "report.html")
        self.assertEqual(r.returncode, 0, r.stderr)
        rows = self.assert_drawn(self.screenshot(self.path("report.html")), 100,
                                 {"curves": RUN_BLUE, "motor-on bands": MOTOR_ON})
        # text at the top of the page: the title and the tables are dark pixels there
        top = [p for row in rows[0:400] for p in row]
        self.assertGreater(sum(1 for p in top if sum(p) < 200), 2000)

    def test_headline_and_cam_panels_render(self):
        r = self.dosesim("run", "--drive", "cam", "--cycles", "2", "--report", "cam.html")
        self.assertEqual(r.returncode, 0, r.stderr)
        rows = self.assert_drawn(self.screenshot(self.path("cam.html")), 100, {"curves": RUN_BLUE})
        # the headline's tiles (cli/report.c: border #d6dde8) right under the title
        tile_border = (0xD6, 0xDD, 0xE8)
        top = [p for row in rows[60:420] for p in row]
        self.assertGreater(sum(1 for p in top if near(p, tile_border, 6)), 1500, "no headline tiles at the top")
        # the page is long: the cam's panels over its angle come after the time figure, near its end
        width, height, tall = self.screenshot(self.path("cam.html"), (1200, 4400))
        blue_rows = [y for y, row in enumerate(tall) if sum(1 for p in row[100:1000] if near(p, RUN_BLUE)) > 3]
        # two figures of blue curves: the time histories and, a gap of tables and captions below, the cam
        gaps = [b - a for a, b in zip(blue_rows, blue_rows[1:]) if b - a > 60]
        self.assertTrue(gaps, "only one figure of curves on the page")

    def dump_dom(self, page, budget_ms=6000):
        """The page's DOM after its scripts ran for budget_ms of virtual time, and Chromium's log."""
        profile = tempfile.mkdtemp(prefix="dosesim-chromium-")
        self.addCleanup(shutil.rmtree, profile, ignore_errors=True)
        r = subprocess.run([CHROMIUM, "--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                            "--disable-background-networking", "--disable-component-update", "--disable-sync",
                            "--enable-logging=stderr", "--v=0", f"--user-data-dir={profile}",
                            f"--virtual-time-budget={budget_ms}", "--dump-dom", "file://" + page],
                           capture_output=True, text=True, timeout=180)
        errors = [line for line in r.stderr.splitlines() if "CONSOLE" in line or "Uncaught" in line]
        return r.stdout, errors

    def test_mechanism_animation_runs(self):
        import re
        for drive in ("cam", "hydraulic"):
            r = self.dosesim("run", "--drive", drive, "--cycles", "2", "--report", drive + ".html")
            self.assertEqual(r.returncode, 0, r.stderr)
            with open(self.path(drive + ".html"), encoding="utf-8") as f:
                written = f.read()
            # Chromium draws animation frames as the machine lets it: on a loaded one six seconds of
            # virtual time have given only the first two frames (both frame 0), so a page that has
            # not yet advanced is given longer before it is judged
            for budget_ms in (6000, 30000, 90000):
                dom, errors = self.dump_dom(self.path(drive + ".html"), budget_ms)
                self.assertEqual(errors, [], drive)
                shown = int(re.search(r'data-frames-shown="(\d+)"', dom).group(1))
                if shown > 2:
                    break
            self.assertGreater(shown, 2, f"{drive}: the animation did not advance")
            self.assertNotEqual(re.search(r'<g id="plunger"[^>]*>', dom).group(0),
                                re.search(r'<g id="plunger"[^>]*>', written).group(0), "the plunger did not move")
            cursor = re.search(r'<line id="time-cursor"[^>]*x1="([\d.]+)"', dom)
            self.assertIsNotNone(cursor, f"{drive}: no time cursor on the figure")
            self.assertTrue(70 <= float(cursor.group(1)) <= 936)  # inside the time axis of cli/svg.c
        # the valves open and close over the cycle: both colours are in the frames the script shows
        self.assertIn("'#009E73':'#bbbbbb'", written)

    def test_compare_report_renders(self):
        r = self.dosesim("compare", "--cycles", "1", "--report", "cmp.html")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assert_drawn(self.screenshot(self.path("cmp.html")), 100,
                          {"hydraulic curves": (0x00, 0x72, 0xB2), "cam curves": (0xD5, 0x5E, 0x00)})


if __name__ == "__main__":
    unittest.main()
