#include <keyray/scene/mesh_files.hpp>

#include <keyray/core/error.hpp>

#include <tiny_obj_loader.h>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

namespace keyray::scene {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void fail(const std::string& path, const std::string& what) { throw Error(ErrorKind::Data, path + ": " + what); }

void requireFile(const std::string& path) {
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) throw Error(ErrorKind::MissingInput, path + ": no such file");
}

bool finite(const glm::dvec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

/// Drops zero-area triangles; returns how many
std::size_t dropDegenerate(MeshData& mesh) {
    std::vector<unsigned> kept;
    kept.reserve(mesh.indices.size());
    std::size_t dropped = 0;
    for (std::size_t t = 0; t + 2 < mesh.indices.size(); t += 3) {
        const glm::vec3 a = mesh.positions[mesh.indices[t]], b = mesh.positions[mesh.indices[t + 1]], c = mesh.positions[mesh.indices[t + 2]];
        const glm::vec3 n = glm::cross(b - a, c - a);
        if (!(glm::dot(n, n) > 0) || !std::isfinite(glm::dot(n, n))) {
            ++dropped;
            continue;
        }
        kept.insert(kept.end(), {mesh.indices[t], mesh.indices[t + 1], mesh.indices[t + 2]});
    }
    mesh.indices = std::move(kept);
    return dropped;
}

// Bernstein basis and its derivative at t
std::array<double, 4> bernstein(double t) {
    const double s = 1 - t;
    return {s * s * s, 3 * t * s * s, 3 * t * t * s, t * t * t};
}
std::array<double, 4> bernsteinDerivative(double t) {
    const double s = 1 - t;
    return {-3 * s * s, 3 * s * s - 6 * t * s, 6 * t * s - 3 * t * t, 3 * t * t};
}

glm::dvec3 combine(const BezierPatch& p, const std::array<double, 4>& bu, const std::array<double, 4>& bv) {
    glm::dvec3 sum(0);
    for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 4; ++j) sum += bu[std::size_t(i)] * bv[std::size_t(j)] * p[std::size_t(4 * i + j)];
    return sum;
}

}  // namespace

/// tinyobjloader reads an unparseable or non-finite number ("nan", "1e999", "x") as 0 without a word:
/// check every number of the vertex lines first
void checkObjNumbers(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw Error(ErrorKind::MissingInput, path + ": cannot be read");
    std::string line;
    for (long number = 1; std::getline(in, line); ++number) {
        std::istringstream words(line);
        std::string keyword;
        words >> keyword;
        if (keyword != "v" && keyword != "vn" && keyword != "vt") continue;
        for (std::string word; words >> word;) {
            const char* begin = word.c_str();
            char* end = nullptr;
            const double value = std::strtod(begin, &end);
            if (end == begin || *end != '\0') fail(path + ":" + std::to_string(number), "expected a number, got '" + word + "'");
            if (!std::isfinite(value)) fail(path + ":" + std::to_string(number), "expected a finite number, got '" + word + "'");
        }
    }
}

std::shared_ptr<const MeshData> loadObj(const std::string& path) {
    requireFile(path);
    checkObjNumbers(path);
    tinyobj::attrib_t attrib;
    std::vector<tinyobj::shape_t> shapes;
    std::vector<tinyobj::material_t> materials;
    std::string warn, err;
    const std::string base = fs::path(path).parent_path().string();
    if (!tinyobj::LoadObj(&attrib, &shapes, &materials, &warn, &err, path.c_str(), base.empty() ? nullptr : (base + "/").c_str(), true))
        fail(path, err.empty() ? "cannot be read as OBJ" : err.substr(0, err.find('\n')));

    const std::size_t vertexCount = attrib.vertices.size() / 3, normalCount = attrib.normals.size() / 3;
    for (std::size_t v = 0; v < vertexCount; ++v)
        if (!finite({attrib.vertices[3 * v], attrib.vertices[3 * v + 1], attrib.vertices[3 * v + 2]}))
            fail(path, "vertex " + std::to_string(v + 1) + " has a coordinate that is not a finite number");
    for (std::size_t n = 0; n < normalCount; ++n)
        if (!finite({attrib.normals[3 * n], attrib.normals[3 * n + 1], attrib.normals[3 * n + 2]}))
            fail(path, "normal " + std::to_string(n + 1) + " has a coordinate that is not a finite number");

    auto position = [&](int i) { return glm::vec3(attrib.vertices[3 * std::size_t(i)], attrib.vertices[3 * std::size_t(i) + 1], attrib.vertices[3 * std::size_t(i) + 2]); };
    auto normal = [&](int i) { return glm::vec3(attrib.normals[3 * std::size_t(i)], attrib.normals[3 * std::size_t(i) + 1], attrib.normals[3 * std::size_t(i) + 2]); };

    // A vertex per distinct (position, normal source): a file normal, a smoothing group, or the face
    auto mesh = std::make_shared<MeshData>();
    std::map<std::tuple<int, long, long>, unsigned> vertexOf;
    std::map<std::pair<int, unsigned>, glm::vec3> smoothNormal;  // (position, group) -> area-weighted sum
    struct Corner { int position; long normalKey; long group; };
    std::vector<std::array<Corner, 3>> triangles;
    std::vector<glm::vec3> faceNormals;
    std::map<int, std::size_t> materialUse;
    std::size_t face = 0;
    for (const tinyobj::shape_t& shape : shapes) {
        const auto& m = shape.mesh;
        for (std::size_t f = 0; f < m.num_face_vertices.size(); ++f, ++face) {
            std::array<Corner, 3> tri;
            for (int k = 0; k < 3; ++k) {
                const tinyobj::index_t& idx = m.indices[3 * f + std::size_t(k)];
                if (idx.vertex_index < 0 || std::size_t(idx.vertex_index) >= vertexCount)
                    fail(path, "triangle " + std::to_string(face + 1) + ": vertex index " +
                                   std::to_string(idx.vertex_index < 0 ? idx.vertex_index : idx.vertex_index + 1) +
                                   " is out of range (the file has " + std::to_string(vertexCount) + " vertices)");
                if (idx.normal_index >= 0 && std::size_t(idx.normal_index) >= normalCount)
                    fail(path, "triangle " + std::to_string(face + 1) + ": normal index " + std::to_string(idx.normal_index + 1) +
                                   " is out of range (the file has " + std::to_string(normalCount) + " normals)");
                if (idx.normal_index < -1)
                    fail(path, "triangle " + std::to_string(face + 1) + ": normal index " + std::to_string(idx.normal_index) + " is out of range");
                const unsigned group = f < m.smoothing_group_ids.size() ? m.smoothing_group_ids[f] : 0;
                tri[std::size_t(k)] = {idx.vertex_index, idx.normal_index >= 0 ? idx.normal_index : -1, idx.normal_index >= 0 ? -1 : long(group)};
            }
            const glm::vec3 a = position(tri[0].position), b = position(tri[1].position), c = position(tri[2].position);
            const glm::vec3 n = glm::cross(b - a, c - a);
            if (!(glm::dot(n, n) > 0)) {
                ++mesh->droppedTriangles;  // degenerate
                continue;
            }
            for (Corner& corner : tri)
                if (corner.normalKey < 0 && corner.group > 0) smoothNormal[{corner.position, unsigned(corner.group)}] += n;
            triangles.push_back(tri);
            faceNormals.push_back(glm::normalize(n));
            if (f < m.material_ids.size() && m.material_ids[f] >= 0) ++materialUse[m.material_ids[f]];
        }
    }
    for (std::size_t t = 0; t < triangles.size(); ++t)
        for (const Corner& corner : triangles[t]) {
            // Face normals get a key of their own per triangle: flat shading
            const long key2 = corner.normalKey >= 0 ? -1 : corner.group > 0 ? corner.group : -2 - long(t);
            const auto key = std::make_tuple(corner.position, corner.normalKey, key2);
            auto [it, added] = vertexOf.emplace(key, unsigned(mesh->positions.size()));
            if (added) {
                mesh->positions.push_back(position(corner.position));
                glm::vec3 n = corner.normalKey >= 0 ? normal(int(corner.normalKey))
                              : corner.group > 0 ? smoothNormal[{corner.position, unsigned(corner.group)}]
                                                 : faceNormals[t];
                const float length = glm::length(n);
                mesh->normals.push_back(length > 0 ? n / length : faceNormals[t]);
            }
            mesh->indices.push_back(it->second);
        }
    if (mesh->indices.empty()) fail(path, "has no triangles");
    if (!materialUse.empty()) {
        const auto most = std::max_element(materialUse.begin(), materialUse.end(), [](auto& x, auto& y) { return x.second < y.second; });
        const tinyobj::material_t& mat = materials[std::size_t(most->first)];
        mesh->defaultColor = glm::dvec3(mat.diffuse[0], mat.diffuse[1], mat.diffuse[2]);
    }
    return mesh;
}

std::vector<BezierPatch> readBezierPatches(const std::string& path) {
    requireFile(path);
    std::ifstream in(path);
    if (!in) throw Error(ErrorKind::MissingInput, path + ": cannot be read");
    int lineNumber = 0;
    std::string line;
    auto next = [&]() -> std::istringstream {
        while (std::getline(in, line)) {
            ++lineNumber;
            if (line.find_first_not_of(" \t\r") != std::string::npos) return std::istringstream(line);
        }
        fail(path + ":" + std::to_string(lineNumber + 1), "unexpected end of file");
    };
    auto where = [&]() { return path + ":" + std::to_string(lineNumber); };
    long count = 0;
    {
        std::istringstream first = next();
        std::string rest;
        if (!(first >> count) || (first >> rest) || count < 1 || count > 100000)
            fail(where(), "expected the number of patches, got '" + line + "'");
    }
    std::vector<BezierPatch> patches(static_cast<std::size_t>(count));
    for (BezierPatch& patch : patches) {
        std::istringstream degrees = next();
        int du = 0, dv = 0;
        std::string rest;
        if (!(degrees >> du >> dv) || (degrees >> rest)) fail(where(), "expected the patch degrees '3 3', got '" + line + "'");
        if (du != 3 || dv != 3) fail(where(), "only bicubic patches are supported (degrees 3 3), got " + std::to_string(du) + " " + std::to_string(dv));
        for (glm::dvec3& point : patch) {
            std::istringstream numbers = next();
            std::vector<std::string> words;
            for (std::string w; numbers >> w;) words.push_back(w);
            if (words.size() != 3) fail(where(), "expected 3 numbers, got " + std::to_string(words.size()));
            for (int c = 0; c < 3; ++c) {
                std::size_t used = 0;
                double v = 0;
                try {
                    v = std::stod(words[std::size_t(c)], &used);
                } catch (const std::exception&) {
                    used = 0;
                }
                if (used != words[std::size_t(c)].size()) fail(where(), "expected a number, got '" + words[std::size_t(c)] + "'");
                if (!std::isfinite(v)) fail(where(), "expected a finite number, got '" + words[std::size_t(c)] + "'");
                point[c] = v;
            }
        }
    }
    return patches;
}

glm::dvec3 patchPoint(const BezierPatch& patch, double u, double v) { return combine(patch, bernstein(u), bernstein(v)); }

glm::dvec3 patchNormal(const BezierPatch& patch, double u, double v) {
    // At a degenerate point (a pole where a whole edge collapses) one derivative vanishes: step inwards
    // a little, towards the patch centre, until the cross product is meaningful
    for (double step : {0.0, 1e-6, 1e-4, 1e-3, 1e-2}) {
        const double uu = u + (0.5 - u) * step, vv = v + (0.5 - v) * step;
        const glm::dvec3 du = combine(patch, bernsteinDerivative(uu), bernstein(vv));
        const glm::dvec3 dv = combine(patch, bernstein(uu), bernsteinDerivative(vv));
        const glm::dvec3 n = glm::cross(du, dv);
        const double length = glm::length(n);
        if (length > 1e-10 * (glm::dot(du, du) + glm::dot(dv, dv) + 1e-30)) return n / length;
    }
    return glm::dvec3(0, 0, 1);
}

std::shared_ptr<const MeshData> tessellate(const std::vector<BezierPatch>& patches, int n) {
    auto mesh = std::make_shared<MeshData>();
    for (const BezierPatch& patch : patches) {
        const auto base = unsigned(mesh->positions.size());
        for (int i = 0; i <= n; ++i)
            for (int j = 0; j <= n; ++j) {
                const double u = double(i) / n, v = double(j) / n;
                mesh->positions.push_back(glm::vec3(patchPoint(patch, u, v)));
                mesh->normals.push_back(glm::vec3(patchNormal(patch, u, v)));
            }
        for (int i = 0; i < n; ++i)
            for (int j = 0; j < n; ++j) {
                const unsigned a = base + unsigned(i * (n + 1) + j), b = a + 1, c = a + unsigned(n + 1), d = c + 1;
                // counter-clockwise about du x dv
                mesh->indices.insert(mesh->indices.end(), {a, c, d, a, d, b});
            }
    }
    mesh->droppedTriangles = dropDegenerate(*mesh);  // the quads collapsed at the poles
    // The format fixes no orientation (the teapot's du x dv points inwards): orient the whole mesh so
    // that its signed volume is positive, i.e. its normals point out
    double volume = 0;
    for (std::size_t t = 0; t < mesh->indices.size(); t += 3) {
        const glm::dvec3 a = mesh->positions[mesh->indices[t]], b = mesh->positions[mesh->indices[t + 1]], c = mesh->positions[mesh->indices[t + 2]];
        volume += glm::dot(a, glm::cross(b, c)) / 6;
    }
    if (volume < 0) {
        for (std::size_t t = 0; t < mesh->indices.size(); t += 3) std::swap(mesh->indices[t + 1], mesh->indices[t + 2]);
        for (glm::vec3& normal : mesh->normals) normal = -normal;
    }
    mesh->twoSided = true;  // the teapot's spout and lid are open: both sides may be seen
    return mesh;
}

}  // namespace keyray::scene
