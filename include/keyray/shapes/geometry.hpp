#pragma once
/// \file
/// Plain geometry shared by the shape kinds and the renderer: a mesh as read from a file, the triangle
/// mesh or analytic sphere a shape is rendered as (its prototype), and small tessellation helpers.

#include <keyray/core/math.hpp>
#include <keyray/scene/textures.hpp>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include <cmath>
#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace keyray::shapes {

/// Texture coordinates, tangents and colours per vertex, each empty (the file has none) or one per
/// vertex. UVs are in glTF's convention: (0, 0) is the image's top-left corner, v goes down (an OBJ's
/// `vt` is flipped when read).
struct VertexAttributes {
    std::vector<glm::vec2> uv[2];     ///< sets 0 and 1 (glTF TEXCOORD_0, TEXCOORD_1; OBJ vt is set 0)
    std::vector<glm::vec4> tangents;  ///< xyz unit, w = +1 or -1: bitangent = w cross(normal, tangent)
    std::vector<glm::vec4> colors;    ///< linear RGBA (glTF COLOR_0), multiplying the base colour
    bool empty() const { return uv[0].empty() && uv[1].empty() && tangents.empty() && colors.empty(); }
    /// Appends vertex \p i of \p from (for each attribute \p from has).
    void appendFrom(const VertexAttributes& from, std::size_t i) {
        for (int s = 0; s < 2; ++s)
            if (!from.uv[s].empty()) uv[s].push_back(from.uv[s][i]);
        if (!from.tangents.empty()) tangents.push_back(from.tangents[i]);
        if (!from.colors.empty()) colors.push_back(from.colors[i]);
    }
};

/// A material read with a mesh file (an OBJ's .mtl), already in the numbers of the pbr material kind
/// (docs/scene-format.md, "Mesh files", says how each .mtl key maps).
struct FileMaterial {
    std::string name;
    glm::dvec3 baseColor{1};
    double metallic = 0;
    double roughness = 0.5;
    glm::dvec3 emission{0};
    double transmission = 0;
    double ior = 1.5;
    double opacity = 1;  ///< `d` (or 1 - `Tr`), for alpha cut-outs; not rendered by the pbr kind itself
    scene::MaterialTextures textures;  ///< its map_Kd, map_Ke, map_d, norm/bump, in the pbr kind's parameter names
};

struct MeshData;

/// The triangles of a mesh file that share one material (none: faces before any `usemtl`).
struct MeshPart {
    std::optional<FileMaterial> material;
    std::shared_ptr<const MeshData> mesh;
};

/// Triangles of a mesh file in object space, checked when loaded (indices in range, numbers finite, no
/// degenerate triangles). Shared by every object that uses the same file.
struct MeshData {
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> normals;  ///< per vertex, unit; empty: flat shading
    std::vector<unsigned> indices;   ///< three per triangle
    VertexAttributes attributes;     ///< per vertex, each empty or one per position
    bool twoSided = false;           ///< an open surface, shaded from both sides
    std::size_t droppedTriangles = 0;  ///< degenerate triangles left out when the file was read
    std::optional<glm::dvec3> defaultColor;  ///< the file's own diffuse colour (an OBJ's .mtl), if any
    std::optional<FileMaterial> material;    ///< the file's material, when every triangle has the same one
    std::vector<MeshPart> parts;             ///< per material, in order of first use, when triangles have several
    std::size_t triangleCount() const { return indices.size() / 3; }
};

struct TriangleMesh {
    std::vector<glm::vec3> positions;
    std::vector<glm::vec3> normals;      ///< per vertex, unit
    std::vector<unsigned> indices;       ///< three per triangle
    VertexAttributes attributes;         ///< per vertex, each empty or one per position
    bool twoSided = false;               ///< open surfaces (plane, quad, disk) are seen from both sides
    std::size_t triangleCount() const { return indices.size() / 3; }
};

/// What a shape is rendered as, in object space; built once per distinct shape and instanced.
struct Prototype {
    bool sphere = false;  ///< analytic sphere of `radius` at the origin
    float radius = 0;
    TriangleMesh mesh;    ///< when not a sphere
    /// Emitter sampling: cumulative object-space triangle areas (the last entry is the total).
    std::vector<float> areaCdf;
    float area() const {
        if (sphere) return 4 * kPi * radius * radius;
        return areaCdf.empty() ? 0 : areaCdf.back();
    }
};

/// Fills in areaCdf from the mesh.
inline void computeAreas(Prototype& p) {
    p.areaCdf.clear();
    float total = 0;
    const TriangleMesh& m = p.mesh;
    for (std::size_t t = 0; t < m.triangleCount(); ++t) {
        const glm::vec3 a = m.positions[m.indices[3 * t]], b = m.positions[m.indices[3 * t + 1]], c = m.positions[m.indices[3 * t + 2]];
        total += 0.5f * glm::length(glm::cross(b - a, c - a));
        p.areaCdf.push_back(total);
    }
}

/// A prototype of triangles, with its areas.
inline Prototype meshPrototype(TriangleMesh mesh) {
    Prototype p;
    p.mesh = std::move(mesh);
    computeAreas(p);
    return p;
}

constexpr int kSegments = 64;  ///< disk and cylinder tessellation
constexpr float kTwoPi = 2 * kPi;

inline void addQuad(TriangleMesh& m, glm::vec3 a, glm::vec3 b, glm::vec3 c, glm::vec3 d, glm::vec3 n) {
    const auto base = unsigned(m.positions.size());
    for (const glm::vec3& p : {a, b, c, d}) {
        m.positions.push_back(p);
        m.normals.push_back(n);
    }
    for (unsigned i : {0u, 1u, 2u, 0u, 2u, 3u}) m.indices.push_back(base + i);
}

/// A two-sided rectangle in XZ centred on the origin, normal +Y.
inline TriangleMesh quadMesh(float sx, float sz) {
    TriangleMesh m;
    const float x = sx / 2, z = sz / 2;
    addQuad(m, {-x, 0, -z}, {-x, 0, z}, {x, 0, z}, {x, 0, -z}, {0, 1, 0});
    m.attributes.uv[0] = {{0, 0}, {0, 1}, {1, 1}, {1, 0}};  // u along +X, v along +Z
    m.twoSided = true;
    return m;
}

/// A disk of kSegments triangles in the plane y, facing +Y (up) or -Y.
inline void addDisk(TriangleMesh& m, float radius, float y, bool up) {
    const auto centre = unsigned(m.positions.size());
    const glm::vec3 n(0, up ? 1 : -1, 0);
    m.positions.push_back({0, y, 0});
    m.normals.push_back(n);
    for (int i = 0; i < kSegments; ++i) {
        const float a = kTwoPi * float(i) / kSegments;
        m.positions.push_back({radius * std::cos(a), y, radius * std::sin(a)});
        m.normals.push_back(n);
    }
    for (unsigned i = 0; i < unsigned(kSegments); ++i) {
        const unsigned a = centre + 1 + i, b = centre + 1 + (i + 1) % unsigned(kSegments);
        // counter-clockwise about the normal
        if (up) m.indices.insert(m.indices.end(), {centre, b, a});
        else m.indices.insert(m.indices.end(), {centre, a, b});
    }
}

/// How the loader obtains a shape's triangles: none (built from its numbers), or read from its `file`.
enum class MeshSource { None, Obj, BezierPatches };

/// A shape's numbers are fixed (objects move, turn and scale shapes). What each must be:
enum class ShapeParamType {
    Length,  ///< a positive number
    Size2,   ///< [x, z] (y stays 1) or one number for both; positive
    Size3,   ///< [x, y, z] or one number for all; positive
    File,    ///< a path, resolved against the scene's folder
    Count,   ///< an integer in [min, max]
    Smoothing,  ///< `true`, `false` or an angle in degrees in [0, 180] (a Smoothing)
};

/// How a mesh file's triangles are shaded where the file gives no normals. Off: flat, except within the
/// file's own smoothing groups (OBJ `s 1`). On: normals are averaged, weighted by face area, across every
/// shared edge whose two faces meet at no more than `angle` degrees (Blender's Auto Smooth); sharper
/// edges stay sharp, and 180 smooths every edge. A file's normals always win.
struct Smoothing {
    bool on = false;
    double angle = 180;  ///< degrees, in [0, 180]; meaningful when on
    bool operator==(const Smoothing& o) const { return on == o.on && (!on || angle == o.angle); }
    bool operator!=(const Smoothing& o) const { return !(*this == o); }
};

template <typename Owner, typename T>
struct ShapeParam {
    std::string_view name;
    ShapeParamType type;
    T Owner::*member;
    std::string_view doc;
    bool required = false;
    long min = 0, max = 0;  ///< Count only
};

}  // namespace keyray::shapes
