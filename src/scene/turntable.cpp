#include <keyray/scene/turntable.hpp>

#include <keyray/core/error.hpp>
#include <keyray/core/text.hpp>
#include <keyray/scene/assimp_import.hpp>
#include <keyray/scene/clips.hpp>
#include <keyray/scene/deform.hpp>
#include <keyray/scene/mesh_files.hpp>
#include <keyray/scene/snapshot.hpp>

#include <glm/geometric.hpp>
#include <glm/gtc/matrix_transform.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <iterator>
#include <filesystem>
#include <map>
#include <sstream>

namespace keyray::scene {
namespace {

std::string vec(const glm::dvec3& v) {
    return "[" + formatNumber(std::round(v.x * 1e6) / 1e6) + ", " + formatNumber(std::round(v.y * 1e6) / 1e6) + ", " +
           formatNumber(std::round(v.z * 1e6) / 1e6) + "]";
}
std::string num(double v) { return formatNumber(std::round(v * 1e6) / 1e6); }

/// Bumped whenever the generated scene changes what a frame looks like, so that old frames are never
/// taken for new ones (it is part of the frame folder's hash)
constexpr int kGeneratorVersion = 4;

/// Most points kept of the sampled vertices: past it, a sample adds its bounding box's corners only
constexpr std::size_t kMaxBoundsPoints = std::size_t(2) << 20;

bool isGltf(const std::string& ext) { return ext == ".gltf" || ext == ".glb"; }

/// The vertices of an imported model, deformed (skins, morph targets) and placed, at every frame of the
/// turn (\p seconds at \p fps, and its end) when it is animated, else at its rest pose: its bounds over
/// the whole turn. The rest pose keeps every vertex; so do the other times while the points number at
/// most kMaxBoundsPoints, then each adds the corners of its bounding box (which still holds it).
std::shared_ptr<const MeshData> sampledVertices(const std::vector<ObjectDesc>& objects, double seconds, double fps, bool animated) {
    SceneDesc scene;
    scene.objects = objects;
    auto cloud = std::make_shared<MeshData>();
    const int samples = animated ? std::max(1, int(std::ceil(seconds * fps - 1e-9))) : 0;
    std::vector<glm::vec3> points;
    for (int i = 0; i <= samples; ++i) {
        const double t = samples ? std::min(seconds, i / fps) : 0.0;
        const std::vector<glm::dmat4> world = worldTransforms(scene, t);
        points.clear();
        std::map<const Deformer*, DeformedMesh> deformed;
        for (std::size_t k = 0; k < objects.size(); ++k) {
            const auto mesh = objects[k].shape.mesh();
            if (!mesh) continue;
            const std::vector<glm::vec3>* positions = &mesh->positions;
            glm::dmat4 worldFromObject = world[k];
            if (const Deformer* d = objects[k].deformer.get()) {
                // As evaluate() places it: the deformed vertices, a skinned mesh in its space
                auto found = deformed.find(d);
                if (found == deformed.end()) found = deformed.emplace(d, deformMesh(*d, world, t)).first;
                positions = &found->second.positions;
                if (d->skin) worldFromObject = d->space >= 0 ? world[std::size_t(d->space)] : glm::dmat4(1.0);
            }
            for (const glm::vec3& p : *positions) points.push_back(glm::vec3(worldFromObject * glm::dvec4(glm::dvec3(p), 1)));
        }
        if (i == 0 || cloud->positions.size() + points.size() <= kMaxBoundsPoints) {
            cloud->positions.insert(cloud->positions.end(), points.begin(), points.end());
        } else if (!points.empty()) {
            glm::vec3 lo = points[0], hi = points[0];
            for (const glm::vec3& p : points) lo = glm::min(lo, p), hi = glm::max(hi, p);
            for (int c = 0; c < 8; ++c) cloud->positions.emplace_back(c & 1 ? hi.x : lo.x, c & 2 ? hi.y : lo.y, c & 4 ? hi.z : lo.z);
        }
    }
    cloud->defaultColor = glm::dvec3(1);  // the file's own materials: the turntable sets none
    return cloud;
}

glm::dmat4 rotationMatrix(const glm::dvec3& degrees) {
    return glm::rotate(glm::dmat4(1.0), glm::radians(degrees.z), glm::dvec3(0, 0, 1)) *
           glm::rotate(glm::dmat4(1.0), glm::radians(degrees.y), glm::dvec3(0, 1, 0)) *
           glm::rotate(glm::dmat4(1.0), glm::radians(degrees.x), glm::dvec3(1, 0, 0));
}

/// 64-bit FNV-1a: a hash that is the same in every build and on every machine
std::uint64_t fnv1a(const std::string& text) {
    std::uint64_t h = 14695981039346656037ull;
    for (unsigned char c : text) {
        h ^= c;
        h *= 1099511628211ull;
    }
    return h;
}

}  // namespace

std::string guessUpAxis(const MeshData& mesh, const std::string& formatUp, std::string& reason) {
    glm::dvec3 lo(1e300), hi(-1e300);
    for (const glm::vec3& p : mesh.positions) {
        lo = glm::min(lo, glm::dvec3(p));
        hi = glm::max(hi, glm::dvec3(p));
    }
    const glm::dvec3 extent = glm::max(hi - lo, glm::dvec3(0));
    const double size = std::max({extent.x, extent.y, extent.z});
    const std::string convention = formatUp == "z" ? "the .bpt convention (Z up)" : "the .obj convention (Y up)";
    if (mesh.positions.empty() || size <= 0) {
        reason = "an empty model: " + convention;
        return formatUp;
    }
    // 1. Resting on one of the ground planes at the origin, not on the other
    const bool restsOnY = std::abs(lo.y) <= 0.01 * size, restsOnZ = std::abs(lo.z) <= 0.01 * size;
    if (restsOnZ != restsOnY) {
        reason = restsOnZ ? "it rests on z = 0, not on y = 0" : "it rests on y = 0, not on z = 0";
        return restsOnZ ? "z" : "y";
    }
    // 2. Much taller along one axis than along the other
    if (extent.z > 1.25 * extent.y || extent.y > 1.25 * extent.z) {
        const bool z = extent.z > extent.y;
        const double ratio = z ? extent.z / std::max(extent.y, 1e-300) : extent.y / std::max(extent.z, 1e-300);
        reason = "it is " + (ratio > 1e3 ? std::string("far") : formatNumber(std::round(ratio * 100) / 100) + " times") + " taller along " +
                 (z ? "Z than along Y" : "Y than along Z");
        return z ? "z" : "y";
    }
    reason = "no evidence against " + convention;
    return formatUp;
}

TurntableModel readTurntableModel(const TurntableOptions& o) {
    const std::string ext = lowerExtension(o.model);
    TurntableModel m;
    m.patches = ext == ".bpt";
    m.imported = !m.patches && ext != ".obj";
    if (m.imported && !isGltf(ext) && !isAssimpFormat(o.model))
        throw Error(ErrorKind::Usage, o.model + ": unknown model format '" + ext + "' (use .obj, .bpt, .gltf, .glb or a format Assimp reads: .fbx, .dae, .ply, .stl, .3ds, ...)");
    static const char* const kAxes[] = {"x", "y", "z", "-x", "-y", "-z"};
    const bool known = std::find(std::begin(kAxes), std::end(kAxes), o.up) != std::end(kAxes);
    if (!o.up.empty() && o.up != "auto" && !known)
        throw Error(ErrorKind::Usage, "--up: unknown axis '" + o.up + "' (use x, y, z, -x, -y, -z or auto)");
    m.seconds = o.seconds > 0 ? o.seconds : 4;
    if (m.imported) {
        // The clip's length (morph weights and skins count: not only the nodes' channels)
        std::vector<ClipInfo> clips;
        ClipPlacement placement;
        placement.animation = o.animation;
        const std::vector<ObjectDesc> objects = importModel(o.model, "model", -1, 0, placement, &clips);
        for (const ClipInfo& clip : clips)
            if (clip.playing) m.clipSeconds = std::max(m.clipSeconds, clip.length);
        if (o.seconds <= 0 && m.clipSeconds > 0) m.seconds = m.clipSeconds;
        m.mesh = sampledVertices(objects, m.seconds, o.fps > 0 ? o.fps : 24, m.clipSeconds > 0);
        if (m.mesh->positions.empty()) throw Error(ErrorKind::Data, o.model + ": has no triangles");
    } else {
        m.mesh = m.patches ? tessellate(readBezierPatches(o.model), 4) : loadObj(o.model);
    }
    const std::string formatUp = m.patches || ext == ".stl" ? "z" : "y";
    if (o.up == "auto") {
        m.up = guessUpAxis(*m.mesh, formatUp, m.upReason);
    } else if (known) {
        m.up = o.up;
        m.upReason = "--up";
    } else {
        m.up = formatUp;
        m.upReason = "the " + ext + " convention";
    }
    return m;
}

std::string turntableFolderName(const TurntableOptions& o, const TurntableModel& model) {
    std::error_code ec;
    const auto size = std::filesystem::file_size(o.model, ec);
    const auto modified = std::filesystem::last_write_time(o.model, ec).time_since_epoch().count();
    std::ostringstream settings;
    settings << "v" << kGeneratorVersion << "|" << std::filesystem::absolute(o.model).lexically_normal().string() << "|" << size << "|"
             << modified << "|" << o.width << "x" << o.height << "|" << num(o.fps) << "|" << num(o.seconds) << "|" << o.spp << "|"
             << model.up << "|" << o.tessellation << "|" << o.animation << "|" << num(model.seconds);
    if (!o.hdri.empty())
        settings << "|" << o.hdri << "|" << std::filesystem::file_size(o.hdri, ec) << "|"
                 << std::filesystem::last_write_time(o.hdri, ec).time_since_epoch().count();
    char hash[17];
    std::snprintf(hash, sizeof hash, "%08llx", static_cast<unsigned long long>(fnv1a(settings.str()) >> 32));
    return std::filesystem::path(o.model).stem().string() + "_" + std::to_string(o.width) + "x" + std::to_string(o.height) + "_" +
           num(o.fps) + "fps_" + num(model.seconds) + "s_" + std::to_string(o.spp) + "spp_up" + model.up + "_" + hash;
}

int turntableFrames(const TurntableOptions& o, const TurntableModel& model) { return std::max(1, int(std::lround(model.seconds * o.fps))); }

std::string turntableRoundingWarning(const TurntableOptions& o, const TurntableModel& model) {
    const double exact = model.seconds * o.fps;
    const int frames = turntableFrames(o, model);
    if (std::fabs(exact - frames) < 1e-6 * std::max(1.0, exact)) return "";
    return "a turn of " + formatNumber(model.seconds) + " s" + (model.clipSeconds > 0 && model.seconds == model.clipSeconds ? " (the clip's length)" : "") +
           " at " + formatNumber(o.fps) + " fps is " + formatNumber(std::round(exact * 1000) / 1000) + " frames: it takes " +
           std::to_string(frames) + " (" + formatNumber(std::round(frames / o.fps * 10000) / 10000) +
           " s); give --seconds or --fps for a whole number of frames";
}

std::string turntableScene(const TurntableOptions& o) { return turntableScene(o, readTurntableModel(o)); }

std::string turntableScene(const TurntableOptions& o, const TurntableModel& model) {
    const bool patches = model.patches;
    const auto& mesh = model.mesh;
    const glm::dvec3 rotation = uprightRotation(model.up);

    // Bounds after turning the model upright: the ground is its lowest point, the turning axis its centre
    const glm::dmat4 upright = rotationMatrix(rotation);
    glm::dvec3 lo(1e300), hi(-1e300);
    for (const glm::vec3& p : mesh->positions) {
        const glm::dvec3 q = glm::dvec3(upright * glm::dvec4(glm::dvec3(p), 1));
        lo = glm::min(lo, q);
        hi = glm::max(hi, q);
    }
    const glm::dvec3 offset(-(lo.x + hi.x) / 2, -lo.y, -(lo.z + hi.z) / 2);
    double axisRadius = 0;
    for (const glm::vec3& p : mesh->positions) {
        const glm::dvec3 q = glm::dvec3(upright * glm::dvec4(glm::dvec3(p), 1)) + offset;
        axisRadius = std::max(axisRadius, std::hypot(q.x, q.z));
    }
    const double height = hi.y - lo.y;
    // The sphere that holds the model in every turn, about the middle of its height
    const double radius = std::max(1e-6, std::hypot(axisRadius, height / 2));
    const glm::dvec3 centre(0, height / 2, 0);

    // Frame it: the sphere fills the narrower field of view, camera 12 degrees above it
    const double fov = 30, aspect = double(o.width) / o.height;
    const double halfV = glm::radians(fov / 2), halfH = std::atan(std::tan(halfV) * aspect);
    const double distance = 1.06 * radius / std::sin(std::min(halfV, halfH));
    const double elevation = glm::radians(12.0);
    const glm::dvec3 camera = centre + distance * glm::dvec3(0, std::sin(elevation), -std::cos(elevation));
    const int frames = turntableFrames(o, model);

    // Three-point rig, in units of the model's size so the lighting looks the same at any scale
    auto around = [&](double azimuth, double up2, double dist) {
        const double a = glm::radians(azimuth), e = glm::radians(up2);
        return centre + dist * radius * glm::dvec3(std::sin(a) * std::cos(e), std::sin(e), -std::cos(a) * std::cos(e));
    };
    std::ostringstream y;
    y << "# Generated by keyray turntable " << o.model << "\n"
      << "# The model turns once on a platform (seamless: frame " << frames + 1 << " would be frame 1), lit by a\n"
      << "# key, a fill and a rim light; the camera frames the sphere holding the model in every turn.\n"
      << "keyray: 1\n"
      << "render: {resolution: [" << o.width << ", " << o.height << "], frames: [1, " << frames << "], fps: " << num(o.fps)
      << ", spp: " << o.spp << ", max_bounces: 4, seed: 0, loop: true,\n         output: \"" << o.output << "\"}\n"
      << "camera: {position: " << vec(camera) << ", look_at: " << vec(centre) << ", fov: " << num(fov) << "}\n";
    if (!o.hdri.empty()) {
        // Image-based: the map alone lights the model and shows behind it
        y << "environment: {type: map, file: \"" << o.hdri << "\", rotation: 0, intensity: 1}\n";
    } else {
        y << "environment: {type: gradient, top: [0.55, 0.6, 0.7], bottom: [0.12, 0.11, 0.1], intensity: 0.35}\n"
          << "lights:\n"
          << "  - {name: key, type: quad, position: " << vec(around(-40, 40, 3)) << ", size: [" << num(1.2 * radius) << ", " << num(1.2 * radius)
          << "], target: " << vec(centre) << ", intensity: 9}\n"
          << "  - {name: fill, type: quad, position: " << vec(around(50, 20, 3)) << ", size: [" << num(1.6 * radius) << ", " << num(1.6 * radius)
          << "], target: " << vec(centre) << ", color: [0.85, 0.9, 1], intensity: 2.5}\n"
          << "  - {name: rim, type: quad, position: " << vec(around(170, 35, 3)) << ", size: [" << num(0.8 * radius) << ", " << num(0.8 * radius)
          << "], target: " << vec(centre) << ", intensity: 10}\n";
    }
    y << "materials:\n"
      << "  model: {type: diffuse, color: [0.75, 0.72, 0.68]}\n"
      << "  ground: {type: diffuse, color: [0.5, 0.5, 0.5]}\n"
      << "objects:\n"
      << "  - name: platform   # an empty: the turning pivot\n"
      << "    rotation: {interpolation: linear, keys: [[1, [0, 0, 0]], [" << frames + 1 << ", [0, 360, 0]]]}\n"
      << "  - name: model\n"
      << "    parent: platform\n";
    if (model.imported) {
        // The file's hierarchy, materials and clip (which plays from the turn's start)
        y << "    model: " << (o.animation.empty() ? "\"" + o.model + "\"" : "{file: \"" + o.model + "\", animation: \"" + o.animation + "\"}") << "\n";
    } else {
        y << "    shape: {type: " << (patches ? "bezier_patches" : "mesh") << ", file: \"" << o.model << "\""
          << (patches ? ", tessellation: " + std::to_string(o.tessellation) : std::string(", smooth: 30")) << "}\n"
          << (mesh->defaultColor ? "" : "    material: model\n");
    }
    y
      << "    rotation: " << vec(rotation) << "\n"
      << "    position: " << vec(offset) << "\n"
      << "  - {name: ground, shape: {type: plane, size: " << num(2000 * radius) << "}, material: ground}\n";
    return y.str();
}

}  // namespace keyray::scene
