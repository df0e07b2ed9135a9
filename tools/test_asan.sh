#!/bin/sh
# AddressSanitizer + UndefinedBehaviorSanitizer run (CMake preset "asan", build-asan/): builds the
# CPU test binaries and runs them with every sanitizer report fatal — the unit tests (exact
# overlap, grid builder, loader, .gsg reader, CPU traversal) and the replay of every committed
# fuzz corpus. `ASAN_ALL=1` runs the whole CTest suite under the sanitizers instead (GL tests
# included: much slower, llvmpipe runs instrumented).
set -eu
cd "$(dirname "$0")/.."
cmake --preset asan >/dev/null
if [ "${ASAN_ALL:-0}" = 1 ]; then
  cmake --build --preset asan
  exec ctest --preset asan
fi
cmake --build build-asan -j "$(nproc)" --target gridshadow_unit_tests gridshadow_fuzz_replays
exec ctest --preset asan -L '^(unit|fuzz)$'
