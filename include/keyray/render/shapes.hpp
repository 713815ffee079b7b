#pragma once
/// \file
/// The built-in shapes as prototypes in object space: triangle meshes with shading normals, or an
/// analytic sphere. A prototype is built once per distinct shape and instanced by every object using it.

#include <keyray/scene/scene_desc.hpp>

#include <glm/vec3.hpp>

#include <vector>

namespace keyray::render {

struct TriangleMesh {
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> normals;      ///< per vertex, unit
    std::vector<unsigned> indices;       ///< three per triangle
    bool twoSided = false;               ///< open surfaces (plane, quad, disk) are seen from both sides
    std::size_t triangleCount() const { return indices.size() / 3; }
};

struct Prototype {
    bool sphere = false;  ///< analytic sphere of `radius` at the origin
    float radius = 0;
    TriangleMesh mesh;    ///< when not a sphere
    /// Emitter sampling: cumulative object-space triangle areas (the last entry is the total).
    std::vector<float> areaCdf;
    float area() const;
};

/// The prototype of a built-in shape. Throws keyray::Error for shapes that are not built in.
Prototype makePrototype(const scene::ShapeDesc& shape);

/// Fills in areaCdf from the mesh.
void computeAreas(Prototype& prototype);

}  // namespace keyray::render
