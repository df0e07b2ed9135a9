#!/bin/sh
# The main job: install dependencies, build, preprocess the teapot into a budgeted two-level grid
# (printing its statistics), then trace its shadow offscreen (OSMesa) into a PNG.
set -eu
cd "$(dirname "$0")/.."
sh tools/install_deps.sh
sh tools/build.sh
mkdir -p out
./build/tools/gridshadow-preprocess meshes/teapot.obj -o out/teapot.gsg --budget 32
MESA_SHADER_CACHE_DIR="$PWD/build/mesa_shader_cache" \
  ./build/tools/gridshadow-render out/teapot.gsg -o out/teapot.png --size 1024x1024
echo "shadowed teapot: $PWD/out/teapot.png"
