#!/bin/sh
# ThreadSanitizer run of tests/test_threads.c: several threads evaluate their
# own mixers and skeleton instances over one shared, loaded animation set and
# must match the single-threaded results bit for bit; TSan reports any data
# race (halt_on_error: the first report fails the run).
#   scripts/ci-tsan.sh           (TSAN_BUILD=dir, default build-tsan; CC=gcc works too)
set -eu
cd "$(dirname "$0")/.."
build=${TSAN_BUILD:-build-tsan}
cc=${CC:-clang}
command -v "$cc" >/dev/null 2>&1 || cc=gcc
jobs=$(nproc 2>/dev/null || echo 2)

CC=$cc cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DAMX_WERROR=ON \
    -DCMAKE_C_FLAGS="-fsanitize=thread -fno-omit-frame-pointer" \
    -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=thread" >/dev/null
cmake --build "$build" -j "$jobs" --target test_threads >/dev/null
TSAN_OPTIONS="halt_on_error=1 second_deadlock_stack=1" "$build/tests/test_threads"
echo "ci-tsan: no data race ($cc)"
