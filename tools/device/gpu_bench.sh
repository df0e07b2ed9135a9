#!/bin/bash
# On a GPU machine lent through the device tool: the bench's table for EGL on the GPU, at 1024x1024
# and 3840x2160, from the kit tools/device/make_kit.sh packed here (.device/kit.tgz). One call:
#   device.run  command: "bash tools/device/gpu_bench.sh"   carry: [".device"]   timeout_s: 600
# What comes back ($OUT): machine.txt (GL and EGL first: vendor, renderer, the EGL vendor
# libraries found and why NVIDIA's would not load), log.txt, rows_NAME.jsonl (every row of every
# run, written as it finishes), summary_1024.md, summary_4k.md and results.tgz (every finished
# run's results.json/csv, to redraw with gridshadow-bench --summarize). Each scene is its own bench
# run under its own limit, which --scene-seconds trims its sweeps to fit, and the rows reach $OUT
# while it runs, so a call cut short or killed keeps every row measured before. The limits add up
# to 350 s, inside one 9-minute call with the machine's start.
# Here, without a GPU: `bash tools/device/gpu_bench.sh quick` (Mesa's EGL device, 10 s);
# GRIDSHADOW_KIT_GLIBC=1 forces the kit's own glibc, as on a machine whose glibc is too old.
set -u
mode=${1:-full}
out=${OUT:-$PWD/out/device}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$out"
log=$out/log.txt
: >"$log"
say() { echo "$*" | tee -a "$log"; }

tar xzf .device/kit.tgz -C "$work" || { say "gpu_bench: .device/kit.tgz missing: run tools/device/make_kit.sh and carry .device"; exit 1; }
kit=$work/kit
libs=$kit/lib
for d in /usr/local/nvidia/lib64 /usr/local/nvidia/lib; do [ -d "$d" ] && libs=$libs:$d; done
export LD_LIBRARY_PATH=$libs${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}
vendor=/usr/local/nvidia/share/glvnd/egl_vendor.d/10_nvidia.json
[ -f "$vendor" ] && export __EGL_VENDOR_LIBRARY_FILENAMES=$vendor
# The machine's glibc, or the kit's where that is older than the kit was built against.
have=$(getconf GNU_LIBC_VERSION 2>/dev/null | awk '{print $2}')
need=$(cat "$kit/glibc/needed")
launch=()
if [ "${GRIDSHADOW_KIT_GLIBC:-0}" = 1 ] || [ -z "$have" ] || [ "${have#*.}" -lt "${need#*.}" ]; then
    launch=("$kit/glibc/ld-linux-x86-64.so.2" --library-path "$kit/glibc:$LD_LIBRARY_PATH")
fi
# EGL's vendor libraries (glvnd): the JSON files that name them, and whether each library loads.
egl_diagnosis() {
    local found=0
    nvidia=0
    for d in ${__EGL_VENDOR_LIBRARY_FILENAMES:+$(dirname "$__EGL_VENDOR_LIBRARY_FILENAMES")} \
             /usr/local/nvidia/share/glvnd/egl_vendor.d /etc/glvnd/egl_vendor.d /usr/share/glvnd/egl_vendor.d; do
        for j in "$d"/*.json; do
            [ -f "$j" ] || continue
            found=1
            lib=$(grep -o '"library_path"[^,}]*' "$j" | sed 's/.*: *"\(.*\)"/\1/')
            where=$(ldconfig -p 2>/dev/null | awk -v n="$lib" '$1 == n {print $NF; exit}')
            [ -z "$where" ] && for p in ${LD_LIBRARY_PATH//:/ }; do [ -f "$p/$lib" ] && where=$p/$lib && break; done
            echo "egl vendor: $j -> $lib (${where:-not found on the loader path: EGL cannot use this vendor})"
            case $lib in *nvidia*) [ -n "$where" ] && nvidia=1 ;; esac
        done
    done
    [ $found = 1 ] || echo "egl vendor: no glvnd vendor JSON found: EGL has no driver at all here"
    [ "$nvidia" = 1 ] || echo "egl vendor: none is NVIDIA's (10_nvidia.json naming libEGL_nvidia.so.0): EGL cannot reach an NVIDIA GPU"
}
{
    date -u
    echo "cores: $(nproc); glibc: ${have:-unknown}, kit needs $need; $([ ${#launch[@]} -gt 0 ] && echo "the kit's glibc" || echo "the machine's glibc")"
    egl_diagnosis
    if command -v nvidia-smi >/dev/null; then
        nvidia-smi -L 2>&1
        nvidia-smi --query-gpu=name,driver_version,clocks.max.sm,memory.total --format=csv 2>&1
    else
        echo "nvidia-smi: not on this machine"
    fi
} >"$out/machine.txt"
cat "$out/machine.txt" >>"$log"

runs=""
bench() {  # bench LIMIT_S NAME ARGS...: one bench run into $work/NAME; its summary and results kept
    local limit=$1 name=$2
    shift 2
    say "== $name: gridshadow-bench $* ($(date -u +%T))"
    # -k: a process stuck in the driver that ignores TERM still ends inside the limit.
    # The sweeps stop at 60 % of the limit, leaving the rest for the rows every table needs.
    timeout -k 5 "$limit" "${launch[@]}" "$kit/bin/gridshadow-bench" --backend egl --source-dir "$kit/src" \
        --out "$work/$name" --rows "$out/rows_$name.jsonl" --scene-seconds $((limit * 6 / 10)) "$@" >>"$log" 2>&1
    say "   rc $? ($(date -u +%T))"
    [ -f "$work/$name/results.json" ] || return 0
    case $name in *4k*) f=$out/summary_4k.md ;; *) f=$out/summary_1024.md ;; esac
    { echo "# $name"; cat "$work/$name/summary.md"; echo; } >>"$f"
    runs="$runs $name"
    # shellcheck disable=SC2086
    (cd "$work" && tar czf "$out/results.tgz.part" --exclude='*.png' --exclude='*.gp' $runs) &&
        mv "$out/results.tgz.part" "$out/results.tgz"
}

# Does EGL reach the GPU? One frame of the teapot; its renderer string (or the error) in the log.
if ! timeout -k 5 60 "${launch[@]}" "$kit/bin/gridshadow-render" "$kit/src/meshes/teapot.obj" --backend egl --json \
        -o "$work/teapot.png" >"$work/first.json" 2>>"$log"; then
    say "gpu_bench: the first frame failed (above)"
    exit 1
fi
grep -e '"renderer"' -e '"vendor"' -e '"frame_ms"' "$work/first.json" | tee -a "$log" "$out/machine.txt"

all="twolevel,density,uniform,brute,shadowmap,ablation,embree"
if [ "$mode" = quick ]; then
    bench 60 q1024_teapot --quick --no-embree --scenes teapot --methods "$all"
    bench 60 q4k_teapot --quick --size 200 --height 120 --scenes teapot --methods twolevel,uniform,embree --no-check
else
    # In the order of what the table needs first. 1024x1024: every method with the exact check,
    # as on llvmpipe (the build's scaling is CPU work, measured on the project's own machine).
    # 3840x2160: the grids' and Embree's rays/s on the same rays (no check: 8 M pixels a frame).
    bench 50 s1024_teapot --scenes teapot --methods "$all"
    bench 50 s1024_stadium --scenes stadium --methods "$all"
    bench 25 s4k_teapot --size 3840 --height 2160 --scenes teapot --methods twolevel,uniform,embree --no-check
    bench 25 s4k_stadium --size 3840 --height 2160 --scenes stadium --methods twolevel,uniform,embree --no-check
    bench 30 s1024_five_cubes --scenes five_cubes --methods "$all"
    bench 50 s1024_teapot_100k --scenes teapot_100k --methods "$all"
    bench 70 s1024_teapot_1m --scenes teapot_1m --methods "$all"
    bench 25 s4k_teapot_1m --size 3840 --height 2160 --scenes teapot_1m --methods twolevel,uniform,embree --no-check
    bench 25 s4k_teapot_100k --size 3840 --height 2160 --scenes teapot_100k --methods twolevel,uniform,embree --no-check
fi
ls -la "$out" | tee -a "$log"
