#!/bin/sh
# Builds (if needed) and runs the whole test suite.
set -eu
cd "$(dirname "$0")/.."
sh tools/build.sh
cd build
ctest --output-on-failure -j "$(nproc)"
