"""Makes the user guide's pictures of the pipeline's stages from `landform generate` output.

    python guide_pictures.py LANDFORM OUT_DIR

LANDFORM is the `landform` binary. Writes into OUT_DIR (the guide's images folder):
- layout_maps.png: the default world's elevation, temperature, humidity and erosion maps;
- weights.png: its four biomes' weights;
- shapes.png: each biome's shape alone (a config of that biome only, without rules, so it
  covers the world), hill-shaded by `generate`'s relief.png.
Each strip is four 4 km squares (512 samples at 8 m) scaled to 320 pixels, 8 white pixels apart.
Needs Pillow.
"""

import re
import subprocess
import sys
import tempfile
from pathlib import Path

from PIL import Image

SIDE = 320
GAP = 8


def strip(paths, out):
    images = [Image.open(p).convert("RGB").resize((SIDE, SIDE), Image.LANCZOS) for p in paths]
    canvas = Image.new("RGB", (len(images) * SIDE + (len(images) - 1) * GAP, SIDE), "white")
    for i, image in enumerate(images):
        canvas.paste(image, (i * (SIDE + GAP), 0))
    canvas.save(out)
    print(f"wrote {out}")


def generate(landform, args, out):
    subprocess.run([landform, "generate", "--size", "512", "--cell", "8", *args, "--out", str(out)],
                   check=True, stdout=subprocess.DEVNULL)


def main():
    landform, images = sys.argv[1], Path(sys.argv[2])
    work = Path(tempfile.mkdtemp())
    generate(landform, [], work / "default")
    maps = ["elevation", "temperature", "humidity", "erosion"]
    strip([work / "default" / f"{m}.png" for m in maps], images / "layout_maps.png")
    biomes = ["mountains", "desert", "volcanic", "plains"]
    strip([work / "default" / f"weight_{b}.png" for b in biomes], images / "weights.png")

    preset = subprocess.run([landform, "preset", "show", "default"], check=True,
                            capture_output=True, text=True).stdout
    head, *tables = preset.split("[[biome]]")
    reliefs = []
    for biome in biomes:
        table = next(t for t in tables if re.search(rf'^name = "{biome}"', t, re.M))
        # Without its rules a biome is everywhere, with weight 1.
        table = re.sub(r"^rule = \[.*?^\]\n", "", table, flags=re.M | re.S)
        config = work / f"{biome}.toml"
        config.write_text(head + "[[biome]]" + table)
        generate(landform, ["--config", str(config)], work / biome)
        reliefs.append(work / biome / "relief.png")
    strip(reliefs, images / "shapes.png")


main()
