#!/bin/sh
# Load and build times of one scene in every format: the sphere field of about TRIANGLES
# triangles (gridshadow-scenes spheres, a mesh per sphere in rows of nodes, and once instanced) as
# .glb, .gltf with its .bin, .gltf with an embedded buffer, and what assimp exports of it (.dae,
# .fbx), plus .obj, .ply and .stl through the OpenMesh path. Each file is preprocessed RUNS times
# (--no-ground --json): the median of load_seconds and build_seconds, and the wall clock of the
# whole command, as one Markdown table.
# Usage: tools/bench/load_formats.sh BUILD_DIR [TRIANGLES] [RUNS] [WORK_DIR]
set -u
build=$(cd "$1" && pwd)
triangles=${2:-1000000} runs=${3:-5} work=${4:-$(mktemp -d)}
scenes="$build/tools/gridshadow-scenes" pre="$build/tools/gridshadow-preprocess"
mkdir -p "$work"
echo "| file | format | bytes | triangles | nodes | load s | build s | load + build s | command wall s |"
echo "| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |"
for f in unique.glb unique.gltf embedded.gltf instanced.glb unique.dae unique.fbx unique.obj unique.ply unique.stl; do
  opts="--unique"
  case $f in instanced.*) opts="" ;; esac
  case $f in embedded.*) opts="$opts --container embedded" ;; esac
  if ! "$scenes" spheres --triangles "$triangles" $opts -o "$work/$f" >/dev/null 2>"$work/$f.err"; then
    echo "| $f | | | | | could not write: $(head -c 120 "$work/$f.err") | | | |"
    continue
  fi
  bytes=$(du -cb "$work/$f" "$work/${f%.*}.bin" 2>/dev/null | tail -1 | cut -f1)
  : >"$work/$f.runs"
  ok=1
  for i in $(seq "$runs"); do
    start=$(date +%s.%N)
    if ! "$pre" "$work/$f" -o "$work/out.gsg" --no-ground --json >"$work/$f.json" 2>"$work/$f.err"; then ok=0; break; fi
    end=$(date +%s.%N)
    python3 -c "import json,sys; j=json.load(open(sys.argv[1])); print(j['load_seconds'], j['build_seconds'], $end - $start, j['triangles'], j.get('nodes', ''))" "$work/$f.json" >>"$work/$f.runs"
  done
  if [ $ok = 0 ]; then
    echo "| $f | ${f##*.} | $bytes | | | refused: $(head -c 160 "$work/$f.err" | tr '|' '/') | | | |"
    continue
  fi
  python3 - "$work/$f.runs" "$f" "$bytes" <<'PY'
import statistics, sys
rows = [l.split() for l in open(sys.argv[1])]
med = lambda k: statistics.median(float(r[k]) for r in rows)
lo, bu, wa = med(0), med(1), med(2)
nodes = rows[0][4] if len(rows[0]) > 4 else ""
name = sys.argv[2]
print(f"| {name} | {name.rsplit('.', 1)[1]} | {int(sys.argv[3]):,} | {int(rows[0][3]):,} | {nodes} | {lo:.2f} | {bu:.2f} | {lo + bu:.2f} | {wa:.2f} |")
PY
  rm -f "$work/$f" "$work/${f%.*}.bin" "$work/${f%.*}.mtl"
done
