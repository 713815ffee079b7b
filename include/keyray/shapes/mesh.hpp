#pragma once
/// \file
/// The shape kinds read from files: `mesh` (Wavefront OBJ) and `bezier_patches` (bicubic patches,
/// tessellated). The loader reads the file once per path (and tessellation) and shares the triangles.

#include <keyray/core/error.hpp>
#include <keyray/shapes/geometry.hpp>

#include <string>
#include <tuple>

namespace keyray::shapes {

/// A prototype from triangles read from a file: shading normals where the file has them, else flat
/// shading, faithful to the file (each corner gets its own vertex).
inline Prototype filePrototype(const std::shared_ptr<const MeshData>& loaded) {
    if (!loaded) throw Error(ErrorKind::Internal, "a mesh shape without loaded triangles");
    const MeshData& data = *loaded;
    TriangleMesh m;
    m.positions = data.positions;
    m.indices = data.indices;
    m.twoSided = data.twoSided;
    if (data.normals.size() == data.positions.size()) {
        m.normals = data.normals;
        m.attributes = data.attributes;
    } else {
        m.positions.clear();
        m.indices.clear();
        for (std::size_t t = 0; t < data.triangleCount(); ++t) {
            const glm::vec3 a = data.positions[data.indices[3 * t]], b = data.positions[data.indices[3 * t + 1]],
                            c = data.positions[data.indices[3 * t + 2]];
            const glm::vec3 n = glm::normalize(glm::cross(b - a, c - a));
            for (int k = 0; k < 3; ++k) {
                m.indices.push_back(unsigned(m.positions.size()));
                m.positions.push_back(k == 0 ? a : k == 1 ? b : c);
                m.normals.push_back(n);
                m.attributes.appendFrom(data.attributes, data.indices[3 * t + std::size_t(k)]);
            }
        }
    }
    return meshPrototype(std::move(m));
}

struct Mesh {
    static constexpr std::string_view kName = "mesh";
    static constexpr std::string_view kDoc =
        "Triangles and polygons of a Wavefront OBJ file (its .mtl materials as pbr materials), or of any file Assimp reads (.ply, .stl, .fbx, .dae, ...).";
    static constexpr MeshSource kSource = MeshSource::Obj;
    std::string file;                   ///< resolved path (or a glTF mesh's name, for imported meshes)
    Smoothing smooth;                   ///< shading where the file gives no normals
    std::shared_ptr<const MeshData> mesh;  ///< the triangles, loaded (with `smooth` applied)
    static constexpr auto parameters() {
        return std::make_tuple(ShapeParam<Mesh, std::string>{"file", ShapeParamType::File, &Mesh::file, "the .obj file, or a file Assimp reads", true},
                               ShapeParam<Mesh, Smoothing>{"smooth", ShapeParamType::Smoothing, &Mesh::smooth,
                                                           "smooth normals where the file has none: true, false, or an auto-smooth angle in degrees"});
    }
    Prototype build() const { return filePrototype(mesh); }
    double halfHeight() const { return 0; }
    bool operator==(const Mesh& o) const { return file == o.file && smooth == o.smooth && mesh == o.mesh; }
};

struct BezierPatches {
    static constexpr std::string_view kName = "bezier_patches";
    static constexpr std::string_view kDoc = "Bicubic Bezier patches (the Utah teapot's text format), tessellated with exact normals.";
    static constexpr MeshSource kSource = MeshSource::BezierPatches;
    std::string file;
    long tessellation = 16;  ///< quads per patch side
    std::shared_ptr<const MeshData> mesh;
    static constexpr auto parameters() {
        return std::make_tuple(ShapeParam<BezierPatches, std::string>{"file", ShapeParamType::File, &BezierPatches::file, "the patch file", true},
                               ShapeParam<BezierPatches, long>{"tessellation", ShapeParamType::Count, &BezierPatches::tessellation,
                                                               "quads per patch side", false, 1, 256});
    }
    Prototype build() const { return filePrototype(mesh); }
    double halfHeight() const { return 0; }
    bool operator==(const BezierPatches& o) const { return file == o.file && tessellation == o.tessellation && mesh == o.mesh; }
};

}  // namespace keyray::shapes
