# Opens csmfrac GLB frames in Blender (run by scripts/open-glb-in-tools.sh):
#   blender -b --factory-startup --python scripts/tools/blender_glb_check.py -- [--render PNG] FILE.glb...
# Prints one line "RESULT {json}" with, per file, what Blender's own glTF
# importer made of it: the objects, their polygons, UV layers (and a sample
# of the UVs), materials and the piece_id custom property. With --render, the last file is drawn with
# Cycles on the CPU, a checker texture on its UVs, to PNG.
import json
import sys

import numpy

# Debian's Blender 3.4 importer still uses numpy.bool, gone from numpy 1.24,
# which Debian ships beside it; it was an alias of the built-in bool.
if not hasattr(numpy, "bool"):
    numpy.bool = bool

import bpy  # noqa: E402
from mathutils import Vector  # noqa: E402

args = sys.argv[sys.argv.index("--") + 1:]
render = None
if args[:1] == ["--render"]:
    render, args = args[1], args[2:]

result = {}
for path in args:
    bpy.ops.wm.read_factory_settings(use_empty=True)
    status = bpy.ops.import_scene.gltf(filepath=path)
    objects = []
    for o in bpy.data.objects:
        if o.type != "MESH":
            continue
        m = o.data
        # Blender's own UVs (v up, as OBJ has them), the first 400 corners.
        uvs = [list(d.uv) for d in m.uv_layers.active.data[:400]] if m.uv_layers else []
        objects.append({"name": o.name, "polygons": len(m.polygons), "uv_layers": [layer.name for layer in m.uv_layers],
                        "materials": [s.material.name for s in o.material_slots if s.material],
                        "piece_id": o.get("piece_id"), "uv_sample": uvs})
    result[path] = {"status": sorted(status), "objects": objects}

if render:
    scene = bpy.context.scene
    meshes = [o for o in bpy.data.objects if o.type == "MESH"]
    for mat in bpy.data.materials:
        if not mat.use_nodes:
            continue
        nodes, links = mat.node_tree.nodes, mat.node_tree.links
        bsdf = next(n for n in nodes if n.type == "BSDF_PRINCIPLED")
        checker = nodes.new("ShaderNodeTexChecker")
        checker.inputs["Scale"].default_value = 24.0
        checker.inputs["Color1"].default_value = (0.9, 0.9, 0.9, 1) if mat.name == "surface" else (0.95, 0.55, 0.3, 1)
        checker.inputs["Color2"].default_value = (0.15, 0.2, 0.45, 1) if mat.name == "surface" else (0.35, 0.1, 0.05, 1)
        coords = nodes.new("ShaderNodeTexCoord")
        links.new(coords.outputs["UV"], checker.inputs["Vector"])
        links.new(checker.outputs["Color"], bsdf.inputs["Base Color"])
    lo = Vector((min(v[i] for o in meshes for v in o.bound_box) for i in range(3)))
    hi = Vector((max(v[i] for o in meshes for v in o.bound_box) for i in range(3)))
    center, size = (lo + hi) / 2, max(hi - lo)
    bpy.ops.object.camera_add(location=center + Vector((1.2, -2.2, 1.5)) * size)
    camera = bpy.context.object
    camera.rotation_euler = (center - camera.location).to_track_quat("-Z", "Y").to_euler()
    scene.camera = camera
    bpy.ops.object.light_add(type="SUN", location=center + Vector((1, -1, 2)) * size)
    bpy.context.object.data.energy = 4.0
    world = bpy.data.worlds.new("sky")
    world.color = (0.6, 0.62, 0.66)
    scene.world = world
    scene.render.engine = "CYCLES"
    scene.cycles.device = "CPU"
    scene.cycles.samples = 16
    scene.cycles.use_denoising = False  # Debian builds Cycles without OpenImageDenoise
    scene.render.resolution_x, scene.render.resolution_y = 800, 450
    scene.render.filepath = render
    bpy.ops.render.render(write_still=True)
    result["render"] = render

print("RESULT " + json.dumps(result))
