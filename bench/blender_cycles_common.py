# What bench/blender_cycles_turntable.py and blender_cycles_showcase.py share beyond
# tests/render/blender_common.py (the scene settings): a node material of one BSDF.
import bpy


def material(name, bsdf, **inputs):
    m = bpy.data.materials.new(name)
    m.use_nodes = True
    nodes = m.node_tree.nodes
    nodes.remove(nodes["Principled BSDF"])
    n = nodes.new(bsdf)
    for k, v in inputs.items():
        n.inputs[k].default_value = v
    m.node_tree.links.new(n.outputs[0], nodes["Material Output"].inputs["Surface"])
    return m
