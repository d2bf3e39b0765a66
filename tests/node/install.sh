#!/bin/sh
# Installs the readers of tests/node (package-lock.json: the Khronos glTF
# validator, three.js) from the npm registry into DIR (a build folder, never
# the source tree), with the scripts beside them so that node resolves the
# packages. Does nothing when DIR already has this lockfile's packages.
# Never fails the build: without node, npm or the registry it says so and the
# checks that need the packages skip.
set -u
src=$(cd "$(dirname "$0")" && pwd)
dir=${1:?usage: install.sh DIR}
mkdir -p "$dir"
cp "$src/package.json" "$src/package-lock.json" "$src"/*.mjs "$dir/"
if ! command -v node >/dev/null 2>&1 || ! command -v npm >/dev/null 2>&1; then
    echo "node checks: node or npm not found: the glTF validator and three.js checks are skipped"
    exit 0
fi
if [ -f "$dir/node_modules/.package-lock.json" ] && cmp -s "$src/package-lock.json" "$dir/.installed-lock.json"; then
    echo "node checks: packages already installed in $dir"
    exit 0
fi
if (cd "$dir" && npm ci --no-audit --no-fund --loglevel=error); then
    cp "$src/package-lock.json" "$dir/.installed-lock.json"
    echo "node checks: installed $(cd "$dir" && ls node_modules | tr '\n' ' ')into $dir"
else
    echo "node checks: npm ci failed (no access to the npm registry?): the checks that need the packages skip"
fi
exit 0
