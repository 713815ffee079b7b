#pragma once
/// \file
/// Model files to meshes: Wavefront OBJ and bicubic Bézier patches (the classic "teapot" text format).
/// Every index is range-checked and every number finiteness-checked here (tinyobjloader passes negative
/// and out-of-range indices through); degenerate triangles are dropped and counted.

#include <keyray/scene/scene_desc.hpp>

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace keyray::scene {

/// Reads an OBJ file: triangles and polygons (fanned), normals where given, smooth normals per smoothing
/// group where not, flat shading otherwise; the diffuse colour of its most used .mtl material as the
/// default colour. Throws keyray::Error: MissingInput, or Data with "<file>: <what>".
std::shared_ptr<const MeshData> loadObj(const std::string& path);

/// One bicubic Bézier patch: 16 control points, row by row (index 4 i + j).
using BezierPatch = std::array<glm::dvec3, 16>;

/// Reads a patch file: the patch count, then per patch "3 3" and 16 lines "x y z". Throws keyray::Error:
/// MissingInput, or Data with "<file>:<line>: <what>".
std::vector<BezierPatch> readBezierPatches(const std::string& path);

/// Tessellates patches into n x n quads each (two triangles per quad), with normals from the patch
/// derivatives; where they vanish (degenerate poles) the normal is taken a small step into the patch.
/// Coincident patch edges produce coincident vertices, so the mesh has no cracks. The mesh is oriented
/// so that its signed volume is positive: normals point out of the model.
std::shared_ptr<const MeshData> tessellate(const std::vector<BezierPatch>& patches, int n);

/// Point and normal of a patch at (u, v).
glm::dvec3 patchPoint(const BezierPatch& patch, double u, double v);
glm::dvec3 patchNormal(const BezierPatch& patch, double u, double v);

}  // namespace keyray::scene
