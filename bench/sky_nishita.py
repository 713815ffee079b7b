# Cycles side of bench/sky_vs_nishita.sh: Blender's Nishita sky (Sky Texture, defaults: altitude 0,
# air, dust and ozone 1, sun intensity 1, sun disc on) at a sun elevation, measured two ways: a camera
# looking straight up (the zenith radiance) and a white diffuse plane (albedo 1) seen from above (its
# radiance is E / pi, E the horizontal irradiance of sky and sun). Writes OUTDIR/cycles_zenith.exr and
# OUTDIR/cycles_plane.exr.
# Run: blender -b --factory-startup -noaudio --python sky_nishita.py -- OUTDIR ELEVATION_DEGREES SPP
import bpy, sys, math, os
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "render"))
from blender_common import cycles_scene, diffuse_plane
argv = sys.argv[sys.argv.index("--") + 1:]
out, elevation, spp = argv[0], float(argv[1]), int(argv[2])
sc = cycles_scene(16, 16, spp)
sc.cycles.max_bounces = 1
world = bpy.data.worlds.new("sky")
world.use_nodes = True
sky = world.node_tree.nodes.new("ShaderNodeTexSky")
sky.sky_type = 'NISHITA'
sky.sun_elevation = math.radians(elevation)
sky.sun_rotation = 0
world.node_tree.links.new(sky.outputs["Color"], world.node_tree.nodes["Background"].inputs["Color"])
sc.world = world
cam = bpy.data.cameras.new("cam")
cam.angle = math.radians(5)
cam_obj = bpy.data.objects.new("cam", cam)
sc.collection.objects.link(cam_obj)
sc.camera = cam_obj
# The zenith: looking up (+Z), nothing in the scene
cam_obj.location = (0, 0, 1)
cam_obj.rotation_euler = (math.pi, 0, 0)       # rotation 0 looks down -Z: turned over, it looks up
sc.render.filepath = f"{out}/cycles_zenith.exr"
bpy.ops.render.render(write_still=True)
# A white plane seen from 1 m above
diffuse_plane(1000, 1.0)
cam_obj.rotation_euler = (0, 0, 0)             # looking down
sc.render.filepath = f"{out}/cycles_plane.exr"
bpy.ops.render.render(write_still=True)
