"""Reference pixels for crates/app/tests/khronos_render.rs (issue 17): what the KhronosGroup
sample models in crates/scene/tests/data/models/khronos/ must look like from a head-on camera,
computed here from the files alone (json + numpy + PIL; trimesh for the node transforms), not
with scenery3d's code.

The camera is scenery3d's `--camera E,N,H,AZ,ALT,FOV` with AZ = ALT = 0 (looking north along
+y, image right = +x = east, image up = +z), a bare glTF being its own grid (grid = world).
A pinhole: pixel (i, j)'s centre looks along (tan(f/2)·(2(i+½)−W)/W, 1, tan(f/2)·(H−2(j+½))/W)
with f the FOV across the width. glTF is mapped as Blender does, (x, y, z) → (x, −z, y).

- TextureTransformTest (README: six quads; offsets, rotation, scale, all): rays against every
  quad and marker, the nearest hit's TEXCOORD_0 through the material's KHR_texture_transform
  (uv' = T · R · S · uv, offset, rotation r, scale; with R = [[cos r, sin r], [−sin r, cos r]]
  on (u, v): the convention under which the arrow's tip lands on each quad's "Correct" marker,
  checked below against Arrow.png's own tip), then the texture under the sampler's
  CLAMP_TO_EDGE. Only pixels whose whole footprint (±½ pixel, and a texel margin for filtering)
  sees one quad and one texel colour are kept: the expected albedo is that texel, linear, and
  whether the footprint lies past [0, 1] (the texture's edge texel repeated by the clamp).
- AlphaBlendModeTest (README: OPAQUE ignores alpha, BLEND blends, MASK cuts at alphaCutoff,
  0.5 by default): the hits front to back composited by the alpha modes; a pixel is kept where
  the footprint's alphas leave no doubt (MASK: all above or all below the cutoff by 0.06; BLEND:
  all ≥ 0.96 or all ≤ 0.04) and the deciding surface is one texel colour or the bed. The bed's
  textures are not brought in (size), so it is plain white: `bed` in the JSON.
- Duck: the triangles projected (every vertex through the node matrices), filled with PIL:
  the silhouette mask, eroded and dilated by one pixel for the test's inside/outside.

Run: /tmp/astrovenv/bin/python tools/model-reference/khronos_render_reference.py
Writes crates/app/tests/data/khronos_render.json.
"""
import json
import math
from pathlib import Path

import numpy as np
import trimesh
from PIL import Image, ImageDraw, ImageFilter

ROOT = Path(__file__).resolve().parents[2]
KHR = ROOT / "crates/scene/tests/data/models/khronos"
OUT = ROOT / "crates/app/tests/data/khronos_render.json"


def to_scene(p):
    return np.stack([p[..., 0], -p[..., 2], p[..., 1]], -1)


def srgb_to_linear(c):
    c = np.asarray(c, float) / 255.0
    return np.where(c <= 0.04045, c / 12.92, ((c + 0.055) / 1.055) ** 2.4)


class Camera:
    def __init__(self, eye, fov_deg, w, h, alt_deg=0.0):
        self.eye, self.w, self.h = np.array(eye, float), w, h
        self.t = math.tan(math.radians(fov_deg) / 2)
        a = math.radians(alt_deg)
        self.fwd = np.array([0.0, math.cos(a), math.sin(a)])  # north, tilted up by the altitude
        self.up = np.array([0.0, -math.sin(a), math.cos(a)])
        self.arg = f"{eye[0]},{eye[1]},{eye[2]},0,{alt_deg},{fov_deg}"

    def ray(self, x, y):
        """Direction through image point (x, y) in pixels (x right = east, y down; centres at +½)."""
        sx, sy = self.t * (2 * x - self.w) / self.w, self.t * (self.h - 2 * y) / self.w
        return self.fwd + sx * np.array([1.0, 0.0, 0.0]) + sy * self.up

    def project(self, p):
        """Image point (x, y) of world points p (N × 3), looking along +y (altitude 0)."""
        d = p - self.eye
        x = (d[:, 0] / d[:, 1] / self.t * self.w + self.w) / 2
        y = (self.h - d[:, 2] / d[:, 1] / self.t * self.w) / 2
        return np.stack([x, y], 1)


def load(path):
    g = json.loads(path.read_text())
    sc = trimesh.load(str(path), force="scene", process=False)
    bufs = [np.frombuffer((path.parent / b["uri"]).read_bytes(), np.uint8) for b in g["buffers"]]

    def acc(i):
        a = g["accessors"][i]
        v = g["bufferViews"][a["bufferView"]]
        n = {"SCALAR": 1, "VEC2": 2, "VEC3": 3, "VEC4": 4}[a["type"]]
        dt = {5126: np.float32, 5125: np.uint32, 5123: np.uint16, 5121: np.uint8}[a["componentType"]]
        size = np.dtype(dt).itemsize
        stride = v.get("byteStride", size * n)
        off = v.get("byteOffset", 0) + a.get("byteOffset", 0)
        raw = bufs[v["buffer"]]
        rows = [np.frombuffer(raw[off + k * stride: off + k * stride + size * n].tobytes(), dt) for k in range(a["count"])]
        return np.array(rows).reshape(a["count"], n)

    images = {}
    for i, im in enumerate(g["images"]):
        f = path.parent / im["uri"]
        images[i] = np.array(Image.open(f).convert("RGBA")).astype(int) if f.exists() else None
    # Node world matrices from trimesh's scene graph (glTF frame), by node name.
    tris = []  # (name, material, P0 P1 P2 (scene frame), UV0 UV1 UV2)
    for node in sc.graph.nodes_geometry:
        T, _ = sc.graph[node]
        idx = [i for i, n in enumerate(g["nodes"]) if n.get("name") == node]
        assert len(idx) == 1, node
        mesh = g["meshes"][g["nodes"][idx[0]]["mesh"]]
        for p in mesh["primitives"]:
            pos = to_scene(trimesh.transform_points(acc(p["attributes"]["POSITION"]).astype(float), T))
            uv = acc(p["attributes"]["TEXCOORD_0"]).astype(float)
            ind = acc(p["indices"]).reshape(-1, 3)
            for t in ind:
                tris.append((node, p["material"], pos[t], uv[t]))
    return g, images, tris


def hits(tris, eye, d):
    """(t, triangle index, barycentric (b0, b1, b2)) of every triangle the ray meets, nearest first."""
    out = []
    for k, (_, _, P, _) in enumerate(tris):
        e1, e2 = P[1] - P[0], P[2] - P[0]
        q = np.cross(d, e2)
        det = e1 @ q
        if abs(det) < 1e-12:
            continue
        s = eye - P[0]
        b1 = (s @ q) / det
        r = np.cross(s, e1)
        b2 = (d @ r) / det
        t = (e2 @ r) / det
        if t > 0 and b1 >= 0 and b2 >= 0 and b1 + b2 <= 1:
            out.append((t, k, np.array([1 - b1 - b2, b1, b2])))
    return sorted(out, key=lambda h: h[0])


def transform_of(info):
    """KHR_texture_transform as a 2 × 3 matrix (module docstring), identity without it."""
    t = info.get("extensions", {}).get("KHR_texture_transform", {})
    ox, oy = t.get("offset", [0, 0])
    sx, sy = t.get("scale", [1, 1])
    r = t.get("rotation", 0.0)
    c, s = math.cos(r), math.sin(r)
    return np.array([[c * sx, s * sy, ox], [-s * sx, c * sy, oy]])


def texels(img, uvs, clamp, margin):
    """The texels a set of coordinates and a margin (texels) around them reach, wrapped or clamped."""
    h, w = img.shape[:2]
    xs, ys = uvs[:, 0] * w - 0.5, uvs[:, 1] * h - 0.5
    x0, x1 = int(math.floor(xs.min() - margin)), int(math.ceil(xs.max() + margin))
    y0, y1 = int(math.floor(ys.min() - margin)), int(math.ceil(ys.max() + margin))
    X, Y = np.arange(x0, x1 + 1), np.arange(y0, y1 + 1)
    X = np.clip(X, 0, w - 1) if clamp else X % w
    Y = np.clip(Y, 0, h - 1) if clamp else Y % h
    return img[np.ix_(Y, X)].reshape(-1, 4)


def footprint(cam, x, y):
    return [(x, y), (x - 0.5, y - 0.5), (x + 0.5, y - 0.5), (x - 0.5, y + 0.5), (x + 0.5, y + 0.5)]


def uv_at(tris, h):
    _, k, b = h
    return b @ tris[k][3]


# --- TextureTransformTest ------------------------------------------------------------------
def texture_transform_test():
    g, images, tris = load(KHR / "TextureTransformTest/TextureTransformTest.gltf")
    mats = g["materials"]
    # The rotation's sense, from the asset: in "All" (offset, rotation and scale), the Correct
    # marker's centre maps onto Arrow.png's tip (its black texel farthest along +u +v).
    arrow = images[1]
    ys, xs = np.nonzero(arrow[:, :, :3].sum(2) < 100)
    k = np.argmax(xs + ys)
    tip = np.array([(xs[k] + 0.5) / arrow.shape[1], (ys[k] + 0.5) / arrow.shape[0]])
    all_info = mats[5]["pbrMetallicRoughness"]["baseColorTexture"]
    marker = np.array([-0.07 + 0.5, 0.5 - (-0.25)])  # "All - Correct" in the quad's UV (UV0 = x + ½, ½ − y)
    m = transform_of(all_info)
    got = m[:, :2] @ marker + m[:, 2]
    assert np.linalg.norm(got - tip) < 0.2, (got, tip)  # the marker sits just past the tip
    r = 0.3
    flipped = np.array([[math.cos(r), -math.sin(r)], [math.sin(r), math.cos(r)]]) * 1.5 @ marker + m[:, 2]
    assert np.linalg.norm(flipped - tip) > 0.5, "the other sense would also fit"
    sampler = g["samplers"][0]
    assert sampler["wrapS"] == sampler["wrapT"] == 33071  # CLAMP_TO_EDGE

    cam = Camera((0.0, -4.0, -0.05), 50, 320, 320)
    samples = {}
    for j in range(2, cam.h, 5):
        for i in range(2, cam.w, 5):
            x, y = i + 0.5, j + 0.5
            hs = [hits(tris, cam.eye, cam.ray(px, py)) for px, py in footprint(cam, x, y)]
            if any(not h for h in hs) or len({h[0][1] // 2 for h in hs}) != 1:
                continue  # off the quads, or on an edge between two
            name, mi, _, _ = tris[hs[0][0][1]]
            info = mats[mi]["pbrMetallicRoughness"]["baseColorTexture"]
            tex = g["textures"][info["index"]]
            img = images[tex["source"]]
            clamp = "sampler" in tex and g["samplers"][tex["sampler"]].get("wrapS") == 33071
            m = transform_of(info)
            uvs = np.array([m[:, :2] @ uv_at(tris, h[0]) + m[:, 2] for h in hs])
            px = texels(img, uvs, clamp, margin=2.0)
            if (px.max(0) - px.min(0)).max() > 2:
                continue  # the footprint sees more than one colour
            clamped = bool(((uvs < 0) | (uvs > 1)).any())  # reached through CLAMP_TO_EDGE
            samples.setdefault(name, []).append([i, j, srgb_to_linear(px[0][:3]).round(4).tolist(), clamped])
    return {"model": "TextureTransformTest/TextureTransformTest.gltf", "camera": cam.arg,
            "size": f"{cam.w}x{cam.h}", "samples": samples}


# --- AlphaBlendModeTest --------------------------------------------------------------------
def alpha_blend_mode_test(cam, step, decals_only=False):
    g, images, tris = load(KHR / "AlphaBlendModeTest/AlphaBlendModeTest.gltf")
    mats = g["materials"]
    samples = []
    for j in range(1, cam.h, step):
        for i in range(1, cam.w, step):
            x, y = i + 0.5, j + 0.5
            outcome = set()
            for px, py in footprint(cam, x, y):
                res, through = None, ""
                for h in hits(tris, cam.eye, cam.ray(px, py)):
                    name, mi, _, _ = tris[h[1]]
                    mat = mats[mi]
                    if name == "Bed":
                        res = ("bed", None, name, through)
                        break
                    info = mat["pbrMetallicRoughness"]["baseColorTexture"]
                    img = images[g["textures"][info["index"]]["source"]]
                    tx = texels(img, np.array([uv_at(tris, h)]), False, margin=2.5)
                    a = tx[:, 3] / 255.0
                    mode = mat.get("alphaMode", "OPAQUE")
                    if mode == "MASK":
                        cut = mat.get("alphaCutoff", 0.5)
                        if (a >= cut + 0.06).all():
                            keep = True
                        elif (a < cut - 0.06).all():
                            keep = False
                        else:
                            res = ("doubt",)
                            break
                    elif mode == "BLEND":
                        if (a >= 0.96).all():
                            keep = True
                        elif (a <= 0.04).all():
                            keep = False
                        else:
                            res = ("doubt",)
                            break
                    else:
                        keep = True
                    if keep:
                        rgb = tx[:, :3]
                        uniform = (rgb.max(0) - rgb.min(0)).max() <= 6
                        res = ("texel", tuple(int(c) for c in rgb[0]), name, through) if uniform else ("doubt",)
                        break
                    through = through or name
                outcome.add(res)
            if len(outcome) != 1 or None in outcome or ("doubt",) in outcome:
                continue  # an edge, doubt, or past the model
            (kind, rgb, on, through), = outcome
            if decals_only and not on.startswith("Decal"):
                continue
            if kind == "bed" and (through or (i + j) % 30 == 2):  # the bed behind a cut-out, and some plain bed
                samples.append([i, j, on, through, "bed"])
            elif kind == "texel" and max(rgb) - min(rgb) >= 100:  # saturated: stripes, ticks, crosses
                samples.append([i, j, on, through, list(rgb)])
    return {"model": "AlphaBlendModeTest/AlphaBlendModeTest.gltf", "camera": cam.arg,
            "size": f"{cam.w}x{cam.h}", "samples": samples}


# --- Duck ----------------------------------------------------------------------------------
def duck():
    sc = trimesh.load(str(KHR / "Duck.gltf"), force="scene", process=False)
    cam = Camera((0.13, -5.0, 0.87), 25, 256, 256)
    mask = Image.new("L", (cam.w, cam.h), 0)
    draw = ImageDraw.Draw(mask)
    for node in sc.graph.nodes_geometry:
        T, gname = sc.graph[node]
        m = sc.geometry[gname]
        q = cam.project(to_scene(trimesh.transform_points(m.vertices, T)))
        for f in m.faces:
            draw.polygon([tuple(q[k]) for k in f], fill=255)
    inside = np.array(mask.filter(ImageFilter.MinFilter(3))) > 0
    outside = np.array(mask.filter(ImageFilter.MaxFilter(3))) == 0

    def runs(b):
        """Per row, the [first, past-last) columns of each run of true."""
        out = []
        for r in b:
            e = np.flatnonzero(np.diff(np.concatenate([[0], r.astype(int), [0]])))
            out.append(e.reshape(-1, 2).tolist())
        return out
    return {"model": "Duck.gltf", "camera": cam.arg, "size": f"{cam.w}x{cam.h}",
            "inside_runs": runs(inside), "outside_runs": runs(outside),
            "silhouette_pixels": int((np.array(mask) > 0).sum())}


out = {"source": "tools/model-reference/khronos_render_reference.py", "TextureTransformTest": texture_transform_test(),
       "AlphaBlendModeTest": alpha_blend_mode_test(Camera((0.0, -9.0, 1.0), 56, 512, 256), 3),
       # The labels under OPAQUE and BLEND, head-on (their normal is (0, −0.555, 0.832): 56.3° down):
       # the ticks and crosses of AlphaBlendLabels.png the alpha modes show or hide.
       "AlphaBlendModeTestLabels": alpha_blend_mode_test(
           Camera((-1.85, -0.41 - 1.5 * 0.555, 1.5 * 0.832), 70, 384, 192, -56.3), 2, decals_only=True),
       "Duck": duck()}
OUT.write_text(json.dumps(out, separators=(",", ":")).replace("],[", "],\n[") + "\n")
t = out["TextureTransformTest"]["samples"]
print("TTT samples", {k: len(v) for k, v in t.items()})
a = out["AlphaBlendModeTest"]["samples"]
import collections
print("ABM samples", collections.Counter((s[2], s[3], s[4] == "bed") for s in a))
a = out["AlphaBlendModeTestLabels"]["samples"]
print("ABM label samples", collections.Counter((s[2], s[3], tuple(s[4])) for s in a))
print("Duck silhouette", out["Duck"]["silhouette_pixels"])
