"""Lays a `generate --erosion` folder's water.png over its relief.png, for the guide's picture
of the lakes and rivers.

    python water_overlay.py DIR OUT.png

Water is drawn blue over the relief, more opaque with depth (fully at 3 m). Needs numpy and
Pillow.
"""

import sys
from pathlib import Path

import numpy as np
from PIL import Image


def main():
    folder, out = Path(sys.argv[1]), sys.argv[2]
    relief = np.asarray(Image.open(folder / "relief.png").convert("RGB")).astype(np.float64)
    depth = np.asarray(Image.open(folder / "water.png")).astype(np.float64) / 1000.0
    wet = depth > 0
    t = np.clip(depth / 3.0, 0.35, 1.0)[..., None]
    blue = np.array([40.0, 90.0, 200.0])
    relief[wet] = (relief * (1.0 - t) + blue * t)[wet]
    Image.fromarray(relief.astype(np.uint8)).save(out)
    print(f"wrote {out}: {wet.mean() * 100:.1f} % of cells under water")


main()
