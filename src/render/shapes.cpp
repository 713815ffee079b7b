#include <keyray/render/shapes.hpp>

#include <keyray/core/error.hpp>

#include <glm/geometric.hpp>

#include <cmath>

namespace keyray::render {
namespace {

constexpr int kSegments = 64;  // disk and cylinder tessellation
constexpr float kTwoPi = 6.28318530717958647692f;

void addQuad(TriangleMesh& m, glm::vec3 a, glm::vec3 b, glm::vec3 c, glm::vec3 d, glm::vec3 n) {
    const auto base = unsigned(m.positions.size());
    for (const glm::vec3& p : {a, b, c, d}) {
        m.positions.push_back(p);
        m.normals.push_back(n);
    }
    for (unsigned i : {0u, 1u, 2u, 0u, 2u, 3u}) m.indices.push_back(base + i);
}

TriangleMesh box(glm::vec3 size) {
    TriangleMesh m;
    const glm::vec3 h = size * 0.5f;
    // Each face counter-clockwise seen from outside
    addQuad(m, {h.x, -h.y, -h.z}, {h.x, h.y, -h.z}, {h.x, h.y, h.z}, {h.x, -h.y, h.z}, {1, 0, 0});
    addQuad(m, {-h.x, -h.y, h.z}, {-h.x, h.y, h.z}, {-h.x, h.y, -h.z}, {-h.x, -h.y, -h.z}, {-1, 0, 0});
    addQuad(m, {-h.x, h.y, -h.z}, {-h.x, h.y, h.z}, {h.x, h.y, h.z}, {h.x, h.y, -h.z}, {0, 1, 0});
    addQuad(m, {-h.x, -h.y, h.z}, {-h.x, -h.y, -h.z}, {h.x, -h.y, -h.z}, {h.x, -h.y, h.z}, {0, -1, 0});
    addQuad(m, {h.x, -h.y, h.z}, {h.x, h.y, h.z}, {-h.x, h.y, h.z}, {-h.x, -h.y, h.z}, {0, 0, 1});
    addQuad(m, {-h.x, -h.y, -h.z}, {-h.x, h.y, -h.z}, {h.x, h.y, -h.z}, {h.x, -h.y, -h.z}, {0, 0, -1});
    return m;
}

TriangleMesh quad(float sx, float sz) {
    TriangleMesh m;
    const float x = sx / 2, z = sz / 2;
    addQuad(m, {-x, 0, -z}, {-x, 0, z}, {x, 0, z}, {x, 0, -z}, {0, 1, 0});
    m.twoSided = true;
    return m;
}

void addDisk(TriangleMesh& m, float radius, float y, bool up) {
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

TriangleMesh cylinder(float radius, float height) {
    TriangleMesh m;
    const float h = height / 2;
    for (int i = 0; i < kSegments; ++i) {
        const float a = kTwoPi * float(i) / kSegments;
        const glm::vec3 n(std::cos(a), 0, std::sin(a));
        m.positions.push_back({radius * n.x, -h, radius * n.z});
        m.positions.push_back({radius * n.x, h, radius * n.z});
        m.normals.push_back(n);
        m.normals.push_back(n);
    }
    for (unsigned i = 0; i < unsigned(kSegments); ++i) {
        const unsigned j = (i + 1) % unsigned(kSegments);
        const unsigned b0 = 2 * i, t0 = 2 * i + 1, b1 = 2 * j, t1 = 2 * j + 1;
        m.indices.insert(m.indices.end(), {b0, t0, t1, b0, t1, b1});
    }
    addDisk(m, radius, h, true);
    addDisk(m, radius, -h, false);
    return m;
}

}  // namespace

float Prototype::area() const {
    if (sphere) return 4 * kTwoPi / 2 * radius * radius;
    return areaCdf.empty() ? 0 : areaCdf.back();
}

void computeAreas(Prototype& p) {
    p.areaCdf.clear();
    float total = 0;
    const TriangleMesh& m = p.mesh;
    for (std::size_t t = 0; t < m.triangleCount(); ++t) {
        const glm::vec3 a = m.positions[m.indices[3 * t]], b = m.positions[m.indices[3 * t + 1]], c = m.positions[m.indices[3 * t + 2]];
        total += 0.5f * glm::length(glm::cross(b - a, c - a));
        p.areaCdf.push_back(total);
    }
}

Prototype makePrototype(const scene::ShapeDesc& shape) {
    Prototype p;
    const glm::vec3 size(shape.size);
    switch (shape.type) {
        case scene::ShapeType::Sphere:
            p.sphere = true;
            p.radius = float(shape.radius);
            return p;
        case scene::ShapeType::Box: p.mesh = box(size); break;
        case scene::ShapeType::Plane:
        case scene::ShapeType::Quad: p.mesh = quad(size.x, size.z); break;
        case scene::ShapeType::Disk:
            addDisk(p.mesh, float(shape.radius), 0, true);
            p.mesh.twoSided = true;
            break;
        case scene::ShapeType::Cylinder: p.mesh = cylinder(float(shape.radius), float(shape.height)); break;
        case scene::ShapeType::Mesh:
        case scene::ShapeType::BezierPatches: {
            if (!shape.mesh) throw Error(ErrorKind::Internal, "a mesh shape without loaded triangles");
            const scene::MeshData& data = *shape.mesh;
            p.mesh.positions = data.positions;
            p.mesh.indices = data.indices;
            p.mesh.twoSided = data.twoSided;
            if (data.normals.size() == data.positions.size()) {
                p.mesh.normals = data.normals;
            } else {
                // No normals given: flat shading, faithful to the file; each corner gets its own vertex
                p.mesh.positions.clear();
                p.mesh.indices.clear();
                for (std::size_t t = 0; t < data.triangleCount(); ++t) {
                    const glm::vec3 a = data.positions[data.indices[3 * t]], b = data.positions[data.indices[3 * t + 1]],
                                    c = data.positions[data.indices[3 * t + 2]];
                    const glm::vec3 n = glm::normalize(glm::cross(b - a, c - a));
                    for (const glm::vec3& v : {a, b, c}) {
                        p.mesh.indices.push_back(unsigned(p.mesh.positions.size()));
                        p.mesh.positions.push_back(v);
                        p.mesh.normals.push_back(n);
                    }
                }
            }
            break;
        }
        case scene::ShapeType::Empty: throw Error(ErrorKind::Internal, "an empty has no shape");
    }
    computeAreas(p);
    return p;
}

}  // namespace keyray::render
