"""Hill-shades folders of `landform tiles` output side by side, for README pictures.

    python hillshade_tiles.py OUT.png Z0 X0 ROWS COLS DIR [DIR ...]

Each DIR is a folder `landform tiles` wrote (its `manifest.json` and `tile_{x}_{z}/heightmap.r16`);
its tiles are laid back into one height field (neighbours share their edge samples), lit from
the north-west, and rows Z0..Z0+ROWS, columns X0..X0+COLS of each are placed left to right,
8 white pixels apart. Needs numpy; writes the PNG itself.
"""

import json
import struct
import sys
import zlib
from pathlib import Path

import numpy as np


def heights(folder: Path) -> tuple[np.ndarray, float]:
    m = json.loads((folder / "manifest.json").read_text())
    lo, hi = m["height_range"]["min"], m["height_range"]["max"]
    tiles = sorted(folder.glob("tile_*_*"))
    coords = [tuple(int(v) for v in t.name.split("_")[1:]) for t in tiles]
    first = tiles[0] / "heightmap.r16"
    side = int(round((first.stat().st_size // 2) ** 0.5))
    cells = side - 1
    xs = [c[0] for c in coords]
    zs = [c[1] for c in coords]
    field = np.zeros(((max(zs) - min(zs) + 1) * cells + 1, (max(xs) - min(xs) + 1) * cells + 1), np.float32)
    for t, (x, z) in zip(tiles, coords):
        a = np.fromfile(t / "heightmap.r16", "<u2").reshape(side, side).astype(np.float32)
        r, c = (z - min(zs)) * cells, (x - min(xs)) * cells
        field[r : r + side, c : c + side] = lo + a / 65535.0 * (hi - lo)
    return field, float(m["metres_per_pixel"])


def shade(field: np.ndarray, cell: float) -> np.ndarray:
    gz, gx = np.gradient(field, cell)
    n = np.stack([-gx, np.ones_like(field), -gz], -1)
    n /= np.linalg.norm(n, axis=-1, keepdims=True)
    light = np.array([-1.0, 1.2, -1.0])
    light /= np.linalg.norm(light)
    lit = np.clip(n @ light, 0.0, 1.0)
    tint = np.array([236, 214, 196], np.float32)
    return (tint * (0.25 + 0.75 * lit[..., None])).clip(0, 255).astype(np.uint8)


def write_png(path: str, rgb: np.ndarray) -> None:
    h, w, _ = rgb.shape
    raw = b"".join(b"\x00" + rgb[r].tobytes() for r in range(h))

    def chunk(kind: bytes, data: bytes) -> bytes:
        crc = zlib.crc32(kind + data) & 0xFFFFFFFF
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", crc)

    header = struct.pack(">IIBBBBB", w, h, 8, 2, 0, 0, 0)
    Path(path).write_bytes(
        b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", header) + chunk(b"IDAT", zlib.compress(raw, 9)) + chunk(b"IEND", b"")
    )


def main() -> None:
    out, z0, x0, rows, cols, *folders = sys.argv[1:]
    z0, x0, rows, cols = int(z0), int(x0), int(rows), int(cols)
    panels = []
    for f in folders:
        field, cell = heights(Path(f))
        panels.append(shade(field, cell)[z0 : z0 + rows, x0 : x0 + cols])
        panels.append(np.full((rows, 8, 3), 255, np.uint8))
    write_png(out, np.concatenate(panels[:-1], 1))


if __name__ == "__main__":
    main()
