#!/usr/bin/env python3
"""Keep the documents true to the program (make docs-check, make docs-update).

Three checks, each failing with the file and line of the drift:

1. Numbers computed, not copied. A deterministic number in a document (a cycle figure, a step
   count; never a timing) is written with the expression that computes it, in a comment that
   Markdown does not show:

       the default cycle takes <!--= hyd[0]["nsteps"] | ,d -->586<!----> steps

   EXPR is Python over the namespace below, FMT a format() spec (',' groups thousands with a
   space, as the documents write them). `--update` rewrites the text between the markers.

2. Examples that run. Every ```python block that holds `>>>` lines is run as a doctest (the
   standard library's doctest module, with ELLIPSIS and NORMALIZE_WHITESPACE), so what a
   document says a call prints is what it prints.

3. C examples that build and run. Every ```c block that holds a `main` is compiled as it stands
   with -std=c99 -Wall -Wextra -Werror against include/dose.h and the static library, and run:
   it must exit with 0 (an example checks what it shows and returns nonzero otherwise).

4. References that resolve. Every relative link [text](path) or [text](path#anchor) names a file
   of the repository (and a heading of it), and no document cites a file that is not in the
   repository.

The namespace of the expressions: `hyd`, `cam` -- the cycles (dicts of `dosesim run --json`, 3
cycles, the default method) of the default designs; `hyd_dopri5`, `cam_dopri5`, `hyd_rodas4`,
`cam_rodas4` -- the same with those methods; `run(drive, method, rtol)` -- the same at another
tolerance; `sil(drive, k)` -- the k-th step of examples/sil's scenario (`settled`, `ppm`,
`strokes`); `param(name, drive)` -- a parameter's default;
`motor_probe(drive, method)` -- the motor speeds a motor hook is asked for over those 3 cycles
(the Kloss law as a Python hook: "lo", "hi", "calls") beside the motor speeds of the solution
("omega_lo", "omega_hi", the cycles' extremes times gear.ratio); `math`. Runs are made once, on
first use.
"""
import argparse
import doctest
import functools
import json
import math
import os
import re
import subprocess
import sys

ROOT = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), os.pardir))
DOSESIM = os.environ.get("DOSESIM", os.path.join(ROOT, "build", "dosesim"))
DOCUMENTS = ["README.md"] + sorted(os.path.join("docs", f) for f in os.listdir(os.path.join(ROOT, "docs"))
                                   if f.endswith(".md"))
MARKER = re.compile(r"<!--=\s*(?P<expr>.+?)\s*(?:\|\s*(?P<fmt>[^|]*?)\s*)?-->(?P<text>.*?)<!---->", re.S)
LINK = re.compile(r"\[[^\]]*\]\((?P<target>[^)\s]+)\)")
FOREIGN = re.compile(r"\b(MODEL|DESIGN)\.md\b")


@functools.lru_cache(maxsize=None)
def cycles(drive, method=None, rtol=None):
    args = [DOSESIM, "run", "--drive", drive, "--cycles", "3", "--json"]
    if method:
        args += ["--method", method]
    if rtol:
        args += ["--rtol", repr(rtol)]
    r = subprocess.run(args, capture_output=True, text=True, check=True)
    return json.loads(r.stdout)["cycles"]


SIL_HOST = os.environ.get("SIL_HOST", os.path.join(ROOT, "build", "examples", "sil_host"))
SIL_LINE = re.compile(r"# (?P<drive>\w+): (?P<step>[^:]+): settled in (?P<ms>\d+) ms .* within (?P<ppm>\d+) ppm "
                      r".* over (?P<strokes>\d+) strokes")


@functools.lru_cache(maxsize=None)
def sil_runs():
    r = subprocess.run([SIL_HOST], capture_output=True, text=True, check=True)
    return [m.groupdict() for m in map(SIL_LINE.match, r.stdout.splitlines()) if m]


def sil(drive, k):
    """The k-th step of the drive's SIL scenario (examples/sil): settled after (s), ppm, strokes."""
    row = [r for r in sil_runs() if r["drive"] == drive][k]
    return {"settled": int(row["ms"]) / 1e3, "ppm": int(row["ppm"]), "strokes": int(row["strokes"])}


@functools.lru_cache(maxsize=None)
def parameter_table():
    r = subprocess.run([DOSESIM, "params", "--json"], capture_output=True, text=True, check=True)
    return json.loads(r.stdout)


def param(name, drive="hydraulic"):
    table = parameter_table()
    rows = table["parameters"] if isinstance(table, dict) else table
    for row in rows:
        if row["name"] == name:
            return row["default"][drive]
    raise KeyError(name)


@functools.lru_cache(maxsize=None)
def motor_probe(drive, method=None):
    sys.path.insert(0, os.path.join(ROOT, "python"))
    import dosing  # noqa: E402 - the binding of the library under test (DOSE_LIBRARY)
    m = dosing.Model(drive)
    if method:
        m["solver.method"] = method
    w0, mk, sk, gear = (m["motor.sync_speed"], m["motor.breakdown_torque"], m["motor.critical_slip"],
                        m["gear.ratio"])
    seen = []

    def kloss(w):
        seen.append(w)
        return dosing.kloss(w, w0, mk, sk)

    m.set_motor(kloss)
    cycles = m.run(3)
    return {"lo": min(seen), "hi": max(seen), "calls": len(seen),
            "omega_lo": gear * min(c.omega_min for c in cycles), "omega_hi": gear * max(c.omega_max for c in cycles)}


class Namespace(dict):
    """The expressions' names, each run made when first looked up."""
    LAZY = {"hyd": ("hydraulic", None), "cam": ("cam", None), "hyd_dopri5": ("hydraulic", "dopri5"),
            "cam_dopri5": ("cam", "dopri5"), "hyd_rodas4": ("hydraulic", "rodas4"), "cam_rodas4": ("cam", "rodas4")}

    def __missing__(self, key):
        if key in self.LAZY:
            value = cycles(*self.LAZY[key])
            self[key] = value
            return value
        raise KeyError(key)


def formatted(value, fmt):
    text = format(value, fmt or "")
    return text.replace(",", " ") if fmt and "," in fmt else text


def line_of(text, offset):
    return text.count("\n", 0, offset) + 1


def check_numbers(path, text, update):
    problems, out, last = [], [], 0
    names = Namespace(math=math, param=param, motor_probe=motor_probe, run=cycles, sil=sil)
    for m in MARKER.finditer(text):
        try:
            want = formatted(eval(m.group("expr"), {"__builtins__": {}}, names), m.group("fmt"))
        except Exception as e:  # noqa: BLE001 - reported with its place
            problems.append("%s:%d: %s: %s" % (path, line_of(text, m.start()), m.group("expr"), e))
            continue
        if want != m.group("text"):
            problems.append("%s:%d: %s is %s, the document says %s" % (path, line_of(text, m.start()),
                                                                      m.group("expr"), want, m.group("text")))
        out.append(text[last:m.start("text")] + want)
        last = m.end("text")
    out.append(text[last:])
    return problems, "".join(out)


def check_examples(path, text):
    blocks = re.findall(r"```python\n(.*?)```", text, re.S)
    examples = "\n".join(b for b in blocks if ">>>" in b)
    if not examples:
        return []
    sys.path.insert(0, os.path.join(ROOT, "python"))
    import dosing  # noqa: F401 - the examples' context, as a reader of the document has it
    parser = doctest.DocTestParser()
    test = parser.get_doctest(examples, {"dosing": dosing}, path, path, 0)
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    report = []
    runner.run(test, out=report.append)
    failed = runner.failures
    return ["%s: %d example(s) print otherwise than written:\n%s" % (path, failed, "".join(report))] if failed else []


def check_c_examples(path, text):
    import tempfile
    blocks = [b for b in re.findall(r"```c\n(.*?)```", text, re.S) if re.search(r"\bint main\s*\(", b)]
    problems = []
    library = os.path.join(os.path.dirname(os.path.abspath(DOSESIM)), "libdose.a")
    for k, block in enumerate(blocks):
        with tempfile.TemporaryDirectory(prefix="docs-check-") as tmp:
            source, program = os.path.join(tmp, "example.c"), os.path.join(tmp, "example")
            with open(source, "w", encoding="utf-8") as f:
                f.write(block)
            cc = [os.environ.get("CC", "cc"), "-std=c99", "-Wall", "-Wextra", "-Werror", "-I",
                  os.path.join(ROOT, "include"), source, library, "-lm", "-o", program]
            r = subprocess.run(cc, capture_output=True, text=True)
            if r.returncode != 0:
                problems.append("%s: C example %d does not build:\n%s" % (path, k + 1, r.stderr))
                continue
            r = subprocess.run([program], capture_output=True, text=True, timeout=300, cwd=tmp)
            if r.returncode != 0:
                problems.append("%s: C example %d exits with %d:\n%s%s" % (path, k + 1, r.returncode, r.stdout,
                                                                           r.stderr))
    return problems


def slug(heading):
    s = heading.strip().lower()
    s = re.sub(r"[^\w\- ]", "", s)
    return s.replace(" ", "-")


def anchors(path):
    with open(os.path.join(ROOT, path), encoding="utf-8") as f:
        return {slug(h) for h in re.findall(r"^#+\s+(.*)$", f.read(), re.M)}


def check_links(path, text):
    problems = []
    here = os.path.dirname(path)
    for m in LINK.finditer(text):
        target = m.group("target")
        if re.match(r"^[a-z]+:", target):
            continue
        file_part, _, anchor = target.partition("#")
        resolved = os.path.normpath(os.path.join(here, file_part)) if file_part else path
        if not os.path.exists(os.path.join(ROOT, resolved)):
            problems.append("%s:%d: link to %s: no such file" % (path, line_of(text, m.start()), target))
        elif anchor and resolved.endswith(".md") and anchor not in anchors(resolved):
            problems.append("%s:%d: link to %s: no such heading" % (path, line_of(text, m.start()), target))
    for m in FOREIGN.finditer(text):
        problems.append("%s:%d: cites %s, which is not in the repository" % (path, line_of(text, m.start()),
                                                                            m.group(0)))
    return problems


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--update", action="store_true", help="rewrite the computed numbers in place")
    ap.add_argument("documents", nargs="*", help="documents (default: README.md and docs/*.md)")
    args = ap.parse_args()
    problems = []
    for path in args.documents or DOCUMENTS:
        with open(os.path.join(ROOT, path), encoding="utf-8") as f:
            text = f.read()
        found, updated = check_numbers(path, text, args.update)
        if args.update and updated != text:
            with open(os.path.join(ROOT, path), "w", encoding="utf-8") as f:
                f.write(updated)
            print("docs-check: %s: numbers updated" % path)
        elif not args.update:
            problems += found
        problems += check_examples(path, text if not args.update else updated)
        problems += check_c_examples(path, text)
        problems += check_links(path, text)
    for p in problems:
        print(p)
    if problems:
        print("docs-check: %d problem(s)" % len(problems))
        return 1
    print("docs-check: numbers, examples and references of %d documents agree with the program"
          % len(args.documents or DOCUMENTS))
    return 0


if __name__ == "__main__":
    sys.exit(main())
