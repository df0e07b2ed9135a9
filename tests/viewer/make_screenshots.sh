#!/bin/sh
# Runs gridshadow-view in scripted mode under one Xvfb server and leaves the screenshots, logs
# and a gridshadow-render reference in WORK for the check tests (tests/viewer/CMakeLists.txt).
# usage: make_screenshots.sh VIEWER RENDER SOURCE_DIR WORK
set -eu
viewer=$1 render=$2 src=$3 work=$4
rm -rf "$work"
mkdir -p "$work"

# The same frame offscreen (OSMesa), for the viewer's no-HUD screenshot to match.
"$render" "$src/meshes/teapot.obj" -o "$work/render.png" --size 1280x720 > "$work/render.log"
"$render" "$src/meshes/teapot.obj" -o "$work/render_small.png" --size 320x180 > "$work/render_small.log"

# A shader folder with a compile error for the reload test.
cp -r "$src/shaders" "$work/broken_shaders"
sed -i 's/float lit = shadow == 0u || shadow == 4u ? cos_theta : 0.0;/float lit = shadow == 0u || shadow == 4u ? cos_theta : no_such_variable;/' \
  "$work/broken_shaders/shade.frag"
grep -q no_such_variable "$work/broken_shaders/shade.frag"

xvfb-run -a -s "-screen 0 1280x720x24" sh -eu -c '
  v=$0 w=$1 s=$2
  "$v" --frames 3 --orbit 0 --json --screenshot "$w/hud.png" > "$w/hud.json"
  "$v" --frames 1 --no-hud --screenshot "$w/nohud.png" > "$w/nohud.log"
  "$v" "$s/tests/viewer/no_casters.json" --frames 1 --no-hud --screenshot "$w/no_casters.png" > "$w/no_casters.log"
  "$v" --frames 1 --no-hud --grid --screenshot "$w/grid.png" > "$w/grid.log"
  "$v" --frames 1 --no-hud --show cost --screenshot "$w/cost.png" > "$w/cost.log"
  "$v" --frames 1 --no-hud --show mask --screenshot "$w/mask.png" > "$w/mask.log"
  "$v" --frames 1 --no-hud --method uniform --uniform-res 16 --screenshot "$w/uniform.png" > "$w/uniform.log"
  "$v" --frames 1 --no-hud --method bvh --screenshot "$w/bvh.png" > "$w/bvh.log"
  "$v" --frames 1 --no-hud --method shadowmap --screenshot "$w/shadowmap.png" > "$w/shadowmap.log"
  "$v" --frames 1 --no-hud --method brute --size 320x180 --screenshot "$w/brute_small.png" > "$w/brute_small.log"
  "$v" --frames 1 --no-hud --render-scale 0.5 --screenshot "$w/half.png" > "$w/half.log"
  "$v" --frames 4 --no-hud --orbit 10 --light-path 20 --screenshot "$w/orbit.png" > "$w/orbit.log"
  "$v" --frames 6 --no-hud --light-shape sphere --light-size 0.15 --samples 4 --json --screenshot "$w/soft.png" > "$w/soft.json"
  "$v" --frames 3 --reload --shader-dir "$w/broken_shaders" --screenshot "$w/reload_error.png" \
    > "$w/reload_error.log" 2> "$w/reload_error.err"
' "$viewer" "$work" "$src"
echo "screenshots in $work"
