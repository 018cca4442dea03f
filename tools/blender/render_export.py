"""Renders a `landform export` folder's terrain.glb with Blender's Cycles, as a user would see it
after File > Import > glTF 2.0: the guide's and the README's picture of an export in Blender.

Usage: python render_export.py DIR OUT.png [WIDTH HEIGHT SAMPLES]

The mesh is imported as it is; its vertex colours (the Color attribute) feed a matte material's
base colour; a sun low in the south-west and a sky light it; the camera looks down across the
terrain from its south-east corner. Needs bpy (`pip install bpy`), renders on the CPU.
"""

import math
import sys
from pathlib import Path

import bpy
from mathutils import Vector


def main():
    args = sys.argv[sys.argv.index("--") + 1 :] if "--" in sys.argv else sys.argv[1:]
    folder, out = Path(args[0]), Path(args[1])
    width, height, samples = (int(a) for a in (args[2:5] if len(args) >= 5 else (960, 540, 48)))

    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.ops.import_scene.gltf(filepath=str(folder / "terrain.glb"))
    terrain = next(o for o in bpy.context.scene.objects if o.type == "MESH")

    material = bpy.data.materials.new("landform")
    material.use_nodes = True
    nodes = material.node_tree.nodes
    shader = nodes["Principled BSDF"]
    shader.inputs["Roughness"].default_value = 0.9
    colour = nodes.new("ShaderNodeVertexColor")
    colour.layer_name = terrain.data.color_attributes[0].name
    material.node_tree.links.new(colour.outputs["Color"], shader.inputs["Base Color"])
    terrain.data.materials.clear()
    terrain.data.materials.append(material)

    corners = [terrain.matrix_world @ Vector(c) for c in terrain.bound_box]
    lo = Vector([min(c[i] for c in corners) for i in range(3)])
    hi = Vector([max(c[i] for c in corners) for i in range(3)])
    centre, span = (lo + hi) / 2, hi - lo

    scene = bpy.context.scene
    scene.render.engine = "CYCLES"
    scene.cycles.device = "CPU"
    scene.cycles.samples = samples
    scene.render.resolution_x, scene.render.resolution_y = width, height
    scene.view_settings.view_transform = "Standard"

    world = bpy.data.worlds.new("sky")
    world.use_nodes = True
    world.node_tree.nodes["Background"].inputs["Color"].default_value = (0.55, 0.7, 0.95, 1.0)
    world.node_tree.nodes["Background"].inputs["Strength"].default_value = 0.6
    scene.world = world

    sun = bpy.data.objects.new("sun", bpy.data.lights.new("sun", type="SUN"))
    sun.data.energy = 3.5
    sun.data.angle = math.radians(2.0)
    sun.rotation_euler = (math.radians(55.0), 0.0, math.radians(-135.0))
    scene.collection.objects.link(sun)

    camera = bpy.data.objects.new("camera", bpy.data.cameras.new("camera"))
    camera.data.lens = 35.0
    camera.data.clip_end = 100000.0
    reach = max(span.x, span.y)
    camera.location = centre + Vector((0.62 * reach, -0.95 * reach, 0.62 * reach + span.z))
    direction = centre - camera.location
    camera.rotation_euler = direction.to_track_quat("-Z", "Y").to_euler()
    scene.collection.objects.link(camera)
    scene.camera = camera

    scene.render.filepath = str(out.resolve())
    bpy.ops.render.render(write_still=True)
    print(f"wrote {out}")


main()
