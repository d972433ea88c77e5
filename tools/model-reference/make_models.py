#!/usr/bin/env python3
"""Small glTF/GLB/PLY files with known content, and what scenery3d must read from them.

Writes crates/scene/tests/data/models/*.{gltf,glb,bin,ply,ply.gz,png} and expected.json. The
files are written with pygltflib (glTF), trimesh (one PLY) and by hand with struct (PLY in
every encoding and property layout); the expected triangle counts, world-frame bounds, colours
and texture coordinates are computed here with numpy from the same numbers, independently of
the Rust loaders. Run once with the venv of docs (numpy, trimesh, pygltflib):

    /tmp/astrovenv/bin/python tools/model-reference/make_models.py

World frame (docs/MODEL-FORMATS.md): glTF (x, y, z) -> (x, -z, y); PLY as written (z up).
"""
import base64
import gzip
import json
import math
import struct
import zlib
from pathlib import Path

import numpy as np
import pygltflib as g
import trimesh

OUT = Path(__file__).resolve().parents[2] / "crates/scene/tests/data/models"
OUT.mkdir(parents=True, exist_ok=True)
expected = {}


def srgb8(c):
    """IEC 61966-2-1 encoding of a linear value, rounded to 8 bits."""
    c = min(max(c, 0.0), 1.0)
    s = 12.92 * c if c <= 0.0031308 else 1.055 * c ** (1 / 2.4) - 0.055
    return int(s * 255 + 0.5)


def gltf_to_world(p):
    p = np.asarray(p, dtype=float)
    return np.stack([p[..., 0], -p[..., 2], p[..., 1]], axis=-1)


def bounds(points):
    p = np.asarray(points, dtype=float)
    return {"min": p.min(axis=0).tolist(), "max": p.max(axis=0).tolist()}


def png_bytes(w, h, rgba_fn):
    """A minimal RGBA PNG (zlib + CRC), written without any imaging library."""
    raw = b"".join(b"\x00" + b"".join(bytes(rgba_fn(x, y)) for x in range(w)) for y in range(h))

    def chunk(t, d):
        return struct.pack(">I", len(d)) + t + d + struct.pack(">I", zlib.crc32(t + d) & 0xFFFFFFFF)

    ihdr = struct.pack(">IIBBBBB", w, h, 8, 6, 0, 0, 0)
    return b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(raw)) + chunk(b"IEND", b"")


# ---------------------------------------------------------------------------------------------
# PLY: a unit quad (one 4-corner face) and a triangle above it, with normals, colours, UVs.
PLY_POS = [(0, 0, 0), (2, 0, 0), (2, 1, 0), (0, 1, 0), (0, 0, 3)]
PLY_NRM = [(0, 0, 1)] * 4 + [(0, -1, 0)]
PLY_RGB = [(255, 0, 0, 255), (0, 255, 0, 255), (0, 0, 255, 255), (255, 255, 0, 128), (10, 20, 30, 255)]
PLY_UV = [(0, 0), (1, 0), (1, 1), (0, 1), (0.5, 0.5)]
PLY_FACES = [(0, 1, 2, 3), (0, 1, 4)]


def ply_header(fmt, color_type="uchar", count_type="uchar", index_type="int", index_name="vertex_indices", extra=""):
    h = ["ply", f"format {fmt} 1.0", "comment written by tools/model-reference/make_models.py"]
    h += [f"element vertex {len(PLY_POS)}", "property float x", "property float y", "property float z"]
    h += ["property float nx", "property float ny", "property float nz"]
    h += [f"property {color_type} {c}" for c in ("red", "green", "blue", "alpha")]
    h += ["property float s", "property float t"]
    h += [f"element face {len(PLY_FACES)}", f"property list {count_type} {index_type} {index_name}"]
    h += [extra] if extra else []
    h += ["end_header"]
    return ("\n".join(h) + "\n").encode()


def write_ply_ascii():
    body = []
    for p, n, c, uv in zip(PLY_POS, PLY_NRM, PLY_RGB, PLY_UV):
        body.append(" ".join(str(v) for v in (*p, *n, *c, *uv)))
    for f in PLY_FACES:
        body.append(" ".join(str(v) for v in (len(f), *f)))
    (OUT / "colored_ascii.ply").write_bytes(ply_header("ascii") + ("\n".join(body) + "\n").encode())


def write_ply_binary(name, endian, float_colors):
    e = "<" if endian == "little" else ">"
    ct = "float" if float_colors else "uchar"
    hdr = ply_header(f"binary_{endian}_endian", color_type=ct, count_type="uint8", index_type="int32" if endian == "big" else "uint",
                     index_name="vertex_index")
    body = b""
    for p, n, c, uv in zip(PLY_POS, PLY_NRM, PLY_RGB, PLY_UV):
        body += struct.pack(e + "6f", *p, *n)
        body += struct.pack(e + "4f", *[v / 255 for v in c]) if float_colors else struct.pack("4B", *c)
        body += struct.pack(e + "2f", *uv)
    for f in PLY_FACES:
        body += struct.pack("B", len(f)) + struct.pack(e + f"{len(f)}" + ("i" if endian == "big" else "I"), *f)
    (OUT / name).write_bytes(hdr + body)


write_ply_ascii()
write_ply_binary("colored_le.ply", "little", False)
write_ply_binary("colored_be.ply", "big", True)
ply_expect = {
    "triangles": 3,
    "vertices": 5,
    "bounds": bounds(PLY_POS),
    "colors": [list(c) for c in PLY_RGB],
    "uvs": [list(map(float, uv)) for uv in PLY_UV],
}
for n in ("colored_ascii.ply", "colored_le.ply", "colored_be.ply"):
    expected[n] = ply_expect

# A trimesh-written binary PLY: a displaced 20 x 10 grid with vertex colours, and its .gz.
xs, ys = np.meshgrid(np.linspace(0, 19, 20), np.linspace(0, 9, 10))
zs = 0.5 * np.sin(xs / 3.0) * np.cos(ys / 2.0)
verts = np.stack([xs.ravel(), ys.ravel(), zs.ravel()], axis=1)
faces = []
for j in range(9):
    for i in range(19):
        a = j * 20 + i
        faces += [[a, a + 1, a + 21], [a, a + 21, a + 20]]
cols = np.stack([(xs.ravel() * 13) % 256, (ys.ravel() * 29) % 256, np.full(200, 77), np.full(200, 255)], axis=1).astype(np.uint8)
tm = trimesh.Trimesh(vertices=verts, faces=np.array(faces), vertex_colors=cols, process=False)
scan = tm.export(file_type="ply", encoding="binary")
(OUT / "scan_trimesh.ply").write_bytes(scan)
(OUT / "scan_trimesh.ply.gz").write_bytes(gzip.compress(scan, mtime=0))
scan_expect = {"triangles": len(faces), "vertices": 200, "bounds": bounds(verts),
               "colors_first_last": [cols[0].tolist(), cols[-1].tolist()]}
expected["scan_trimesh.ply"] = scan_expect
expected["scan_trimesh.ply.gz"] = scan_expect

# MeshLab style: per-corner texcoord lists and comment TextureFile.
(OUT / "checker.png").write_bytes(png_bytes(4, 4, lambda x, y: (255, 255, 255, 255) if (x + y) % 2 else (0, 0, 0, 255)))
meshlab = ["ply", "format ascii 1.0", "comment TextureFile checker.png", "element vertex 4",
           "property float x", "property float y", "property float z", "element face 2",
           "property list uchar int vertex_indices", "property list uchar float texcoord", "end_header",
           "0 0 0", "1 0 0", "1 1 0", "0 1 0",
           "3 0 1 2 6 0 0 1 0 1 1", "3 0 2 3 6 0.25 0.25 0.75 0.75 0.25 0.75"]
(OUT / "meshlab_textured.ply").write_text("\n".join(meshlab) + "\n")
expected["meshlab_textured.ply"] = {"triangles": 2, "vertices": 6, "bounds": bounds([(0, 0, 0), (1, 1, 0)]),
                                    "uvs": [[0, 0], [1, 0], [1, 1], [0.25, 0.25], [0.75, 0.75], [0.25, 0.75]],
                                    "textures": 1}

(OUT / "pointcloud.ply").write_text("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                    "property float z\nend_header\n0 0 0\n1 0 0\n0 1 0\n")


# ---------------------------------------------------------------------------------------------
# glTF helpers.
class Blob:
    def __init__(self):
        self.data = b""
        self.views = []
        self.accessors = []

    def add(self, arr, comp, typ, normalized=False, target=None, minmax=False):
        arr = np.ascontiguousarray(arr)
        while len(self.data) % 4:
            self.data += b"\x00"
        off = len(self.data)
        self.data += arr.tobytes()
        self.views.append(g.BufferView(buffer=0, byteOffset=off, byteLength=arr.nbytes, target=target))
        count = arr.shape[0]
        acc = g.Accessor(bufferView=len(self.views) - 1, componentType=comp, count=count, type=typ, normalized=normalized)
        if minmax:
            acc.min = arr.min(axis=0).astype(float).tolist()
            acc.max = arr.max(axis=0).astype(float).tolist()
        self.accessors.append(acc)
        return len(self.accessors) - 1


def doc(blob, meshes, nodes, scene_nodes, **kw):
    d = g.GLTF2(asset=g.Asset(version="2.0", generator="tools/model-reference/make_models.py"),
                accessors=blob.accessors, bufferViews=blob.views, meshes=meshes, nodes=nodes,
                scenes=[g.Scene(nodes=scene_nodes)], scene=0, **kw)
    return d


def save_gltf_datauri(d, blob, name):
    d.buffers = [g.Buffer(byteLength=len(blob.data),
                          uri="data:application/octet-stream;base64," + base64.b64encode(blob.data).decode())]
    d.save_json(str(OUT / name))


def save_glb(d, blob, name):
    d.buffers = [g.Buffer(byteLength=len(blob.data))]
    d.set_binary_blob(blob.data)
    d.save_binary(str(OUT / name))


def trs(t=(0, 0, 0), r=(0, 0, 0, 1), s=(1, 1, 1)):
    x, y, z, w = r
    R = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                  [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                  [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
    M = np.eye(4)
    M[:3, :3] = R @ np.diag(s)
    M[:3, 3] = t
    return M


def apply(M, p):
    p = np.asarray(p, dtype=float)
    return (M[:3, :3] @ p.T).T + M[:3, 3]


# Node hierarchy: parent (translate 10,0,-5; rotate 90 deg about +Y) -> child (scale 2, translate 0,1,0)
# -> a triangle with COLOR_0 (linear floats).
tri = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0]], dtype=np.float32)
lin = np.array([[1.0, 0.0, 0.0, 1.0], [0.5, 0.5, 0.5, 1.0], [0.214, 0.0, 1.0, 0.5]], dtype=np.float32)
b = Blob()
pa = b.add(tri, g.FLOAT, "VEC3", minmax=True)
ca = b.add(lin, g.FLOAT, "VEC4")
q = (0, math.sin(math.pi / 4), 0, math.cos(math.pi / 4))
parent = g.Node(name="parent", translation=[10, 0, -5], rotation=list(q), children=[1])
child = g.Node(name="child", scale=[2, 2, 2], translation=[0, 1, 0], mesh=0)
mesh = g.Mesh(name="tri", primitives=[g.Primitive(attributes=g.Attributes(POSITION=pa, COLOR_0=ca))])
d = doc(b, [mesh], [parent, child], [0])
save_gltf_datauri(d, b, "hierarchy.gltf")
M = trs(t=(10, 0, -5), r=q) @ trs(t=(0, 1, 0), s=(2, 2, 2))
expected["hierarchy.gltf"] = {"triangles": 1, "bounds": bounds(gltf_to_world(apply(M, tri))),
                              "colors": [[srgb8(c[0]), srgb8(c[1]), srgb8(c[2]), int(c[3] * 255 + 0.5)] for c in lin.tolist()]}

# Strip (non-indexed, 6 vertices -> 4 triangles), fan (u8 indices, 5 corners -> 3 triangles),
# points (skipped) in one GLB; the strip lies in the xz plane of glTF (a floor: faces up).
strip = np.array([[0, 0, -1], [0, 0, 0], [1, 0, -1], [1, 0, 0], [2, 0, -1], [2, 0, 0]], dtype=np.float32)
fan = np.array([[0, 1, 0], [1, 1, 0], [1, 2, 0], [0, 2, 0], [-1, 1.5, 0]], dtype=np.float32)
b = Blob()
sa = b.add(strip, g.FLOAT, "VEC3", minmax=True)
fa = b.add(fan, g.FLOAT, "VEC3", minmax=True)
fi = b.add(np.array([0, 1, 2, 3, 4], dtype=np.uint8), g.UNSIGNED_BYTE, "SCALAR")
mesh = g.Mesh(primitives=[g.Primitive(attributes=g.Attributes(POSITION=sa), mode=g.TRIANGLE_STRIP),
                          g.Primitive(attributes=g.Attributes(POSITION=fa), indices=fi, mode=g.TRIANGLE_FAN),
                          g.Primitive(attributes=g.Attributes(POSITION=fa), mode=g.POINTS)])
d = doc(b, [mesh], [g.Node(mesh=0)], [0])
save_glb(d, b, "strip_fan.glb")
expected["strip_fan.glb"] = {"triangles": 7, "bounds": bounds(gltf_to_world(np.concatenate([strip, fan]))),
                             "strip_up": True}

# KHR_mesh_quantization: int16 positions scaled by the node, int8 normalised normals, u16
# normalised UVs, u8 normalised colours.
qpos = np.array([[0, 0, 0], [1000, 0, 0], [0, 1000, 0], [-1000, -500, 200]], dtype=np.int16)
qnrm = np.array([[0, 0, 127]] * 4, dtype=np.int8)
quv = np.array([[0, 0], [65535, 0], [0, 65535], [32768, 32768]], dtype=np.uint16)
qcol = np.array([[255, 0, 0, 255], [0, 255, 0, 255], [0, 0, 255, 255], [128, 128, 128, 255]], dtype=np.uint8)
qidx = np.array([0, 1, 2, 0, 2, 3], dtype=np.uint16)
b = Blob()
a_p = b.add(qpos, g.SHORT, "VEC3", minmax=True)
a_n = b.add(qnrm, g.BYTE, "VEC3", normalized=True)
a_t = b.add(quv, g.UNSIGNED_SHORT, "VEC2", normalized=True)
a_c = b.add(qcol, g.UNSIGNED_BYTE, "VEC4", normalized=True)
a_i = b.add(qidx, g.UNSIGNED_SHORT, "SCALAR")
mesh = g.Mesh(primitives=[g.Primitive(attributes=g.Attributes(POSITION=a_p, NORMAL=a_n, TEXCOORD_0=a_t, COLOR_0=a_c), indices=a_i)])
d = doc(b, [mesh], [g.Node(mesh=0, scale=[0.001, 0.001, 0.001])], [0],
        extensionsUsed=["KHR_mesh_quantization"], extensionsRequired=["KHR_mesh_quantization"])
save_glb(d, b, "quantized.glb")
lin_c = qcol[:, :3] / 255.0
expected["quantized.glb"] = {"triangles": 2, "bounds": bounds(gltf_to_world(qpos * 0.001)),
                             "colors": [[srgb8(c) for c in row] + [255] for row in lin_c.tolist()],
                             "normal_world": gltf_to_world([0, 0, 1]).tolist()}

# External buffer and image, KHR_texture_transform on the base colour (offset, rotation, scale),
# emissive strength, MASK and double-sided.
uv = np.array([[0, 0], [1, 0], [0, 1]], dtype=np.float32)
b = Blob()
a_p = b.add(tri, g.FLOAT, "VEC3", minmax=True)
a_t = b.add(uv, g.FLOAT, "VEC2")
(OUT / "textured.bin").write_bytes(b.data)
off, rot, sc = [0.5, 0.25], math.pi / 2, [2.0, 3.0]
mat = g.Material(
    name="masked",
    pbrMetallicRoughness=g.PbrMetallicRoughness(
        baseColorFactor=[0.5, 0.25, 1.0, 1.0], metallicFactor=0.0, roughnessFactor=0.5,
        baseColorTexture=g.TextureInfo(index=0, extensions={"KHR_texture_transform": {"offset": off, "rotation": rot, "scale": sc}})),
    emissiveFactor=[1.0, 0.5, 0.0], alphaMode="MASK", alphaCutoff=0.3, doubleSided=True,
    extensions={"KHR_materials_emissive_strength": {"emissiveStrength": 4.0}})
d = doc(b, [g.Mesh(primitives=[g.Primitive(attributes=g.Attributes(POSITION=a_p, TEXCOORD_0=a_t), material=0)])],
        [g.Node(mesh=0)], [0], materials=[mat], textures=[g.Texture(source=0)], images=[g.Image(uri="checker.png")],
        extensionsUsed=["KHR_texture_transform", "KHR_materials_emissive_strength"])
d.buffers = [g.Buffer(byteLength=len(b.data), uri="textured.bin")]
d.save_json(str(OUT / "textured.gltf"))
c, s_ = math.cos(rot), math.sin(rot)
T = np.array([[1, 0, off[0]], [0, 1, off[1]], [0, 0, 1]]) @ np.array([[c, s_, 0], [-s_, c, 0], [0, 0, 1]]) @ np.diag([sc[0], sc[1], 1])
tuv = [(T @ np.array([u, v, 1.0]))[:2] for u, v in uv.tolist()]
expected["textured.gltf"] = {"triangles": 1, "bounds": bounds(gltf_to_world(tri)),
                             "uvs": [[float(u), float(1 - v)] for u, v in tuv],
                             "kd": [0.5, 0.25, 1.0], "ke": [4.0, 2.0, 0.0], "alpha_test": True, "alpha_threshold": 0.3,
                             "backface": True, "blend": False, "textures": 1}

# Draco required: refused by name.
d = doc(Blob(), [], [], [], extensionsUsed=["KHR_draco_mesh_compression"], extensionsRequired=["KHR_draco_mesh_compression"])
d.buffers = []
d.save_json(str(OUT / "draco_required.gltf"))
expected["draco_required.gltf"] = {"error_contains": "KHR_draco_mesh_compression"}

# ---------------------------------------------------------------------------------------------
# Hostile files.
hostile = OUT / "hostile"
hostile.mkdir(exist_ok=True)
glb = (OUT / "quantized.glb").read_bytes()
(hostile / "truncated.glb").write_bytes(glb[: len(glb) // 2])
(hostile / "bad_magic.glb").write_bytes(b"glTX" + glb[4:])
b = Blob()
a_p = b.add(tri, g.FLOAT, "VEC3", minmax=True)
a_i = b.add(np.array([0, 1, 7], dtype=np.uint16), g.UNSIGNED_SHORT, "SCALAR")
d = doc(b, [g.Mesh(primitives=[g.Primitive(attributes=g.Attributes(POSITION=a_p), indices=a_i)])], [g.Node(mesh=0)], [0])
d.buffers = [g.Buffer(byteLength=len(b.data), uri="data:application/octet-stream;base64," + base64.b64encode(b.data).decode())]
d.save_json(str(hostile / "index_out_of_range.gltf"))
d.accessors[0].count = 1000
d.save_json(str(hostile / "accessor_past_end.gltf"))
d.accessors[0].count = 2 ** 31
d.save_json(str(hostile / "huge_count.gltf"))
d.accessors[0].count = 3
d.meshes[0].primitives[0].indices = None
d.nodes = [g.Node(mesh=0, children=[1]), g.Node(children=[0])]
d.save_json(str(hostile / "node_cycle.gltf"))
(hostile / "lies.ply").write_bytes(b"ply\nformat binary_little_endian 1.0\nelement vertex 1000000000\nproperty float x\n"
                                   b"property float y\nproperty float z\nend_header\n" + b"\x00" * 36)
(hostile / "huge_list.ply").write_bytes(b"ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
                                        b"property float y\nproperty float z\nelement face 1\n"
                                        b"property list uint int vertex_indices\nend_header\n" + b"\x00" * 36
                                        + struct.pack("<I", 2 ** 31) + b"\x00" * 12)
(hostile / "bad_index.ply").write_text("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                       "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                                       "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 5\n")
(hostile / "no_end_header.ply").write_text("ply\nformat ascii 1.0\nelement vertex 3\n")
expected["hostile"] = {
    "truncated.glb": "GLB", "bad_magic.glb": "neither a GLB", "index_out_of_range.gltf": "index 7",
    "accessor_past_end.gltf": "need", "huge_count.gltf": "need", "node_cycle.gltf": "twice",
    "lies.ply": "claims 1000000000", "huge_list.ply": "2147483648", "bad_index.ply": "vertex 5",
    "no_end_header.ply": "end_header", "pointcloud.ply": "point cloud",
}

# ---------------------------------------------------------------------------------------------
# KhronosGroup sample models in khronos/ (brought in, not written here; licences in
# khronos/LICENSE.md): triangle counts from their index accessors and world bounds from the
# exporters' POSITION min/max (corners through the node matrices; exact for these axis-aligned
# and quarter-turn transforms). SimpleSparseAccessor's min/max include the sparse substitution.
def node_matrix(n):
    if n.matrix:
        return np.array(n.matrix, dtype=float).reshape(4, 4).T
    M = trs(t=n.translation or (0, 0, 0), r=n.rotation or (0, 0, 0, 1), s=n.scale or (1, 1, 1))
    return M


def khronos_expect(name):
    d = g.GLTF2().load(str(OUT / "khronos" / name))
    corners, tris = [], 0
    stack = [(i, np.eye(4)) for i in d.scenes[d.scene or 0].nodes]
    while stack:
        i, parent = stack.pop()
        n = d.nodes[i]
        M = parent @ node_matrix(n)
        if n.mesh is not None:
            for p in d.meshes[n.mesh].primitives:
                a = d.accessors[p.attributes.POSITION]
                lo, hi = np.array(a.min), np.array(a.max)
                box = np.array([[(lo, hi)[k >> j & 1][j] for j in range(3)] for k in range(8)])
                corners.append(apply(M, box))
                tris += (d.accessors[p.indices].count if p.indices is not None else a.count) // 3
        stack += [(c, M) for c in n.children or []]
    return {"triangles": tris, "bounds": bounds(gltf_to_world(np.concatenate(corners)))}


for name, extra in [("Box.gltf", {"kd": [0.800000011920929, 0.0, 0.0]}), ("SimpleSparseAccessor.gltf", {}),
                    ("RiggedSimple.glb", {"warning_contains": "skinned"}),
                    ("BoxAnimated.glb", {"warning_contains": "animations"})]:
    expected["khronos/" + name] = {**khronos_expect(name), **extra}
expected["khronos/Box-Draco.gltf"] = {"error_contains": "KHR_draco_mesh_compression"}

(OUT / "expected.json").write_text(json.dumps(expected, indent=1, sort_keys=True) + "\n")
print("wrote", sorted(p.name for p in OUT.iterdir()))
