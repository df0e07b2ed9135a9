#!/bin/sh
# breakdown.sh: where a frame's time goes, by subtraction. Renders one input with shader copies
# cut short at successive points of the walk (the cuts are edits of traverse.glsl that fail
# loudly if the line they replace has changed) and times them interleaved, median of ROUNDS:
#   fixed   the ray is never traced: the compiler removes the tracing code (G-buffer, shading,
#           the visible triangle's fetches, and the pre-pass where it runs: prepass.hpp)
#   skipped every ray returns at the start of trace_shadow_ray on a uniform test: llvmpipe
#           still runs every branch of the code after it once per 8 pixels (masked)
#   walk    both levels walked, headers and cell records fetched, no triangle fetched or tested
#   nofine  everything but the fine walks (split cells' shared lists are still tested)
#   full    the real shader
# so skipped-fixed is what the tracing code costs where no lane needs it, walk-fixed the walk,
# full-walk the triangle fetches and tests, full-nofine the fine walks with their triangles.
# The cut shaders give wrong shadows: timing only.
#
# usage: tools/bench/breakdown.sh RENDER INPUT ROUNDS [gridshadow-render options...]
# e.g.   tools/bench/breakdown.sh build/tools/gridshadow-render meshes/teapot.obj 5 --method twolevel --budget 32
# With gridshadow-bench in place of RENDER, INPUT is a bench scene and the times are its GPU
# segment pass on the Embree comparison's rays (budget 32), where `fixed` is reading the segment
# and writing the answer (twice where the pre-pass runs); extra options go to gridshadow-bench:
#        tools/bench/breakdown.sh build/tools/bench/gridshadow-bench teapot_1m 3
set -eu
render=$1 input=$2 rounds=$3
shift 3
src=$(cd "$(dirname "$0")/../.." && pwd)/shaders
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

make_cut() {  # make_cut NAME 'exact line' 'replacement line'
    mkdir -p "$work/$1"
    cp "$src"/* "$work/$1/"
    grep -qxF "$2" "$work/$1/traverse.glsl" || { echo "error: $src/traverse.glsl: no line '$2' to cut ($1)" >&2; exit 1; }
    awk -v old="$2" -v new="$3" '$0 == old { print new; next } { print }' "$src/traverse.glsl" > "$work/$1/traverse.glsl"
}
# Code after an unconditional return is removed by the compiler, so each cut removes what it
# names (and only that: the walk cut still reads every leaf's record). A return on a runtime
# test would not: llvmpipe runs all code after it, masked.
make_cut fixed 'bool trace_shadow_ray(vec3 o, vec3 dir, float t_max, int exclude) {' \
    'bool trace_shadow_ray(vec3 o, vec3 dir, float t_max, int exclude) { return false;'
make_cut skipped 'bool trace_shadow_ray(vec3 o, vec3 dir, float t_max, int exclude) {' \
    'bool trace_shadow_ray(vec3 o, vec3 dir, float t_max, int exclude) { if (gs_grid_res.x > 0) return false;'
make_cut nofine '            walking = f_begin <= f_end;' '            walking = false;'
make_cut walk '    int begin = int(cell.x);' '    return cell.x == 0xFFFFFFFFu; int begin = int(cell.x);'
mkdir -p "$work/full" && cp "$src"/* "$work/full/"

export MESA_SHADER_CACHE_DIR="$work/cache"
for r in $(seq "$rounds"); do
    for v in fixed skipped walk nofine full; do
        case $(basename "$render") in
        gridshadow-bench*)
            line=$("$render" --scenes "$input" --methods embree --no-check --out "$work/bench" --shader-dir "$work/$v" "$@" 2>&1 >/dev/null |
                   grep '"gridshadow_rays_per_s"' | tail -n 1)
            rays=$(echo "$line" | grep -o '"rays": *[0-9]*' | grep -o '[0-9]*$' || true)
            rps=$(echo "$line" | grep -o '"gridshadow_rays_per_s": *[-0-9.eE+]*' | sed 's/.*: *//' || true)
            [ -n "$rays" ] && [ -n "$rps" ] || { echo "error: $render gave no segment-pass timing ($v)" >&2; exit 1; }
            ms=$(awk -v n="$rays" -v r="$rps" 'BEGIN { printf "%.3f", n / r * 1000 }') ;;
        *)
            ms=$("$render" "$input" -o "$work/x.png" --repeat 5 --json --shader-dir "$work/$v" "$@" |
                 grep -o '"frame_ms": *[0-9.]*' | grep -o '[0-9.]*$') ;;
        esac
        [ -n "$ms" ] || { echo "error: $render gave no timing ($v)" >&2; exit 1; }
        echo "$v $ms" >> "$work/times"
    done
done
for v in fixed skipped walk nofine full; do
    printf '%s ' "$v"
    grep "^$v " "$work/times" | cut -d' ' -f2 | sort -n | awk '{a[NR]=$1} END {printf "%.1f ms (median of %d)\n", a[int((NR+1)/2)], NR}'
done
