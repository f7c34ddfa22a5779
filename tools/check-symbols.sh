#!/bin/sh
# The shared library must export exactly the DOSE_API functions of the public header, and the
# version script must list exactly those: no internal symbol leaks, no declared function missing.
# usage: check-symbols.sh LIBRARY VERSION_SCRIPT HEADER
set -eu
lib=$1 map=$2 header=$3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
grep -o 'DOSE_API [^(]*(' "$header" | grep -v -e declspec -e attribute |
    sed 's/.*[ *]\([A-Za-z_0-9]*\)($/\1/' | sort > "$tmp/header"
sed -n 's/^ *\(dose_[A-Za-z_0-9]*\);.*/\1/p' "$map" | sort > "$tmp/map"
nm -D --defined-only "$lib" | awk '$2 ~ /^[TDBRVW]$/ {print $3}' | sed 's/@.*//' |
    grep -v '^LIBDOSE_' | sort > "$tmp/exported"
status=0
if ! cmp -s "$tmp/header" "$tmp/map"; then
    echo "check-symbols: $map and $header disagree:"; diff "$tmp/header" "$tmp/map" | sed -n 's/^[<>]/  &/p'
    status=1
fi
if ! cmp -s "$tmp/header" "$tmp/exported"; then
    echo "check-symbols: $lib exports differ from the DOSE_API functions of $header:"
    diff "$tmp/header" "$tmp/exported" | sed -n 's/^[<>]/  &/p'
    status=1
fi
if grep -qv '^dose_' "$tmp/exported"; then
    echo "check-symbols: $lib exports symbols outside the dose_ namespace"; status=1
fi
[ $status -eq 0 ] && echo "check-symbols: $(wc -l < "$tmp/exported") dose_* symbols exported, all declared, nothing else"
exit $status
