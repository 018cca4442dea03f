"""Hill-shades height fields side by side at one scale, for the guide's comparison of a world
with real land.

    python hillshade_compare.py OUT.png CELL_M PNG16:MIN:MAX[:LABEL] [PNG16:MIN:MAX ...]

Each input is a 16-bit greyscale PNG whose 0 and 65535 are MIN and MAX metres (a `landform
generate` heightmap with its world.json's height_range, or a DEM in whole metres: 0:65535).
All are lit from the north-west at 45°, with the same cell size, so slopes read alike; they
are placed left to right, 8 white pixels apart, cropped to the smallest's size. Needs numpy and
Pillow.
"""

import sys

import numpy as np
from PIL import Image


def shade(z, cell):
    gy, gx = np.gradient(z, cell)
    slope = np.arctan(np.hypot(gx, gy))
    aspect = np.arctan2(-gx, gy)
    az, alt = np.radians(315.0), np.radians(45.0)
    lit = np.sin(alt) * np.cos(slope) + np.cos(alt) * np.sin(slope) * np.cos(az - aspect)
    return np.clip(lit * 255.0, 0, 255).astype(np.uint8)


def main():
    out, cell = sys.argv[1], float(sys.argv[2])
    fields = []
    for spec in sys.argv[3:]:
        path, lo, hi = spec.split(":")[:3]
        raw = np.asarray(Image.open(path), dtype=np.float64)
        fields.append(float(lo) + raw / 65535.0 * (float(hi) - float(lo)))
    h = min(f.shape[0] for f in fields)
    w = min(f.shape[1] for f in fields)
    canvas = np.full((h, len(fields) * (w + 8) - 8), 255, np.uint8)
    for i, f in enumerate(fields):
        canvas[:, i * (w + 8) : i * (w + 8) + w] = shade(f[:h, :w], cell)
    Image.fromarray(canvas).save(out)
    print(f"wrote {out}")


main()
