#include <keyray/scene/mesh_files.hpp>

#include <keyray/core/error.hpp>
#include <keyray/core/paths.hpp>
#include <keyray/core/text.hpp>

#include <tiny_obj_loader.h>

#include <glm/geometric.hpp>

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <numeric>
#include <optional>
#include <sstream>
#include <string_view>
#include <thread>

namespace keyray::scene {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void fail(const std::string& path, const std::string& what) { throw Error(ErrorKind::Data, path + ": " + what); }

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

namespace {

using Clock = std::chrono::steady_clock;

bool space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

std::string readWhole(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(ErrorKind::MissingInput, path + ": cannot be read");
    std::string text;
    in.seekg(0, std::ios::end);
    const std::streamoff size = in.tellg();
    in.seekg(0, std::ios::beg);
    if (size > 0) {
        text.resize(std::size_t(size));
        if (!in.read(text.data(), size)) throw Error(ErrorKind::Io, path + ": cannot be read to the end");
    }
    return text;
}

/// A number without exponent ("-0.25", "3.", ".5"), short enough to be finite: what exporters write,
/// checked without strtod's cost
bool plainDecimal(const char* begin, const char* end) {
    const char* p = begin;
    if (p < end && (*p == '-' || *p == '+')) ++p;
    std::size_t digits = 0;
    bool point = false;
    for (; p < end; ++p) {
        if (*p >= '0' && *p <= '9') ++digits;
        else if (*p == '.' && !point) point = true;
        else return false;
    }
    return digits > 0 && end - begin < 300;
}

/// tinyobjloader reads an unparseable or non-finite number ("nan", "1e999", "x") as 0 without a word:
/// check every number of the vertex lines first. Counts the triangles the faces will fan into.
std::size_t checkObjNumbers(const std::string& path, const std::string& text) {
    std::size_t triangles = 0;
    const char* p = text.c_str();
    const char* const end = p + text.size();
    for (long number = 1; p < end; ++number) {
        const char* eol = static_cast<const char*>(std::memchr(p, '\n', std::size_t(end - p)));
        if (!eol) eol = end;
        while (p < eol && space(*p)) ++p;
        const char* keyword = p;
        while (p < eol && !space(*p)) ++p;
        const std::string_view word(keyword, std::size_t(p - keyword));
        if (word == "f") {
            std::size_t corners = 0;
            for (;;) {
                while (p < eol && space(*p)) ++p;
                if (p == eol) break;
                ++corners;
                while (p < eol && !space(*p)) ++p;
            }
            if (corners > 2) triangles += corners - 2;
        } else if (word == "v" || word == "vn" || word == "vt") {
            for (;;) {
                while (p < eol && space(*p)) ++p;
                if (p == eol) break;
                const char* begin = p;
                while (p < eol && !space(*p)) ++p;
                if (plainDecimal(begin, p)) continue;
                // strtod stops at the white space or line end after the word at the latest
                char* stop = nullptr;
                const double value = std::strtod(begin, &stop);
                if (stop != p) fail(path + ":" + std::to_string(number), "expected a number, got " + excerpt(std::string_view(begin, std::size_t(p - begin))));
                if (!std::isfinite(value))
                    fail(path + ":" + std::to_string(number), "expected a finite number, got " + excerpt(std::string_view(begin, std::size_t(p - begin))));
            }
        }
        p = eol + 1;
    }
    return triangles;
}

std::string triangleCount(std::size_t n) {
    char text[32];
    if (n >= 100'000) std::snprintf(text, sizeof text, "%.1f M", double(n) / 1e6);
    else std::snprintf(text, sizeof text, "%zu", n);
    return text;
}

/// Reports one file's progress as LoadProgress asks, as a fraction of the whole load
class Reporter {
public:
    Reporter(const LoadProgress& how, const std::string& path)
        : how_(how), out_(how.out ? *how.out : std::cerr), name_(fs::path(path).filename().string()), start_(Clock::now()) {}
    Reporter(const Reporter&) = delete;
    Reporter& operator=(const Reporter&) = delete;
    ~Reporter() {
        if (printed_ && how_.terminal && !finished_) out_ << std::endl;  // an error follows on a line of its own
    }

    void triangles(std::size_t n) { triangles_ = n; }  ///< from the pre-scan's thread: nothing is shown before

    void at(double fraction) {
        if (how_.when == LoadProgress::When::Never || triangles_ == 0) return;
        if (how_.when == LoadProgress::When::Auto && (!how_.terminal || seconds(Clock::now() - start_) < how_.delay)) return;
        const int percent = std::clamp(int(fraction * 100), 0, 100);
        if (printed_ && (how_.terminal ? percent == percent_ : percent / 10 == percent_ / 10)) return;
        percent_ = percent;
        printed_ = true;
        const std::string line = "reading " + name_ + ": " + triangleCount(triangles_) + " triangles, " + std::to_string(percent) + " %";
        if (how_.terminal) out_ << '\r' << line << std::flush;
        else out_ << line << std::endl;
    }

    void finish() {
        at(1.0);
        if (printed_ && how_.terminal) out_ << std::endl;
        finished_ = true;
    }

private:
    static double seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }
    const LoadProgress& how_;
    std::ostream& out_;
    std::string name_;
    Clock::time_point start_;
    std::atomic<std::size_t> triangles_{0};
    int percent_ = -1;
    bool printed_ = false, finished_ = false;
};

/// The file's bytes as a stream for tinyobjloader, in chunks, reporting how far it has read
class ProgressBuffer : public std::streambuf {
public:
    ProgressBuffer(std::string& text, std::function<void(double)> report) : text_(text), report_(std::move(report)) {}

protected:
    int_type underflow() override {
        if (gptr() < egptr()) return traits_type::to_int_type(*gptr());
        if (next_ >= text_.size()) return traits_type::eof();
        const std::size_t n = std::min(kChunk, text_.size() - next_);
        char* begin = text_.data() + next_;
        setg(begin, begin, begin + n);
        next_ += n;
        report_(double(next_) / double(text_.size()));
        return traits_type::to_int_type(*begin);
    }

private:
    static constexpr std::size_t kChunk = std::size_t(1) << 20;
    std::string& text_;
    std::function<void(double)> report_;
    std::size_t next_ = 0;
};

// How the load's time divides between parsing and building, for the progress (measured on a 1 M
// triangle sphere)
constexpr double kParsed = 0.75;

/// An OBJ's material libraries (`mtllib`), each resolved by resolveModelReference: inside the model's
/// folder tree, a regular file (not `../../dev/zero`), or the first refusal is kept for after the parse
class ContainedMaterialReader : public tinyobj::MaterialReader {
public:
    explicit ContainedMaterialReader(const std::string& model) : model_(model) {}

    bool operator()(const std::string& name, std::vector<tinyobj::material_t>* materials, std::map<std::string, int>* names,
                    std::string* warn, std::string* err) override {
        if (error) return false;
        try {
            std::ifstream in(resolveModelReference(model_, name, "material library"));
            tinyobj::LoadMtl(names, materials, &in, warn, err);
            return true;
        } catch (const Error& e) {
            error = e;
            return false;
        }
    }

    std::optional<Error> error;

private:
    std::string model_;
};

/// Union-find over the few corners around one vertex
unsigned root(std::vector<unsigned>& parent, unsigned i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
}

}  // namespace

namespace {

using shapes::FileMaterial;

/// An .mtl material in the pbr kind's numbers (docs/scene-format.md, "Mesh files").
FileMaterial fileMaterial(const tinyobj::material_t& m) {
    auto number = [](tinyobj::real_t v, double lo, double hi, double otherwise) { return std::isfinite(v) ? std::clamp(double(v), lo, hi) : otherwise; };
    auto rgb = [&](const tinyobj::real_t* c, double hi) { return glm::dvec3(number(c[0], 0, hi, 0), number(c[1], 0, hi, 0), number(c[2], 0, hi, 0)); };
    FileMaterial f;
    f.name = m.name;
    f.baseColor = rgb(m.diffuse, 1);
    // Ks: the dielectric's F0 = 0.08 mean(Ks) (Blender's "specular" = mean(Ks), F0 = 0.08 specular), as an ior
    const glm::dvec3 ks = rgb(m.specular, 1);
    f.ior = iorOfSpecular(ks);
    f.roughness = roughnessOfShininess(number(m.shininess, 0, 1e6, 1));
    // The PBR extension's Pr and Pm, when the file uses them (tinyobjloader reads 0 when absent)
    if (m.roughness > 0 || m.metallic > 0) {
        f.roughness = number(m.roughness, 0, 1, 0.5);
        f.metallic = number(m.metallic, 0, 1, 0);
    }
    f.emission = rgb(m.emission, 1e9);
    f.opacity = number(m.dissolve, 0, 1, 1);
    if (m.illum == 5) {  // a mirror, tinted by Ks
        f.metallic = 1;
        f.roughness = 0;
        f.baseColor = ks == glm::dvec3(0) ? glm::dvec3(1) : ks;
    } else if (m.illum == 7) {  // glass: refraction with Ni, tinted by Tf
        const glm::dvec3 tf = rgb(m.transmittance, 1);
        f.metallic = 0;
        f.roughness = 0;
        f.transmission = 1;
        f.ior = number(m.ior, 1, 10, 1.5);
        f.baseColor = tf == glm::dvec3(0) ? glm::dvec3(1) : tf;
    }
    return f;
}

/// A file's texture: resolved against the model's folder (the one rule), and there (MissingInput).
TextureRef mtlTexture(const std::string& path, const tinyobj::material_t& mat, const std::string& key, const std::string& name,
                      TextureColorSpace space) {
    TextureRef ref;
    ref.path = resolveModelTexture(path, name, "material '" + mat.name + "' " + key);
    ref.colorSpace = space;
    ref.where = path + ": material '" + mat.name + "' " + key + " " + name;
    return ref;
}

/// The textures of an .mtl material, in the pbr kind's parameter names: map_Kd the base colour, map_Ke
/// the emission, map_d a cut-out, norm (or bump) the normal map.
MaterialTextures mtlTextures(const std::string& path, const tinyobj::material_t& mat) {
    MaterialTextures textures;
    if (!mat.diffuse_texname.empty()) textures.params.push_back({"base_color", mtlTexture(path, mat, "map_Kd", mat.diffuse_texname, TextureColorSpace::Srgb)});
    if (!mat.emissive_texname.empty()) textures.params.push_back({"emission", mtlTexture(path, mat, "map_Ke", mat.emissive_texname, TextureColorSpace::Srgb)});
    // `map_d` makes a cut-out (alpha below 1/2 is not there; its grey value x `d`); `d` < 1 (or `Tr` > 0)
    // alone a uniform coverage, by stochastic transparency
    if (!mat.alpha_texname.empty()) {
        textures.alpha.mode = AlphaMode::Mask;
        textures.alpha.factor = std::clamp(double(mat.dissolve), 0.0, 1.0);
        textures.alpha.texture = mtlTexture(path, mat, "map_d", mat.alpha_texname, TextureColorSpace::Linear);  // channel 0: grey
    } else if (mat.dissolve < 1) {
        textures.alpha.mode = AlphaMode::Blend;
        textures.alpha.factor = std::clamp(double(mat.dissolve), 0.0, 1.0);
    }
    // `norm` is a tangent-space normal map; so is `bump` here, as Blender's exporter writes its normal
    // maps there (a true height map read this way shades wrongly: convert it to a normal map)
    const bool norm = !mat.normal_texname.empty();
    if (norm || !mat.bump_texname.empty()) {
        NormalMap map;
        map.texture = mtlTexture(path, mat, norm ? "norm" : "bump", norm ? mat.normal_texname : mat.bump_texname, TextureColorSpace::Linear);
        const float bm = norm ? mat.normal_texopt.bump_multiplier : mat.bump_texopt.bump_multiplier;
        map.scale = bm > 0 ? double(bm) : 1.0;
        textures.normalMap = map;
    }
    return textures;
}

/// The triangles of \p whole whose material is \p id, as a mesh of their own.
std::shared_ptr<const MeshData> trianglesWith(const MeshData& whole, const std::vector<int>& materialOf, int id) {
    auto part = std::make_shared<MeshData>();
    part->twoSided = whole.twoSided;
    std::vector<unsigned> vertexOf(whole.positions.size(), ~0u);
    for (std::size_t t = 0; t < materialOf.size(); ++t) {
        if (materialOf[t] != id) continue;
        for (std::size_t k = 0; k < 3; ++k) {
            const unsigned v = whole.indices[3 * t + k];
            if (vertexOf[v] == ~0u) {
                vertexOf[v] = unsigned(part->positions.size());
                part->positions.push_back(whole.positions[v]);
                if (!whole.normals.empty()) part->normals.push_back(whole.normals[v]);
                part->attributes.appendFrom(whole.attributes, v);
            }
            part->indices.push_back(vertexOf[v]);
        }
    }
    return part;
}

}  // namespace

LoadProgress progressFromEnvironment() {
    LoadProgress progress;
    const char* value = std::getenv("KEYRAY_PROGRESS");
    const std::string when = value ? value : "";
    progress.when = when == "0" ? LoadProgress::When::Never : when == "1" ? LoadProgress::When::Always : LoadProgress::When::Auto;
    progress.terminal = isatty(STDERR_FILENO) != 0;
    return progress;
}

std::shared_ptr<const MeshData> loadObj(const std::string& path, const shapes::Smoothing& smoothing, const LoadProgress& progress) {
    requireReadableFile(path);
    std::string text = readWhole(path);
    Reporter report(progress, path);

    // The pre-scan runs beside tinyobjloader's parse (the text is only read by both); its errors come
    // first, as if it had run before
    std::exception_ptr scanError;
    std::optional<Error> materialError;
    std::thread scan([&] {
        try {
            report.triangles(checkObjNumbers(path, text));
        } catch (...) {
            scanError = std::current_exception();
        }
    });
    tinyobj::attrib_t attrib;
    std::vector<tinyobj::shape_t> shapes;
    std::vector<tinyobj::material_t> materials;
    std::string warn, err;
    bool parsed = false;
    try {
        ProgressBuffer buffer(text, [&](double f) { report.at(kParsed * f); });
        std::istream in(&buffer);
        ContainedMaterialReader materialReader(path);
        parsed = tinyobj::LoadObj(&attrib, &shapes, &materials, &warn, &err, &in, &materialReader, true);
        if (materialReader.error) materialError = *materialReader.error;
    } catch (...) {
        scan.join();
        throw;
    }
    scan.join();
    if (scanError) std::rethrow_exception(scanError);
    if (materialError) throw *materialError;
    if (!parsed) fail(path, err.empty() ? "cannot be read as OBJ" : err.substr(0, err.find('\n')));
    std::string().swap(text);

    const std::size_t vertexCount = attrib.vertices.size() / 3, normalCount = attrib.normals.size() / 3, texcoordCount = attrib.texcoords.size() / 2;
    for (std::size_t v = 0; v < vertexCount; ++v)
        if (!finite({attrib.vertices[3 * v], attrib.vertices[3 * v + 1], attrib.vertices[3 * v + 2]}))
            fail(path, "vertex " + std::to_string(v + 1) + " has a coordinate that is not a finite number");
    for (std::size_t n = 0; n < normalCount; ++n)
        if (!finite({attrib.normals[3 * n], attrib.normals[3 * n + 1], attrib.normals[3 * n + 2]}))
            fail(path, "normal " + std::to_string(n + 1) + " has a coordinate that is not a finite number");

    auto position = [&](int i) { return glm::vec3(attrib.vertices[3 * std::size_t(i)], attrib.vertices[3 * std::size_t(i) + 1], attrib.vertices[3 * std::size_t(i) + 2]); };
    auto normal = [&](int i) { return glm::vec3(attrib.normals[3 * std::size_t(i)], attrib.normals[3 * std::size_t(i) + 1], attrib.normals[3 * std::size_t(i) + 2]); };

    // The triangles kept (degenerate ones dropped): per corner its position and file normal (-1: none),
    // per triangle its smoothing group and its normal times twice its area
    auto mesh = std::make_shared<MeshData>();
    std::vector<int> cornerPosition, cornerNormal, cornerTexcoord;
    std::vector<unsigned> groupOf;
    std::vector<glm::vec3> areaNormal;
    std::size_t faces = 0;
    for (const tinyobj::shape_t& shape : shapes) faces += shape.mesh.num_face_vertices.size();
    cornerPosition.reserve(3 * faces);
    cornerNormal.reserve(3 * faces);
    if (texcoordCount > 0) cornerTexcoord.reserve(3 * faces);
    groupOf.reserve(faces);
    areaNormal.reserve(faces);
    std::vector<std::size_t> materialUse(materials.size(), 0);
    std::vector<int> materialOf;  // per kept triangle: its .mtl material, or -1
    materialOf.reserve(faces);
    std::size_t face = 0;
    for (const tinyobj::shape_t& shape : shapes) {
        const auto& m = shape.mesh;
        for (std::size_t f = 0; f < m.num_face_vertices.size(); ++f, ++face) {
            int positions[3];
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
                if (idx.texcoord_index < -1 || (idx.texcoord_index >= 0 && std::size_t(idx.texcoord_index) >= texcoordCount))
                    fail(path, "triangle " + std::to_string(face + 1) + ": texture coordinate index " +
                                   std::to_string(idx.texcoord_index < 0 ? idx.texcoord_index : idx.texcoord_index + 1) +
                                   " is out of range (the file has " + std::to_string(texcoordCount) + " texture coordinates)");
                positions[k] = idx.vertex_index;
            }
            const glm::vec3 a = position(positions[0]), b = position(positions[1]), c = position(positions[2]);
            const glm::vec3 n = glm::cross(b - a, c - a);
            if (!(glm::dot(n, n) > 0) || !std::isfinite(glm::dot(n, n))) {
                ++mesh->droppedTriangles;  // degenerate
                continue;
            }
            for (int k = 0; k < 3; ++k) {
                cornerPosition.push_back(positions[k]);
                cornerNormal.push_back(m.indices[3 * f + std::size_t(k)].normal_index);
                if (texcoordCount > 0) cornerTexcoord.push_back(m.indices[3 * f + std::size_t(k)].texcoord_index);
            }
            groupOf.push_back(f < m.smoothing_group_ids.size() ? m.smoothing_group_ids[f] : 0);
            areaNormal.push_back(n);
            const bool hasMaterial = f < m.material_ids.size() && m.material_ids[f] >= 0 && std::size_t(m.material_ids[f]) < materials.size();
            if (hasMaterial) ++materialUse[std::size_t(m.material_ids[f])];
            materialOf.push_back(hasMaterial ? m.material_ids[f] : -1);
        }
    }
    const std::size_t triangles = groupOf.size();
    if (triangles == 0) fail(path, "has no triangles");
    shapes.clear();

    // Which edges are smooth: in a file with smoothing groups, those between two faces of one group;
    // in a file without, all of them when smoothing is on; and of those, the ones whose faces meet at
    // no more than the smoothing angle
    const bool fileGroups = std::any_of(groupOf.begin(), groupOf.end(), [](unsigned g) { return g > 0; });
    const double limit = smoothing.on ? smoothing.angle : 180;
    const float minCosine = limit >= 180 ? -2.0f : float(std::cos(limit * kPi / 180));
    auto smoothFace = [&](std::size_t t) { return fileGroups ? groupOf[t] > 0 : smoothing.on; };
    std::vector<glm::vec3> unitNormal(triangles);
    for (std::size_t t = 0; t < triangles; ++t) unitNormal[t] = glm::normalize(areaNormal[t]);

    // The corners around each position
    std::vector<unsigned> first(vertexCount + 1, 0);
    for (int p : cornerPosition) ++first[std::size_t(p) + 1];
    for (std::size_t v = 0; v < vertexCount; ++v) first[v + 1] += first[v];
    std::vector<unsigned> around(cornerPosition.size());
    {
        std::vector<unsigned> next(first.begin(), first.end() - 1);
        for (std::size_t c = 0; c < cornerPosition.size(); ++c) around[next[std::size_t(cornerPosition[c])]++] = unsigned(c);
    }

    // A vertex per position and file normal; per fan of corners joined by smooth edges, with the
    // area-weighted mean of their faces' normals; else per corner, with its face's normal (flat)
    mesh->indices.resize(cornerPosition.size());
    mesh->positions.reserve(cornerPosition.size());
    mesh->normals.reserve(cornerPosition.size());
    struct Neighbour {
        int position;    ///< the other end of an edge from this vertex
        bool outgoing;   ///< the edge leaves this vertex in its triangle's winding
        bool joinable;   ///< the corner has no file normal and its face may be smoothed
        unsigned slot;   ///< the corner, in this vertex's list
        bool operator<(const Neighbour& o) const { return position != o.position ? position < o.position : outgoing < o.outgoing; }
    };
    std::vector<Neighbour> edges;
    std::vector<unsigned> parent;
    std::vector<glm::vec3> sum;
    std::vector<std::pair<std::pair<int, int>, unsigned>> withNormal;  // ((file normal, texture coordinate), slot)
    struct FanVertex {
        unsigned root;
        int texcoord;
        unsigned vertex;
    };
    std::vector<FanVertex> fanVertices;  // a smooth fan's vertex per texture coordinate (UV seams split it)
    // Texture coordinates per corner (-1: none), flipped to glTF's convention (v down the image)
    auto texcoordOf = [&](unsigned corner) { return cornerTexcoord.empty() ? -1 : cornerTexcoord[corner]; };
    auto addVertex = [&](int p, const glm::vec3& n, int texcoord) {
        mesh->positions.push_back(position(p));
        mesh->normals.push_back(n);
        if (texcoordCount > 0)
            mesh->attributes.uv[0].push_back(texcoord < 0 ? glm::vec2(0) : glm::vec2(attrib.texcoords[2 * std::size_t(texcoord)], 1 - attrib.texcoords[2 * std::size_t(texcoord) + 1]));
        return unsigned(mesh->positions.size() - 1);
    };
    for (std::size_t v = 0; v < vertexCount; ++v) {
        if ((v & 0xffff) == 0) report.at(kParsed + (1 - kParsed) * double(v) / double(vertexCount));
        const unsigned* corners = around.data() + first[v];
        const unsigned count = first[v + 1] - first[v];
        if (count == 0) continue;
        parent.resize(count);
        std::iota(parent.begin(), parent.end(), 0u);
        edges.clear();
        withNormal.clear();
        for (unsigned i = 0; i < count; ++i) {
            const unsigned c = corners[i], t = c / 3, k = c % 3;
            if (cornerNormal[c] >= 0) withNormal.push_back({{cornerNormal[c], texcoordOf(c)}, i});
            const bool joinable = cornerNormal[c] < 0 && smoothFace(t);
            edges.push_back({cornerPosition[3 * t + (k + 1) % 3], true, joinable, i});
            edges.push_back({cornerPosition[3 * t + (k + 2) % 3], false, joinable, i});
        }
        // An edge joins two corners when exactly two faces share it, wound the same way round
        std::sort(edges.begin(), edges.end());
        for (std::size_t e = 0; e < edges.size();) {
            std::size_t run = e + 1;
            while (run < edges.size() && edges[run].position == edges[e].position) ++run;
            if (run - e == 2 && !edges[e].outgoing && edges[e + 1].outgoing && edges[e].joinable && edges[e + 1].joinable) {
                const unsigned i = edges[e].slot, j = edges[e + 1].slot, ti = corners[i] / 3, tj = corners[j] / 3;
                if (groupOf[ti] == groupOf[tj] && glm::dot(unitNormal[ti], unitNormal[tj]) >= minCosine)
                    parent[root(parent, i)] = root(parent, j);
            }
            e = run;
        }
        std::sort(withNormal.begin(), withNormal.end());
        for (std::size_t w = 0; w < withNormal.size(); ++w) {
            const unsigned vertex = w > 0 && withNormal[w].first == withNormal[w - 1].first
                                        ? mesh->indices[corners[withNormal[w - 1].second]]
                                        : addVertex(int(v), glm::normalize(normal(withNormal[w].first.first)), withNormal[w].first.second);
            mesh->indices[corners[withNormal[w].second]] = vertex;
        }
        sum.assign(count, glm::vec3(0));
        fanVertices.clear();
        for (unsigned i = 0; i < count; ++i)
            if (cornerNormal[corners[i]] < 0) sum[root(parent, i)] += areaNormal[corners[i] / 3];
        for (unsigned i = 0; i < count; ++i) {
            const unsigned c = corners[i];
            if (cornerNormal[c] >= 0) continue;
            const unsigned r = root(parent, i);
            const float length = glm::length(sum[r]);
            if (!(length > 0)) {
                mesh->indices[c] = addVertex(int(v), unitNormal[c / 3], texcoordOf(c));  // the fan's normals cancel out
                continue;
            }
            const auto found = std::find_if(fanVertices.begin(), fanVertices.end(), [&](const FanVertex& f) { return f.root == r && f.texcoord == texcoordOf(c); });
            if (found != fanVertices.end()) {
                mesh->indices[c] = found->vertex;
                continue;
            }
            fanVertices.push_back({r, texcoordOf(c), addVertex(int(v), sum[r] / length, texcoordOf(c))});
            mesh->indices[c] = fanVertices.back().vertex;
        }
    }
    // A zero-length file normal: the face's
    for (std::size_t c = 0; c < mesh->indices.size(); ++c) {
        glm::vec3& n = mesh->normals[mesh->indices[c]];
        if (!std::isfinite(n.x) || !std::isfinite(n.y) || !std::isfinite(n.z)) n = unitNormal[c / 3];
    }

    const auto most = std::max_element(materialUse.begin(), materialUse.end());
    if (most != materialUse.end() && *most > 0) {
        const tinyobj::material_t& mat = materials[std::size_t(most - materialUse.begin())];
        mesh->defaultColor = glm::dvec3(mat.diffuse[0], mat.diffuse[1], mat.diffuse[2]);
    }
    // The materials: the file's one, or a part per material
    std::vector<int> used;
    for (int id : materialOf)
        if (std::find(used.begin(), used.end(), id) == used.end()) used.push_back(id);
    auto materialOfId = [&](int id) -> std::optional<FileMaterial> {
        if (id < 0) return std::nullopt;
        FileMaterial material = fileMaterial(materials[std::size_t(id)]);
        material.textures = mtlTextures(path, materials[std::size_t(id)]);
        // map_Ke with no Ke: the texture is the emission (a factor of 0 would hide it)
        if (!materials[std::size_t(id)].emissive_texname.empty() && material.emission == glm::dvec3(0)) material.emission = glm::dvec3(1);
        return material;
    };
    if (used.size() == 1) mesh->material = materialOfId(used[0]);
    else
        for (int id : used) mesh->parts.push_back({materialOfId(id), trianglesWith(*mesh, materialOf, id)});
    report.finish();
    return mesh;
}

double iorOfSpecular(const glm::dvec3& ks) {
    const double sqrtF0 = std::sqrt(0.08 * (ks.x + ks.y + ks.z) / 3);
    return (1 + sqrtF0) / (1 - sqrtF0);
}

// The Phong exponent whose lobe is as wide as GGX alpha = sqrt(2 / (Ns + 2)) (Walter et al. 2007)
double roughnessOfShininess(double ns) { return std::sqrt(std::sqrt(2 / (ns + 2))); }

materials::Pbr pbrMaterial(const shapes::FileMaterial& material) {
    materials::Pbr pbr;
    pbr.baseColor = ColorChannel(material.baseColor);
    pbr.metallic = ScalarChannel(material.metallic);
    pbr.roughness = ScalarChannel(material.roughness);
    pbr.emission = ColorChannel(material.emission);
    pbr.transmission = ScalarChannel(material.transmission);
    pbr.ior = ScalarChannel(material.ior);
    return pbr;
}

std::vector<ObjectDesc> splitByMaterial(ObjectDesc& object, int index) {
    const auto* shape = object.shape.as<shapes::Mesh>();
    const std::shared_ptr<const MeshData> whole = object.shape.mesh();
    if (!shape || !whole) return {};
    const shapes::Mesh original = *shape;
    std::vector<ObjectDesc> children;
    for (std::size_t i = 0; i < whole->parts.size(); ++i) {
        const shapes::MeshPart& part = whole->parts[i];
        const std::string name = part.material ? part.material->name : "default";
        shapes::Mesh piece = original;
        piece.file = original.file + "#" + name;  // a shape of its own: equal only to the same part
        piece.mesh = part.mesh;
        MaterialDesc material;
        if (part.material) {
            material.kind = pbrMaterial(*part.material);
            material.textures = part.material->textures;
        }
        if (i == 0) {
            object.shape.kind = piece;
            object.material = material;
            continue;
        }
        ObjectDesc child;
        child.name = object.name + "#" + name;
        child.shape.kind = piece;
        child.material = material;
        child.parent = index;
        children.push_back(std::move(child));
    }
    return children;
}

constexpr long kMaxPatches = 100'000;

std::vector<BezierPatch> readBezierPatches(const std::string& path) {
    requireReadableFile(path);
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
        if (!(first >> count) || (first >> rest) || count < 1 || count > kMaxPatches)
            fail(where(), "expected the number of patches (1 to " + std::to_string(kMaxPatches) + "), got " + excerpt(line));
    }
    std::vector<BezierPatch> patches(static_cast<std::size_t>(count));
    for (BezierPatch& patch : patches) {
        std::istringstream degrees = next();
        int du = 0, dv = 0;
        std::string rest;
        if (!(degrees >> du >> dv) || (degrees >> rest)) fail(where(), "expected the patch degrees '3 3', got " + excerpt(line));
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
                if (used != words[std::size_t(c)].size()) fail(where(), "expected a number, got " + excerpt(words[std::size_t(c)]));
                if (!std::isfinite(v)) fail(where(), "expected a finite number, got " + excerpt(words[std::size_t(c)]));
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
