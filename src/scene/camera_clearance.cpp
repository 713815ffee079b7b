#include <keyray/scene/camera_clearance.hpp>
#include <keyray/scene/snapshot.hpp>

#include <keyray/core/text.hpp>

#include <glm/gtc/matrix_inverse.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <type_traits>

namespace keyray::scene {
namespace {

template <typename>
constexpr bool kAlwaysFalse = false;

/// A shape's object-space bounds, and whether a point is inside it (null: an open surface).
struct ShapeVolume {
    glm::dvec3 lo{0}, hi{0};
    std::function<bool(const glm::dvec3&)> inside;
};

std::optional<ShapeVolume> volumeOf(const ShapeDesc& shape) {
    return std::visit(
        [](const auto& k) -> std::optional<ShapeVolume> {
            using K = std::decay_t<decltype(k)>;
            ShapeVolume v;
            if constexpr (std::is_same_v<K, shapes::Empty>) {
                return std::nullopt;
            } else if constexpr (std::is_same_v<K, shapes::Sphere>) {
                const double r = k.radius;
                v.lo = glm::dvec3(-r), v.hi = glm::dvec3(r);
                v.inside = [r](const glm::dvec3& p) { return glm::dot(p, p) < r * r; };
            } else if constexpr (std::is_same_v<K, shapes::Box>) {
                const glm::dvec3 h = k.size / 2.0;
                v.lo = -h, v.hi = h;
                v.inside = [h](const glm::dvec3& p) { return std::fabs(p.x) < h.x && std::fabs(p.y) < h.y && std::fabs(p.z) < h.z; };
            } else if constexpr (std::is_same_v<K, shapes::Cylinder>) {
                const double r = k.radius, h = k.height / 2;
                v.lo = glm::dvec3(-r, -h, -r), v.hi = glm::dvec3(r, h, r);
                v.inside = [r, h](const glm::dvec3& p) { return p.x * p.x + p.z * p.z < r * r && std::fabs(p.y) < h; };
            } else if constexpr (std::is_same_v<K, shapes::Plane> || std::is_same_v<K, shapes::Quad>) {
                v.lo = glm::dvec3(-k.size.x / 2, 0, -k.size.z / 2), v.hi = glm::dvec3(k.size.x / 2, 0, k.size.z / 2);
            } else if constexpr (std::is_same_v<K, shapes::Disk>) {
                v.lo = glm::dvec3(-k.radius, 0, -k.radius), v.hi = glm::dvec3(k.radius, 0, k.radius);
            } else if constexpr (std::is_same_v<K, shapes::Mesh> || std::is_same_v<K, shapes::BezierPatches>) {
                if (!k.mesh || k.mesh->positions.empty()) return std::nullopt;
                v.lo = glm::dvec3(std::numeric_limits<double>::max()), v.hi = -v.lo;
                for (const glm::vec3& p : k.mesh->positions) {
                    v.lo = glm::min(v.lo, glm::dvec3(p));
                    v.hi = glm::max(v.hi, glm::dvec3(p));
                }
                if (!k.mesh->twoSided) {  // closed: inside its bounds counts as inside
                    const glm::dvec3 lo = v.lo, hi = v.hi;
                    v.inside = [lo, hi](const glm::dvec3& p) { return glm::all(glm::greaterThan(p, lo)) && glm::all(glm::lessThan(p, hi)); };
                }
            } else {
                static_assert(kAlwaysFalse<K>, "a new shape kind needs its bounds here");
            }
            return v;
        },
        shape.kind);
}

/// Distance from \p p to the world-space box around \p lo..hi transformed by \p world (0 inside it).
double distanceToWorldBounds(const glm::dmat4& world, const glm::dvec3& lo, const glm::dvec3& hi, const glm::dvec3& p) {
    glm::dvec3 wlo(std::numeric_limits<double>::max()), whi = -wlo;
    for (int c = 0; c < 8; ++c) {
        const glm::dvec3 corner(c & 1 ? hi.x : lo.x, c & 2 ? hi.y : lo.y, c & 4 ? hi.z : lo.z);
        const glm::dvec3 w(world * glm::dvec4(corner, 1));
        wlo = glm::min(wlo, w);
        whi = glm::max(whi, w);
    }
    return glm::length(glm::max(glm::dvec3(0), glm::max(wlo - p, p - whi)));
}

void addFrame(std::vector<std::pair<int, int>>& ranges, int frame) {
    if (!ranges.empty() && ranges.back().second == frame - 1) ranges.back().second = frame;
    else ranges.emplace_back(frame, frame);
}

/// "frame 5", "frames 5-9", "frames 5-9, 12"
std::string frameList(const std::vector<std::pair<int, int>>& ranges) {
    const bool several = ranges.size() > 1 || ranges.front().first != ranges.front().second;
    std::string text = several ? "frames " : "frame ";
    for (std::size_t i = 0; i < ranges.size(); ++i) {
        if (i) text += ", ";
        text += std::to_string(ranges[i].first);
        if (ranges[i].second != ranges[i].first) text += "-" + std::to_string(ranges[i].second);
    }
    return text;
}

}  // namespace

std::string CameraClearanceProblem::message(double clearance) const {
    const std::string within = "within " + formatNumber(clearance) + " of ";
    if (inside.empty()) return frameList(near) + ": the camera is " + within + "object '" + object + "'";
    std::string text = frameList(inside) + ": the camera is inside object '" + object + "'";
    if (!near.empty()) text += "; " + within + "it at " + frameList(near);
    return text;
}

std::vector<CameraClearanceProblem> checkCameraClearance(const SceneDesc& scene, double clearance) {
    const std::size_t count = scene.objects.size();
    std::vector<std::optional<ShapeVolume>> volumes(count);
    for (std::size_t i = 0; i < count; ++i) volumes[i] = volumeOf(scene.objects[i].shape);
    std::vector<std::vector<std::pair<int, int>>> inside(count), near(count);
    if (std::none_of(volumes.begin(), volumes.end(), [](const auto& v) { return v.has_value(); })) return {};
    // Every frame, within a budget of 2 million evaluations of an object, a light or the camera (about
    // 0.1 s); a longer range is checked at evenly spaced frames (frames: [1, 100000000] took 36 s per
    // object, and an empty scene with frames: [1, 94967298] 15 s under the fuzzing sanitizers)
    const long span = long(scene.render.lastFrame) - long(scene.render.firstFrame) + 1;
    const double perFrame = double(count + scene.lights.size() + 1);
    const long budget = std::max(100L, long(2e6 / perFrame));
    const long step = span <= budget ? 1 : (span + budget - 1) / budget;
    for (long f = scene.render.firstFrame; f <= scene.render.lastFrame; f += step) {
        const int frame = int(f);
        const FrameSnapshot snapshot = evaluate(scene, frame);
        const glm::dvec3 eye = snapshot.camera.position;
        for (std::size_t i = 0; i < count; ++i) {
            const ObjectState& object = snapshot.objects[i];
            if (!volumes[i] || !object.visible) continue;
            const ShapeVolume& v = *volumes[i];
            if (distanceToWorldBounds(object.worldFromObject, v.lo, v.hi, eye) > clearance) continue;
            const glm::dvec3 local(glm::inverse(object.worldFromObject) * glm::dvec4(eye, 1));
            addFrame(v.inside && v.inside(local) ? inside[i] : near[i], frame);
        }
    }
    std::vector<CameraClearanceProblem> problems;
    for (std::size_t i = 0; i < count; ++i) {
        if (inside[i].empty() && near[i].empty()) continue;
        CameraClearanceProblem p;
        p.object = scene.objects[i].name;
        p.inside = inside[i];
        p.near = near[i];
        problems.push_back(std::move(p));
    }
    return problems;
}

}  // namespace keyray::scene
