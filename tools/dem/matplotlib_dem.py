"""Writes the real DEM that matplotlib ships as a 16-bit PNG that `landform analyze --dem` reads.

    python matplotlib_dem.py OUT.png

The DEM is matplotlib's sample `jacksboro_fault_dem.npz` (3 arc-seconds, about 32 km x 32 km of
the folded Cumberland Mountains around the Jacksboro fault, Tennessee; elevations in whole
metres). Its cells are 3" of latitude (92.6 m) by 3" of longitude (74.4 m at 36.6° N): the rows
are resampled linearly to square cells of the longitude spacing, so that slopes and areas are
right. Prints the cell size and the command to analyse it. Needs matplotlib and Pillow.
"""

import math
import sys

import numpy as np
from matplotlib import cbook
from PIL import Image


def main():
    out = sys.argv[1]
    with cbook.get_sample_data("jacksboro_fault_dem.npz") as data:
        z = data["elevation"].astype(np.float64)
        dx, dy = float(data["dx"]), float(data["dy"])
        lat = (float(data["ymin"]) + float(data["ymax"])) / 2.0
    metres_per_degree = 111_320.0
    cell_x = dx * metres_per_degree * math.cos(math.radians(lat))
    cell_y = dy * metres_per_degree
    rows, cols = z.shape
    new_rows = int(round((rows - 1) * cell_y / cell_x)) + 1
    at = np.linspace(0.0, rows - 1.0, new_rows)
    square = np.empty((new_rows, cols))
    for c in range(cols):
        square[:, c] = np.interp(at, np.arange(rows), z[:, c])
    values = np.clip(np.round(square), 0, 65535).astype(np.uint16)
    Image.fromarray(values).save(out)
    print(f"wrote {out}: {cols}x{new_rows} samples of {cell_x:.1f} m, heights "
          f"{values.min()} to {values.max()} m")
    print(f"landform analyze --dem {out} --cell {cell_x:.1f}")


main()
