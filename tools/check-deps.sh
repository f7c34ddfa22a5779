#!/bin/sh
# Make sure the packages the tests need are there: install them through apt-get when running
# as root, otherwise stop with a one-line message naming what is missing.
set -u
PYTHON=${PYTHON:-python3}
missing=""
have_header() { printf '#include <stdarg.h>\n#include <stddef.h>\n#include <setjmp.h>\n#include <stdint.h>\n#include <%s>\n' "$1" |
    ${CC:-cc} -E -x c - >/dev/null 2>&1; }
have_header cmocka.h || missing="$missing libcmocka-dev"
if command -v "$PYTHON" >/dev/null 2>&1; then
    "$PYTHON" -c 'import numpy' >/dev/null 2>&1 || missing="$missing python3-numpy"
    "$PYTHON" -c 'import matplotlib' >/dev/null 2>&1 || missing="$missing python3-matplotlib"
    "$PYTHON" -c 'import scipy.optimize' >/dev/null 2>&1 || missing="$missing python3-scipy"
    "$PYTHON" -c 'import pandas' >/dev/null 2>&1 || missing="$missing python3-pandas"
else
    missing="$missing python3 python3-numpy python3-matplotlib"
fi
command -v nm >/dev/null 2>&1 || missing="$missing binutils"
command -v pkg-config >/dev/null 2>&1 || missing="$missing pkg-config"
# dosesim optimize searches with NLopt (dosesim builds without the command where it is absent)
pkg-config --exists nlopt 2>/dev/null || missing="$missing libnlopt-dev"
# the command-line tests render the report and the figure in a headless browser
command -v chromium >/dev/null 2>&1 || missing="$missing chromium"
if command -v dpkg >/dev/null 2>&1; then  # fonts for the rendered pages, on Debian
    dpkg -s fonts-dejavu-core >/dev/null 2>&1 || missing="$missing fonts-dejavu-core"
fi
[ -z "$missing" ] && exit 0
if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then
    echo "check-deps: installing$missing"
    export DEBIAN_FRONTEND=noninteractive
    { apt-get update -qq && apt-get install -y -qq --no-install-recommends $missing; } >/dev/null 2>&1 ||
        { echo "check-deps: apt-get could not install$missing"; exit 1; }
    exit 0
fi
echo "check-deps: the tests need$missing; install with: sudo apt-get install$missing"
exit 1
