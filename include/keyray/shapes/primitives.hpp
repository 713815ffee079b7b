#pragma once
/// \file
/// The shape kinds built from their own numbers: sphere, box, plane, quad, disk, cylinder, and the
/// empty (no shape: an object that is only a transform, a pivot for its children). Each lists its
/// numbers once (`parameters()`: the loader and the docs use it) and builds its own prototype.

#include <keyray/shapes/geometry.hpp>

#include <tuple>

namespace keyray::shapes {

/// No shape: the object is only a transform. Not named in scene files (leave `shape` out).
struct Empty {
    static constexpr std::string_view kName = "";
    static constexpr std::string_view kDoc = "No shape: the object is a transform only, a pivot for its children.";
    static constexpr MeshSource kSource = MeshSource::None;
    static constexpr auto parameters() { return std::tuple<>(); }
    Prototype build() const { return {}; }
    double halfHeight() const { return 0; }
    bool operator==(const Empty&) const { return true; }
};

struct Sphere {
    static constexpr std::string_view kName = "sphere";
    static constexpr std::string_view kDoc = "An analytic sphere centred on the origin.";
    static constexpr MeshSource kSource = MeshSource::None;
    double radius = 0.5;
    static constexpr auto parameters() {
        return std::make_tuple(ShapeParam<Sphere, double>{"radius", ShapeParamType::Length, &Sphere::radius, "radius"});
    }
    Prototype build() const {
        Prototype p;
        p.sphere = true;
        p.radius = float(radius);
        return p;
    }
    double halfHeight() const { return radius; }
    bool operator==(const Sphere& o) const { return radius == o.radius; }
};

struct Box {
    static constexpr std::string_view kName = "box";
    static constexpr std::string_view kDoc = "An axis-aligned box centred on the origin.";
    static constexpr MeshSource kSource = MeshSource::None;
    glm::dvec3 size{1, 1, 1};
    static constexpr auto parameters() {
        return std::make_tuple(ShapeParam<Box, glm::dvec3>{"size", ShapeParamType::Size3, &Box::size, "edge lengths along x, y, z"});
    }
    Prototype build() const {
        TriangleMesh m;
        const glm::vec3 h = glm::vec3(size) * 0.5f;
        // Each face counter-clockwise seen from outside
        addQuad(m, {h.x, -h.y, -h.z}, {h.x, h.y, -h.z}, {h.x, h.y, h.z}, {h.x, -h.y, h.z}, {1, 0, 0});
        addQuad(m, {-h.x, -h.y, h.z}, {-h.x, h.y, h.z}, {-h.x, h.y, -h.z}, {-h.x, -h.y, -h.z}, {-1, 0, 0});
        addQuad(m, {-h.x, h.y, -h.z}, {-h.x, h.y, h.z}, {h.x, h.y, h.z}, {h.x, h.y, -h.z}, {0, 1, 0});
        addQuad(m, {-h.x, -h.y, h.z}, {-h.x, -h.y, -h.z}, {h.x, -h.y, -h.z}, {h.x, -h.y, h.z}, {0, -1, 0});
        addQuad(m, {h.x, -h.y, h.z}, {h.x, h.y, h.z}, {-h.x, h.y, h.z}, {-h.x, -h.y, h.z}, {0, 0, 1});
        addQuad(m, {-h.x, -h.y, -h.z}, {-h.x, h.y, -h.z}, {h.x, h.y, -h.z}, {h.x, -h.y, -h.z}, {0, 0, -1});
        return meshPrototype(std::move(m));
    }
    double halfHeight() const { return size.y / 2; }
    bool operator==(const Box& o) const { return size == o.size; }
};

/// A two-sided rectangle in XZ (normal +Y): a floor.
struct Plane {
    static constexpr std::string_view kName = "plane";
    static constexpr std::string_view kDoc = "A two-sided rectangle in XZ facing +Y, 100 x 100 unless sized: a floor.";
    static constexpr MeshSource kSource = MeshSource::None;
    glm::dvec3 size{100, 1, 100};
    static constexpr auto parameters() {
        return std::make_tuple(ShapeParam<Plane, glm::dvec3>{"size", ShapeParamType::Size2, &Plane::size, "[x, z] extent"});
    }
    Prototype build() const { return meshPrototype(quadMesh(float(size.x), float(size.z))); }
    double halfHeight() const { return 0; }
    bool operator==(const Plane& o) const { return size == o.size; }
};

struct Quad {
    static constexpr std::string_view kName = "quad";
    static constexpr std::string_view kDoc = "A two-sided rectangle in XZ facing +Y.";
    static constexpr MeshSource kSource = MeshSource::None;
    glm::dvec3 size{1, 1, 1};
    static constexpr auto parameters() {
        return std::make_tuple(ShapeParam<Quad, glm::dvec3>{"size", ShapeParamType::Size2, &Quad::size, "[x, z] extent"});
    }
    Prototype build() const { return meshPrototype(quadMesh(float(size.x), float(size.z))); }
    double halfHeight() const { return 0; }
    bool operator==(const Quad& o) const { return size == o.size; }
};

struct Disk {
    static constexpr std::string_view kName = "disk";
    static constexpr std::string_view kDoc = "A two-sided disk in XZ facing +Y.";
    static constexpr MeshSource kSource = MeshSource::None;
    double radius = 0.5;
    static constexpr auto parameters() {
        return std::make_tuple(ShapeParam<Disk, double>{"radius", ShapeParamType::Length, &Disk::radius, "radius"});
    }
    Prototype build() const {
        TriangleMesh m;
        addDisk(m, float(radius), 0, true);
        m.twoSided = true;
        return meshPrototype(std::move(m));
    }
    double halfHeight() const { return 0; }
    bool operator==(const Disk& o) const { return radius == o.radius; }
};

struct Cylinder {
    static constexpr std::string_view kName = "cylinder";
    static constexpr std::string_view kDoc = "A closed cylinder along Y, centred on the origin.";
    static constexpr MeshSource kSource = MeshSource::None;
    double radius = 0.5;
    double height = 1;
    static constexpr auto parameters() {
        return std::make_tuple(ShapeParam<Cylinder, double>{"radius", ShapeParamType::Length, &Cylinder::radius, "radius"},
                               ShapeParam<Cylinder, double>{"height", ShapeParamType::Length, &Cylinder::height, "length along Y"});
    }
    Prototype build() const {
        TriangleMesh m;
        const float r = float(radius), h = float(height) / 2;
        for (int i = 0; i < kSegments; ++i) {
            const float a = kTwoPi * float(i) / kSegments;
            const glm::vec3 n(std::cos(a), 0, std::sin(a));
            m.positions.push_back({r * n.x, -h, r * n.z});
            m.positions.push_back({r * n.x, h, r * n.z});
            m.normals.push_back(n);
            m.normals.push_back(n);
        }
        for (unsigned i = 0; i < unsigned(kSegments); ++i) {
            const unsigned j = (i + 1) % unsigned(kSegments);
            const unsigned b0 = 2 * i, t0 = 2 * i + 1, b1 = 2 * j, t1 = 2 * j + 1;
            m.indices.insert(m.indices.end(), {b0, t0, t1, b0, t1, b1});
        }
        addDisk(m, r, h, true);
        addDisk(m, r, -h, false);
        return meshPrototype(std::move(m));
    }
    double halfHeight() const { return height / 2; }
    bool operator==(const Cylinder& o) const { return radius == o.radius && height == o.height; }
};

}  // namespace keyray::shapes
