#!/bin/sh
# Static analysis: the library sources (core and animix_io) compiled with
# gcc -fanalyzer. Every finding must be fixed or listed, with the reason it
# is a false positive, in scripts/analyze-suppressions.txt; any other finding,
# or a suppression that no longer matches anything, fails the run.
#   scripts/ci-analyze.sh          (ANALYZE_BUILD=dir, default build-analyze)
set -eu
cd "$(dirname "$0")/.."
build=${ANALYZE_BUILD:-build-analyze}
jobs=$(nproc 2>/dev/null || echo 2)
suppressions=scripts/analyze-suppressions.txt

CC=${ANALYZE_CC:-gcc} cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DAMX_BUILD_TESTS=OFF \
    -DCMAKE_C_FLAGS="-fanalyzer -fdiagnostics-plain-output" >/dev/null
log=$(mktemp "${TMPDIR:-/tmp}/animix-analyze.XXXXXX")
cmake --build "$build" -j "$jobs" --clean-first --target animix_objects animix_io >"$log" 2>&1 || {
    cat "$log"
    echo "ci-analyze: the build failed"
    exit 1
}
# "path/file.c:line:col: warning: text [CWE-n] [-Wanalyzer-kind]" -> "src/file.c -Wanalyzer-kind"
findings=$(grep -E ': warning: .*\[-W[a-z-]+\]$' "$log" |
    sed -E "s|^$(pwd)/||; s|^([^:]+):[0-9]+:[0-9]+: warning: .*\[(-W[a-z-]+)\]$|\1 \2|" | sort -u)
status=0
total=$(grep -cE ': warning: ' "$log" || true)
echo "$findings" | while read -r file option; do
    [ -n "$file" ] || continue
    if ! grep -v '^#' "$suppressions" | grep -q "^$file $option "; then
        echo "finding without an explanation: $file $option"
        grep -E "$file:[0-9]+:[0-9]+: warning: .*\\[$option\\]" "$log" | head -5
        exit 1
    fi
done || status=1
grep -v '^#' "$suppressions" | while read -r file option reason; do
    [ -n "$file" ] || continue
    if ! echo "$findings" | grep -q "^$file $option\$"; then
        echo "stale suppression (no such finding any more): $file $option"
        exit 1
    fi
done || status=1
rm -f "$log"
if [ "$status" = 0 ]; then
    echo "ci-analyze: gcc -fanalyzer: $total findings, all explained in $suppressions"
else
    echo "ci-analyze: unexplained findings or stale suppressions (see above)"
fi
exit "$status"
