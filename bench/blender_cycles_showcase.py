# keyray's showcase (scenes/showcase.yaml) at one frame, rebuilt in Blender Cycles (CPU) for
# bench/cycles_efficiency.sh, in the way of ../shared/bench/blender_turntable.py (the project's shared
# Blender benchmark): one frame to a 32-bit linear EXR (Blender writes EXR scene-linear, no view
# transform), no denoiser (Debian 12's Blender 3.4.1 is built without OpenImageDenoise: Cycles lists no
# denoiser), a fixed seed, a given sample count, optional adaptive sampling, fixed threads.
# keyray is Y-up, Blender Z-up: keyray (x, y, z) is Blender (x, -z, y), a rotation (no mirror).
# The animated values at the frame (camera, ball, orb, cube's turn, spot's intensity) come from
# `keyray eval` through the command line, so that the frame is keyray's; the rest is the scene file's.
# Approximations (what Blender does not have, or has otherwise):
#   - light units by docs/rendering.md ("Light units for Blender users", checked by render.blender_units):
#     point and spot P = 4 pi I (W/sr -> W), radius 0.25 as keyray's (Cycles 3.4 samples a sized point or
#     spot as a disc facing the shading point, keyray as a sphere: the same radiant intensity and power,
#     the same soft shadows to within the shape's difference); the quad panel an area light of the same size
#     with P = 4 A L (W/(m^2 sr) -> W) and the panel's colour;
#   - the spot: Cycles dims a spot by a further cos(theta) off its axis, docs/rendering.md says (keyray
#     does not: keyray would be up to 8 % brighter at the edge of its 22-degree cone); the edge's
#     smoothstep has the same bounds (spot_blend computed from keyray's blend 0.15 of the angle);
#   - metals are the Principled BSDF with metallic 1 (its Fresnel blends from the base colour towards white
#     as keyray's Schlick does with the colour as F0; both GGX with alpha = roughness^2); the glass the
#     Principled BSDF with transmission 1, roughness 0, IOR 1.5 and the tint as base colour (Cycles
#     tints the refracted light, keyray the transmitted light; neither the reflection);
#   - sphere, cylinder and disk are meshes (128 x 64 UV spheres, 128-sided cylinder and disk, smooth
#     shaded, flat caps), keyray's are analytic; the cube and the floor are the same;
#   - the gradient sky: Blender's world with the direction's height mapped from [-1, 1] to [0, 1] and
#     mixing bottom to top linearly, times the intensity, as keyray's `gradient`;
#   - hex colours (#e8a27a, #3a6ea5) decoded from sRGB to linear, as keyray's loader does;
#   - bounces: keyray's max_bounces 5 as Cycles' total and per-kind limits (diffuse, glossy,
#     transmission) all 5;
#   - Cycles' own defaults against fireflies stay on unless asked (CLAMP and FILTER_GLOSSY arguments):
#     indirect clamp 10, filter glossy 1.0, caustics on.
# Run: blender -b --factory-startup -noaudio --python blender_cycles_showcase.py -- \
#        OUT.exr SPP W H THREADS SEED THRESHOLD MIN_SPP CLAMP FILTER_GLOSSY \
#        CAM_X,CAM_Y,CAM_Z BALL_X,BALL_Y,BALL_Z ORB_X,ORB_Y,ORB_Z CUBE_YAW_DEG SPOT_W_PER_SR [LIGHTS]
#   (positions in keyray's coordinates; THRESHOLD 0 = no adaptive sampling; LIGHTS a comma list of the
#    lights to keep, of key, spot, panel, orb, sky, for calibrating one light at a time; default all)
# prints: PEER blender-cycles showcase ... render_seconds=... (bpy.ops.render.render)
import bpy, sys, math, os, time
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "render"))
from blender_common import cycles_scene
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from blender_cycles_common import material
from mathutils import Vector
argv = sys.argv[sys.argv.index("--") + 1:]
out, spp, W, H, threads, seed = argv[0], int(argv[1]), int(argv[2]), int(argv[3]), int(argv[4]), int(argv[5])
threshold, min_spp, clamp, filter_glossy = float(argv[6]), int(argv[7]), float(argv[8]), float(argv[9])
vec = lambda s: [float(v) for v in s.split(",")]
cam_pos, ball_pos, orb_pos = vec(argv[10]), vec(argv[11]), vec(argv[12])
cube_yaw, spot_intensity = float(argv[13]), float(argv[14])
keep = set(argv[15].split(",")) if len(argv) > 15 else {"key", "spot", "panel", "orb", "sky"}


def b(p):  # keyray (x, y, z) -> Blender (x, -z, y)
    return Vector((p[0], -p[2], p[1]))


sc = cycles_scene(W, H, spp)                   # tests/render/blender_common.py: EXR, Standard view, no denoiser
cy = sc.cycles
cy.seed = seed
cy.use_adaptive_sampling = threshold > 0
cy.adaptive_threshold = threshold
cy.adaptive_min_samples = min_spp
cy.sample_clamp_indirect = clamp
cy.blur_glossy = filter_glossy
cy.max_bounces = cy.diffuse_bounces = cy.glossy_bounces = cy.transmission_bounces = 5
sc.render.threads_mode = 'FIXED'
sc.render.threads = threads
sc.render.filepath = out


def principled(name, **inputs):
    return material(name, "ShaderNodeBsdfPrincipled", **inputs)


def add(obj_op, mat, location, smooth=True, **kw):
    obj_op(location=location, **kw)
    o = bpy.context.active_object
    if smooth:
        bpy.ops.object.shade_smooth()
        o.data.use_auto_smooth = True           # flat caps, smooth sides
        o.data.auto_smooth_angle = math.radians(30)
    o.data.materials.append(mat)
    return o


rgba = lambda c: (*c, 1)
chrome = principled("chrome", **{"Base Color": rgba((0.95, 0.93, 0.88)), "Metallic": 1.0, "Roughness": 0.08})
copper = principled("copper", **{"Base Color": rgba((0.80695, 0.36131, 0.19462)), "Metallic": 1.0, "Roughness": 0.35})
glass = principled("glass", **{"Base Color": rgba((0.92, 0.97, 1.0)), "Transmission": 1.0, "Roughness": 0.0, "IOR": 1.5})
floor = material("floor", "ShaderNodeBsdfDiffuse", Color=rgba((0.55, 0.55, 0.52)))
blue = material("disk", "ShaderNodeBsdfDiffuse", Color=rgba((0.04231, 0.15593, 0.37626)))
orb = material("orb", "ShaderNodeEmission", Color=rgba((1.0, 0.55, 0.2)), Strength=6.0 if "orb" in keep else 0.0)

add(bpy.ops.mesh.primitive_uv_sphere_add, chrome, b(ball_pos), segments=128, ring_count=64, radius=0.45)
cube = add(bpy.ops.mesh.primitive_cube_add, glass, b((0.6, 0.4, 1)), smooth=False, size=0.8)
cube.rotation_euler = (0, 0, math.radians(cube_yaw))   # keyray's turn about +Y is Blender's about +Z
add(bpy.ops.mesh.primitive_uv_sphere_add, orb, b(orb_pos), segments=128, ring_count=64, radius=0.25)
add(bpy.ops.mesh.primitive_cylinder_add, copper, b((-1.4, 0.8, 1.6)), vertices=128, radius=0.3, depth=1.6)
add(bpy.ops.mesh.primitive_circle_add, blue, b((1.9, 0.01, 1.4)), smooth=False, vertices=128, radius=0.6, fill_type='NGON')
add(bpy.ops.mesh.primitive_plane_add, floor, b((0, 0, 0)), smooth=False, size=40)


def aim(obj, target):  # point the object's -Z at target, its Y up
    obj.rotation_euler = (target - obj.location).to_track_quat('-Z', 'Y').to_euler()


def light(kind, name, position, energy, color=(1, 1, 1), target=None, **attrs):
    data = bpy.data.lights.new(name, kind)
    data.energy = energy if name in keep else 0.0
    data.color = color
    for k, v in attrs.items():
        setattr(data, k, v)
    obj = bpy.data.objects.new(name, data)
    obj.location = b(position)
    sc.collection.objects.link(obj)
    if target is not None:
        aim(obj, b(target))
    return obj


# keyray's spot (angle 22, blend 0.15) is full inside 22 x (1 - 0.15) degrees and falls off by a
# smoothstep in the cosine to 22; Cycles' by a smoothstep in the cosine over (1 - cos 22) x spot_blend
cos_outer, cos_inner = math.cos(math.radians(22)), math.cos(math.radians(22 * (1 - 0.15)))
spot_blend = (cos_inner - cos_outer) / (1 - cos_outer)
light('POINT', "key", (-3, 5, -2), 4 * math.pi * 45, shadow_soft_size=0.25)
light('SPOT', "spot", (3, 4, -1), 4 * math.pi * spot_intensity, (1, 0.85, 0.6), (0.5, 0, 0.5),
      shadow_soft_size=0.25, spot_size=math.radians(44), spot_blend=spot_blend)
light('AREA', "panel", (0, 3.5, 2), 4 * 3 * 1 * 3, (0.8, 0.9, 1), (0, 0, 0), shape='RECTANGLE', size=3, size_y=1)

world = bpy.data.worlds.new("gradient")
world.use_nodes = True
wn = world.node_tree.nodes
coords = wn.new("ShaderNodeTexCoord")
xyz = wn.new("ShaderNodeSeparateXYZ")
height = wn.new("ShaderNodeMapRange")
height.inputs["From Min"].default_value, height.inputs["From Max"].default_value = -1.0, 1.0
mix = wn.new("ShaderNodeMixRGB")
mix.inputs["Color1"].default_value = rgba((0.04, 0.035, 0.03))
mix.inputs["Color2"].default_value = rgba((0.35, 0.45, 0.7))
links = world.node_tree.links
links.new(coords.outputs["Generated"], xyz.inputs[0])
links.new(xyz.outputs["Z"], height.inputs["Value"])
links.new(height.outputs["Result"], mix.inputs["Fac"])
links.new(mix.outputs["Color"], wn["Background"].inputs["Color"])
wn["Background"].inputs["Strength"].default_value = 0.6 if "sky" in keep else 0.0
sc.world = world

cam = bpy.data.cameras.new("cam")
cam.sensor_fit = 'VERTICAL'
cam.angle_y = math.radians(38)                 # keyray's fov is vertical
cam_obj = bpy.data.objects.new("cam", cam)
cam_obj.location = b(cam_pos)
sc.collection.objects.link(cam_obj)
aim(cam_obj, b((0, 0.5, 0)))
sc.camera = cam_obj

t = time.time(); bpy.ops.render.render(write_still=True); dt = time.time() - t
print(f"PEER blender-cycles showcase {W}x{H} spp={spp} threshold={threshold} render_seconds={dt:.3f}")
