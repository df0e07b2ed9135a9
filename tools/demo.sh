#!/bin/sh
# The main job: install dependencies, build, preprocess the teapot into a budgeted two-level grid
# and print its statistics.
set -eu
cd "$(dirname "$0")/.."
sh tools/install_deps.sh
sh tools/build.sh
mkdir -p out
./build/tools/gridshadow-preprocess meshes/teapot.obj -o out/teapot.gsg --budget 32
