"""The KhronosGroup sample models of issue 17 in crates/scene/tests/data/models/khronos/:
checks that each file is whole and what its authors wrote, and writes their entries in
expected.json (the other entries, make_models.py's, are left as they are).

Checks, independent of scenery3d: the SHA-256 of TextureTransformTest's files against the values
pinned for glTF-Sample-Assets (when brought in, Duck.gltf's buffer and PNG were also found byte
for byte in Duck.glb of the same commit, whose SHA-1 78170efd… is pinned likewise; that GLB is not
kept here), the JSON parses, every data URI and file decodes,
each buffer's length is its byteLength, each PNG's chunk CRCs (zlib.crc32) hold and PIL decodes
it, and every accessor's min/max (the exporters') is what its data gives. Counts and bounds come
from trimesh (node transforms applied, glTF y-up → scene (x, −z, y)); materials and texture
transforms from the glTF JSON.

Run: /tmp/astrovenv/bin/python tools/model-reference/khronos_samples.py
"""
import base64
import hashlib
import io
import json
import math
import struct
import zlib
from pathlib import Path

import numpy as np
import trimesh
from PIL import Image

MODELS = Path(__file__).resolve().parents[2] / "crates/scene/tests/data/models"
KHR = MODELS / "khronos"

# SHA-256 of the files at KhronosGroup/glTF-Sample-Assets edc7c9e6 (Models/TextureTransformTest/glTF/).
TTT_SHA256 = {
    "TextureTransformTest.gltf": "c22c8c6c96c0ea4bcbb9b47ea245a093c5ef59acc5fd425effa4c00da4cdf164",
    "TextureTransformTest.bin": "d0cdd23f2fa0996a0db99d4932fb9912a51a34e27c8bf832d072dc856ee9a7af",
    "UV.png": "ac37ff52fe06a4c8c35ad4e1e7e8da039dfa8afc9b629d40a44ca8b8cfe9d03d",
    "Arrow.png": "5df5b251fed0ac306cf859a30b59a4953d152483a4bed2b84e5bba1c667a1e64",
    "Correct.png": "3a14b12635ebbcee3ea427fbdb4d20da73e4740ec7a51683d700a2d6b4b7861a",
    "NotSupported.png": "1fbdeca7e5c105d677a39578e4bab82b89c8aa9f406ee681ede05635ea0f8c74",
    "Error.png": "8d1032ef535a5c379bf78f9f565d3180ee3fc2d1cfef6892dee6e567728b619c",
}
COMP = {5121: ("B", 1), 5123: ("H", 2), 5125: ("I", 4), 5126: ("f", 4)}
WIDTH = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4}


def uri_bytes(uri, folder):
    if uri.startswith("data:"):
        head, b64 = uri.split(",", 1)
        assert head.endswith(";base64"), head
        return base64.b64decode(b64, validate=True)
    p = folder / uri
    return p.read_bytes() if p.exists() else None


def check_png(b, what):
    assert b[:8] == b"\x89PNG\r\n\x1a\n", what
    p = 8
    while p < len(b):
        n, = struct.unpack(">I", b[p:p + 4])
        kind = b[p + 4:p + 8]
        crc, = struct.unpack(">I", b[p + 8 + n:p + 12 + n])
        assert zlib.crc32(kind + b[p + 8:p + 8 + n]) == crc, f"{what}: CRC of {kind} at {p}"
        p += 12 + n
    assert p == len(b), f"{what}: bytes past IEND"
    im = Image.open(io.BytesIO(b))
    im.load()
    return im.size


def check(path):
    """Validates one glTF; returns (json, image sizes by index, buffers)."""
    folder = path.parent
    g = json.loads(path.read_text(encoding="utf-8"))
    bufs = []
    for i, b in enumerate(g["buffers"]):
        d = uri_bytes(b["uri"], folder)
        assert d is not None and len(d) == b["byteLength"], (path, i)
        bufs.append(d)
    sizes = {}
    for i, im in enumerate(g.get("images", [])):
        d = uri_bytes(im["uri"], folder)
        if d is None:
            print(f"  {path.name}: image {i} {im['uri']} not brought in")
            continue
        sizes[i] = check_png(d, f"{path.name} image {i}")
    for i, a in enumerate(g["accessors"]):
        v = g["bufferViews"][a["bufferView"]]
        ch, size = COMP[a["componentType"]]
        n = WIDTH[a["type"]]
        stride = v.get("byteStride", size * n)
        base = v.get("byteOffset", 0) + a.get("byteOffset", 0)
        assert base + stride * (a["count"] - 1) + size * n <= v.get("byteOffset", 0) + v["byteLength"]
        rows = np.array([struct.unpack_from("<" + ch * n, bufs[v["buffer"]], base + k * stride)
                         for k in range(a["count"])])
        if "min" in a:
            f32 = lambda x: np.asarray(x, dtype=np.float32)
            assert np.array_equal(f32(rows.min(0)), f32(a["min"])), (path.name, i, "min")
            assert np.array_equal(f32(rows.max(0)), f32(a["max"])), (path.name, i, "max")
    print(f"  {path.name}: {len(bufs)} buffers, {len(sizes)} PNGs and {len(g['accessors'])} accessors check out")
    return g, sizes


def counts(path):
    sc = trimesh.load(str(path), force="scene", process=False)
    tris, verts, pts = 0, 0, []
    for node in sc.graph.nodes_geometry:
        T, name = sc.graph[node]
        m = sc.geometry[name]
        tris += len(m.faces)
        verts += len(m.vertices)
        pts.append(trimesh.transform_points(m.vertices, T))
    p = np.concatenate(pts)
    s = np.stack([p[:, 0], -p[:, 2], p[:, 1]], 1)
    return {"triangles": tris, "vertices": verts, "bounds": {"min": s.min(0).tolist(), "max": s.max(0).tolist()}}


for f, want in TTT_SHA256.items():
    assert hashlib.sha256((KHR / "TextureTransformTest" / f).read_bytes()).hexdigest() == want, f
print("TextureTransformTest: all 7 files have glTF-Sample-Assets' SHA-256")

entries = {}
g, sizes = check(KHR / "Duck.gltf")
entries["khronos/Duck.gltf"] = {
    **counts(KHR / "Duck.gltf"), "textures": [list(sizes[0])],
    "source": "trimesh (node matrices applied, y-up to (x, -z, y)); images[0] PNG decoded by PIL",
}

path = KHR / "TextureTransformTest/TextureTransformTest.gltf"
g, sizes = check(path)
transforms = {}
for m in g["materials"]:
    info = m["pbrMetallicRoughness"]["baseColorTexture"]
    t = info.get("extensions", {}).get("KHR_texture_transform", {})
    tex = g["textures"][info["index"]]
    clamp = "sampler" in tex and g["samplers"][tex["sampler"]]["wrapS"] == 33071 == g["samplers"][tex["sampler"]]["wrapT"]
    transforms[m["name"]] = {"offset": t.get("offset", [0.0, 0.0]), "rotation": t.get("rotation", 0.0),
                             "scale": t.get("scale", [1.0, 1.0]), "clamp": clamp}
# The UVs a loader should give each material's vertices: TEXCOORD_0 through the transform
# (uv' = T·R·S·uv, R = [[cos r, sin r], [−sin r, cos r]] on (u, v): the sense in which the asset's
# arrows meet its "Correct" markers, khronos_render_reference.py), then OBJ's v = 1 − v'.
bufs = [(path.parent / b["uri"]).read_bytes() for b in g["buffers"]]


def vec2s(i):
    a = g["accessors"][i]
    v = g["bufferViews"][a["bufferView"]]
    o = v.get("byteOffset", 0) + a.get("byteOffset", 0)
    return [struct.unpack_from("<2f", bufs[v["buffer"]], o + 8 * k) for k in range(a["count"])]


for mesh in g["meshes"]:
    for p in mesh["primitives"]:
        name = g["materials"][p["material"]]["name"]
        t = transforms[name]
        c, s = math.cos(t["rotation"]), math.sin(t["rotation"])
        (sx, sy), (ox, oy) = t["scale"], t["offset"]
        uvs = []
        for u, v in vec2s(p["attributes"]["TEXCOORD_0"]):
            u2, v2 = c * sx * u + s * sy * v + ox, -s * sx * u + c * sy * v + oy
            uvs.append([round(u2, 6), round(1.0 - v2, 6)])
        transforms[name]["uvs"] = sorted(uvs)
entries["khronos/TextureTransformTest/TextureTransformTest.gltf"] = {
    **counts(path), "textures": [list(sizes[i]) for i in sorted(sizes)], "texture_transforms": transforms,
    "source": "trimesh (counts, bounds); materials' KHR_texture_transform and samplers from the glTF JSON; "
              "uvs: TEXCOORD_0 through T·R·S, v flipped, sorted, per material",
}

path = KHR / "AlphaBlendModeTest/AlphaBlendModeTest.gltf"
g, sizes = check(path)
modes = {}
for m in g["materials"]:
    mode = m.get("alphaMode", "OPAQUE")
    modes[m["name"]] = {"alpha_test": mode == "MASK",
                        "alpha_threshold": m.get("alphaCutoff", 0.5) if mode == "MASK" else None,
                        "blend": mode == "BLEND", "double_sided": m.get("doubleSided", False)}
entries["khronos/AlphaBlendModeTest/AlphaBlendModeTest.gltf"] = {
    **counts(path), "alpha_modes": modes, "warning_contains": "MatBed_baseColor.jpg",
    "source": "trimesh (counts, bounds); alphaMode, alphaCutoff (default 0.5), doubleSided from the glTF JSON; "
              "the bed's three JPEG textures are not brought in (3 MB)",
}

exp_path = MODELS / "expected.json"
expected = json.loads(exp_path.read_text())
expected.update(entries)
exp_path.write_text(json.dumps(expected, indent=1, sort_keys=True) + "\n")
print("wrote", sorted(entries))
