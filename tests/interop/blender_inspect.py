# Runs inside Blender (blender -b --python tests/interop/blender_inspect.py -- BODY.glb):
# imports a .glb bodyspace wrote, as a user would, and prints what Blender made of it as one
# JSON line (BODYSPACE_REPORT {...}): the mesh, its UV layer, vertex groups and weights, the
# armature's bones and hierarchy, the texture; then turns one bone and reports which vertices
# the skinned mesh moved. blender_test.sh checks the report.
#
# Debian 12's Blender 3.4 glTF importer fails in its default shading mode on a mesh with
# normals (it calls np.bool, which numpy 1.24 removed); SMOOTH shading avoids that code.
import json
import math
import sys

import bpy

glb, bone_name = sys.argv[sys.argv.index("--") + 1:]
bpy.ops.wm.read_factory_settings(use_empty=True)
bpy.ops.import_scene.gltf(filepath=glb, import_shading="SMOOTH")

meshes = [o for o in bpy.context.scene.objects if o.type == "MESH"]
armatures = [o for o in bpy.context.scene.objects if o.type == "ARMATURE"]
mesh, armature = meshes[0], armatures[0]
data = mesh.data
group_names = {g.index: g.name for g in mesh.vertex_groups}

# Weights: each vertex's groups and their sum.
sums = [sum(g.weight for g in v.groups) for v in data.vertices]
bones = armature.data.bones

# The bone and everything below it: the vertices they weigh move when it turns.
below = {bone_name}
for b in bones:
    p = b.parent
    while p is not None:
        if p.name == bone_name:
            below.add(b.name)
            break
        p = p.parent
weighted = {v.index for v in data.vertices if any(group_names[g.group] in below and g.weight > 1e-4 for g in v.groups)}

rest = [mesh.matrix_world @ v.co for v in data.vertices]
pose_bone = armature.pose.bones[bone_name]
pose_bone.rotation_mode = "XYZ"
pose_bone.rotation_euler = (0.0, 0.0, math.radians(40))
bpy.context.view_layer.update()
evaluated = mesh.evaluated_get(bpy.context.evaluated_depsgraph_get())
posed_mesh = evaluated.to_mesh()
posed = [mesh.matrix_world @ v.co for v in posed_mesh.vertices]
moved = {i for i, (a, b) in enumerate(zip(rest, posed)) if (a - b).length > 1e-4}
bone_head = armature.matrix_world @ bones[bone_name].head_local

report = {
    "vertices": len(data.vertices),
    "faces": len(data.polygons),
    "triangles": sum(len(p.vertices) == 3 for p in data.polygons),
    "uv_layers": [uv.name for uv in data.uv_layers],
    "vertex_groups": len(mesh.vertex_groups),
    "weights_sum_min": min(sums),
    "weights_sum_max": max(sums),
    "unweighted": sum(1 for s in sums if s <= 0),
    "bones": len(bones),
    "parents": {b.name: (b.parent.name if b.parent else None) for b in bones},
    "images": [[im.name, im.size[0], im.size[1]] for im in bpy.data.images if im.size[0] > 0],
    "material_textures": sorted({n.image.name for m in data.materials if m and m.use_nodes
                                 for n in m.node_tree.nodes if n.type == "TEX_IMAGE" and n.image}),
    "turned": bone_name,
    "weighted_below": len(weighted),
    "moved": len(moved),
    "moved_not_weighted": len(moved - weighted),
    "moved_on_the_bone_side": sum(1 for i in moved if (rest[i].x - 0.0) * bone_head.x > 0),
    "largest_move_m": max(((a - b).length for a, b in zip(rest, posed)), default=0.0),
}
print("BODYSPACE_REPORT " + json.dumps(report))
