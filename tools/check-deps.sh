#!/bin/sh
# Make sure the packages the tests need are there: install them through apt-get when running
# as root, otherwise stop with a one-line message naming what is missing. With arguments, the
# packages of those extra jobs too: fuzz (make fuzz: clang and its libFuzzer runtime), tsan
# (make check-tsan), valgrind (make check-valgrind).
set -u
PYTHON=${PYTHON:-python3}
missing=""
can_link() { # can_link COMPILER FLAGS...: a C program with a fuzzer entry point builds and links
    tmp=$(mktemp -d) || return 1
    printf '#include <stddef.h>\n#include <stdint.h>\nint LLVMFuzzerTestOneInput(const uint8_t *d, size_t n);\nint LLVMFuzzerTestOneInput(const uint8_t *d, size_t n) { (void)d; (void)n; return 0; }\n' >"$tmp/t.c"
    cc_=$1; shift
    "$cc_" "$@" -o "$tmp/t" "$tmp/t.c" >/dev/null 2>&1; ok=$?
    rm -rf "$tmp"
    return $ok
}
for job in "$@"; do
    case $job in
    fuzz)
        if ! command -v "${FUZZ_CC:-clang}" >/dev/null 2>&1; then missing="$missing clang libclang-rt-dev"
        elif ! can_link "${FUZZ_CC:-clang}" -fsanitize=fuzzer,address,undefined; then missing="$missing libclang-rt-dev"; fi ;;
    tsan)
        printf 'int main(void) { return 0; }\n' | ${CC:-cc} -fsanitize=thread -x c -o /dev/null - >/dev/null 2>&1 ||
            missing="$missing libtsan2" ;;
    valgrind) command -v valgrind >/dev/null 2>&1 || missing="$missing valgrind" ;;
    *) echo "check-deps: unknown job '$job' (fuzz, tsan, valgrind)"; exit 1 ;;
    esac
done
have_header() { printf '#include <stdarg.h>\n#include <stddef.h>\n#include <setjmp.h>\n#include <stdint.h>\n#include <%s>\n' "$1" |
    ${CC:-cc} -E -x c - >/dev/null 2>&1; }
have_header cmocka.h || missing="$missing libcmocka-dev"
if command -v "$PYTHON" >/dev/null 2>&1; then
    "$PYTHON" -c 'import numpy' >/dev/null 2>&1 || missing="$missing python3-numpy"
    "$PYTHON" -c 'import matplotlib' >/dev/null 2>&1 || missing="$missing python3-matplotlib"
    # dosing.sweep returns a DataFrame, and is tested with a Dask cluster's executor
    "$PYTHON" -c 'import pandas' >/dev/null 2>&1 || missing="$missing python3-pandas"
    "$PYTHON" -c 'import distributed' >/dev/null 2>&1 || missing="$missing python3-distributed"
    "$PYTHON" -c 'import scipy.optimize' >/dev/null 2>&1 || missing="$missing python3-scipy"
else
    missing="$missing python3 python3-numpy python3-matplotlib python3-pandas python3-distributed"
fi
# the binding's packaging test: the system Python's venv, pip and setuptools (offline install)
if [ -x /usr/bin/python3 ]; then
    /usr/bin/python3 -c 'import setuptools, wheel' >/dev/null 2>&1 || missing="$missing python3-setuptools python3-wheel"
    /usr/bin/python3 -c 'import ensurepip, venv' >/dev/null 2>&1 || missing="$missing python3-venv"
else
    missing="$missing python3-setuptools python3-wheel python3-venv"
fi
# dosesim-mpi and its tests (dosesim sweep across MPI ranks)
command -v mpicc >/dev/null 2>&1 || missing="$missing libopenmpi-dev"
command -v mpirun >/dev/null 2>&1 || missing="$missing openmpi-bin"
command -v nm >/dev/null 2>&1 || missing="$missing binutils"
command -v pkg-config >/dev/null 2>&1 || missing="$missing pkg-config"
# make fmu packs the FMUs with zip; their test unzips them and validates them with xmllint
command -v zip >/dev/null 2>&1 || missing="$missing zip"
command -v unzip >/dev/null 2>&1 || missing="$missing unzip"
command -v xmllint >/dev/null 2>&1 || missing="$missing libxml2-utils"
# dosesim optimize searches with NLopt (dosesim builds without the command where it is absent)
pkg-config --exists nlopt 2>/dev/null || missing="$missing libnlopt-dev"
# the command-line tests render the report and the figure in a headless browser
command -v chromium >/dev/null 2>&1 || missing="$missing chromium"
if command -v dpkg >/dev/null 2>&1; then  # fonts for the rendered pages, on Debian
    dpkg -s fonts-dejavu-core >/dev/null 2>&1 || missing="$missing fonts-dejavu-core"
fi
# The Cortex-M images (firmware/): installed like the rest when we can, but their check skips
# with a message when they are absent, so that they do not stop the other tests.
optional=""
command -v arm-none-eabi-gcc >/dev/null 2>&1 || optional="$optional gcc-arm-none-eabi libnewlib-arm-none-eabi"
command -v qemu-system-arm >/dev/null 2>&1 || optional="$optional qemu-system-arm"
[ -z "$missing$optional" ] && exit 0
if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then
    echo "check-deps: installing$missing$optional"
    export DEBIAN_FRONTEND=noninteractive
    log=$(mktemp)
    # a mirror that fails for a moment (a sync, a dropped connection) gets one more try
    for attempt in 1 2; do
        if { apt-get update -qq && apt-get install -y -qq --no-install-recommends $missing $optional; } >"$log" 2>&1; then
            rm -f "$log"
            exit 0
        fi
        delay=${CHECK_DEPS_RETRY_DELAY:-10}
        [ $attempt = 1 ] && { echo "check-deps: apt-get failed; trying once more in $delay s"; sleep "$delay"; }
    done
    echo "check-deps: apt-get could not install$missing$optional; its last words:"
    tail -n 25 "$log" | sed 's/^/  apt: /'
    rm -f "$log"
    exit 1
fi
[ -n "$optional" ] && echo "check-deps: the firmware check will be skipped without$optional (sudo apt-get install$optional)"
[ -z "$missing" ] && exit 0
echo "check-deps: the tests need$missing; install with: sudo apt-get install$missing"
exit 1
