# Peer anchor: the same benchmark turntable scene rendered by Blender Cycles (CPU).
# Derived from ../shared/bench/blender_turntable.py (the project's shared Blender benchmark) for
# bench/cycles_efficiency.sh: one frame to a 32-bit linear EXR (no view transform: Blender writes EXR
# scene-linear), no denoiser, a fixed seed, a given sample count, optional adaptive sampling, fixed
# threads. Changes from blender_turntable.py, each to make the picture keyray's scenes/bench/spheres.yaml:
#   - Diffuse BSDF instead of the Principled BSDF (keyray's `color` is a plain diffuse material; the
#     Principled BSDF adds a specular layer of roughness 0.5), the ground an explicit diffuse 0.8 grey;
#   - the point light's radius 0 (keyray's point light is a point; Blender's default is 0.25 m);
#   - smooth shading of the UV spheres (keyray's spheres are analytic);
#   - linear rotation keys (keyray's turntable turns linearly; Blender's default keys are Bezier);
#   - indirect clamping off (Cycles' factory default clamps indirect samples at 10; keyray does not).
# Run: blender -b --factory-startup -noaudio --python blender_cycles_turntable.py -- \
#        OUT.exr SPP W H FRAME THREADS SEED [ADAPTIVE_THRESHOLD [MIN_SPP]]
# prints: PEER blender-cycles frame=... WxH spp=... render_seconds=... (bpy.ops.render.render: scene
# sync, BVH build, sampling and the EXR write; Blender's start-up and the scene's construction excluded)
import bpy, sys, math, os, time
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "tests", "render"))
from blender_common import cycles_scene
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from blender_cycles_common import material
argv = sys.argv[sys.argv.index("--") + 1:]
out, spp, W, H, frame, threads, seed = argv[0], int(argv[1]), int(argv[2]), int(argv[3]), int(argv[4]), int(argv[5]), int(argv[6])
threshold = float(argv[7]) if len(argv) > 7 else 0.0
min_spp = int(argv[8]) if len(argv) > 8 else 0
frames = 4                                     # the turntable's length: one turn over frames 1-5, as keyray's
sc = cycles_scene(W, H, spp)                   # tests/render/blender_common.py: EXR, Standard view, no denoiser
sc.cycles.seed = seed
sc.cycles.use_adaptive_sampling = threshold > 0
sc.cycles.adaptive_threshold = threshold
sc.cycles.adaptive_min_samples = min_spp
sc.cycles.sample_clamp_indirect = 0.0
sc.cycles.max_bounces = 2
sc.cycles.diffuse_bounces = 2
sc.render.threads_mode = 'FIXED'
sc.render.threads = threads
sc.render.filepath = out
sc.frame_start, sc.frame_end = 1, frames


def diffuse(name, rgb):
    return material(name, "ShaderNodeBsdfDiffuse", Color=(*rgb, 1))


root = bpy.data.objects.new("root", None); sc.collection.objects.link(root)
for x in range(-2, 3):
    for z in range(3):
        bpy.ops.mesh.primitive_uv_sphere_add(segments=128, ring_count=64, radius=0.5, location=(x * 1.2, z * 1.5, 0))
        o = bpy.context.active_object; o.parent = root
        bpy.ops.object.shade_smooth()
        o.data.materials.append(diffuse("m", (0.2 + 0.15 * (x + 2), 0.5, 0.8 - 0.2 * z)))
bpy.ops.mesh.primitive_plane_add(size=100, location=(0, 0, -0.5))
bpy.context.active_object.data.materials.append(diffuse("ground", (0.8, 0.8, 0.8)))
bpy.ops.object.light_add(type='POINT', location=(3, -3, 5))
bpy.context.active_object.data.energy = 2000
bpy.context.active_object.data.shadow_soft_size = 0.0
bpy.ops.object.camera_add(location=(0, -6, 1.5), rotation=(math.radians(80), 0, 0)); sc.camera = bpy.context.active_object
root.rotation_euler = (0, 0, 0); root.keyframe_insert("rotation_euler", frame=1)
root.rotation_euler = (0, 0, math.radians(360)); root.keyframe_insert("rotation_euler", frame=frames + 1)
for curve in root.animation_data.action.fcurves:
    for key in curve.keyframe_points:
        key.interpolation = 'LINEAR'
sc.frame_set(frame)
t = time.time(); bpy.ops.render.render(write_still=True); dt = time.time() - t
print(f"PEER blender-cycles frame={frame} {W}x{H} spp={spp} threshold={threshold} render_seconds={dt:.3f}")
