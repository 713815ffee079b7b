#include <keyray/scene/degenerate.hpp>

#include <keyray/core/text.hpp>
#include <keyray/scene/camera_rigs.hpp>
#include <keyray/scene/snapshot.hpp>

#include <glm/geometric.hpp>

#include <algorithm>
#include <cmath>

namespace keyray::scene {
namespace {

/// At most \p count frames of the render range, evenly spaced, the first and last included
std::vector<int> sampleFrames(const RenderSettings& r, int count) {
    const long span = long(r.lastFrame) - long(r.firstFrame);
    std::vector<int> frames;
    if (span < count) {
        for (long f = r.firstFrame; f <= r.lastFrame; ++f) frames.push_back(int(f));
        return frames;
    }
    for (int i = 0; i < count; ++i) frames.push_back(int(r.firstFrame + std::lround(double(span) * i / (count - 1))));
    return frames;
}

/// "frame 4", "frames 3-5, 9", at most 6 ranges then ", ..."
std::string frameList(const std::vector<int>& frames) {
    std::string out = frames.size() == 1 ? "frame " : "frames ";
    std::size_t ranges = 0;
    for (std::size_t i = 0; i < frames.size();) {
        std::size_t j = i;
        while (j + 1 < frames.size() && frames[j + 1] == frames[j] + 1) ++j;
        if (ranges == 6) return out + ", ...";
        out += (ranges++ ? ", " : "") + std::to_string(frames[i]) + (j > i ? "-" + std::to_string(frames[j]) : "");
        i = j + 1;
    }
    return out;
}

double largest(const glm::dvec3& v) { return std::max({std::fabs(v.x), std::fabs(v.y), std::fabs(v.z)}); }

/// The frames where \p bad holds, one entry when there are any
template <typename Bad>
void collect(const std::vector<int>& frames, const Bad& bad, const std::string& subject, const std::string& what,
             std::vector<std::string>& out) {
    std::vector<int> hits;
    for (int f : frames)
        if (bad(f)) hits.push_back(f);
    if (!hits.empty()) out.push_back(subject + ": " + frameList(hits) + ": " + what);
}

}  // namespace

std::vector<std::string> degenerateSceneWarnings(const SceneDesc& scene) {
    std::vector<std::string> out;
    const RenderSettings& r = scene.render;
    // The camera: every object's world transform per frame only when the camera follows an object
    const bool followsObject = scene.camera.lookAtObject >= 0 || (scene.camera.rig == CameraRig::Orbit && scene.camera.orbit.centerObject >= 0) ||
                               scene.camera.rig == CameraRig::Gltf;
    const std::vector<int> frames = sampleFrames(r, followsObject && scene.objects.size() > 1000 ? 200 : 2000);
    std::vector<RigPose> poses;
    const CameraDesc& c = scene.camera;
    for (int f : frames) {
        const double time = r.timeOfFrame(f);
        const std::vector<glm::dmat4> world = followsObject ? worldTransforms(scene, time) : std::vector<glm::dmat4>{};
        if (c.rig != CameraRig::Free) {
            poses.push_back(evaluateRig(scene, world, f));
            continue;
        }
        // The free camera, as evaluate() places it
        RigPose pose;
        pose.position = c.position.value(time);
        pose.target = c.lookAtObject >= 0 ? glm::dvec3(world[std::size_t(c.lookAtObject)][3]) : c.lookAt.value(time);
        pose.up = c.up.value(time);
        poses.push_back(pose);
    }
    auto pose = [&](int f) { return poses[std::size_t(std::lower_bound(frames.begin(), frames.end(), f) - frames.begin())]; };
    collect(frames, [&](int f) {
        const RigPose p = pose(f);
        return glm::length(p.target - p.position) <= 1e-9 * std::max(1.0, largest(p.position));
    }, "camera", "the camera is at its look-at point: it has no view direction", out);
    collect(frames, [&](int f) {
        const RigPose p = pose(f);
        const glm::dvec3 view = p.target - p.position;
        const double lengths = glm::length(view) * glm::length(p.up);
        return lengths > 0 && glm::length(glm::cross(view, p.up)) <= 1e-9 * lengths;
    }, "camera", "the up vector is parallel to the view direction: the camera's roll is undefined", out);
    collect(frames, [&](int f) {
        const double fov = scene.camera.fov.value(r.timeOfFrame(f));
        return !(fov > 0 && fov < 180);
    }, "camera", "the field of view leaves (0, 180) degrees between its keys: the image is flat or flipped", out);
    collect(frames, [&](int f) { return !(largest(pose(f).position) < kFarthestCoordinate); }, "camera",
            "the camera is more than " + formatNumber(kFarthestCoordinate) + " from the origin: such a frame cannot be rendered", out);

    // Objects: sizes and distances at the first frame, animated scales over the range
    const std::vector<int> scaleFrames = sampleFrames(r, 200);
    const std::vector<glm::dmat4> world = worldTransforms(scene, r.timeOfFrame(r.firstFrame));
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
        const ObjectDesc& o = scene.objects[i];
        const std::string subject = "object '" + o.name + "'";
        if (o.scale.keys().size() > 1) {
            const glm::dvec3 first = o.scale.value(r.timeOfFrame(r.firstFrame));
            collect(scaleFrames, [&](int f) {
                const glm::dvec3 s = o.scale.value(r.timeOfFrame(f));
                for (int k = 0; k < 3; ++k)
                    if (std::fabs(s[k]) < 1e-12 || (s[k] > 0) != (first[k] > 0)) return true;
                return false;
            }, subject, "its scale passes through 0: the object turns inside out", out);
        }
        if (o.shape.isEmpty()) continue;
        const glm::dvec3 position(world[i][3]);
        if (!(largest(position) < kFarthestCoordinate))
            out.push_back(subject + ": at " + formatNumber(largest(position)) + " from the origin, beyond what single-precision ray tracing resolves (" +
                          formatNumber(kFarthestCoordinate) + "): it may vanish");
        if (const auto* sphere = o.shape.as<shapes::Sphere>()) {
            const double size = sphere->radius * largest(glm::dvec3(glm::length(glm::dvec3(world[i][0])), glm::length(glm::dvec3(world[i][1])),
                                                                     glm::length(glm::dvec3(world[i][2]))));
            if (size > kFarthestCoordinate || size < kSmallestSize)
                out.push_back(subject + ": a sphere of radius " + formatNumber(size) + ", outside what single-precision ray tracing resolves (" +
                              formatNumber(kSmallestSize) + " to " + formatNumber(kFarthestCoordinate) + "): it may vanish");
        }
    }

    // Emission that a half-float EXR cannot hold (stored there as its largest value, 65504; a PNG clips
    // far below)
    const FrameSnapshot snapshot = evaluate(scene, r.firstFrame);
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
        const double brightest = largest(emission(snapshot.objects[i].material));
        if (brightest > kHalfFloatMax)
            out.push_back("object '" + scene.objects[i].name + "': emits " + formatNumber(brightest) +
                          ", more than a half-float EXR holds: such pixels are stored as 65504");
    }
    return out;
}

}  // namespace keyray::scene
