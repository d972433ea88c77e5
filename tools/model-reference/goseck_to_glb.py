#!/usr/bin/env python3
"""The built-in Goseck scene converted to GLB by an independent writer (trimesh), for comparing
the glTF path with the OBJ path (load, walk, render). Not part of the build; the output is not
checked in (about 2 MB).

    /tmp/astrovenv/bin/python tools/model-reference/goseck_to_glb.py OUT_DIR

Writes OUT_DIR/goseck.glb, OUT_DIR/goseck_ground.glb and OUT_DIR/scenery3d.ini (the scene's
ini with the two model names changed). The OBJ is z-up (obj_order XYZ); glTF is y-up, so the
geometry is turned as Blender's exporter turns it, (x, y, z) -> (x, z, -y), which scenery3d's
loader undoes ((x, y, z)_glTF -> (x, -z, y)).
"""
import shutil
import sys
from pathlib import Path

import numpy as np
import pygltflib
import trimesh

ROOT = Path(__file__).resolve().parents[2] / "scenes/goseck"
out = Path(sys.argv[1] if len(sys.argv) > 1 else "/tmp/goseck_glb")
out.mkdir(parents=True, exist_ok=True)
Z_UP_TO_Y_UP = np.array([[1, 0, 0, 0], [0, 0, 1, 0], [0, -1, 0, 0], [0, 0, 0, 1]], dtype=float)
for name in ("goseck", "goseck_ground"):
    # (maintain_order=True would drop the texture coordinates.)
    scene = trimesh.load(ROOT / f"{name}.obj", force="scene", process=False)
    scene.apply_transform(Z_UP_TO_Y_UP)
    (out / f"{name}.glb").write_bytes(scene.export(file_type="glb", include_normals=True))
    # trimesh writes metallicFactor 1 (glTF's default); the MTL describes no metal: 0, as
    # Blender's exporter writes for a Principled BSDF with metallic 0.
    doc = pygltflib.GLTF2().load(str(out / f"{name}.glb"))
    for m in doc.materials:
        m.pbrMetallicRoughness.metallicFactor = 0.0
    doc.save_binary(str(out / f"{name}.glb"))
    tris = sum(len(g.faces) for g in scene.geometry.values())
    print(name, tris, "triangles", (out / f"{name}.glb").stat().st_size, "bytes")
ini = (ROOT / "scenery3d.ini").read_text()
ini = ini.replace("scenery=goseck.obj", "scenery=goseck.glb").replace("ground=goseck_ground.obj", "ground=goseck_ground.glb")
(out / "scenery3d.ini").write_text(ini)
shutil.copy(ROOT / "viewpoints.ini", out / "viewpoints.ini")
