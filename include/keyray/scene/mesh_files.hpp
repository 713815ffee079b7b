#pragma once
/// \file
/// Model files to meshes: Wavefront OBJ and bicubic Bézier patches (the classic "teapot" text format).
/// Every index is range-checked and every number finiteness-checked here (tinyobjloader passes negative
/// and out-of-range indices through); degenerate triangles are dropped and counted.

#include <keyray/scene/scene_desc.hpp>

#include <array>
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

namespace keyray::scene {

/// When and where loadObj reports how far it is with a large file: "reading f.obj: 1.0 M triangles, 40 %".
struct LoadProgress {
    enum class When {
        Never,
        Auto,    ///< when `out` is a terminal, and only once the file has taken longer than `delay`
        Always,  ///< from the start, whatever `out` is (tests, logs)
    };
    When when = When::Never;
    std::ostream* out = nullptr;  ///< std::cerr when null
    bool terminal = false;        ///< `out` is a terminal: one line rewritten in place; else a line per 10 %
    double delay = 1.0;           ///< seconds, Auto only
};

/// Progress on stderr as the environment asks: KEYRAY_PROGRESS=0 never, =1 always (rewritten in place on
/// a terminal, else a line per 10 %), unset or anything else: on a terminal, for files that take more
/// than a second.
LoadProgress progressFromEnvironment();

/// Reads an OBJ file: triangles and polygons (fanned); the file's normals where it gives them; elsewhere
/// smooth normals as `smoothing` says (see shapes::Smoothing) and within the file's smoothing groups:
/// in a file with `s` groups, faces that are `s off` stay flat and an edge between two groups stays
/// sharp; `smoothing`'s angle sharpens edges within a group too. The diffuse colour of its most used
/// .mtl material is the default colour. Throws keyray::Error: MissingInput, or Data with "<file>: <what>".
std::shared_ptr<const MeshData> loadObj(const std::string& path, const shapes::Smoothing& smoothing = {},
                                        const LoadProgress& progress = {});

/// A classic material's specular colour (Ks, clamped to [0, 1]) as the pbr kind's ior: F0 = 0.08 mean(Ks).
double iorOfSpecular(const glm::dvec3& ks);

/// A Phong exponent (Ns, >= 0) as the pbr kind's roughness: sqrt(GGX alpha), alpha = sqrt(2 / (Ns + 2)).
double roughnessOfShininess(double ns);

/// The pbr material of a mesh file's material.
materials::Pbr pbrMaterial(const shapes::FileMaterial& material);

/// Splits an object whose mesh file has several materials (MeshData::parts): the object keeps the
/// first material's triangles, with that material; each other material's triangles become a child
/// object `OBJECT#MATERIAL` (its parent \p index, at the object's origin). Returns the children.
std::vector<ObjectDesc> splitByMaterial(ObjectDesc& object, int index);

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
