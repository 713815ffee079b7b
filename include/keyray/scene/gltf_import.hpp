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
/// Only one animation plays: \p clip's (by name or index; the first by default, as viewers do; "none":
/// none), placed in the scene's timeline by its offset, speed and loop. \p clips, when given, receives
/// every animation of the file with its length. Only the nodes of the file's `scene` (else its first,
/// else every root) are imported; triangle strips and fans become triangles, points and lines are left
/// out with one warning. asset.version must be 2.x; an unsupported extension in extensionsRequired is an
/// error, one only used a warning. Warnings (one line each) go to \p warnings when given.
/// KHR_lights_punctual: \p lights, when given, receives a light for each node of the scene that carries one,
/// named after the node's object and carried by it (LightDesc::object: at its origin, pointing down its -Z),
/// intensities turned from candela (point, spot) and lux (directional) into W/sr and W/m^2 at 683 lm/W;
/// `range` is ignored with one warning. \p cameras, when given, receives the file's cameras with the objects
/// of the nodes that carry them.
std::vector<ObjectDesc> importGltf(const std::string& path, const std::string& prefix, int parentIndex, int firstIndex,
                                   const ClipPlacement& clip = {}, std::vector<ClipInfo>* clips = nullptr,
                                   std::vector<std::string>* warnings = nullptr, std::vector<LightDesc>* lights = nullptr,
                                   std::vector<ModelCamera>* cameras = nullptr);

}  // namespace keyray::scene
