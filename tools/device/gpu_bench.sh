#!/bin/bash
# On a GPU machine lent through the device tool: the bench's table for EGL on the GPU, at 1024x1024
# and 3840x2160, from the kit tools/device/make_kit.sh packed here (.device/kit.tgz). One call:
#   device.run  command: "bash tools/device/gpu_bench.sh"   carry: [".device"]   timeout_s: 600
# What comes back ($OUT, at most 8 files): machine.txt, log.txt, one summary per frame size and
# results.tgz (every run's results.json/csv, to redraw with gridshadow-bench --summarize here).
# Each scene is its own bench run, so a run cut short by the time limit keeps the scenes before it.
# Without a GPU (here, Mesa's EGL device) `bash tools/device/gpu_bench.sh quick` tries the kit.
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
export LD_LIBRARY_PATH=$kit/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}
for d in /usr/local/nvidia/lib64 /usr/local/nvidia/lib; do [ -d "$d" ] && LD_LIBRARY_PATH=$LD_LIBRARY_PATH:$d; done
vendor=/usr/local/nvidia/share/glvnd/egl_vendor.d/10_nvidia.json
[ -f "$vendor" ] && export __EGL_VENDOR_LIBRARY_FILENAMES=$vendor
{ date -u; nproc; nvidia-smi -L 2>&1; nvidia-smi --query-gpu=name,driver_version,clocks.max.sm --format=csv 2>&1; } >"$out/machine.txt"

bench() {  # bench LIMIT_S NAME ARGS...: one run into $work/NAME, its summary into $out
    local limit=$1 name=$2
    shift 2
    say "== $name: gridshadow-bench $* ($(date -u +%T))"
    timeout "$limit" "$kit/bin/gridshadow-bench" --backend egl --source-dir "$kit/src" --out "$work/$name" "$@" >>"$log" 2>&1
    local rc=$?
    say "   rc $rc ($(date -u +%T))"
    # Kept as each run ends, so a call cut short keeps what was done (at most 8 files come back).
    if [ -f "$work/$name/summary.md" ]; then
        case $name in *4k) f=$out/summary_4k.md ;; *) f=$out/summary_1024.md ;; esac
        { echo "# $name"; cat "$work/$name/summary.md"; echo; } >>"$f"
    fi
    done_runs="$done_runs $name"
    (cd "$work" && tar czf "$out/results.tgz" --exclude='*.png' --exclude='*.gp' $done_runs)
}
done_runs=""

# Does EGL reach the GPU? One frame of the teapot, its renderer string in the log.
if ! "$kit/bin/gridshadow-render" "$kit/src/meshes/teapot.obj" --backend egl --json -o "$work/teapot.png" \
        >"$work/first.json" 2>>"$log"; then
    say "gpu_bench: the first frame failed (above)"; cp "$work/first.json" "$out/" 2>/dev/null; exit 1
fi
grep -e '"renderer"' -e '"frame_ms"' "$work/first.json" | tee -a "$log"

if [ "$mode" = quick ]; then
    bench 120 q1024 --quick --no-embree --scenes teapot
    bench 120 q4k --quick --size 200 --height 120 --scenes teapot --methods twolevel,uniform,embree --no-check
else
    # 1024x1024, every method with the exact check, as on llvmpipe; the build's scaling is CPU work
    # and is measured on the project's own machine.
    # Limits: 540 s in all, inside device.run's 600 (the first frame and the unpacking take ~10 s).
    for s in teapot:90 stadium:90 five_cubes:60 teapot_100k:90 teapot_1m:120; do
        bench "${s#*:}" "s1024_${s%%:*}" --scenes "${s%%:*}" --methods twolevel,density,uniform,brute,shadowmap,ablation,embree
    done
    # 3840x2160: rays/s of the grids and of Embree on the same rays (no check: 8 M pixels a frame).
    bench 90 s4k --size 3840 --height 2160 --methods twolevel,uniform,embree --no-check
fi
ls -la "$out" | tee -a "$log"
