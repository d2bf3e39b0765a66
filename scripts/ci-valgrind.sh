#!/bin/sh
# Valgrind memcheck on the reader and mixer tests and on the fuzz corpus
# replays (the plain, non-sanitized build: valgrind and ASan do not mix).
# Any memcheck error or leak fails the run.
#   scripts/ci-valgrind.sh            (after make test; BUILD=dir to choose the build)
set -eu
cd "$(dirname "$0")/.."
build=${BUILD:-build}
jobs=$(nproc 2>/dev/null || echo 2)

if ! command -v valgrind >/dev/null 2>&1; then
    echo "ci-valgrind: valgrind not installed (apt-get install valgrind)" >&2
    exit 1
fi
if [ ! -f "$build/CMakeCache.txt" ]; then
    cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DAMX_WERROR=ON >/dev/null
fi
cmake --build "$build" -j "$jobs" >/dev/null

# Tests: the readers, the mixer and its users, fault injection.
programs=""
for t in test_gltf test_gltf_data test_gltf_errors test_bvh test_binary_format test_json_format test_mixer \
         test_skeleton_mixer test_playlist test_faults test_threads; do
    [ -x "$build/tests/$t" ] && programs="$programs $build/tests/$t"
done
# Fuzz targets replaying their corpus (committed + generated).
"$build/fuzz/fuzz_gen_corpus" "$build/fuzz/corpus-generated" >/dev/null
replays=""
for t in $(cat "$build/fuzz/targets.txt"); do
    replays="$replays $t"
done

logdir=$(mktemp -d "${TMPDIR:-/tmp}/animix-valgrind.XXXXXX")
vg="valgrind -q --error-exitcode=1 --leak-check=full --track-origins=yes --num-callers=30"
run() { # name command...
    name=$1
    shift
    if $vg "$@" >"$logdir/$name.log" 2>&1; then
        echo "ok   $name"
    else
        echo "FAIL $name"
        tail -40 "$logdir/$name.log"
        return 1
    fi
}
status=0
# Two at a time: valgrind is single-threaded.
pids=""
for p in $programs; do
    run "$(basename "$p")" "$p" &
    pids="$pids $!"
    if [ "$(echo $pids | wc -w)" -ge "$jobs" ]; then
        for pid in $pids; do wait "$pid" || status=1; done
        pids=""
    fi
done
for pid in $pids; do wait "$pid" || status=1; done
for t in $replays; do
    corpora="$build/fuzz/corpus-generated/$t"
    [ -d "fuzz/corpus/$t" ] && corpora="fuzz/corpus/$t $corpora"
    # shellcheck disable=SC2086
    run "fuzz_${t}_replay" "$build/fuzz/fuzz_${t}_replay" $corpora || status=1
done
rm -rf "$logdir"
[ "$status" = 0 ] && echo "ci-valgrind: no memcheck error, no leak"
exit "$status"
