#!/bin/sh
# The same input gives the same .gsg bytes, run after run and on any number of cores: every
# input twice on all cores and once pinned to one core (taskset -c 0, so TBB runs one thread),
# compared with cmp. A mesh, a scene, and a teapot large enough for many parallel blocks.
#
# Usage: test_determinism.sh TOOLS_DIR SOURCE_DIR WORK_DIR
set -u
tools=$(cd "$1" && pwd) src=$(cd "$2" && pwd) work=$3
pre="$tools/gridshadow-preprocess"
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
fails=0 passes=0
fail() { fails=$((fails + 1)); echo "FAIL: $*"; }
if ! command -v taskset >/dev/null; then
  echo "FAIL: taskset (util-linux) is missing"
  exit 1
fi
# The large mesh is tessellated from the repository's own patch file, meshes/teapot.bpt.
"$tools/gridshadow-teapot" "$src/meshes/teapot.bpt" --level 40 -o teapot40.obj >/dev/null ||
  { echo "FAIL: cannot generate teapot40.obj"; exit 1; }

# same NAME INPUT ARGS...: three runs, identical bytes.
same() {
  name=$1 input=$2; shift 2
  "$pre" "$input" -o "$name.1.gsg" "$@" >/dev/null || fail "$name: first build failed"
  "$pre" "$input" -o "$name.2.gsg" "$@" >/dev/null || fail "$name: second build failed"
  taskset -c 0 "$pre" "$input" -o "$name.one_core.gsg" "$@" >/dev/null || fail "$name: one-core run failed"
  if cmp -s "$name.1.gsg" "$name.2.gsg" && cmp -s "$name.1.gsg" "$name.one_core.gsg"; then
    passes=$((passes + 1))
    echo "$name: $(wc -c <"$name.1.gsg") bytes, identical on $(nproc) cores (twice) and on 1"
  else
    fail "$name: the .gsg files differ ($(cmp "$name.1.gsg" "$name.2.gsg"; cmp "$name.1.gsg" "$name.one_core.gsg"))"
  fi
}
same teapot "$src/meshes/teapot.obj"
same teapot_budget8 "$src/meshes/teapot.obj" --budget 8
same teapot_uniform "$src/meshes/teapot.obj" --uniform 40
same five_cubes "$src/meshes/five_cubes.json" --budget 4
same teapot40 teapot40.obj

echo "$passes passed, $fails failed"
[ "$fails" -eq 0 ]
