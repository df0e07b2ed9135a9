#!/bin/sh
# Builds, here, the kit a GPU machine lent through the device tool runs (tools/device/gpu_bench.sh):
# the bench and render tools without OSMesa (whose LLVM alone is over the 64 MiB a call may carry),
# every shared library they load except the C library's and the GL vendor's, and the scene inputs
# (meshes/, the teapot patches), packed into .device/kit.tgz. The machine is bare (no Debian
# packages) and reaches no network, so nothing may be left for it to find.
#   sh tools/device/make_kit.sh          (~4 min on 2 cores; then call device.run with carry [".device"])
set -eu
root=$(cd "$(dirname "$0")/../.." && pwd)
build=${GRIDSHADOW_DEVICE_BUILD:-$root/build-device}
kit=$root/.device/kit
tools="gridshadow-bench gridshadow-render gridshadow-check gridshadow-preprocess gridshadow-teapot"

cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DGRIDSHADOW_OSMESA=OFF \
      -DGRIDSHADOW_BUILD_TESTS=OFF >/dev/null
# shellcheck disable=SC2086
cmake --build "$build" --target $tools -j "${GRIDSHADOW_JOBS:-2}"

rm -rf "$kit" "$root/.device/kit.tgz"
mkdir -p "$kit/bin" "$kit/lib" "$kit/src" "$kit/shared/data"
for t in $tools; do
    found=$(find "$build/tools" -name "$t" -type f -perm -u+x | head -n 1)
    [ -n "$found" ] || { echo "make_kit: $t was not built (is Embree installed? sh tools/install_deps.sh)" >&2; exit 1; }
    cp "$found" "$kit/bin/"
done
# What the dynamic loader of the machine brings itself: glibc's libraries. Everything else travels,
# libstdc++ too (the machine's may be older than Debian 12's).
is_system() {
    case $1 in
        libc.so.*|libm.so.*|libdl.so.*|libpthread.so.*|librt.so.*|ld-linux*|linux-vdso*) return 0 ;;
    esac
    return 1
}
for b in "$kit"/bin/*; do ldd "$b"; done | awk '$2 == "=>" && $3 ~ /^\// {print $3}' | sort -u |
while read -r lib; do
    is_system "$(basename "$lib")" || cp -L "$lib" "$kit/lib/"
done
# The kit must not load OSMesa (LLVM); and nothing but glibc may come from outside it.
if ls "$kit/lib" | grep -q -e OSMesa -e LLVM; then
    echo "make_kit: OSMesa/LLVM in the kit: the build did not take -DGRIDSHADOW_OSMESA=OFF" >&2; exit 1
fi
for b in "$kit"/bin/* "$kit"/lib/*; do
    LD_LIBRARY_PATH="$kit/lib" ldd "$b" | awk '$2 == "=>" {print $1, $3}' | while read -r name path; do
        is_system "$name" && continue
        case $path in
            "$kit"/lib/*) ;;
            *) echo "make_kit: $(basename "$b") loads $name from $path, outside the kit" >&2; exit 1 ;;
        esac
    done
done
cp -r "$root/meshes" "$kit/src/"
cp "$root/../shared/data/teapot.bpt" "$kit/shared/data/"
cp "$root/tools/device/gpu_bench.sh" "$kit/"
tar czf "$root/.device/kit.tgz" -C "$root/.device" kit
rm -rf "$kit"
echo "$root/.device/kit.tgz: $(du -h "$root/.device/kit.tgz" | cut -f1) ($(ls "$build/tools" >/dev/null && echo "$tools"))"
