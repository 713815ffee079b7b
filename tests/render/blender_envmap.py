# Cycles side of blender_envmap.sh: the world is an equirectangular map (Environment Texture, default
# mapping), nothing else; a camera at the origin looks along each of four directions in turn and writes
# linear EXR to OUTDIR/cycles_VIEW.exr. Directions are given in keyray's axes (+Y up) and turned into
# Blender's (+Z up, keyray +Z = Blender -Y).
# Run: blender -b --factory-startup -noaudio --python blender_envmap.py -- OUTDIR MAP WIDTH HEIGHT FOV_DEGREES SPP
import bpy, sys, math, os
from mathutils import Vector
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from blender_common import cycles_scene
argv = sys.argv[sys.argv.index("--") + 1:]
out, map_file, width, height, fov, spp = argv[0], argv[1], int(argv[2]), int(argv[3]), float(argv[4]), int(argv[5])
sc = cycles_scene(width, height, spp)
sc.cycles.pixel_filter_type = 'BOX'
world = bpy.data.worlds.new("map")
world.use_nodes = True
nodes = world.node_tree.nodes
texture = nodes.new("ShaderNodeTexEnvironment")
texture.image = bpy.data.images.load(map_file)
texture.interpolation = 'Linear'
world.node_tree.links.new(texture.outputs["Color"], nodes["Background"].inputs["Color"])
sc.world = world

cam = bpy.data.cameras.new("cam")
cam.sensor_fit = 'VERTICAL'
cam.angle_y = math.radians(fov)                # keyray's fov is vertical
cam_obj = bpy.data.objects.new("cam", cam)
sc.collection.objects.link(cam_obj)
sc.camera = cam_obj
views = {"px": (1, 0, 0), "pz": (0, 0, 1), "nx": (-1, 0, 0), "nz": (0, 0, -1)}
for name, (x, y, z) in views.items():
    forward = Vector((x, -z, y))               # keyray (x, y, z) is Blender (x, -z, y)
    cam_obj.rotation_euler = forward.to_track_quat('-Z', 'Y').to_euler()
    sc.render.filepath = f"{out}/cycles_{name}.exr"
    bpy.ops.render.render(write_still=True)
