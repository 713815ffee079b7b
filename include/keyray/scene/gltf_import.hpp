#pragma once
/// \file
/// glTF 2.0 import: nodes become objects (their hierarchy kept), mesh primitives become mesh shapes,
/// base colours become materials, and animations become keyray channels.

#include <keyray/scene/scene_desc.hpp>

#include <string>
#include <vector>

namespace keyray::scene {

/// The objects of a glTF file (.gltf or .glb), named PREFIX/NODE, parented under \p parentIndex (an index
/// into the scene's objects, or -1), numbered from \p firstIndex. Animation times are seconds from the
/// first frame. Node transforms (TRS or matrix) and animated translation, rotation and scale:
/// STEP -> step, LINEAR -> linear (slerp for rotations), CUBICSPLINE -> Hermite with the file's in and out
/// tangents (rotations: the spec's cubic of the quaternion components, normalised, exactly: a hermite
/// QuatChannel). Skins and morph targets become a Deformer (deform.hpp) on the primitive's object:
/// joints are the nodes' objects, skinned vertices are in the import root's space (parentIndex), morph
/// weights are animated by the nodes' "weights" channels (else the node's or the mesh's weights). Throws keyray::Error.
std::vector<ObjectDesc> importGltf(const std::string& path, const std::string& prefix, int parentIndex, int firstIndex);

}  // namespace keyray::scene
