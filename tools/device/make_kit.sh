#!/bin/sh
# Builds, here, the kit a GPU machine lent through the device tool runs (tools/device/gpu_bench.sh):
# the bench and render tools without OSMesa (whose LLVM alone is over the 64 MiB a call may carry),
# every shared library they load except the C library's and the GL vendor's, and the scene inputs
# (meshes/, the teapot patches among them), packed into .device/kit.tgz. The machine is bare (no Debian
# packages) and reaches no network, so nothing may be left for it to find.
#   sh tools/device/make_kit.sh          (a full build; then call device.run with carry [".device"])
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
mkdir -p "$kit/bin" "$kit/lib" "$kit/src"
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
# glibc's own go to glibc/, for a machine whose glibc is older than the kit needs (gpu_bench.sh
# then starts every tool through this loader instead of the machine's); the rest to lib/.
mkdir -p "$kit/glibc"
for b in "$kit"/bin/*; do ldd "$b"; done | awk '{print ($2 == "=>") ? $3 : $1}' | grep '^/' | sort -u |
while read -r lib; do
    if is_system "$(basename "$lib")"; then cp -L "$lib" "$kit/glibc/"; else cp -L "$lib" "$kit/lib/"; fi
done
# Loaded with dlopen, so ldd does not list it: without it TBB falls back to malloc, and the
# builds' and checks' timings would not compare with this machine's.
tbbmalloc=$(ldconfig -p | awk '/libtbbmalloc\.so\.2 / {print $NF; exit}')
[ -n "$tbbmalloc" ] && cp -L "$tbbmalloc" "$kit/lib/"
# What a GL vendor's own libraries (NVIDIA's) may load beside those.
for extra in librt.so.1 libdl.so.2 libpthread.so.0; do
    path=$(ldconfig -p | awk -v n="$extra" '$1 == n && /x86-64/ {print $NF; exit}')
    [ -n "$path" ] && cp -L "$path" "$kit/glibc/"
done
needed=$(for f in "$kit"/bin/* "$kit"/lib/*; do objdump -T "$f"; done | grep -o 'GLIBC_2\.[0-9]*' | sort -t. -k2 -n -u | tail -n 1)
echo "${needed#GLIBC_}" >"$kit/glibc/needed"
# The kit must not load OSMesa (LLVM); and nothing but glibc may come from outside it.
for f in "$kit"/lib/*OSMesa* "$kit"/lib/*LLVM*; do
    [ -e "$f" ] || continue
    echo "make_kit: $(basename "$f") in the kit: the build did not take -DGRIDSHADOW_OSMESA=OFF" >&2; exit 1
done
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
cp "$root/tools/device/gpu_bench.sh" "$kit/"
tar czf "$root/.device/kit.tgz" -C "$root/.device" kit
echo "$root/.device/kit.tgz: $(du -h "$root/.device/kit.tgz" | cut -f1) ($tools; needs glibc $(cat "$kit/glibc/needed" 2>/dev/null || echo "?") or its own)"
rm -rf "$kit"
