#!/bin/sh
# Installs the build tree into a temporary prefix, then builds an outside
# program against it through find_package (static and shared) and pkg-config.
# Usage: run.sh BUILD_DIR SOURCE_DIR C_COMPILER [C_FLAGS]
# (C_FLAGS: what the library was built with that its users need, e.g. sanitizers)
set -eu
build=$1 src=$2 cc=$3 cflags=${4:-}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cmake --install "$build" --prefix "$work/prefix" >/dev/null
cmake -S "$src/tests/install" -B "$work/consumer" -DCMAKE_C_COMPILER="$cc" \
    -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_C_FLAGS="$cflags" >/dev/null
cmake --build "$work/consumer" >/dev/null
"$work/consumer/consumer_static"
LD_LIBRARY_PATH="$work/prefix/lib:${LD_LIBRARY_PATH:-}" "$work/consumer/consumer_shared"
if command -v pkg-config >/dev/null 2>&1; then
    pcdir=$(find "$work/prefix" -name animix.pc -exec dirname {} \; | head -n 1)
    flags=$(PKG_CONFIG_PATH="$pcdir" pkg-config --cflags --libs --static animix)
    # shellcheck disable=SC2086
    "$cc" -std=c11 $cflags "$src/tests/install/consumer.c" -o "$work/consumer_pc" $flags
    LD_LIBRARY_PATH="$work/prefix/lib:${LD_LIBRARY_PATH:-}" "$work/consumer_pc"
else
    echo "pkg-config not installed: pkg-config check skipped"
fi
