#!/bin/sh
# example_package.sh BUILD SRC NAME WORK RENDER COMPARE GENERATOR: installs the build into a fresh
# prefix, builds examples/NAME there as its own CMake project with find_package(gridshadow), runs
# it offscreen, renders the grid it saved with gridshadow-render (same default view) and compares
# the two shadows pixel for pixel.
set -eu
build=$1 src=$2 name=$3 work=$4 render=$5 compare=$6 generator=$7
rm -rf "$work"
mkdir -p "$work"
cmake --install "$build" --prefix "$work/prefix" >"$work/install.log"
echo "installed: $(find "$work/prefix" -type f | wc -l) files under $work/prefix"
cmake -S "$src/examples/$name" -B "$work/build" -G "$generator" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$work/prefix" >"$work/configure.log"
cmake --build "$work/build" >"$work/build.log"
"$work/build/gridshadow-$name" --offscreen "$work/frame.png" --mask "$work/mask.png" --save-grid "$work/scene.gsg" \
  --size 320x240
"$render" "$work/scene.gsg" -o "$work/render.png" --size 320x240 --dump "$work/dump" --json >"$work/render.json"
# For the companion test that proves the comparison bites: the default light moved by 2 %.
sed -n '/"light"/,/]/p' "$work/dump/meta.json" | tr -d ' \n' | sed 's/.*"position":\[\([^]]*\)\].*/\1/' |
  awk -F, '{ printf "%.6f,%.6f,%.6f\n", $1 * 1.02, $2, $3 }' >"$work/moved_light"
"$compare" "$work/mask.png" "$work/dump"
