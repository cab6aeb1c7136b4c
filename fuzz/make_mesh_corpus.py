#!/usr/bin/env python3
"""Writes the seed corpus of fuzz_mesh (fuzz/corpus/mesh/): small valid PLY, STL, glTF and GLB files,
each prefixed by the byte fuzz_mesh.cpp reads the format from ('0' PLY, '1' STL, '2' .gltf, '3' .glb)."""
import base64
import json
import os
import struct
import sys

TRI = [(0.0, 0.0, 0.0), (1.0, 0.0, 0.0), (0.0, 1.0, 0.0)]
QUAD = TRI + [(1.0, 1.0, 0.0)]


def ply_ascii():
    return (b"ply\nformat ascii 1.0\ncomment rendeq fuzz seed\nelement vertex 3\n"
            b"property float x\nproperty float y\nproperty float z\n"
            b"element face 1\nproperty list uchar int vertex_indices\nend_header\n"
            b"0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n")


def ply_ascii_attrs():
    head = (b"ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
            b"property float nx\nproperty float ny\nproperty float nz\nproperty float s\nproperty float t\n"
            b"element face 1\nproperty list uchar int vertex_indices\nend_header\n")
    body = b"".join(b"%g %g %g 0 0 1 %g %g\n" % (x, y, z, x, y) for x, y, z in QUAD)
    return head + body + b"4 0 1 3 2\n"


def ply_binary(endian):
    fmt = "<" if endian == "little" else ">"
    head = ("ply\nformat binary_%s_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
            "property float z\nelement face 1\nproperty list uchar uint vertex_indices\nend_header\n" % endian).encode()
    body = b"".join(struct.pack(fmt + "3f", *v) for v in TRI) + struct.pack(fmt + "B3I", 3, 0, 1, 2)
    return head + body


def stl_ascii():
    return (b"solid seed\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
            b"endloop\nendfacet\nendsolid seed\n")


def stl_binary():
    facet = struct.pack("<3f", 0, 0, 1) + b"".join(struct.pack("<3f", *v) for v in TRI) + b"\0\0"
    return b"rendeq fuzz seed".ljust(80, b" ") + struct.pack("<I", 1) + facet


def gltf_doc(bin_len, uri, attrs):
    """A glTF 2.0 document of one indexed triangle (the buffer: positions [, normals, uvs], indices)."""
    views, accessors, offset = [], [], 0
    names = {"POSITION": ("VEC3", 12), "NORMAL": ("VEC3", 12), "TEXCOORD_0": ("VEC2", 8)}
    prim = {}
    for a in attrs:
        kind, stride = names[a]
        views.append({"buffer": 0, "byteOffset": offset, "byteLength": 3 * stride})
        acc = {"bufferView": len(views) - 1, "componentType": 5126, "count": 3, "type": kind}
        if a == "POSITION":
            acc.update({"min": [0, 0, 0], "max": [1, 1, 0]})
        accessors.append(acc)
        prim[a] = len(accessors) - 1
        offset += 3 * stride
    views.append({"buffer": 0, "byteOffset": offset, "byteLength": 6})
    accessors.append({"bufferView": len(views) - 1, "componentType": 5123, "count": 3, "type": "SCALAR"})
    buf = {"byteLength": bin_len}
    if uri:
        buf["uri"] = uri
    return {"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
            "nodes": [{"mesh": 0, "translation": [0, 0, -1]}],
            "meshes": [{"primitives": [{"attributes": prim, "indices": len(accessors) - 1}]}],
            "buffers": [buf], "bufferViews": views, "accessors": accessors}


def gltf_bin(attrs):
    b = b"".join(struct.pack("<3f", *v) for v in TRI)
    if "NORMAL" in attrs:
        b += struct.pack("<3f", 0, 0, 1) * 3
    if "TEXCOORD_0" in attrs:
        b += b"".join(struct.pack("<2f", x, y) for x, y, _ in TRI)
    return b + struct.pack("<3H", 0, 1, 2) + b"\0\0"


def gltf(attrs):
    b = gltf_bin(attrs)
    uri = "data:application/octet-stream;base64," + base64.b64encode(b).decode()
    return json.dumps(gltf_doc(len(b), uri, attrs), separators=(",", ":")).encode()


def glb(attrs):
    b = gltf_bin(attrs)
    j = json.dumps(gltf_doc(len(b), None, attrs), separators=(",", ":")).encode()
    j += b" " * (-len(j) % 4)
    chunks = struct.pack("<I4s", len(j), b"JSON") + j + struct.pack("<I4s", len(b), b"BIN\0") + b
    return struct.pack("<4sII", b"glTF", 2, 12 + len(chunks)) + chunks


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "corpus", "mesh")
    os.makedirs(out, exist_ok=True)
    seeds = {
        "ply-ascii": b"0" + ply_ascii(),
        "ply-ascii-attrs": b"0" + ply_ascii_attrs(),
        "ply-binary-le": b"0" + ply_binary("little"),
        "ply-binary-be": b"0" + ply_binary("big"),
        "stl-ascii": b"1" + stl_ascii(),
        "stl-binary": b"1" + stl_binary(),
        "gltf": b"2" + gltf(["POSITION"]),
        "gltf-attrs": b"2" + gltf(["POSITION", "NORMAL", "TEXCOORD_0"]),
        "glb": b"3" + glb(["POSITION"]),
        "glb-attrs": b"3" + glb(["POSITION", "NORMAL", "TEXCOORD_0"]),
    }
    for name, data in seeds.items():
        with open(os.path.join(out, "seed-" + name), "wb") as f:
            f.write(data)


if __name__ == "__main__":
    main()
