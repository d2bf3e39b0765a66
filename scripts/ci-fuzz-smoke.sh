#!/bin/sh
# Runs every libFuzzer target for SECONDS seconds (default 20), one after the
# other, from the committed seed corpus fuzz/corpus/<target>/ plus a freshly
# generated one. New corpus entries go to a temporary directory (printed; not
# the repository), crash reproducers to fuzz/crashes/ (gitignored).
# Prints each target's executions, coverage (cov: edges, ft: features) and
# corpus size; fails when a target crashes, leaks or breaks an invariant.
#   scripts/ci-fuzz-smoke.sh [SECONDS]       (make fuzz FUZZ_SECONDS=N)
# Environment: FUZZ_BUILD (build directory, default build-fuzz), FUZZ_TARGETS
# (default: every target built), FUZZ_KEEP=1 keeps the new corpus entries.
set -eu
cd "$(dirname "$0")/.."
seconds=${1:-20}
build=${FUZZ_BUILD:-build-fuzz}
jobs=$(nproc 2>/dev/null || echo 2)

# Without clang or its libFuzzer: skipped (exit 0), or a failure with FUZZ_REQUIRED=1 (CI).
skip() {
    echo "ci-fuzz-smoke: $1, fuzzing skipped"
    [ "${FUZZ_REQUIRED:-0}" = 1 ] && exit 1
    exit 0
}
command -v clang >/dev/null 2>&1 || skip "clang not installed (apt-get install clang)"
libfuzzer=$(clang -print-file-name=libclang_rt.fuzzer-x86_64.a)
[ -f "$libfuzzer" ] || skip "clang has no libFuzzer ($libfuzzer)"

CC=clang CXX=clang++ cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DAMX_WERROR=ON -DAMX_FUZZ=ON >/dev/null
targets=${FUZZ_TARGETS:-$(cat "$build/fuzz/targets.txt")}
build_list=fuzz_gen_corpus
for t in $targets; do build_list="$build_list fuzz_$t"; done
# shellcheck disable=SC2086
cmake --build "$build" -j "$jobs" --target $build_list >/dev/null

work=$(mktemp -d "${TMPDIR:-/tmp}/animix-fuzz.XXXXXX")
"$build/fuzz/fuzz_gen_corpus" "$work/seeds" >/dev/null
mkdir -p fuzz/crashes
status=0
printf '%-10s %10s %8s %8s %7s %9s  %s\n' target execs exec/s cov ft corpus result
for t in $targets; do
    mkdir -p "$work/new/$t"
    seeds="$work/seeds/$t"
    [ -d "fuzz/corpus/$t" ] && seeds="fuzz/corpus/$t $seeds"
    dict=""
    [ -f "fuzz/dict/$t.dict" ] && dict="-dict=fuzz/dict/$t.dict"
    log="$work/$t.log"
    result=ok
    # shellcheck disable=SC2086
    ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1 \
        "$build/fuzz/fuzz_$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 \
        -artifact_prefix="fuzz/crashes/$t-" $dict "$work/new/$t" $seeds >"$log" 2>&1 || result=CRASH
    done_line=$(grep -E '^#[0-9]+[[:space:]]+DONE' "$log" | tail -1 || true)
    [ -n "$done_line" ] || done_line=$(grep -E '^#[0-9]+' "$log" | tail -1 || true)
    execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
    speed=$(echo "$done_line" | sed -n 's/.*exec\/s: \([0-9]*\).*/\1/p')
    cov=$(echo "$done_line" | sed -n 's/.*cov: \([0-9]*\).*/\1/p')
    ft=$(echo "$done_line" | sed -n 's/.*ft: \([0-9]*\).*/\1/p')
    corp=$(echo "$done_line" | sed -n 's/.*corp: \([0-9]*\/[0-9a-zA-Z]*\).*/\1/p')
    printf '%-10s %10s %8s %8s %7s %9s  %s\n' "$t" "${execs:-?}" "${speed:-?}" "${cov:-?}" "${ft:-?}" "${corp:-?}" "$result"
    if [ "$result" != ok ]; then
        status=1
        grep -E 'ERROR|invariant|SUMMARY|Test unit written' "$log" | head -20 || true
    fi
done
if [ "${FUZZ_KEEP:-0}" = 1 ]; then
    echo "new corpus entries and logs: $work"
else
    rm -rf "$work"
fi
[ "$status" = 0 ] && echo "ci-fuzz-smoke: no crash (${seconds}s per target)"
exit "$status"
