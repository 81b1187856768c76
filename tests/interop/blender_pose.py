# Run by tests/interop/blender.test.mjs inside Blender (blender -b --python
# this -- JOBS.json OUT.json). Each job imports one glTF file with Blender's
# own glTF importer and reads its armature's bone heads: at rest, and posed
# by the file's animation at the given frames. Positions are written back
# in glTF's frame (the importer turns +Y up into Blender's +Z up), metres.
import json
import sys

import bpy
import numpy

# Debian 12's Blender 3.4 glTF add-on still says numpy.bool, an alias that
# Debian 12's numpy 1.24 removed; it meant the builtin.
if 'bool' not in vars(numpy):
    numpy.bool = bool

args = sys.argv[sys.argv.index('--') + 1:]
jobs = json.load(open(args[0]))
out = []
for job in jobs:
    bpy.ops.wm.read_factory_settings(use_empty=True)
    bpy.context.scene.render.fps = job.get('fps', 30)
    bpy.ops.import_scene.gltf(filepath=job['file'])
    arm = [o for o in bpy.data.objects if o.type == 'ARMATURE'][0]
    to_gltf = lambda v: [v[0], v[2], -v[1]]
    rest = {b.name: to_gltf(arm.matrix_world @ b.head_local) for b in arm.data.bones}
    frames = {}
    action = arm.animation_data.action if arm.animation_data else None
    for f in job.get('frames', []):
        bpy.context.scene.frame_set(f)
        bpy.context.view_layer.update()
        frames[str(f)] = {pb.name: to_gltf(arm.matrix_world @ pb.head) for pb in arm.pose.bones}
    out.append({'name': job['name'], 'bones': len(arm.data.bones), 'rest': rest, 'frames': frames,
                'action': action.name if action else None,
                'frame_range': list(action.frame_range) if action else None})
json.dump(out, open(args[1], 'w'))
