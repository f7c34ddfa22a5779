#!/bin/sh
# Install into a scratch DESTDIR with PREFIX=/usr, check the tree, then build a program against
# the installed dose.pc (both the shared and the static library) and run it.
set -eu
make=${MAKE:-make}
root=$(mktemp -d)
trap 'rm -rf "$root"' EXIT
$make --no-print-directory install DESTDIR="$root" PREFIX=/usr >/dev/null
major=$(sed -n 's/^#define DOSE_VERSION_MAJOR \([0-9]*\).*/\1/p' include/dose.h)
for f in usr/include/dose.h usr/lib/libdose.a usr/lib/libdose.so usr/lib/libdose.so.$major \
         usr/lib/pkgconfig/dose.pc; do
    [ -e "$root/$f" ] || { echo "check-install: $f missing from the installed tree"; exit 1; }
done
[ "$(readlink "$root/usr/lib/libdose.so")" = "libdose.so.$major" ] ||
    { echo "check-install: libdose.so does not point to libdose.so.$major"; exit 1; }
soname=$(objdump -p "$root/usr/lib/libdose.so.$major" | awk '/SONAME/ {print $2}')
[ "$soname" = "libdose.so.$major" ] || { echo "check-install: SONAME is '$soname'"; exit 1; }
cat > "$root/app.c" <<'APP'
#include <dose.h>
#include <stdio.h>
int main(void)
{
    dose_model_t *m = dose_model_new(DOSE_DRIVE_CAM);
    dose_cycle_t c = {sizeof c};
    int rc = dose_run_cycle(m, &c);
    printf("libdose %s: %d, %.4f s, %.4f mL\n", dose_version_string(), rc, c.duration, c.v_delivered * 1e6);
    dose_model_free(m);
    return rc == DOSE_OK && c.v_delivered > 5e-6 ? 0 : 1;
}
APP
export PKG_CONFIG_PATH="$root/usr/lib/pkgconfig" PKG_CONFIG_SYSROOT_DIR="$root"
cflags=$(pkg-config --cflags dose) libs=$(pkg-config --libs dose) static=$(pkg-config --static --libs dose)
${CC:-cc} $cflags "$root/app.c" -o "$root/app_shared" $libs
LD_LIBRARY_PATH="$root/usr/lib" "$root/app_shared"
${CC:-cc} $cflags "$root/app.c" -o "$root/app_static" "$root/usr/lib/libdose.a" $(echo "$static" | sed 's/-ldose//')
"$root/app_static"
# the binding where the system Python finds it, loading the installed library, without numpy
python=${SYSTEM_PYTHON:-/usr/bin/python3}
if [ -x "$python" ]; then
    site=$($make --no-print-directory -s print-python-sitedir PREFIX=/usr)
    [ -f "$root$site/dosing/__init__.py" ] || { echo "check-install: dosing missing from $site"; exit 1; }
    (cd "$root" && PYTHONPATH="$root$site" DOSE_LIBRARY="$root/usr/lib/libdose.so.$major" "$python" -c '
import sys; sys.modules["numpy"] = None   # the binding needs numpy only for trajectories
import dosing
c = dosing.Model("cam").run_cycle()
assert c.v_delivered > 5e-6, c
assert dosing.library_path().startswith(sys.argv[1]), dosing.library_path()
' "$root") || { echo "check-install: the installed binding does not run"; exit 1; }
fi
$make --no-print-directory uninstall DESTDIR="$root" PREFIX=/usr >/dev/null
left=$(find "$root/usr" -type f | wc -l)
[ "$left" -eq 0 ] || { echo "check-install: uninstall left $left files"; exit 1; }
echo "check-install: installed tree, pkg-config build (shared and static), Python binding and uninstall all correct"
