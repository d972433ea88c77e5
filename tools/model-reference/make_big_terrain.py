#!/usr/bin/env python3
"""A displaced terrain of about 30 M triangles with vertex colours, as binary PLY and GLB, for
the memory and frame-time figures of issue 17 (never checked in: hundreds of MB).

Written with numpy + trimesh (PLY, trimesh's own binary writer) and pygltflib (GLB), independent
of scenery3d's loaders. Default: 3873 x 3873 quads (30.0 M triangles) over 2 km x 2 km, heights
from a few octaves of sines (+-40 m), colours from the height; the GLB has POSITION + COLOR_0
(no normals, as photogrammetry exports often are), the PLY x y z + red green blue.

    /tmp/astrovenv/bin/python tools/model-reference/make_big_terrain.py [--quads N] [--out /tmp/big]

glTF is y-up: (x_east, y_north, z_up) is written as (x, z, -y) (docs/MODEL-FORMATS.md).
"""
import argparse
from pathlib import Path

import numpy as np

ap = argparse.ArgumentParser()
ap.add_argument("--quads", type=int, default=3873)
ap.add_argument("--out", default="/tmp/big")
a = ap.parse_args()
n = a.quads
out = Path(a.out)
out.mkdir(parents=True, exist_ok=True)

size = 2000.0
t = np.linspace(-size / 2, size / 2, n + 1, dtype=np.float64)
x, y = np.meshgrid(t, t)  # row j = y, column i = x
z = (25.0 * np.sin(x * 0.004) * np.cos(y * 0.003)
     + 10.0 * np.sin(x * 0.021 + 1.0) * np.sin(y * 0.017)
     + 3.0 * np.cos(x * 0.11) * np.sin(y * 0.13 + 0.5)
     + 0.5 * np.sin(x * 0.9) * np.cos(y * 1.1))
pos = np.stack([x.ravel(), y.ravel(), z.ravel()], axis=1).astype(np.float32)
del x, y
h = ((z.ravel() + 40.0) / 80.0).clip(0.0, 1.0)
del z
col = np.empty((pos.shape[0], 4), dtype=np.uint8)
col[:, 0] = (90 + 120 * h).astype(np.uint8)
col[:, 1] = (140 - 40 * h).astype(np.uint8)
col[:, 2] = 60
col[:, 3] = 255
del h
r = n + 1
j, i = np.meshgrid(np.arange(n, dtype=np.uint32), np.arange(n, dtype=np.uint32), indexing="ij")
a0 = (j * r + i).ravel()
del i, j
faces = np.empty((2 * a0.size, 3), dtype=np.uint32)
faces[0::2, 0] = a0
faces[0::2, 1] = a0 + 1
faces[0::2, 2] = a0 + r + 1
faces[1::2, 0] = a0
faces[1::2, 1] = a0 + r + 1
faces[1::2, 2] = a0 + r
del a0
print(f"{pos.shape[0]} vertices, {faces.shape[0]} triangles")

# PLY through trimesh's exporter (binary little endian, vertex colours).
import trimesh  # noqa: E402

m = trimesh.Trimesh(vertices=pos, faces=faces, vertex_colors=col, process=False, validate=False)
(out / "terrain.ply").write_bytes(trimesh.exchange.ply.export_ply(m, encoding="binary", vertex_normal=False))
del m
print("wrote", out / "terrain.ply")

# GLB through pygltflib: one mesh, one primitive, indices u32, POSITION f32, COLOR_0 u8 normalised.
import pygltflib as g  # noqa: E402

gpos = np.stack([pos[:, 0], pos[:, 2], -pos[:, 1]], axis=1).astype(np.float32)
blob_p = gpos.tobytes()
blob_c = col.tobytes()
blob_i = faces.astype(np.uint32).tobytes()
lo, hi = gpos.min(axis=0).tolist(), gpos.max(axis=0).tolist()
del gpos
blob = blob_i + blob_p + blob_c
views = [
    g.BufferView(buffer=0, byteOffset=0, byteLength=len(blob_i), target=g.ELEMENT_ARRAY_BUFFER),
    g.BufferView(buffer=0, byteOffset=len(blob_i), byteLength=len(blob_p), target=g.ARRAY_BUFFER),
    g.BufferView(buffer=0, byteOffset=len(blob_i) + len(blob_p), byteLength=len(blob_c), target=g.ARRAY_BUFFER),
]
acc = [
    g.Accessor(bufferView=0, componentType=g.UNSIGNED_INT, count=faces.size, type=g.SCALAR),
    g.Accessor(bufferView=1, componentType=g.FLOAT, count=pos.shape[0], type=g.VEC3, min=lo, max=hi),
    g.Accessor(bufferView=2, componentType=g.UNSIGNED_BYTE, normalized=True, count=pos.shape[0], type=g.VEC4),
]
gl = g.GLTF2(
    scene=0,
    scenes=[g.Scene(nodes=[0])],
    nodes=[g.Node(mesh=0)],
    meshes=[g.Mesh(primitives=[g.Primitive(attributes=g.Attributes(POSITION=1, COLOR_0=2), indices=0)])],
    accessors=acc,
    bufferViews=views,
    buffers=[g.Buffer(byteLength=len(blob))],
)
gl.set_binary_blob(blob)
gl.save_binary(str(out / "terrain.glb"))
print("wrote", out / "terrain.glb")
