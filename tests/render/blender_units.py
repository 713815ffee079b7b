# Cycles side of blender_units.sh: a white diffuse plane (albedo 0.8) at z = 0, seen straight down by a
# camera 1 m above it, lit by one light 2 m above its centre pointing down: point, spot, sun and area in
# turn, each written as linear EXR to OUTDIR/cycles_KIND.exr.
# Run: blender -b --factory-startup -noaudio --python blender_units.py -- OUTDIR SIZE SPP POWER SUN_STRENGTH AREA_SIZE
import bpy, sys, math, os
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from blender_common import cycles_scene, diffuse_plane
argv = sys.argv[sys.argv.index("--") + 1:]
out, size, spp = argv[0], int(argv[1]), int(argv[2])
power, sun_strength, area_size = float(argv[3]), float(argv[4]), float(argv[5])
sc = cycles_scene(size, size, spp)
sc.cycles.max_bounces = 1
sc.render.threads_mode = 'FIXED'
sc.render.threads = 1
world = bpy.data.worlds.new("black")           # no light but the one under test
world.use_nodes = True
world.node_tree.nodes["Background"].inputs["Strength"].default_value = 0.0
sc.world = world

diffuse_plane(20, 0.8)

cam = bpy.data.cameras.new("cam")
cam.angle = math.radians(10)                   # a square image: the same angle both ways
cam_obj = bpy.data.objects.new("cam", cam)
cam_obj.location = (0, 0, 1)                   # rotation 0: looking down -Z
sc.collection.objects.link(cam_obj)
sc.camera = cam_obj

def light(kind, energy, **attrs):
    data = bpy.data.lights.new(kind, kind)
    data.energy = energy
    for k, v in attrs.items():
        setattr(data, k, v)
    obj = bpy.data.objects.new(kind, data)
    obj.location = (0, 0, 2)                   # rotation 0: pointing down -Z
    sc.collection.objects.link(obj)
    return obj

cases = [
    ("point", lambda: light('POINT', power, shadow_soft_size=0.0)),
    ("spot", lambda: light('SPOT', power, shadow_soft_size=0.0, spot_size=math.radians(60), spot_blend=0.0)),
    ("sun", lambda: light('SUN', sun_strength, angle=0.0)),
    ("area", lambda: light('AREA', power, shape='SQUARE', size=area_size)),
]
for name, make in cases:
    obj = make()
    sc.render.filepath = f"{out}/cycles_{name}.exr"
    bpy.ops.render.render(write_still=True)
    bpy.data.objects.remove(obj)
