#!/bin/sh
# The NEON kernels (src/kernel/kernel_simd.h: AArch64 Advanced SIMD, used by
# the pose path, the mixer's bones, skeleton instances and compressed clips) under emulation: cross-compiles the core library, its tests
# and the examples for aarch64 (AMX_CORE_ONLY: no animix_io, tool or fuzz
# targets) with cmake/toolchain-aarch64.cmake and runs them under qemu-aarch64.
# tests/test_pose compares the NEON sampling, blending and model matrices bit
# for bit with the scalar reference and prints "NEON == scalar" lines, which
# this script requires; the objects of the modules that run the kernels must
# contain no fused multiply-add.
# Correctness only: emulated timings say nothing about ARM hardware.
# Missing tools are installed with apt-get when run as root; otherwise (or if
# that fails) the run is skipped with exit status 0, unless NEON_REQUIRED=1.
#   scripts/ci-neon.sh        (NEON_BUILD=dir, default build-aarch64)
set -eu
cd "$(dirname "$0")/.."
build=${NEON_BUILD:-build-aarch64}
triple=aarch64-linux-gnu
sysroot=/usr/$triple
packages="gcc-aarch64-linux-gnu libc6-dev-arm64-cross qemu-user"
jobs=$(nproc 2>/dev/null || echo 2)

have_tools() {
    command -v "$triple-gcc" >/dev/null 2>&1 && command -v qemu-aarch64 >/dev/null 2>&1 &&
        [ -e "$sysroot/lib/ld-linux-aarch64.so.1" ] && [ -e "$sysroot/include/stdio.h" ]
}
if ! have_tools && [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then
    echo "ci-neon: installing $packages"
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq >/dev/null || true
    # shellcheck disable=SC2086
    apt-get install -y -qq $packages >/dev/null || true
fi
if ! have_tools; then
    echo "ci-neon: skipped: needs $triple-gcc, its libc and qemu-aarch64 (apt-get install $packages)"
    [ "${NEON_REQUIRED:-0}" = 1 ] && exit 1
    exit 0
fi

# Release (-O3, the benchmark flags): Debian's aarch64 gcc 12.2 hits an
# internal compiler error vectorising tests/test_math.c at -O2.
cmake -S . -B "$build" -DCMAKE_TOOLCHAIN_FILE=cmake/toolchain-aarch64.cmake -DAMX_CORE_ONLY=ON \
    -DCMAKE_BUILD_TYPE=Release -DAMX_WERROR=ON >/dev/null
cmake --build "$build" -j "$jobs" >/dev/null

# No fused multiply-add where the kernels run (bit-identity with the scalar code).
modules="kernel pose compress mixer skeleton"
fused=0
for m in $modules; do
    n=$(for o in "$build"/CMakeFiles/animix_objects.dir/src/$m/*.o; do
        "$triple-objdump" -d "$o"; done | grep -cE '\s(fmla|fmls|fmadd|fmsub|fnmadd|fnmsub)\s' || true)
    [ "$n" = 0 ] || echo "ci-neon: $n fused multiply-add instructions in src/$m objects" >&2
    fused=$((fused + n))
done
[ "$fused" = 0 ] || exit 1

log="$build/test_pose.log"
qemu-aarch64 -L "$sysroot" "$build/tests/test_pose" >"$log" 2>&1 || { cat "$log"; echo "ci-neon: test_pose failed" >&2; exit 1; }
grep -E '== scalar|passed' "$log"
checked=$(grep -c 'NEON == scalar.*: 0 differ' "$log" || true)
if [ "$checked" -lt 7 ]; then
    echo "ci-neon: expected 7 'NEON == scalar ... 0 differ' lines from test_pose, got $checked" >&2
    exit 1
fi
(cd "$build" && ctest --output-on-failure -j "$jobs" -E '^test_pose$')
echo "ci-neon: NEON kernels bit-identical to the scalar reference under qemu-aarch64 ($checked checks), core tests passed"
