#include <keyray/scene/camera_rigs.hpp>

#include <keyray/core/math.hpp>

#include <glm/geometric.hpp>
#include <glm/gtc/constants.hpp>

#include <algorithm>
#include <cmath>

namespace keyray::scene {
namespace {

constexpr int kSamplesPerSegment = 256;
constexpr double kGravity = 9.81;  // for the coordinated-turn bank angle

glm::dvec3 orthonormalUp(const glm::dvec3& up, const glm::dvec3& tangent) {
    glm::dvec3 u = up - glm::dot(up, tangent) * tangent;
    const double length = glm::length(u);
    if (length > 1e-9) return u / length;
    // the tangent is along up: any perpendicular
    u = std::fabs(tangent.x) < 0.9 ? glm::dvec3(1, 0, 0) : glm::dvec3(0, 0, 1);
    return glm::normalize(u - glm::dot(u, tangent) * tangent);
}

/// How far the reference up follows the camera's `up` rather than the carried frame, from how far
/// \p axis (the path's tangent or the view direction) is from `up`: 1 up to 60 degrees from
/// vertical, 0 within 10 degrees of it, smooth in between.
double levelWeight(const glm::dvec3& up, const glm::dvec3& axis) {
    const double s = glm::length(glm::cross(glm::normalize(up), axis));  // sine of the angle to vertical
    const double x = std::clamp((s - 0.17) / (0.5 - 0.17), 0.0, 1.0);
    return x * x * (3 - 2 * x);
}

/// \p carried turned about \p axis towards \p up made perpendicular to it, by the fraction
/// levelWeight: the level up where the axis is well away from vertical, the carried one near it.
glm::dvec3 levelUp(const glm::dvec3& carried, const glm::dvec3& up, const glm::dvec3& axis) {
    const glm::dvec3 from = orthonormalUp(carried, axis);
    const double w = levelWeight(up, axis);
    if (w <= 0) return from;
    const glm::dvec3 to = orthonormalUp(up, axis);
    if (w >= 1) return to;
    const double angle = std::atan2(glm::dot(glm::cross(from, to), axis), glm::dot(from, to));
    const glm::dvec3 side = glm::cross(axis, from);
    return glm::normalize(std::cos(w * angle) * from + std::sin(w * angle) * side);
}

std::size_t segmentOf(const std::vector<double>& values, double v) {
    const auto it = std::upper_bound(values.begin(), values.end(), v);
    return std::size_t(std::clamp<std::ptrdiff_t>(it - values.begin() - 1, 0, std::ptrdiff_t(values.size()) - 2));
}

glm::dvec3 positionAtLength(const PathRig& path, double length) {
    const PathTable& table = *path.table;
    const double total = table.total();
    if (length <= total) return path.points.value(timeAtLength(table, std::max(0.0, length)));
    // beyond the end: straight on along the end tangent
    const double end = table.times.back();
    const glm::dvec3 tangent = path.points.sample(end).derivative;
    const double speed = glm::length(tangent);
    return path.points.value(end) + (speed > 0 ? tangent / speed : glm::dvec3(0, 0, 1)) * (length - total);
}

}  // namespace

std::shared_ptr<const PathTable> buildPathTable(const Vec3Channel& points, const glm::dvec3& up) {
    auto table = std::make_shared<PathTable>();
    const double t0 = points.firstTime(), t1 = points.lastTime();
    const std::size_t samples = std::max<std::size_t>(2, (points.keys().size() - 1) * kSamplesPerSegment + 1);
    glm::dvec3 previous = points.value(t0);
    glm::dvec3 tangent = points.sample(t0).derivative;
    tangent = glm::length(tangent) > 0 ? glm::normalize(tangent) : glm::dvec3(0, 0, 1);
    glm::dvec3 r = orthonormalUp(up, tangent);
    double length = 0;
    for (std::size_t i = 0; i < samples; ++i) {
        const double t = t1 > t0 ? t0 + (t1 - t0) * double(i) / double(samples - 1) : t0;
        const glm::dvec3 p = points.value(t);
        if (i > 0) {
            // Double reflection: carries r along the curve without twisting it
            const glm::dvec3 v1 = p - previous;
            const double c1 = glm::dot(v1, v1);
            glm::dvec3 next = points.sample(t).derivative;
            next = glm::length(next) > 0 ? glm::normalize(next) : tangent;
            if (c1 > 0) {
                const glm::dvec3 rL = r - (2 / c1) * glm::dot(v1, r) * v1;
                const glm::dvec3 tL = tangent - (2 / c1) * glm::dot(v1, tangent) * v1;
                const glm::dvec3 v2 = next - tL;
                const double c2 = glm::dot(v2, v2);
                r = c2 > 0 ? rL - (2 / c2) * glm::dot(v2, rL) * v2 : rL;
            }
            // A rotation-minimising frame alone drifts from level on a path that turns while it
            // climbs or dives (its holonomy: tens of degrees over a descending then climbing turn),
            // which reads as a tilted horizon; so it only carries the up where the path is near
            // vertical and `up` perpendicular to it is undefined or unstable
            r = levelUp(r, up, next);
            tangent = next;
            length += std::sqrt(c1);
        }
        table->times.push_back(t);
        table->lengths.push_back(length);
        table->ups.push_back(r);
        previous = p;
    }
    return table;
}

double timeAtLength(const PathTable& table, double length) {
    if (table.times.size() < 2 || table.total() <= 0) return table.times.empty() ? 0 : table.times.front();
    length = std::clamp(length, 0.0, table.total());
    const std::size_t i = segmentOf(table.lengths, length);
    const double span = table.lengths[i + 1] - table.lengths[i];
    const double f = span > 0 ? (length - table.lengths[i]) / span : 0;
    return table.times[i] + f * (table.times[i + 1] - table.times[i]);
}

double lengthAtTime(const PathTable& table, double time) {
    if (table.times.size() < 2) return 0;
    time = std::clamp(time, table.times.front(), table.times.back());
    const std::size_t i = segmentOf(table.times, time);
    const double span = table.times[i + 1] - table.times[i];
    const double f = span > 0 ? (time - table.times[i]) / span : 0;
    return table.lengths[i] + f * (table.lengths[i + 1] - table.lengths[i]);
}

glm::dvec3 upAtLength(const PathTable& table, double length) {
    if (table.ups.size() < 2) return table.ups.empty() ? glm::dvec3(0, 1, 0) : table.ups.front();
    length = std::clamp(length, 0.0, table.total());
    const std::size_t i = segmentOf(table.lengths, length);
    const double span = table.lengths[i + 1] - table.lengths[i];
    const double f = span > 0 ? (length - table.lengths[i]) / span : 0;
    return glm::normalize(glm::mix(table.ups[i], table.ups[i + 1], f));
}

double rangeProgress(const RenderSettings& render, double frame) {
    const double steps = render.lastFrame - render.firstFrame + (render.loop ? 1 : 0);
    return steps > 0 ? (frame - render.firstFrame) / steps : 0;
}

double easeInOut(double p, double ease) {
    p = std::clamp(p, 0.0, 1.0);
    ease = std::clamp(ease, 0.0, 0.5);
    if (ease <= 0) return p;
    const double peak = 1 / (1 - ease);  // the cruising speed, so that the distance adds up to 1
    if (p < ease) return peak * p * p / (2 * ease);
    if (p > 1 - ease) return 1 - peak * (1 - p) * (1 - p) / (2 * ease);
    return peak * (p - ease / 2);
}

RigPose evaluateRig(const SceneDesc& scene, const std::vector<glm::dmat4>& world, double frame) {
    const CameraDesc& c = scene.camera;
    const double time = scene.render.timeOfFrame(frame);
    auto objectPosition = [&](int index) { return glm::dvec3(world[std::size_t(index)][3]); };
    RigPose pose;
    pose.up = c.up.value(time);
    if (c.rig == CameraRig::Gltf) {
        // A glTF camera node: at its origin, looking down its -Z with its +Y up (the target one unit ahead)
        const glm::dmat4& worldFromCamera = world[std::size_t(c.gltfObject)];
        pose.position = glm::dvec3(worldFromCamera[3]);
        pose.target = pose.position + safeNormalize(-glm::dvec3(worldFromCamera[2]), glm::dvec3(0, 0, -1));
        pose.up = glm::dvec3(worldFromCamera[1]);
    } else if (c.rig == CameraRig::Orbit) {
        const OrbitRig& o = c.orbit;
        const glm::dvec3 centre = o.centerObject >= 0 ? objectPosition(o.centerObject) : o.center.value(time);
        const double angle = glm::radians(o.startAngle.value(time) + 360.0 * o.turns.value(time) * rangeProgress(scene.render, frame));
        const double radius = o.radius.value(time);
        pose.position = centre + glm::dvec3(radius * std::sin(angle), o.height.value(time), -radius * std::cos(angle));
        pose.target = centre;
    } else {
        const PathRig& p = c.path;
        const PathTable& table = *p.table;
        double length;
        if (p.constantSpeed) {
            length = easeInOut(rangeProgress(scene.render, frame), p.ease.value(time)) * table.total();
            pose.position = positionAtLength(p, length);
        } else {
            pose.position = p.points.value(time);
            length = lengthAtTime(table, time);
        }
        pose.target = positionAtLength(p, length + std::max(1e-3, p.lookAhead.value(time)));
        // Level about the view direction itself (the look-ahead point is off the tangent in turns),
        // so the roll below is the whole angle between the camera's up and the level up
        const glm::dvec3 forward = pose.target - pose.position;
        pose.up = upAtLength(table, length);
        if (glm::length(forward) > 0) pose.up = levelUp(pose.up, c.up.value(time), glm::normalize(forward));
        // Bank like an aircraft in a coordinated turn, tan(roll) = v^2 k / g, bounded
        const double delta = std::max(1e-3, 0.01 * table.total());
        const glm::dvec3 a = positionAtLength(p, length - delta), m = positionAtLength(p, length), b = positionAtLength(p, length + delta);
        const glm::dvec3 t1 = m - a, t2 = b - m;
        if (glm::length(t1) > 0 && glm::length(t2) > 0) {
            const glm::dvec3 turn = glm::cross(glm::normalize(t1), glm::normalize(t2));
            const double curvature = glm::dot(turn, pose.up) / delta;  // signed, about up
            const double dt = 1.0 / scene.render.fps;
            const double speed = p.constantSpeed
                                     ? glm::length(positionAtLength(p, easeInOut(rangeProgress(scene.render, frame + 0.5), p.ease.value(time)) * table.total()) -
                                                   positionAtLength(p, easeInOut(rangeProgress(scene.render, frame - 0.5), p.ease.value(time)) * table.total())) / dt
                                     : glm::length(p.points.sample(time).derivative);
            const double limit = glm::radians(std::clamp(p.bank.value(time), 0.0, 89.0));
            pose.roll = std::clamp(std::atan(speed * speed * curvature / kGravity), -limit, limit);
        }
    }
    if (c.lookAtGiven) pose.target = c.lookAtObject >= 0 ? objectPosition(c.lookAtObject) : c.lookAt.value(time);
    return pose;
}

}  // namespace keyray::scene
