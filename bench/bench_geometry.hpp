#pragma once
// Geometry shared by the bench programs: the UV sphere of ../shared/bench/embree_ceiling.cpp.

#include <keyray/scene/scene_desc.hpp>

#include <cmath>
#include <memory>

namespace keyray::bench {

/// A UV sphere of radius r at the origin with n rings and 2n segments (4 n^2 triangles), with normals:
/// the vertex and index order of embree_ceiling.cpp's addSphere.
inline std::shared_ptr<scene::MeshData> uvSphere(float r, int n) {
    auto mesh = std::make_shared<scene::MeshData>();
    for (int i = 0; i <= n; ++i)
        for (int j = 0; j <= 2 * n; ++j) {
            const float th = float(M_PI) * float(i) / float(n), ph = float(M_PI) * float(j) / float(n);
            const glm::vec3 d(std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph));
            mesh->positions.push_back(r * d);
            mesh->normals.push_back(d);
        }
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < 2 * n; ++j) {
            const unsigned a = unsigned(i * (2 * n + 1) + j), b = a + 1, c = a + unsigned(2 * n + 1), d = c + 1;
            mesh->indices.insert(mesh->indices.end(), {a, c, b, b, c, d});
        }
    // The poles repeat a vertex: drop the triangles that collapse there, as the mesh loaders do
    std::vector<unsigned> kept;
    for (std::size_t t = 0; t < mesh->indices.size(); t += 3) {
        const glm::vec3 p0 = mesh->positions[mesh->indices[t]], p1 = mesh->positions[mesh->indices[t + 1]], p2 = mesh->positions[mesh->indices[t + 2]];
        if (glm::length(glm::cross(p1 - p0, p2 - p0)) > 1e-12f) kept.insert(kept.end(), {mesh->indices[t], mesh->indices[t + 1], mesh->indices[t + 2]});
    }
    mesh->indices = kept;
    return mesh;
}

inline scene::ShapeDesc meshShape(std::shared_ptr<scene::MeshData> mesh) {
    shapes::Mesh shape;
    shape.mesh = std::move(mesh);
    return scene::ShapeDesc{shape};
}

}  // namespace keyray::bench
