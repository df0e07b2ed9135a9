#!/bin/sh
# Faults during gridshadow-preprocess: kill -9 while the grid is being built and while the .gsg is
# being written never leaves a partial output file; the temporary file a killed writer leaves is
# removed by the next run that writes the same output (only if its process is gone).
# Full disk and read-only directories are covered by errors_table.sh.
#
# Usage: test_faults.sh TOOLS_DIR SOURCE_DIR WORK_DIR
# GRIDSHADOW_FAULT_LEVEL: teapot patch level of the large mesh (default 260: 4.3 M triangles,
# big enough that the build reports progress, which it does once its parallel part has run 1 s,
# with a margin on a fast machine: at 2.56 M triangles that part took about 1 s here, and one run
# in several finished before reporting).
set -u
tools=$(cd "$1" && pwd) src=$(cd "$2" && pwd) work=$3
level=${GRIDSHADOW_FAULT_LEVEL:-260}
pre="$tools/gridshadow-preprocess"
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
fails=0 passes=0
fail() { fails=$((fails + 1)); echo "FAIL: $*"; }
check() { name=$1; shift; if "$@"; then passes=$((passes + 1)); else fail "$name"; fi; }

# The large mesh is tessellated from the repository's own patch file, meshes/teapot.bpt.
"$tools/gridshadow-teapot" "$src/meshes/teapot.bpt" --level "$level" -o big.obj >/dev/null ||
  { echo "FAIL: cannot generate big.obj"; exit 1; }

# start_and_kill WHAT: starts a preprocess of big.obj into out.gsg, waits until WHAT happens
# ("build": the build reports progress; "write": the temporary file exists), then kill -9.
# Sets $killed_pid; returns 1 if the process ended before WHAT was seen.
start_and_kill() {
  what=$1
  "$pre" big.obj -o out.gsg >stdout.txt 2>stderr.txt &
  killed_pid=$!
  i=0
  while kill -0 "$killed_pid" 2>/dev/null; do
    case $what in
      build) grep -q 'building grid' stderr.txt 2>/dev/null && break ;;
      write) [ -e "out.gsg.tmp.$killed_pid" ] && break ;;
    esac
    sleep 0.01
    i=$((i + 1))
  done
  if ! kill -9 "$killed_pid" 2>/dev/null; then
    wait "$killed_pid"
    return 1
  fi
  wait "$killed_pid" 2>/dev/null
  return 0
}

# 1. Killed while building the grid: no output, no temporary file yet.
if start_and_kill build; then
  check "kill -9 while building: no out.gsg" [ ! -e out.gsg ]
  check "kill -9 while building: no temporary file" [ -z "$(ls | grep '\.tmp\.' || true)" ]
else
  fail "the preprocess finished before the build reported progress (raise GRIDSHADOW_FAULT_LEVEL)"
fi

# 2. Killed while writing: no output; its temporary file stays behind (nothing could remove it).
caught=no
for attempt in 1 2 3; do
  rm -f out.gsg out.gsg.tmp.*
  if start_and_kill write; then caught=yes; break; fi
done
if [ "$caught" = yes ]; then
  stale="out.gsg.tmp.$killed_pid"
  check "kill -9 while writing: no out.gsg" [ ! -e out.gsg ]
  check "kill -9 while writing: the temporary file remains" [ -e "$stale" ]
else
  fail "never caught the write in progress in 3 attempts"
  stale=""
fi

# 3. The next run completes and removes the dead writer's temporary file, but not a live one's.
live="out.gsg.tmp.$$"
: >"$live"
"$pre" big.obj -o out.gsg >stdout.txt 2>stderr.txt
check "the next run succeeds" [ $? -eq 0 ]
check "the next run writes out.gsg" [ -s out.gsg ]
[ -n "$stale" ] && check "the next run removes the dead writer's $stale" [ ! -e "$stale" ]
check "the next run keeps a live process's temporary file" [ -e "$live" ]
rm -f "$live"
"$tools/gridshadow-render" out.gsg -o out.png --size 64x64 >/dev/null 2>stderr.txt
check "the written .gsg reads back" [ $? -eq 0 ]

echo "$passes passed, $fails failed"
[ "$fails" -eq 0 ]
