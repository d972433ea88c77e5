#!/usr/bin/env python3
"""Small GeoTIFF elevation rasters and their expected heights for scenery3d's DEM reader tests.

Written with `tifffile` (an independent TIFF writer; the GeoTIFF tags are set by hand after
OGC 19-008r4), the geographic positions of the UTM pixels computed with pyproj (PROJ), not with
scenery3d's own UTM code. Outputs (checked in under crates/scene/tests/data/dem/):

  geo_f32_area.tif   EPSG:4326, 40 x 30 float32, PixelIsArea, strips, GDAL_NODATA -9999
  utm_i16_point.tif  EPSG:32632, 48 x 40 int16, PixelIsPoint, 16 x 16 tiles, deflate
  utm_f64_trafo.tif  EPSG:32733 (south), 20 x 20 float64, ModelTransformationTag, LZW-free
  geo_u16_point.tif  EPSG:4326, 12 x 10 uint16 (> 32767), PixelIsPoint, GDAL_NODATA 65535
  geo_i32_predictor.tif  EPSG:4326, 12 x 10 int32, PixelIsArea, deflate + horizontal predictor
  plain.tif          a TIFF with no GeoKeys (no georeference)
  swiss_lv95.tif     projected EPSG:2056 (unsupported projection)
  rgb_4326.tif       3 samples per pixel (not an elevation raster)
  expected.csv       file, lat_deg, lon_deg, height_m (blank = no data) at chosen points
  utm_reference.csv  zone, north, lat_deg, lon_deg, easting_m, northing_m from pyproj
  N00E010.hgt.zip    a 3" SRTM tile, deflated in a zip: all 7 m, row 600 col 600 = 1000 m,
                     row 0 col 0 void (-32768); written with Python's zipfile

Heights: h(col, row) = 100 + 10*col + 3*row (+ 0.25*col*row for the float rasters), which is
bilinear in the pixel coordinates, so bilinear interpolation reproduces it exactly between
pixel centres.

Run: /tmp/astrovenv/bin/python tools/terrain-reference/make_geotiffs.py crates/scene/tests/data/dem
"""
import csv
import os
import sys

import numpy as np
import pyproj
import tifffile

OUT = sys.argv[1] if len(sys.argv) > 1 else "."


def geokeys(model, raster, pairs):
    keys = [(1024, 0, 1, model), (1025, 0, 1, raster)] + list(pairs)
    d = [1, 1, 0, len(keys)]
    for k in sorted(keys):
        d += list(k)
    return d


def write(name, data, keys=None, scale=None, tie=None, trafo=None, nodata=None, **kw):
    extra = []
    if scale is not None:
        extra.append((33550, "d", 3, scale, False))
    if tie is not None:
        extra.append((33922, "d", 6, tie, False))
    if trafo is not None:
        extra.append((34264, "d", 16, trafo, False))
    if keys is not None:
        extra.append((34735, "H", len(keys), keys, False))
    if nodata is not None:
        extra.append((42113, "s", 0, nodata, False))
    tifffile.imwrite(os.path.join(OUT, name), data, extratags=extra, metadata=None, **kw)


def height(col, row, cross):
    return 100.0 + 10.0 * col + 3.0 * row + (0.25 * col * row if cross else 0.0)


rows = []

# 1. Geographic, PixelIsArea: tiepoint = the upper-left corner of pixel (0, 0).
w, h = 40, 30
lon0, lat0, step = 6.5, 46.5, 1.0 / 120.0  # 30" pixels
data = np.array([[height(c, r, True) for c in range(w)] for r in range(h)], dtype=np.float32)
data[10, 12] = -9999.0
write("geo_f32_area.tif", data, geokeys(2, 1, [(2048, 0, 1, 4326), (2054, 0, 1, 9102)]),
      scale=[step, step, 0.0], tie=[0, 0, 0, lon0, lat0, 0], nodata="-9999")


def geo_centre(c, r):
    return lat0 - (r + 0.5) * step, lon0 + (c + 0.5) * step


for c, r in [(0, 0), (39, 29), (5.5, 7.25), (20.1, 3.9), (38.5, 28.5)]:
    lat, lon = geo_centre(c, r)
    rows.append(("geo_f32_area.tif", lat, lon, height(c, r, True)))
# The void pixel: exactly at its centre the only corner with weight is void -> falls back to
# a neighbour only when on a cell edge; a centre hit has weight 1 on the void: no data.
lat, lon = geo_centre(12, 10)
rows.append(("geo_f32_area.tif", lat, lon, None))
# Outside the grid (north of the first centre row by a full pixel).
lat, lon = geo_centre(3, -1.5)
rows.append(("geo_f32_area.tif", lat, lon, None))

# 2. UTM 32N, PixelIsPoint: tiepoint = the centre of pixel (0, 0).
w, h = 48, 40
e0, n0, px = 350_000.0, 5_100_000.0, 30.0
data = np.array([[height(c, r, False) for c in range(w)] for r in range(h)], dtype=np.int16)
write("utm_i16_point.tif", data, geokeys(1, 2, [(3072, 0, 1, 32632), (3076, 0, 1, 9001)]),
      scale=[px, px, 0.0], tie=[0, 0, 0, e0, n0, 0], tile=(16, 16), compression="zlib")
to_geo = pyproj.Transformer.from_crs("EPSG:32632", "EPSG:4326", always_xy=True)
for c, r in [(0, 0), (47, 39), (10.5, 20.25), (33.3, 1.7)]:
    lon, lat = to_geo.transform(e0 + c * px, n0 - r * px)
    rows.append(("utm_i16_point.tif", lat, lon, height(c, r, False)))

# 3. UTM 33S by ModelTransformationTag (PixelIsArea): x = e0 + col*px, y = n0 - row*px at the
#    pixel's upper-left corner.
w, h = 20, 20
e0, n0, px = 600_000.0, 8_500_000.0, 90.0
data = np.array([[height(c, r, True) for c in range(w)] for r in range(h)], dtype=np.float64)
trafo = [px, 0, 0, e0, 0, -px, 0, n0, 0, 0, 0, 0, 0, 0, 0, 1]
write("utm_f64_trafo.tif", data, geokeys(1, 1, [(3072, 0, 1, 32733)]), trafo=trafo)
to_geo = pyproj.Transformer.from_crs("EPSG:32733", "EPSG:4326", always_xy=True)
for c, r in [(0, 0), (19, 19), (7.5, 11.2)]:
    lon, lat = to_geo.transform(e0 + (c + 0.5) * px, n0 - (r + 0.5) * px)
    rows.append(("utm_f64_trafo.tif", lat, lon, height(c, r, True)))

# 3b. u16 with nodata 65535 (values above 32767, so kept as floats), PixelIsPoint, and i32
#     deflated with the horizontal predictor, both geographic.
w, h = 12, 10
lon0, lat0, step = -70.0, -33.0, 1.0 / 1200.0
data = np.array([[40000 + 10 * c + 3 * r for c in range(w)] for r in range(h)], dtype=np.uint16)
data[9, 11] = 65535
write("geo_u16_point.tif", data, geokeys(2, 2, [(2048, 0, 1, 4326)]),
      scale=[step, step, 0.0], tie=[0, 0, 0, lon0, lat0, 0], nodata="65535")
rows.append(("geo_u16_point.tif", lat0 - 4.5 * step, lon0 + 2.5 * step, 40000 + 25 + 13.5))
rows.append(("geo_u16_point.tif", lat0 - 9 * step, lon0 + 11 * step, None))
data = np.array([[-500 + 10 * c + 3 * r for c in range(w)] for r in range(h)], dtype=np.int32)
write("geo_i32_predictor.tif", data, geokeys(2, 1, [(2048, 0, 1, 4326)]),
      scale=[step, step, 0.0], tie=[0, 0, 0, lon0, lat0, 0], compression="zlib", predictor=True)
rows.append(("geo_i32_predictor.tif", lat0 - 5.0 * step, lon0 + 3.0 * step, -500 + 25 + 13.5))

# 4. Bad inputs.
tifffile.imwrite(os.path.join(OUT, "plain.tif"), np.zeros((8, 8), dtype=np.int16), metadata=None)
write("swiss_lv95.tif", np.zeros((8, 8), dtype=np.float32), geokeys(1, 1, [(3072, 0, 1, 2056)]),
      scale=[2.0, 2.0, 0.0], tie=[0, 0, 0, 2600000.0, 1200000.0, 0])
write("rgb_4326.tif", np.zeros((8, 8, 3), dtype=np.uint8), geokeys(2, 1, [(2048, 0, 1, 4326)]),
      scale=[0.01, 0.01, 0.0], tie=[0, 0, 0, 7.0, 46.0, 0], photometric="rgb")

with open(os.path.join(OUT, "expected.csv"), "w", newline="") as f:
    wr = csv.writer(f)
    wr.writerow(["file", "lat_deg", "lon_deg", "height_m"])
    for name, lat, lon, hh in rows:
        wr.writerow([name, f"{lat:.12f}", f"{lon:.12f}", "" if hh is None else f"{hh:.6f}"])

# UTM forward reference points (pyproj / PROJ's own Poder/Engsager extended TM).
with open(os.path.join(OUT, "utm_reference.csv"), "w", newline="") as f:
    wr = csv.writer(f)
    wr.writerow(["zone", "north", "lat_deg", "lon_deg", "easting_m", "northing_m"])
    pts = [(32, True, 46.5, 7.25), (32, True, 0.0, 9.0), (32, True, 71.0, 5.9), (32, True, 60.0, 12.0),
           (1, True, 10.0, -179.9), (60, True, 45.0, 179.0), (33, False, -23.5, 14.2), (33, False, -0.001, 15.0),
           (19, False, -54.8, -68.3), (31, True, 84.0, 3.0), (18, False, -79.9, -72.0), (32, True, 46.0, 3.5)]
    for zone, north, lat, lon in pts:
        tr = pyproj.Transformer.from_crs("EPSG:4326", f"EPSG:{(32600 if north else 32700) + zone}", always_xy=True)
        e, n = tr.transform(lon, lat)
        wr.writerow([zone, int(north), lat, lon, f"{e:.4f}", f"{n:.4f}"])
import zipfile  # noqa: E402

tile = np.full((1201, 1201), 7, dtype=">i2")
tile[600, 600] = 1000
tile[0, 0] = -32768
with zipfile.ZipFile(os.path.join(OUT, "N00E010.hgt.zip"), "w", compression=zipfile.ZIP_DEFLATED) as z:
    info = zipfile.ZipInfo("N00E010.hgt", date_time=(2020, 1, 1, 0, 0, 0))  # reproducible
    info.compress_type = zipfile.ZIP_DEFLATED
    z.writestr(info, tile.tobytes())
print("wrote", OUT)
