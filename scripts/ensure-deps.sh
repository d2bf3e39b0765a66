#!/bin/sh
# Makes sure the tools and Debian packages the build needs are present.
# As root on Debian it installs what is missing with apt-get; otherwise it
# prints what is missing and exits 1. Usage: scripts/ensure-deps.sh [extra-package ...]
set -eu

# command:package pairs the build needs
need="cc:gcc c++:g++ cmake:cmake make:make"
missing=""
for pair in $need; do
    cmd=${pair%%:*}
    pkg=${pair#*:}
    command -v "$cmd" >/dev/null 2>&1 || missing="$missing $pkg"
done
# Debian packages (libraries) the build needs, plus those given as arguments.
packages="libcjson-dev libstb-dev fonts-dejavu-core $*"
for pkg in $packages; do
    dpkg -s "$pkg" >/dev/null 2>&1 || missing="$missing $pkg"
done

[ -z "$missing" ] && exit 0

if [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null 2>&1; then
    echo "animix: installing missing Debian packages:$missing" >&2
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq >/dev/null
    # shellcheck disable=SC2086
    apt-get install -y -qq $missing >/dev/null
    exit 0
fi

echo "animix: missing packages:$missing" >&2
echo "animix: install them with: sudo apt-get install$missing" >&2
exit 1
