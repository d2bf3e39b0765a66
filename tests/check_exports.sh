#!/bin/sh
# The shared library exports exactly the public API: every function
# libanimix.so defines dynamically is declared with AMX_API in
# include/animix/*.h, and every AMX_API function is defined by libanimix.so
# or (the importers' part) by libanimix_io.a. Prints the counts.
# usage: check_exports.sh INCLUDE_DIR LIBANIMIX_SO LIBANIMIX_IO_A
set -eu
include=$1 shared=$2 io=$3
tmp=$(mktemp -d "${TMPDIR:-/tmp}/animix-exports.XXXXXX")
trap 'rm -rf "$tmp"' EXIT INT TERM

# "AMX_API <type> <name>(" over the headers, one name per declaration.
cat "$include"/animix/*.h | sed -n 's/^AMX_API .*[^a-z0-9_]\(amx_[a-z0-9_]*\)(.*/\1/p' | sort -u >"$tmp/declared"
nm -D --defined-only "$shared" | awk '$2 == "T" {print $3}' | sort -u >"$tmp/exported"
nm -g --defined-only "$io" 2>/dev/null | awk '$2 == "T" {print $3}' | sort -u >"$tmp/io"
status=0
extra=$(comm -13 "$tmp/declared" "$tmp/exported")
if [ -n "$extra" ]; then
    echo "exported by $(basename "$shared") but not declared with AMX_API:"; echo "$extra" | sed 's/^/  /'
    status=1
fi
sort -u "$tmp/exported" "$tmp/io" >"$tmp/defined"
missing=$(comm -23 "$tmp/declared" "$tmp/defined")
if [ -n "$missing" ]; then
    echo "declared with AMX_API but defined by neither library:"; echo "$missing" | sed 's/^/  /'
    status=1
fi
unprefixed=$(grep -v '^amx_' "$tmp/io" || true)
if [ -n "$unprefixed" ]; then
    echo "global functions of $(basename "$io") without the amx_ / amx__ prefix:"; echo "$unprefixed" | sed 's/^/  /'
    status=1
fi
echo "public functions: $(wc -l <"$tmp/declared") declared, $(wc -l <"$tmp/exported") exported by $(basename "$shared"), $(comm -12 "$tmp/declared" "$tmp/io" | wc -l) in $(basename "$io")"
exit $status
