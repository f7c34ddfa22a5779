#!/usr/bin/env python3
"""The memory report of the Cortex-M images (firmware/firmware.mk writes build/firmware/sizes.txt):
per image the flash (.text incl. read-only data), initialized and zeroed RAM, and the part of
the flash each archive takes (the library, newlib's libc and libm, libgcc) from the link map;
which newlib members the library drags in and why (the input for a malloc-free build); and
the largest stack frames of the library's functions from -fstack-usage.

Usage: sizes.py BUILD_DIR TARGET... (BUILD_DIR/TARGET/{test,tick}.elf, .map, lib/**/*.su)"""
import collections
import glob
import os
import re
import subprocess
import sys

WATCH = {  # what a firmware build wants to know about: newlib functions kept in the image
    "malloc/free": ["malloc", "free", "_malloc_r", "_free_r", "_calloc_r", "_realloc_r", "_sbrk"],
    "printf family": ["snprintf", "vsnprintf", "_svfprintf_r", "_vfprintf_r", "_svfiprintf_r", "_vfiprintf_r"],
    "strtod": ["strtod", "_strtod_r"],
    "dtoa (number formatting; allocates)": ["_dtoa_r", "_Balloc"],
    "stdio FILE layer": ["__sinit", "_fflush_r", "__swsetup_r", "__smakebuf_r", "fopen", "fwrite"],
}


def kept_symbols(elf):
    """Names of the functions and objects the final image holds (after --gc-sections)."""
    out = subprocess.run([os.environ.get("ARM_NM", "arm-none-eabi-nm"), elf],
                         capture_output=True, text=True, check=True).stdout
    return {line.split()[-1] for line in out.splitlines() if len(line.split()) == 3}


def section_sizes(elf):
    out = subprocess.run([os.environ.get("ARM_SIZE", "arm-none-eabi-size"), "-A", elf],
                         capture_output=True, text=True, check=True).stdout
    sizes = {}
    for line in out.splitlines():
        parts = line.split()
        if len(parts) >= 2 and parts[0].startswith(".") and parts[1].isdigit():
            sizes[parts[0]] = int(parts[1])
    return sizes


def owner(path):
    """The archive (or 'image') an input section of the map comes from."""
    m = re.search(r"([^/]+\.a)\(", path)
    if not m:
        return "image's own objects"
    name = m.group(1)
    return {"libdose.a": "libdose.a", "libc.a": "newlib libc", "libg.a": "newlib libc",
            "libm.a": "newlib libm", "libgcc.a": "libgcc"}.get(name, name)


def flash_by_archive(map_path):
    """Bytes of the kept .text/.rodata/.data input sections per archive."""
    text = open(map_path).read()
    text = text[text.index("Linker script and memory map"):]
    totals = collections.Counter()
    pending = None
    for line in text.splitlines():
        m = re.match(r"^ (\.(?:text|rodata|data|ARM\.exidx)\S*)\s*$", line)
        if m:
            pending = m.group(1)
            continue
        m = re.match(r"^ (\.(?:text|rodata|data|ARM\.exidx)\S*)?\s+0x([0-9a-f]+)\s+0x([0-9a-f]+)\s+(\S+)", line)
        if m and (m.group(1) or pending):
            totals[owner(m.group(4))] += int(m.group(3), 16)
        pending = None
    return totals


def newlib_members(map_path):
    """(member, why: 'referencing member (symbol)') of every archive member the link took."""
    text = open(map_path).read()
    head = text[:text.index("Discarded input sections")] if "Discarded input sections" in text else text
    lines = head.splitlines()
    result = []
    for i, line in enumerate(lines):
        m = re.match(r"^\S*/(lib[a-z]+\.a)\(([^)]+)\)$", line)
        if m and i + 1 < len(lines):
            why = lines[i + 1].strip()
            why = re.sub(r"^\S*/([^/]+\.a\([^)]+\))", r"\1", why)
            why = re.sub(r"^\S*/([^/ ]+\.o)", r"\1", why)
            result.append((m.group(1), m.group(2), why))
    return result


def stack_frames(lib_dir, n=8):
    frames = []
    for su in glob.glob(os.path.join(lib_dir, "**", "*.su"), recursive=True):
        for line in open(su):
            parts = line.rstrip("\n").split("\t")
            if len(parts) == 3:
                where, size, kind = parts
                frames.append((int(size), where.split(":")[-1], os.path.basename(where.split(":")[0]), kind))
    frames.sort(reverse=True)
    return frames[:n]


def main():
    build, targets = sys.argv[1], sys.argv[2:]
    for t in targets:
        for image in ("test", "tick"):
            elf = os.path.join(build, t, image + ".elf")
            s = section_sizes(elf)
            flash = s.get(".text", 0) + s.get(".ARM.exidx", 0) + s.get(".data", 0)
            print(f"{t} {image}.elf: flash {flash} bytes (.text {s.get('.text', 0)}, .data image {s.get('.data', 0)}),"
                  f" RAM .data {s.get('.data', 0)} + .bss {s.get('.bss', 0)}"
                  f" (+ heap region {s.get('.heap', 0)}, stack region {s.get('.stack', 0)})")
            per = flash_by_archive(os.path.join(build, t, image + ".map"))
            print("    flash by origin: " + ", ".join(f"{k} {v}" for k, v in sorted(per.items(), key=lambda kv: -kv[1])))
        members = newlib_members(os.path.join(build, t, "test.map"))
        kept = kept_symbols(os.path.join(build, t, "test.elf"))
        print(f"{t}: newlib functions kept in the test image after --gc-sections"
              f" ({len(members)} archive members pulled before it)")
        for label, names in WATCH.items():
            have = [n for n in names if n in kept]
            print(f"    {label}: " + (", ".join(have) if have else "none"))
        direct = sorted({f"{why.split('(')[-1].rstrip(')')} ({why.split('(')[1].split(')')[0]})"
                         for a, mem, why in members if a != "libdose.a" and why.startswith("libdose.a")})
        print("    what the library itself calls in newlib (symbol, from object): " + ", ".join(direct))
        print(f"{t}: largest stack frames of the library (-fstack-usage)")
        for size, fn, src, kind in stack_frames(os.path.join(build, t, "lib")):
            print(f"    {size:6d} bytes  {fn} ({src}, {kind})")


if __name__ == "__main__":
    main()
