#!/bin/sh
# Writes the seed corpora fuzz/corpus/<target>/seed-* from the bad-input corpus and small real
# files of the repository (run from anywhere; files are overwritten, libFuzzer's own findings
# are left alone). The obj target reads its first byte as the chunk size: each seed gets two
# prefixes, 0x00 (one line per chunk, the split and merge at every line) and 0xff (one chunk).
set -eu
cd "$(dirname "$0")/.."
bad=crates/scene/tests/data/bad
mini=crates/scene/tests/data/scenes/mini
goseck=scenes/goseck
out=fuzz/corpus
mkdir -p "$out/obj" "$out/mtl" "$out/ini" "$out/ground"

# OBJ seeds: every bad-input OBJ under 16 KiB, the mini scene's ground, the head of the
# built-in scene's model and ground, and a few shapes the loader treats specially.
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
for f in "$bad"/*.obj; do
    [ "$(wc -c < "$f")" -le 16384 ] && cp "$f" "$tmp/$(basename "$f")"
done
cp "$bad"/escape_scene/model.obj "$tmp/escape_model.obj"
cp "$mini"/ground.obj "$tmp/mini_ground.obj"
head -n 400 "$goseck"/goseck.obj > "$tmp/goseck_head.obj"
head -n 400 "$goseck"/goseck_ground.obj > "$tmp/goseck_ground_head.obj"
printf 'v 0 0 0\nv 4 0 0\nv 2 1 0\nv 4 4 0\nv 0 4 0\nf 1 2 3 4 5\nf -5 -4 -3 -2 -1\n' > "$tmp/concave_pentagon.obj"
printf 'v 0 0 0\nv 1000 0 0\nv 0 1000 5\n' > "$tmp/stacked_triangles.obj"
i=0; while [ $i -lt 64 ]; do echo 'f 1 2 3' >> "$tmp/stacked_triangles.obj"; i=$((i + 1)); done
printf 'o a\r\nv 0 0 0\r\nv 1 0 0\r\nv 1 1 0 \\\r\n\r\nvt 0 0\r\nvn 0 0 1\r\ng x y\r\nusemtl m\r\ns 1\r\nf 1/1/1 2/1/1 \\\r\n 3/1/1\r\nl 1 2\r\n' > "$tmp/continuation_crlf.obj"
for f in "$tmp"/*.obj; do
    n=$(basename "$f" .obj)
    { printf '\000'; cat "$f"; } > "$out/obj/seed-$n-lines.bin"
    { printf '\377'; cat "$f"; } > "$out/obj/seed-$n-whole.bin"
    cp "$f" "$out/ground/seed-$n.obj"
done

# MTL seeds.
cp "$bad"/properties_before_newmtl.mtl "$out/mtl/seed-properties_before_newmtl.mtl"
cp "$bad"/missing_texture.mtl "$out/mtl/seed-missing_texture.mtl"
cp "$bad"/escape_scene/sub/inner.mtl "$out/mtl/seed-escape_inner.mtl"
cp "$mini/models/my materials.mtl" "$out/mtl/seed-mini.mtl"
cp "$goseck"/goseck.mtl "$out/mtl/seed-goseck.mtl"
printf 'newmtl opts\nKd 1 0.5 0\nd -halo 0.5\nmap_Kd -clamp on -o 0.5 0.5 -s 2 2 1 -bm 0.3 tex\\\\a b.png\nbump -imfchan l bump.tga\nbAlphatest 1\nfAlphaThreshold 0.4\nvis_fadeIn 2451545.0 2451546.0\nvis_fadeOut 2451547.0 2451548.0\nKe spectral x.rfl\nillum 42\n' > "$out/mtl/seed-options.mtl"

# INI seeds.
cp "$bad"/broken.ini "$out/ini/seed-broken.ini"
cp "$bad"/escape_scene/scenery3d.ini "$out/ini/seed-escape.ini"
cp "$mini"/scenery3d.ini "$out/ini/seed-mini.ini"
cp "$mini"/viewpoints.ini "$out/ini/seed-mini-viewpoints.ini"
cp "$goseck"/scenery3d.ini "$out/ini/seed-goseck.ini"
cp "$goseck"/viewpoints.ini "$out/ini/seed-goseck-viewpoints.ini"

# glTF and PLY seeds: the model-format test files (tools/model-reference/make_models.py and the
# Khronos samples), hostile ones included.
models=crates/scene/tests/data/models
mkdir -p "$out/gltf" "$out/ply"
for f in "$models"/*.gltf "$models"/*.glb "$models"/hostile/*.gltf "$models"/hostile/*.glb "$models"/khronos/*.gltf "$models"/khronos/*.glb; do
    cp "$f" "$out/gltf/seed-$(basename "$f")"
done
for f in "$models"/*.ply "$models"/hostile/*.ply; do
    cp "$f" "$out/ply/seed-$(basename "$f")"
done
