#!/bin/sh
# Command-line behaviour of gridshadow-preprocess and gridshadow-render: the JSON keys scripts rely
# on, one-line errors with exit status 1, and no output file left behind on failure.
# Usage: test_cli.sh BUILD_TOOLS_DIR SOURCE_DIR WORK_DIR
set -u
tools=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
fails=0 passes=0
check() {  # check NAME CONDITION...
  name=$1; shift
  if "$@"; then passes=$((passes + 1)); else fails=$((fails + 1)); echo "FAIL: $name"; fi
}
# expect_error NAME EXPECTED_SUBSTRING OUTPUT_FILE CMD...: exit 1, one stderr line "error: ...", no output file
expect_error() {
  name=$1 want=$2 out=$3; shift 3
  "$@" >"$work/stdout" 2>"$work/stderr"; rc=$?
  check "$name: exit 1 (got $rc)" [ "$rc" -eq 1 ]
  check "$name: one line on stderr" [ "$(wc -l <"$work/stderr")" -eq 1 ]
  check "$name: starts with 'error: '" grep -q '^error: ' "$work/stderr"
  check "$name: mentions '$want'" grep -qF -- "$want" "$work/stderr"
  check "$name: no output left" [ ! -e "$out" ]
  check "$name: no temporary left" [ -z "$(ls "$(dirname "$out")" 2>/dev/null | grep '\.tmp\.' || true)" ]
}

pre="$tools/gridshadow-preprocess"
ren="$tools/gridshadow-render"
chk="$tools/gridshadow-check"

"$pre" "$src/meshes/teapot.obj" -o "$work/teapot.gsg" --json >"$work/stats.json"
check "preprocess exits 0" [ $? -eq 0 ]
for key in triangles_in triangles_degenerate_removed triangles budget coarse_resolution subgrids \
           voxels tris_per_voxel voxels_over_budget references bytes build_seconds \
           refinement_steps probed_steps build_phase_seconds; do
  check "json has $key" grep -q "\"$key\":" "$work/stats.json"
done
check "json min/mean/max" grep -q '"mean":' "$work/stats.json"
check "teapot triangles_in 6400" grep -q '"triangles_in": 6400' "$work/stats.json"
check "teapot degenerate 80" grep -q '"triangles_degenerate_removed": 80' "$work/stats.json"
"$pre" "$src/meshes/teapot.obj" -o "$work/u50.gsg" --uniform 50 --json >"$work/u50.json"
check "uniform 50 has 125000 voxels" grep -q '"voxels": 125000' "$work/u50.json"
"$pre" "$src/meshes/five_cubes.json" -o "$work/cubes.gsg" >"$work/cubes.txt"
check "scene file preprocesses" [ -s "$work/cubes.gsg" ]

expect_error "missing input" "nope.obj" "$work/x.gsg" "$pre" "$work/nope.obj" -o "$work/x.gsg"
printf 'v 0 0 0\nv 1 0 0\nf 1 2 9\n' >"$work/bad.obj"
expect_error "bad index" "bad.obj" "$work/y.gsg" "$pre" "$work/bad.obj" -o "$work/y.gsg"
expect_error "budget 0" "--budget" "$work/z.gsg" "$pre" "$src/meshes/cube.obj" -o "$work/z.gsg" --budget 0
expect_error "unwritable output" "missing_dir/o.gsg" "$work/missing_dir/o.gsg" \
  "$pre" "$src/meshes/cube.obj" -o "$work/missing_dir/o.gsg"
head -c 100 "$work/teapot.gsg" >"$work/trunc.gsg"
expect_error "truncated gsg" "trunc.gsg" "$work/t.png" "$ren" "$work/trunc.gsg" -o "$work/t.png"
expect_error "unknown method" "--method" "$work/m.png" "$ren" "$work/teapot.gsg" -o "$work/m.png" --method fast
expect_error "no-trace with dump" "--no-trace" "$work/nt.png" "$ren" "$work/teapot.gsg" -o "$work/nt.png" --no-trace --dump "$work/ntdump"
expect_error "heatmap over the output" "--heatmap" "$work/h.png" "$ren" "$work/teapot.gsg" -o "$work/h.png" --heatmap "$work/h.png"
expect_error "no-trace with heatmap" "--no-trace" "$work/nth.png" "$ren" "$work/teapot.gsg" -o "$work/nto.png" --no-trace --heatmap "$work/nth.png"
check "no-trace with heatmap: no image left" [ ! -e "$work/nto.png" ]
expect_error "heatmap option without heatmap" "--cost-max" "$work/nh.png" "$ren" "$work/teapot.gsg" -o "$work/nh.png" --cost-max 8
expect_error "heatmap in a missing directory" "missing_dir" "$work/hm.png" "$ren" "$work/teapot.gsg" -o "$work/hm.png" --heatmap "$work/missing_dir/x.png"
expect_error "heatmap of a shadow map" "shadowmap" "$work/hs.png" "$ren" "$work/teapot.gsg" -o "$work/hso.png" --method shadowmap --heatmap "$work/hs.png"
check "heatmap of a shadow map: no image left" [ ! -e "$work/hso.png" ]
expect_error "negative cost max" "--cost-max" "$work/cm.png" "$ren" "$work/teapot.gsg" -o "$work/cm.png" --heatmap "$work/cmh.png" --cost-max -3
check "negative cost max: no heatmap left" [ ! -e "$work/cmh.png" ]
expect_error "tiny texture limit" "--max-texture-size" "$work/s.png" \
  "$ren" "$work/teapot.gsg" -o "$work/s.png" --max-texture-size 8

"$ren" "$work/teapot.gsg" -o "$work/teapot.png" --size 96x64 --json --dump "$work/dump" >"$work/render.json"
check "render exits 0" [ $? -eq 0 ]
for key in method width height frame_ms shadowed_pixels lit_pixels facing_away_pixels texture_pages texture_bytes; do
  check "render json has $key" grep -q "\"$key\":" "$work/render.json"
done
check "png written" [ -s "$work/teapot.png" ]
# A scene format's import counts, in both tools' statistics; none for a mesh file.
for tool in pre ren; do
  case $tool in
    pre) "$pre" "$src/meshes/room.glb" -o "$work/room.gsg" --json >"$work/room_$tool.json" ;;
    ren) "$ren" "$src/meshes/room.glb" -o "$work/room.png" --size 32x32 --json >"$work/room_$tool.json" ;;
  esac
  check "$tool: room.glb exits 0" [ $? -eq 0 ]
  check "$tool json: 15 nodes" grep -q '"nodes": 15' "$work/room_$tool.json"
  check "$tool json: 7 instances expanded" grep -q '"instances_expanded": 7' "$work/room_$tool.json"
  check "$tool json: 2 line segments skipped" grep -q '"primitives_skipped": 2' "$work/room_$tool.json"
  check "$tool json: meshes" grep -q '"meshes": 7' "$work/room_$tool.json"
done
check "render json of a .gsg has no import counts" sh -c "! grep -q '\"nodes\"' '$work/render.json'"
for f in position triangle shadow triangles caster; do
  check "dump has $f.npy" [ -s "$work/dump/$f.npy" ]
done
check "dump meta names the light" grep -q '"type": "point"' "$work/dump/meta.json"
check "dump meta names the method" grep -q '"method": "twolevel"' "$work/dump/meta.json"

"$ren" "$work/teapot.gsg" -o "$work/teapot2.png" --size 96x64 --json --heatmap "$work/heat.png" --cost-simd-group \
  --cost-channel cells >"$work/heat.json"
check "heatmap render exits 0" [ $? -eq 0 ]
check "heatmap png written" [ -s "$work/heat.png" ]
for key in cells_visited_per_traced_pixel triangles_tested_per_traced_pixel group_cells_visited_per_traced_pixel \
           group_triangles_tested_per_traced_pixel heatmap; do
  check "heatmap json has $key" grep -q "\"$key\":" "$work/heat.json"
done
# The figures are measured, not placeholders: some triangles tested, and a group's most no less.
figure() { sed -n "s/.*\"$1\": \([0-9.e+-]*\).*/\1/p" "$work/heat.json"; }
own=$(figure triangles_tested_per_traced_pixel) group=$(figure group_triangles_tested_per_traced_pixel)
check "heatmap json: tests per pixel > 0 ($own)" awk -v a="$own" 'BEGIN { exit !(a > 0) }'
check "heatmap json: group's tests >= own ($group >= $own)" awk -v a="$own" -v b="$group" 'BEGIN { exit !(b >= a) }'
# The PNG has the frame's size (IHDR: width and height, big-endian, at bytes 16..23).
check "heatmap png is 96x64" [ "$(od -An -tu1 -j16 -N8 "$work/heat.png" | tr -s ' ')" = " 0 0 0 96 0 0 0 64" ]

# Area lights: the soft shadow's classes in --json and its dump; each bad light one line.
"$ren" "$work/teapot.gsg" -o "$work/soft.png" --size 64x48 --light-sphere -4.7,-2,11.4,0.4 --samples 16 --json \
  --dump "$work/soft_dump" >"$work/soft.json"
check "soft render exits 0" [ $? -eq 0 ]
for key in samples first_sample penumbra_pixels beam_lit beam_shadowed sampled; do
  check "soft json has $key" grep -q "\"$key\":" "$work/soft.json"
done
check "soft json names the light" grep -q '"light": "sphere"' "$work/soft.json"
figure() { sed -n "s/.*\"$1\": \([0-9.e+-]*\).*/\1/p" "$work/soft.json"; }
classes=$(( $(figure beam_lit) + $(figure beam_shadowed) + $(figure sampled) ))
due=$(( $(figure lit_pixels) + $(figure shadowed_pixels) + $(figure penumbra_pixels) ))
check "soft json: the beam classes cover the pixels sampled ($classes = $due)" [ "$classes" -eq "$due" ]
check "soft dump has samples.npy" [ -s "$work/soft_dump/samples.npy" ]
check "soft dump meta names the sphere" grep -q '"type": "sphere"' "$work/soft_dump/meta.json"
"$chk" "$work/soft_dump" --json >"$work/soft_check.json"
check "soft dump checks exactly" grep -q '"passed": true' "$work/soft_check.json"
expect_error "sphere of radius 0" "radius" "$work/s0.png" "$ren" "$work/teapot.gsg" -o "$work/s0.png" --light-sphere 0,0,9,0
expect_error "rect with parallel edges" "parallel" "$work/s1.png" "$ren" "$work/teapot.gsg" -o "$work/s1.png" \
  --light-rect 0,0,9,1,0,0,2,0,0
expect_error "sphere with three numbers" "x,y,z,r" "$work/s2.png" "$ren" "$work/teapot.gsg" -o "$work/s2.png" --light-sphere 0,0,9
expect_error "samples out of range" "--samples" "$work/s3.png" "$ren" "$work/teapot.gsg" -o "$work/s3.png" \
  --light-sphere 0,0,9,1 --samples 2000
expect_error "sun angle without sun" "--sun-angle" "$work/s4.png" "$ren" "$work/teapot.gsg" -o "$work/s4.png" --sun-angle 2
expect_error "two lights" "one light" "$work/s5.png" "$ren" "$work/teapot.gsg" -o "$work/s5.png" --light 0,0,9 \
  --light-sphere 0,0,9,1
expect_error "pcss of a point light" "pcss" "$work/s6.png" "$ren" "$work/teapot.gsg" -o "$work/s6.png" --method pcss
expect_error "shadowmap of an area light" "pcss" "$work/s7.png" "$ren" "$work/teapot.gsg" -o "$work/s7.png" \
  --method shadowmap --light-sphere 0,0,9,1

echo "$passes passed, $fails failed"
[ "$fails" -eq 0 ]
