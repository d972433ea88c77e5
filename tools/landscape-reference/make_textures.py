#!/usr/bin/env python3
"""Synthetic textures for scenery3d's landscape tests (crates/scene/tests/data/landscapes/).

Written with PIL, independently of the Rust code under test. Each texture has a layout whose
placement on the sky the tests work out by hand from Stellarium's formulas
(Landscape.cpp getOpacity / draw; see crates/scene/src/landscape/panorama.rs):

- synth_spherical/pano.png (360 x 180): four quarters of the width, left to right red, green,
  blue, white; opaque below a skyline whose altitude is 10, 20, 5, 0 degrees in the four
  quarters (the image spans 90..-90 degrees, 1 degree a row), transparent above.
- synth_fisheye/fish.png (200 x 200, texturefov 180): the quarter toward the right edge red,
  toward the top green, toward the left blue, toward the bottom white (by the angle of the
  pixel centre from the image centre); transparent within radius 0.8 (altitude > 18 degrees
  for a 180-degree fisheye: r = (90 - h) / 90), opaque outside.
- synth_old_style/side{0..3}.png (64 x 32): solid red, green, blue, white; the top 16 rows
  transparent, the bottom 16 opaque. ground.png (32 x 32): left half black, right half grey
  128, opaque.
- stellarium stand-ins: the texture files that Stellarium's own moon, trees and guereins
  landscapes name, as small flat-colour images (the originals are large photos not kept
  here): opaque below the image's middle row, transparent above.
"""
import math
import os
import sys

from PIL import Image

root = sys.argv[1] if len(sys.argv) > 1 else os.path.join(os.path.dirname(__file__), "../../crates/scene/tests/data/landscapes")

COLOURS = [(255, 0, 0), (0, 255, 0), (0, 0, 255), (255, 255, 255)]


def spherical(path):
    im = Image.new("RGBA", (360, 180), (0, 0, 0, 0))
    tops = [10, 20, 5, 0]
    for x in range(360):
        q = x // 90
        for y in range(180):
            alt = 90 - (y + 0.5)  # row centre altitude
            if alt < tops[q]:
                im.putpixel((x, y), COLOURS[q] + (255,))
    im.save(path)


def fisheye(path):
    n = 200
    im = Image.new("RGBA", (n, n), (0, 0, 0, 0))
    for y in range(n):
        for x in range(n):
            dx = (x + 0.5) / (n / 2) - 1.0
            dy = (y + 0.5) / (n / 2) - 1.0  # down positive
            r = math.hypot(dx, dy)
            if r < 0.8:
                continue
            ang = math.degrees(math.atan2(dx, -dy)) % 360  # 0 toward the top, 90 toward the right
            q = {0: 1, 1: 0, 2: 3, 3: 2}[int(((ang + 45) % 360) // 90)]  # top green, right red, bottom white, left blue
            im.putpixel((x, y), COLOURS[q] + (255,))
    im.save(path)


def side(path, colour):
    im = Image.new("RGBA", (64, 32), (0, 0, 0, 0))
    for y in range(16, 32):
        for x in range(64):
            im.putpixel((x, y), colour + (255,))
    im.save(path)


def ground(path):
    im = Image.new("RGBA", (32, 32), (0, 0, 0, 255))
    for y in range(32):
        for x in range(16, 32):
            im.putpixel((x, y), (128, 128, 128, 255))
    im.save(path)


def standin(path, size, colour):
    w, h = size
    im = Image.new("RGBA", (w, h), (0, 0, 0, 0))
    for y in range(h // 2, h):
        for x in range(w):
            im.putpixel((x, y), colour + (255,))
    im.save(path)


def main():
    j = lambda *p: os.path.join(root, *p)
    spherical(j("synth_spherical", "pano.png"))
    fisheye(j("synth_fisheye", "fish.png"))
    for i, c in enumerate(COLOURS):
        side(j("synth_old_style", f"side{i}.png"), c)
    ground(j("synth_old_style", "ground.png"))
    standin(j("moon", "apollo17.png"), (64, 32), (120, 110, 100))
    for name in ["trees_512.png", "trees_illum_512.png", "trees_fog_512.png"]:
        standin(j("trees", name), (32, 32), (40, 80, 40))
    for i in range(1, 9):
        standin(j("guereins", f"guereins{i}.png"), (32, 32), (60 + 10 * i, 90, 60))
    ground(j("guereins", "guereinsb.png"))


if __name__ == "__main__":
    main()
