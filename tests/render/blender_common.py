# What the Cycles sides of the Blender comparisons share (blender_units.py, blender_envmap.py,
# bench/sky_nishita.py): an empty scene rendered by Cycles on the CPU at a fixed sample count, no
# adaptive sampling, no denoising, to 32-bit linear EXR with the Standard view transform (no Filmic tone
# curve); and a diffuse ground plane.
import bpy


def cycles_scene(width, height, spp):
    bpy.ops.wm.read_factory_settings(use_empty=True)
    sc = bpy.context.scene
    sc.render.engine = 'CYCLES'
    sc.cycles.device = 'CPU'
    sc.cycles.samples = spp
    sc.cycles.use_adaptive_sampling = False
    sc.cycles.use_denoising = False
    sc.render.resolution_x, sc.render.resolution_y = width, height
    sc.render.resolution_percentage = 100
    sc.render.image_settings.file_format = 'OPEN_EXR'
    sc.render.image_settings.color_depth = '32'
    sc.view_settings.view_transform = 'Standard'
    sc.view_settings.exposure = 0.0
    sc.view_settings.gamma = 1.0
    return sc


def diffuse_plane(size, albedo):
    """A plane of side size at z = 0 with a plain diffuse BSDF of grey albedo."""
    mat = bpy.data.materials.new("diffuse")
    mat.use_nodes = True
    nodes = mat.node_tree.nodes
    nodes.remove(nodes["Principled BSDF"])
    diffuse = nodes.new("ShaderNodeBsdfDiffuse")
    diffuse.inputs["Color"].default_value = (albedo, albedo, albedo, 1)
    mat.node_tree.links.new(diffuse.outputs["BSDF"], nodes["Material Output"].inputs["Surface"])
    bpy.ops.mesh.primitive_plane_add(size=size, location=(0, 0, 0))
    bpy.context.active_object.data.materials.append(mat)
