#!/bin/sh
# Every kind of bad input a user can feed the command-line tools, run for real through
# gridshadow-preprocess, gridshadow-render and gridshadow-check. For each refusal: exit status 1,
# exactly one line on stderr starting with "error: " and naming the file (or option) at fault, no
# output file and no temporary file left behind. A few inputs that must be ACCEPTED (non-manifold
# and polygonal faces are kept, degenerate ones dropped and counted) are checked too.
#
# Usage: errors_table.sh TOOLS_DIR SOURCE_DIR WORK_DIR [--markdown]
#   --markdown  print the rows of the table in docs/errors.md (input, command, message, exit)
#               instead of pass/fail lines.
# Runs inside WORK_DIR, so messages name short relative paths. Needs python3 (to craft binary
# files). Rows that need a tmpfs mount (full disk, read-only directory) are skipped, and say so,
# where mounting is not allowed.
set -u
tools=$(cd "$1" && pwd) src=$(cd "$2" && pwd) work=$3 mode=${4:-}
pre="$tools/gridshadow-preprocess" ren="$tools/gridshadow-render" chk="$tools/gridshadow-check"
rm -rf "$work" && mkdir -p "$work" && cd "$work" || exit 1
export MESA_SHADER_CACHE_DIR="${MESA_SHADER_CACHE_DIR:-$work/mesa_cache}"
fails=0 passes=0 rows=0 section=""

fail() { fails=$((fails + 1)); echo "FAIL: $*"; }
pass() { passes=$((passes + 1)); }
# The command as the table shows it: tool names without their directory.
shown_command() {
  out=""
  for a in "$@"; do
    case $a in "$tools"/*) a=${a#"$tools"/} ;; esac
    case $a in *" "*) a="'$a'" ;; esac
    out="$out${out:+ }$a"
  done
  printf '%s' "$out"
}
row() {  # row INPUT COMMAND MESSAGE EXIT
  rows=$((rows + 1))
  [ "$mode" = --markdown ] || return 0
  msg=$(printf '%s' "$3" | sed 's/|/\\|/g')
  printf '| %s | %s | `%s` | `` %s `` | %s |\n' "$section" "$1" "$2" "$msg" "$4"
}
heading() { section=$1; }

# refuse INPUT WANT OUTPUT CMD...: exit 1, one line "error: ..." naming WANT, OUTPUT not created.
refuse() {
  input=$1 want=$2 out=$3; shift 3
  rm -f "$out"
  "$@" >stdout.txt 2>stderr.txt </dev/null; rc=$?
  msg=$(cat stderr.txt)
  name="$section: $input"
  [ "$rc" -eq 1 ] || fail "$name: exit status $rc, expected 1 ($msg)"
  [ "$(wc -l <stderr.txt)" -eq 1 ] || fail "$name: $(wc -l <stderr.txt) lines on stderr: $msg"
  case $msg in "error: "*) ;; *) fail "$name: does not start with 'error: ': $msg" ;; esac
  case $msg in *"$want"*) ;; *) fail "$name: does not name '$want': $msg" ;; esac
  [ ! -e "$out" ] || fail "$name: left $out behind"
  leftovers=$(ls -a "$(dirname "$out")" 2>/dev/null | grep '\.tmp\.' || true)
  [ -z "$leftovers" ] || fail "$name: left temporary files: $leftovers"
  [ ! -s stdout.txt ] || fail "$name: printed on stdout: $(head -c 200 stdout.txt)"
  pass
  row "$input" "$(shown_command "$@")" "$msg" "$rc"
}
# refuse_mesh INPUT FILE: gridshadow-preprocess FILE -o out.gsg refuses, naming FILE.
refuse_mesh() { refuse "$1" "$2" out.gsg "$pre" "$2" -o out.gsg; }
# accept INPUT JSON_KEY VALUE CMD...: exit 0 and "JSON_KEY": VALUE in the --json statistics.
accept() {
  input=$1 key=$2 value=$3; shift 3
  "$@" --json >stdout.txt 2>stderr.txt </dev/null; rc=$?
  name="$section: $input"
  [ "$rc" -eq 0 ] || fail "$name: exit status $rc, expected 0 ($(cat stderr.txt))"
  grep -q "\"$key\": $value[,}]\?$" stdout.txt || fail "$name: no \"$key\": $value in $(tr -d '\n ' <stdout.txt | head -c 300)"
  pass
  row "$input" "$(shown_command "$@")" "accepted: \"$key\": $value" "$rc"
}
skip() {  # skip INPUT WHY
  echo "skipped: $section: $1 ($2)"
  row "$1" "" "skipped here: $2" "—"
}

# Binary files and edits that sh cannot write portably.
py() { python3 -c "$@"; }
patch_gsg() {  # patch_gsg IN OUT MODE: edits a .gsg, then recomputes the checksums it breaks
  python3 - "$@" <<'EOF'
import struct, sys, zlib
src, dst, mode = sys.argv[1:4]
b = bytearray(open(src, "rb").read())
TABLE, ENTRY, HEADER_CRC = 104, 36, 104 + 5 * 36
def entry(i):
    e = TABLE + i * ENTRY
    return struct.unpack_from("<QQ", b, e + 16)
def fix(sections=True):
    if sections:
        for i in range(5):
            off, size = entry(i)
            if off + size <= len(b):
                struct.pack_into("<I", b, TABLE + i * ENTRY + 32, zlib.crc32(b[off:off + size]))
    struct.pack_into("<I", b, HEADER_CRC, zlib.crc32(b[:HEADER_CRC]))
if mode == "version":         # a file from a newer gridshadow (checked before any checksum)
    struct.pack_into("<I", b, 8, struct.unpack_from("<I", b, 8)[0] + 1)
elif mode == "version1":      # a file from before shared lists (format version 1)
    struct.pack_into("<I", b, 8, 1)
elif mode == "flip":          # one flipped bit in the references section
    off, size = entry(4); b[off + size // 2] ^= 0x10
elif mode == "flip-header":   # one flipped bit in the header's bounds
    b[30] ^= 0x01
elif mode == "cell-range":    # a cell whose reference range runs past the references
    off, size = entry(2); struct.pack_into("<II", b, off, 10**9, 5); fix()
elif mode == "ref-range":     # a reference naming a triangle that does not exist
    off, size = entry(4); struct.pack_into("<I", b, off, 10**9); fix()
elif mode == "subgrid-ptr":   # a coarse cell pointing at a sub-grid that does not exist
    off, size = entry(2); struct.pack_into("<II", b, off, 12345, 0x80000000); fix()
elif mode == "section-offset":# a section table entry pointing outside the file
    struct.pack_into("<Q", b, TABLE + 2 * ENTRY + 16, 1 << 40); fix(sections=False)
elif mode == "count":         # header counts larger than the sections hold
    struct.pack_into("<Q", b, 16, 1 << 30); fix(sections=False)
elif mode == "trailing":      # bytes after the last section
    b += b"\0" * 7
open(dst, "wb").write(b)
EOF
}

gltf_edit() {  # gltf_edit IN.glb OUT MODE: a deliberately broken glTF from a good .glb
  python3 - "$@" <<'EOF'
import json, struct, sys
src, dst, mode = sys.argv[1:4]
b = open(src, "rb").read()
n = struct.unpack_from("<I", b, 12)[0]
doc = json.loads(b[20:20 + n])
binary = bytearray(b[20 + n + 8:])
def glb(d, data=binary):
    text = json.dumps(d).encode()
    text += b" " * (-len(text) % 4)
    out = struct.pack("<II", len(text), 0x4E4F534A) + text + struct.pack("<II", len(data), 0x004E4942) + bytes(data)
    open(dst, "wb").write(struct.pack("<III", 0x46546C67, 2, 12 + len(out)) + out)
def view_of(accessor):
    v = doc["bufferViews"][doc["accessors"][accessor]["bufferView"]]
    return v.get("byteOffset", 0)
prim = doc["meshes"][0]["primitives"][0]
if mode == "truncated":     open(dst, "wb").write(b[: len(b) // 2])
elif mode == "magic":       open(dst, "wb").write(b"glTX" + b[4:])
elif mode == "count":       doc["accessors"][prim["attributes"]["POSITION"]]["count"] *= 1000; glb(doc)
elif mode == "huge-count":  doc["accessors"][prim["attributes"]["POSITION"]]["count"] = 2**50; glb(doc)
elif mode == "view":        doc["bufferViews"][0]["byteLength"] = 10**9; glb(doc)
elif mode == "index":       struct.pack_into("<I", binary, view_of(prim["indices"]), 99999); glb(doc)
elif mode == "nan":         struct.pack_into("<f", binary, view_of(prim["attributes"]["POSITION"]), float("nan")); glb(doc)
elif mode == "extension":   doc["extensionsUsed"] = doc["extensionsRequired"] = ["KHR_draco_mesh_compression"]; glb(doc)
elif mode == "lines":
    for m in doc["meshes"]:
        for p in m["primitives"]: p["mode"] = 1
    glb(doc)
elif mode == "cycle":       doc["nodes"][1].setdefault("children", []).append(0); glb(doc)
elif mode == "two-parents": doc["nodes"][2].setdefault("children", []).append(1); glb(doc)
elif mode == "deep":
    first = len(doc["nodes"])
    doc["nodes"] += [{"name": "d%d" % i, "children": [first + i + 1]} for i in range(299)] + [{"name": "leaf", "mesh": 0}]
    doc["nodes"][0]["children"].append(first); glb(doc)
elif mode == "not-gltf":    open(dst, "w").write('{"hello": "world"}')
elif mode == "external":    # a .gltf beside its .bin, written from the .glb's parts
    bin_name = dst[:-5] + ".bin"
    open(bin_name, "wb").write(binary)
    doc["buffers"][0]["uri"] = bin_name.split("/")[-1]
    open(dst, "w").write(json.dumps(doc))
EOF
}

cp "$src/meshes/cube.obj" "$src/meshes/teapot.obj" .
tri='v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n'

# ---------------------------------------------------------------------------------------------
heading "mesh file"
for ext in obj off ply stl; do
  refuse_mesh "missing .$ext" "nope.$ext"
done
for ext in obj off ply stl; do
  : >"empty.$ext"
  refuse_mesh "empty .$ext" "empty.$ext"
done
for ext in obj off ply stl; do
  printf 'this is not a mesh\n\001\002 1 2 3 garbage\n' >"garbage.$ext"
  refuse_mesh "text garbage .$ext" "garbage.$ext"
done
py "import random; r = random.Random(7); open('binary_garbage.stl', 'wb').write(bytes(r.randrange(256) for _ in range(3000)))"
refuse_mesh "binary garbage .stl" "binary_garbage.stl"
mkdir -p a_directory.obj
refuse_mesh "a directory" "a_directory.obj"
printf "$tri"'f 1 2 3\n' >mesh.xyz
refuse_mesh "unknown extension" "mesh.xyz"

# Truncated files: every encoding.
printf "$tri"'f 1 2 3\nf 1 2 4\nv 1 1' >truncated.obj
refuse_mesh "truncated .obj (inside a vertex)" "truncated.obj"
printf 'OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n3 0 1' >truncated.off
refuse_mesh "truncated ASCII .off" "truncated.off"
py "
import struct
v = [(0,0,0),(1,0,0),(0,1,0),(0,0,1)]; f = [(0,1,2),(0,1,3)]
off = b'OFF BINARY\n' + struct.pack('<3I', 4, 2, 0) + b''.join(struct.pack('<3f', *p) for p in v) + b''.join(struct.pack('<4I', 3, *t) for t in f)
open('truncated_binary.off', 'wb').write(off[:-6])
head = lambda enc: ('ply\nformat %s 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n' % enc).encode()
ply = head('binary_little_endian') + b''.join(struct.pack('<3f', *p) for p in v) + b''.join(struct.pack('<B3i', 3, *t) for t in f)
open('truncated_binary.ply', 'wb').write(ply[:-5])
open('truncated.ply', 'wb').write(head('ascii') + b'0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n3 0')
stl = b'x' * 80 + struct.pack('<I', 2) + b''.join(struct.pack('<12fH', 0,0,1, *v[t[0]], *v[t[1]], *v[t[2]], 0) for t in f)
open('truncated_binary.stl', 'wb').write(stl[:-20])
open('truncated.stl', 'w').write('solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n')
"
refuse_mesh "truncated binary .off" "truncated_binary.off"
refuse_mesh "truncated ASCII .ply" "truncated.ply"
refuse_mesh "truncated binary .ply" "truncated_binary.ply"
refuse_mesh "truncated ASCII .stl" "truncated.stl"
refuse_mesh "truncated binary .stl" "truncated_binary.stl"
printf 'OFF BINARY' >header_only.off
refuse_mesh "binary .off that ends after its header (fuzz finding)" "header_only.off"

# Numbers.
printf 'v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n' >nan.obj
refuse_mesh "NaN coordinate .obj" "nan.obj"
printf 'OFF\n3 1 0\n0 0 0\ninf 0 0\n0 1 0\n3 0 1 2\n' >inf.off
refuse_mesh "Inf coordinate .off" "inf.off"
py "
import struct
head = b'ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n'
open('nan.ply', 'wb').write(head + struct.pack('<9f', 0,0,0, 1,0,0, 0,float('nan'),0) + struct.pack('<B3i', 3, 0, 1, 2))
open('inf.stl', 'wb').write(b'x' * 80 + struct.pack('<I', 1) + struct.pack('<12fH', 0,0,1, 0,0,0, 1,0,0, 0,0,float('-inf'), 0))
"
refuse_mesh "NaN coordinate binary .ply" "nan.ply"
refuse_mesh "-Inf coordinate binary .stl" "inf.stl"
printf 'v 0 0 0\nv 1e30 0 0\nv 0 1 0\nf 1 2 3\n' >huge.obj
refuse_mesh "coordinate beyond 2^60" "huge.obj"
printf 'v 0 0 0\nv one 0 0\nv 0 1 0\nf 1 2 3\n' >word.obj
refuse_mesh "non-numeric coordinate" "word.obj"

# Indices and counts.
printf "$tri"'f 1 2 9\n' >index.obj
refuse_mesh "index out of range .obj" "index.obj"
printf "$tri"'f 1 2 0\n' >index0.obj
refuse_mesh "index 0 .obj" "index0.obj"
printf "$tri"'f -1 -2 -9\n' >negative.obj
refuse_mesh "relative index out of range .obj" "negative.obj"
printf 'OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n' >index.off
refuse_mesh "index out of range .off" "index.off"
printf 'OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n' >negative.off
refuse_mesh "negative index .off" "negative.off"
printf 'ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n' >negative.ply
refuse_mesh "negative index .ply" "negative.ply"
printf 'OFF\n3 1000000000 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n' >counts.off
refuse_mesh "face count larger than the file .off" "counts.off"
printf 'ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1000000000\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n' >counts.ply
refuse_mesh "face count larger than the file .ply" "counts.ply"
py "
import struct
open('counts.stl', 'wb').write(b'x' * 80 + struct.pack('<I', 1000000) + struct.pack('<12fH', 0,0,1, 0,0,0, 1,0,0, 0,1,0, 0))
"
refuse_mesh "triangle count larger than the file .stl" "counts.stl"
printf "$tri"'f 1 2\n' >two.obj
refuse_mesh "face with 2 vertices" "two.obj"
printf "$tri"'f 1 2 3 1\n' >repeated.obj
refuse_mesh "polygon with a repeated index" "repeated.obj"
printf 'ply\nformat ascii 2.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n' >version.ply
refuse_mesh "PLY version other than 1.0 (fuzz finding: OpenMesh hangs on a non-number)" "version.ply"

# Nothing to build.
printf "$tri" >vertices_only.obj
refuse_mesh "zero triangles .obj" "vertices_only.obj"
printf 'OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n' >no_faces.off
refuse_mesh "zero faces .off" "no_faces.off"
printf 'solid empty\nendsolid empty\n' >no_facets.stl
refuse_mesh "zero facets .stl" "no_facets.stl"
printf 'v 0 0 0\nv 1 1 1\nv 2 2 2\nv 3 3 3\nf 1 2 3\nf 2 3 4\nf 1 1 2\n' >degenerate.obj
refuse_mesh "all triangles degenerate" "degenerate.obj"

# Accepted, never dropped.
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nf 1 2 3\nf 1 2 4\nf 1 2 5\n' >nonmanifold.obj
accept "non-manifold edge (3 faces on one edge): kept" triangles 3 "$pre" nonmanifold.obj -o ok.gsg --no-ground
printf 'v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1.5 0.5 1\nv 1 1 1\nv 0 1 1\nf 1 2 3 4\nf 5 6 7 8 9\n' >polygons.obj
accept "quad and pentagon: fan-triangulated" triangles 5 "$pre" polygons.obj -o ok.gsg --no-ground
printf "$tri"'f 1 2 3\nf 1 2 2\nf 1 2 4\n' >some_degenerate.obj
accept "one degenerate triangle of 3: dropped and counted" triangles_degenerate_removed 1 "$pre" some_degenerate.obj -o ok.gsg --no-ground

# ---------------------------------------------------------------------------------------------
heading "option"
refuse "budget 0" "--budget" out.gsg "$pre" cube.obj -o out.gsg --budget 0
refuse "budget negative" "--budget" out.gsg "$pre" cube.obj -o out.gsg --budget -3
refuse "budget absurd (beyond 2^32-1)" "--budget" out.gsg "$pre" cube.obj -o out.gsg --budget 99999999999
refuse "budget not a number" "--budget" out.gsg "$pre" cube.obj -o out.gsg --budget many
refuse "uniform resolution out of range" "--uniform" out.gsg "$pre" cube.obj -o out.gsg --uniform 5000
refuse "zero density" "--coarse-density" out.gsg "$pre" cube.obj -o out.gsg --coarse-density 0
refuse "negative smallest fine cell" "--min-fine-cell-margins" out.gsg "$pre" cube.obj -o out.gsg --min-fine-cell-margins -1
refuse "unknown up axis" "--up" out.gsg "$pre" cube.obj -o out.gsg --up x
refuse "missing -o" "--output" out.gsg "$pre" cube.obj
refuse "render: budget 0" "--budget" out.png "$ren" cube.obj -o out.png --budget 0
refuse "render: size 0x0" "--size" out.png "$ren" cube.obj -o out.png --size 0x0
refuse "render: texture limit below 64" "--max-texture-size" out.png "$ren" cube.obj -o out.png --max-texture-size 8
refuse "render: shadow map size 0" "--shadowmap-size" out.png "$ren" cube.obj -o out.png --method shadowmap --shadowmap-size 0
refuse "render: shadow map bias NaN" "--shadowmap-bias" out.png "$ren" cube.obj -o out.png --method shadowmap --shadowmap-bias nan
refuse "render: light at NaN" "--light" out.png "$ren" cube.obj -o out.png --light nan,0,0
refuse "render: sphere light of radius 0" "--light-sphere" out.png "$ren" cube.obj -o out.png --light-sphere 0,0,9,0
refuse "render: sphere light without its radius" "--light-sphere" out.png "$ren" cube.obj -o out.png --light-sphere 0,0,9
refuse "render: rectangle light of parallel edges" "--light-rect" out.png "$ren" cube.obj -o out.png --light-rect 0,0,9,1,0,0,2,0,0
refuse "render: sun angle of 60 degrees" "--sun-angle" out.png "$ren" cube.obj -o out.png --sun 0,0,1 --sun-angle 60
refuse "render: two lights" "--light" out.png "$ren" cube.obj -o out.png --light 0,0,9 --light-sphere 0,0,9,1
refuse "render: 2,000 samples" "--samples" out.png "$ren" cube.obj -o out.png --light-sphere 0,0,9,1 --samples 2000
refuse "render: PCSS of a point light" "--method pcss" out.png "$ren" cube.obj -o out.png --method pcss
refuse "render: camera eye at its target" "--eye" out.png "$ren" cube.obj -o out.png --eye 1,1,1 --target 1,1,1
refuse "render: unknown method" "--method" out.png "$ren" cube.obj -o out.png --method fast
refuse "render: heatmap onto the image" "--heatmap" out.png "$ren" cube.obj -o out.png --heatmap out.png
refuse "render: heatmap of a shadow map" "shadowmap" heat.png "$ren" cube.obj -o out.png --method shadowmap --heatmap heat.png
refuse "render: heatmap without rays" "--no-trace" heat.png "$ren" cube.obj -o out.png --no-trace --heatmap heat.png
refuse "render: heatmap ramp top below 1" "--cost-max" heat.png "$ren" cube.obj -o out.png --heatmap heat.png --cost-max 0.5
refuse "render: heatmap option without --heatmap" "--cost-channel" out.png "$ren" cube.obj -o out.png --cost-channel cells

heading "memory"
refuse "mesh larger than --max-memory" "teapot.obj" out.gsg "$pre" teapot.obj -o out.gsg --max-memory 1
refuse "grid larger than --max-memory (--uniform 1024: 2^30 cells)" "cube.obj" out.gsg "$pre" cube.obj -o out.gsg --uniform 1024 --max-memory 4096
refuse "sub-grids larger than --max-memory" "teapot.obj" out.gsg "$pre" teapot.obj -o out.gsg --fine-density 1e6 --max-fine-res 1023 --max-memory 200
refuse "render: mesh larger than --max-memory" "teapot.obj" out.png "$ren" teapot.obj -o out.png --size 32x32 --max-memory 1
refuse "render: frame larger than --max-memory" "--size" out.png "$ren" cube.obj -o out.png --size 16384x16384 --max-memory 4096

# ---------------------------------------------------------------------------------------------
heading "scene JSON"
printf '{"meshes": [{"file": "nope.obj"}]}' >missing_mesh.json
refuse "mesh file missing" "missing_mesh.json: meshes[0]: nope.obj" out.gsg "$pre" missing_mesh.json -o out.gsg
printf '{"meshes": [{"file": "empty.obj"}]}' >empty_mesh.json
refuse "mesh file empty" "empty_mesh.json: meshes[0]: empty.obj" out.gsg "$pre" empty_mesh.json -o out.gsg
printf '{"meshes": [{"file": "cube.obj", "scale": 0}]}' >scale0.json
refuse "bad transform: zero scale" "scale0.json: meshes[0].scale" out.gsg "$pre" scale0.json -o out.gsg
printf '{"meshes": [{"file": "cube.obj", "rotate": [0, 90]}]}' >rotate2.json
refuse "bad transform: rotate with 2 numbers" "rotate2.json: meshes[0].rotate" out.gsg "$pre" rotate2.json -o out.gsg
printf '{"meshes": [{"file": "cube.obj", "translate": [0, "up", 0]}]}' >translate.json
refuse "bad transform: translate with a string" "translate.json: meshes[0].translate" out.gsg "$pre" translate.json -o out.gsg
printf '{"meshes": [{"file": "cube.obj", "scale": 1e38}]}' >overflow.json
refuse "bad transform: overflows float" "cube.obj" out.gsg "$pre" overflow.json -o out.gsg
printf '{"meshes": [{"file": "cube.obj", "scael": 2}]}' >unknown_key.json
refuse "unknown key in a mesh" "unknown_key.json: meshes[0]: unknown key 'scael'" out.gsg "$pre" unknown_key.json -o out.gsg
printf '{"meshes": [{"file": "cube.obj"}], "lights": []}' >unknown_top.json
refuse "unknown top-level key" "unknown_top.json: unknown key 'lights'" out.gsg "$pre" unknown_top.json -o out.gsg
printf '{"meshes": [{"file": "cube.obj"}], "ground": {"size": 2, "colour": 1}}' >unknown_ground.json
refuse "unknown key in ground" "unknown_ground.json: ground" out.gsg "$pre" unknown_ground.json -o out.gsg
printf '{"meshes": [{"file": "cube.obj", "up": "x"}]}' >up.json
refuse "up neither y nor z" "up.json: meshes[0].up" out.gsg "$pre" up.json -o out.gsg
printf '{"meshes": []}' >no_meshes.json
refuse_mesh "no meshes" "no_meshes.json"
printf '{"meshes": [{"up": "z"}]}' >no_file.json
refuse "mesh without a file" "no_file.json: meshes[0]" out.gsg "$pre" no_file.json -o out.gsg
printf '{"meshes": [{"file": "cube.obj"}' >invalid.json
refuse_mesh "not valid JSON" "invalid.json"
printf '{"meshes": [{"file": "cube.obj", "scale": 1e99999}]}' >huge_number.json
refuse_mesh "a number beyond double" "huge_number.json"
: >empty.json
refuse_mesh "empty file" "empty.json"
refuse_mesh "missing file" "nope.json"

# ---------------------------------------------------------------------------------------------
heading "scene format"
"$tools/gridshadow-scenes" room -o room.glb >/dev/null || fail "cannot write room.glb"
for edit in truncated magic count huge-count view index nan extension lines cycle two-parents deep; do
  gltf_edit room.glb "bad_$edit.glb" "$edit"
done
refuse_mesh "truncated .glb" "bad_truncated.glb"
refuse_mesh "not a GLB (wrong magic)" "bad_magic.glb"
refuse_mesh "accessor beyond its bufferView" "bad_count.glb"
refuse_mesh "accessor count of 2^50" "bad_huge-count.glb"
refuse_mesh "bufferView beyond its buffer" "bad_view.glb"
refuse_mesh "index out of range" "bad_index.glb"
refuse_mesh "NaN position" "bad_nan.glb"
refuse_mesh "required extension that changes geometry" "bad_extension.glb"
refuse_mesh "only points and lines, no triangles" "bad_lines.glb"
refuse_mesh "hierarchy with a cycle" "bad_cycle.glb"
refuse_mesh "node with two parents" "bad_two-parents.glb"
refuse_mesh "hierarchy 300 levels deep" "bad_deep.glb"
gltf_edit room.glb not_gltf.gltf not-gltf
refuse_mesh "JSON that is not glTF" "not_gltf.gltf"
gltf_edit room.glb no_bin.gltf external && rm -f no_bin.bin
refuse_mesh "missing .bin" "no_bin.gltf"
gltf_edit room.glb short_bin.gltf external && py "open('short_bin.bin', 'r+b').truncate(100)"
refuse_mesh "short .bin" "short_bin.gltf"
printf '{"meshes": [{"file": "room.glb", "receivers": ["sofa"]}]}' >unknown_name.json
refuse "receivers: a name no node or mesh has" "unknown_name.json: meshes[0]: room.glb: receivers" out.gsg "$pre" unknown_name.json -o out.gsg
printf '{"meshes": [{"file": "cube.obj", "casters": ["cube"]}]}' >names_obj.json
refuse "casters on an OBJ (no named nodes)" "names_obj.json: meshes[0].casters" out.gsg "$pre" names_obj.json -o out.gsg
for ext in fbx dae 3ds; do
  printf 'this is not a scene\n\001\002 1 2 3 garbage\n' >"garbage.$ext"
  refuse_mesh "text garbage .$ext (through assimp)" "garbage.$ext"
done
refuse "render: --up neither y, z nor auto" "--up" out.png "$ren" room.glb -o out.png --up x

# ---------------------------------------------------------------------------------------------
heading ".gsg file"
"$pre" teapot.obj -o good.gsg >/dev/null || fail "cannot build good.gsg"
refuse "missing" "nope.gsg" out.png "$ren" nope.gsg -o out.png
: >empty.gsg
refuse "empty" "empty.gsg" out.png "$ren" empty.gsg -o out.png
cp garbage.obj garbage.gsg
refuse "not a .gsg" "garbage.gsg" out.png "$ren" garbage.gsg -o out.png
head -c 100 good.gsg >truncated_header.gsg
refuse "truncated in the header" "truncated_header.gsg" out.png "$ren" truncated_header.gsg -o out.png
size=$(wc -c <good.gsg)
head -c $((size - 10)) good.gsg >truncated.gsg
refuse "truncated in the last section" "truncated.gsg" out.png "$ren" truncated.gsg -o out.png
patch_gsg good.gsg newer.gsg version
refuse "newer format version" "newer.gsg" out.png "$ren" newer.gsg -o out.png
patch_gsg good.gsg old.gsg version1
refuse "format version 1 (before shared lists)" "old.gsg" out.png "$ren" old.gsg -o out.png
patch_gsg good.gsg flipped.gsg flip
refuse "bad section checksum (one bit)" "flipped.gsg" out.png "$ren" flipped.gsg -o out.png
patch_gsg good.gsg flipped_header.gsg flip-header
refuse "bad header checksum (one bit)" "flipped_header.gsg" out.png "$ren" flipped_header.gsg -o out.png
patch_gsg good.gsg cell_range.gsg cell-range
refuse "cell range outside the references (valid checksums)" "cell_range.gsg" out.png "$ren" cell_range.gsg -o out.png
patch_gsg good.gsg ref_range.gsg ref-range
refuse "reference outside the triangles (valid checksums)" "ref_range.gsg" out.png "$ren" ref_range.gsg -o out.png
patch_gsg good.gsg subgrid_ptr.gsg subgrid-ptr
refuse "sub-grid index outside the sub-grids (valid checksums)" "subgrid_ptr.gsg" out.png "$ren" subgrid_ptr.gsg -o out.png
patch_gsg good.gsg section_offset.gsg section-offset
refuse "section offset outside the file (valid checksum)" "section_offset.gsg" out.png "$ren" section_offset.gsg -o out.png
patch_gsg good.gsg counts.gsg count
refuse "header count larger than the file (valid checksum)" "counts.gsg" out.png "$ren" counts.gsg -o out.png
patch_gsg good.gsg trailing.gsg trailing
refuse "trailing bytes" "trailing.gsg" out.png "$ren" trailing.gsg -o out.png

# ---------------------------------------------------------------------------------------------
heading "GL limits"
refuse "scene beyond the texture capacity (--max-texture-size 64: 8,388,608 texels per array)" \
  "cube.obj" out.png "$ren" cube.obj -o out.png --size 32x32 --method uniform --uniform-res 210 --max-texture-size 64
mkdir -p broken_shaders && cp "$src"/shaders/* broken_shaders/
# A line that every variant compiles, found by its text (the line number moves with edits).
bad_line=$(grep -n '^uniform ivec3 gs_grid_res;$' "$src/shaders/traverse.glsl" | cut -d: -f1)
sed "${bad_line}s/\$/ this is not GLSL/" "$src/shaders/traverse.glsl" >broken_shaders/traverse.glsl
refuse "shader that fails to compile (--shader-dir)" "broken_shaders/traverse.glsl:$bad_line:" out.png \
  "$ren" cube.obj -o out.png --size 32x32 --shader-dir broken_shaders
refuse "shader directory missing" "no_shaders" out.png "$ren" cube.obj -o out.png --size 32x32 --shader-dir no_shaders

# ---------------------------------------------------------------------------------------------
heading "output"
refuse "directory of -o missing" "no_dir/out.gsg" no_dir/out.gsg "$pre" cube.obj -o no_dir/out.gsg
mkdir -p out_is_a_dir.gsg
refuse "-o is a directory" "out_is_a_dir.gsg" out_is_a_dir.gsg/x "$pre" cube.obj -o out_is_a_dir.gsg
refuse "render: directory of -o missing" "no_dir/out.png" no_dir/out.png "$ren" cube.obj -o no_dir/out.png --size 32x32
mounted=""
if [ "$(id -u)" -eq 0 ] && mkdir -p full ro && mount -t tmpfs -o size=64k tmpfs full 2>/dev/null; then
  mounted="full"
  refuse "disk full (64 KiB tmpfs)" "full/teapot.gsg" full/teapot.gsg "$pre" teapot.obj -o full/teapot.gsg
  refuse "render: disk full (64 KiB tmpfs)" "full/teapot.png" full/teapot.png "$ren" teapot.obj -o full/teapot.png --size 512x512
  # The heatmap is written first and removed if the image then fails: neither is left alone.
  refuse "render: heatmap on a full disk" "full/heat.png" full/heat.png "$ren" teapot.obj -o heat_image.png --size 1024x1024 --heatmap full/heat.png
  [ ! -e heat_image.png ] || fail "render: heatmap on a full disk: left heat_image.png behind"
  refuse "render: image on a full disk, heatmap elsewhere" "full/teapot.png" heat_ok.png "$ren" teapot.obj -o full/teapot.png --size 512x512 --heatmap heat_ok.png
  # A dump that fills the disk half way is removed whole, and so is one beside a failed image.
  refuse "render: dump on a full disk" "full/dump" full/dump "$ren" teapot.obj -o dump_image.png --size 64x64 --dump full/dump
  [ ! -e dump_image.png ] || fail "render: dump on a full disk: left dump_image.png behind"
  refuse "render: image on a full disk, dump elsewhere" "full/teapot.png" dump_ok "$ren" teapot.obj -o full/teapot.png --size 512x512 --dump dump_ok
  if mount -t tmpfs -o size=1m,ro tmpfs ro 2>/dev/null; then
    mounted="full ro"
    refuse "read-only directory" "ro/out.gsg" ro/out.gsg "$pre" cube.obj -o ro/out.gsg
    refuse "render: read-only --dump directory (refused before rendering: no PNG either)" "ro/dump" out.png "$ren" cube.obj -o out.png --size 32x32 --dump ro/dump
  else
    skip "read-only directory" "cannot mount a read-only tmpfs"
  fi
else
  skip "disk full" "cannot mount a tmpfs (needs root and CAP_SYS_ADMIN)"
  skip "read-only directory" "cannot mount a tmpfs (needs root and CAP_SYS_ADMIN)"
fi
for m in $mounted; do umount "$m"; done

# ---------------------------------------------------------------------------------------------
heading "gridshadow-check"
refuse "dump directory missing" "no_dump" out.png "$chk" no_dump
refuse "a file instead of a dump directory" "cube.obj" out.png "$chk" cube.obj
"$ren" cube.obj -o dump.png --size 32x32 --dump dump >/dev/null || fail "cannot write a dump"
cp -r dump dump_no_meta && rm dump_no_meta/meta.json
refuse "meta.json missing" "dump_no_meta/meta.json" out.png "$chk" dump_no_meta
cp -r dump dump_bad_meta && printf '{"light": ' >dump_bad_meta/meta.json
refuse "meta.json not valid JSON" "dump_bad_meta/meta.json" out.png "$chk" dump_bad_meta
cp -r dump dump_truncated && head -c 100 dump/position.npy >dump_truncated/position.npy
refuse "truncated .npy" "dump_truncated/position.npy" out.png "$chk" dump_truncated
cp -r dump dump_dtype && cp dump/triangle.npy dump_dtype/shadow.npy
refuse ".npy of the wrong dtype" "dump_dtype/shadow.npy" out.png "$chk" dump_dtype
cp -r dump dump_shape && py "
import re
b = open('dump/triangles.npy', 'rb').read()
open('dump_shape/triangles.npy', 'wb').write(b.replace(b\"'shape': (\", b\"'shape': (99999999999999999, \", 1))
"
refuse ".npy whose shape needs more data than it holds" "dump_shape/triangles.npy" out.png "$chk" dump_shape
cp -r dump dump_image && refuse "--image into a missing directory" "no_dir/v.png" no_dir/v.png "$chk" dump_image --image no_dir/v.png
"$ren" cube.obj -o soft.png --size 32x32 --light-sphere 2,1,6,0.3 --samples 4 --dump dump_soft >/dev/null ||
  fail "cannot write an area light's dump"
cp -r dump_soft dump_soft_no_samples && rm dump_soft_no_samples/samples.npy
refuse "an area light's dump without samples.npy" "dump_soft_no_samples/samples.npy" out.png "$chk" dump_soft_no_samples
"$ren" cube.obj -o pcss.png --size 32x32 --light-sphere 2,1,6,0.3 --samples 4 --method pcss --dump dump_pcss >/dev/null ||
  fail "cannot write a pcss dump"
refuse "a pcss frame's dump" "dump_pcss" out.png "$chk" dump_pcss

if [ "$mode" = --markdown ]; then
  echo
  echo "$rows rows, $passes passed, $fails failed" >&2
else
  echo "$passes passed, $fails failed"
fi
[ "$fails" -eq 0 ]
