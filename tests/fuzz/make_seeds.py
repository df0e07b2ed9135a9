#!/usr/bin/env python3
"""Writes small valid seed files for the fuzz targets: the same few meshes in every encoding the
loader reads (OBJ, ASCII/binary OFF, ASCII/binary PLY, ASCII/binary STL) and .gsg files built from
them with gridshadow-preprocess. The committed corpus (corpus/<target>/) is what libFuzzer grew
from these seeds, merged down with -merge=1.

Usage: make_seeds.py TOOLS_DIR OUT_DIR   (writes OUT_DIR/{obj,off,ply,stl,gsg}/)
"""
import os
import struct
import subprocess
import sys

CUBE_V = [(-0.5, -0.5, 0), (0.5, -0.5, 0), (0.5, 0.5, 0), (-0.5, 0.5, 0),
          (-0.5, -0.5, 1), (0.5, -0.5, 1), (0.5, 0.5, 1), (-0.5, 0.5, 1)]
CUBE_QUADS = [(0, 3, 2, 1), (4, 5, 6, 7), (0, 1, 5, 4), (1, 2, 6, 5), (2, 3, 7, 6), (3, 0, 4, 7)]
# A fan of thin triangles around one apex (over any budget, never separable) and a lone one.
FAN_V = [(0, 0, 1)] + [(0.5 * i / 8 - 0.25, 0.3 * ((i % 3) - 1), 0) for i in range(9)] + \
        [(2, 0, 0), (3, 0, 0), (2, 1, 0.5)]
FAN_F = [(0, i, i + 1) for i in range(1, 9)] + [(10, 11, 12)]


def tris(faces):
    return [(f[0], f[i], f[i + 1]) for f in faces for i in range(1, len(f) - 1)]


MESHES = {"cube": (CUBE_V, CUBE_QUADS), "fan": (FAN_V, FAN_F)}


def obj(v, f, negative=False):
    out = "# seed\n" + "".join(f"v {x:g} {y:g} {z:g}\n" for x, y, z in v)
    out += "vt 0 0\nvn 0 0 1\n"
    for face in f:
        if negative:
            out += "f " + " ".join(f"{i - len(v)}/1/1" for i in face) + "\n"
        else:
            out += "f " + " ".join(str(i + 1) for i in face) + "\n"
    return out.encode()


def off_ascii(v, f):
    out = f"OFF\n{len(v)} {len(f)} 0\n" + "".join(f"{x:g} {y:g} {z:g}\n" for x, y, z in v)
    out += "".join(f"{len(face)} " + " ".join(map(str, face)) + "\n" for face in f)
    return out.encode()


def off_binary(v, f):
    out = b"OFF BINARY\n" + struct.pack("<3I", len(v), len(f), 0)
    out += b"".join(struct.pack("<3f", *p) for p in v)
    out += b"".join(struct.pack(f"<{len(face) + 1}I", len(face), *face) for face in f)
    return out


def ply(v, f, encoding):
    head = (f"ply\nformat {encoding} 1.0\ncomment seed\nelement vertex {len(v)}\n"
            "property float x\nproperty float y\nproperty float z\n"
            f"element face {len(f)}\nproperty list uchar int vertex_indices\nend_header\n").encode()
    if encoding == "ascii":
        body = "".join(f"{x:g} {y:g} {z:g}\n" for x, y, z in v)
        body += "".join(f"{len(face)} " + " ".join(map(str, face)) + "\n" for face in f)
        return head + body.encode()
    e = "<" if encoding == "binary_little_endian" else ">"
    body = b"".join(struct.pack(e + "3f", *p) for p in v)
    body += b"".join(struct.pack(e + "B" + "i" * len(face), len(face), *face) for face in f)
    return head + body


def stl_ascii(v, f):
    out = "solid seed\n"
    for t in tris(f):
        out += "facet normal 0 0 0\nouter loop\n"
        out += "".join(f"vertex {v[i][0]:g} {v[i][1]:g} {v[i][2]:g}\n" for i in t)
        out += "endloop\nendfacet\n"
    return (out + "endsolid seed\n").encode()


def stl_binary(v, f):
    t = tris(f)
    out = b"seed".ljust(80, b" ") + struct.pack("<I", len(t))
    for tri in t:
        out += struct.pack("<3f", 0, 0, 0) + b"".join(struct.pack("<3f", *v[i]) for i in tri)
        out += struct.pack("<H", 0)
    return out


def main():
    tools, out = sys.argv[1], sys.argv[2]
    for d in ("obj", "off", "ply", "stl", "gsg"):
        os.makedirs(os.path.join(out, d), exist_ok=True)
    files = {}
    for name, (v, f) in MESHES.items():
        files[f"obj/{name}.obj"] = obj(v, f)
        files[f"obj/{name}_negative.obj"] = obj(v, f, negative=True)
        files[f"off/{name}.off"] = off_ascii(v, f)
        files[f"off/{name}_binary.off"] = off_binary(v, f)
        for enc in ("ascii", "binary_little_endian", "binary_big_endian"):
            files[f"ply/{name}_{enc}.ply"] = ply(v, f, enc)
        files[f"stl/{name}_ascii.stl"] = stl_ascii(v, f)
        files[f"stl/{name}_binary.stl"] = stl_binary(v, f)
    for rel, data in files.items():
        with open(os.path.join(out, rel), "wb") as fh:
            fh.write(data)
    pre = os.path.join(tools, "gridshadow-preprocess")
    for name in MESHES:
        for tag, args in (("b1", ["--budget", "1"]), ("b4", ["--budget", "4"]),
                          ("u3", ["--uniform", "3"]), ("one", ["--budget", "64"])):
            subprocess.run([pre, os.path.join(out, f"obj/{name}.obj"), "-o",
                            os.path.join(out, f"gsg/{name}_{tag}.gsg")] + args,
                           check=True, stdout=subprocess.DEVNULL)


if __name__ == "__main__":
    main()
