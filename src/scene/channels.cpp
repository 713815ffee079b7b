#include <keyray/scene/camera_rigs.hpp>
#include <keyray/scene/channels.hpp>
#include <keyray/scene/snapshot.hpp>

#include <glm/trigonometric.hpp>

#include <algorithm>

namespace keyray::scene {
namespace {

std::vector<double> components(double v) { return {v}; }
std::vector<double> components(const glm::dvec2& v) { return {v.x, v.y}; }
std::vector<double> components(const glm::dvec3& v) { return {v.x, v.y, v.z}; }

template <typename T>
NamedChannel named(std::string name, const anim::Channel<T>& channel, std::vector<std::string> columns) {
    NamedChannel c;
    c.name = std::move(name);
    c.components = std::move(columns);
    for (const auto& key : channel.keys()) c.keyTimes.push_back(key.time);
    c.animated = channel.isAnimated();
    c.evaluate = [&channel](double t) { return components(channel.value(t)); };
    return c;
}

const std::vector<std::string> kXyz{"x", "y", "z"};
const std::vector<std::string> kRgb{"r", "g", "b"};
const std::vector<std::string> kValue{"value"};
const std::vector<std::string> kSize{"width", "height"};

const std::vector<std::string>& columnsOf(ParamType type) {
    switch (type) {
        case ParamType::Number: return kValue;
        case ParamType::Color: return kRgb;
        case ParamType::Vector:
        case ParamType::Direction:
        case ParamType::Target: return kXyz;
        case ParamType::Size2: return kSize;
    }
    return kValue;
}

/// Every parameter of a kind, from its own list, as PREFIX + name.
template <typename K>
void addParams(std::vector<NamedChannel>& out, const std::string& prefix, const K& kind) {
    const bool targeted = hasTarget(kind);
    forEachParam<K>([&](const auto& param) {
        const auto& channel = kind.*param.member;
        const std::string name = prefix + std::string(param.name);
        if constexpr (std::is_same_v<std::decay_t<decltype(channel)>, std::optional<Vec3Channel>>) {
            if (channel) out.push_back(named(name, *channel, kXyz));
        } else if (!(targeted && param.type == ParamType::Direction)) {
            out.push_back(named(name, channel, columnsOf(param.type)));
        }
    });
}

NamedChannel worldPosition(const SceneDesc& scene, std::size_t index, std::string name) {
    NamedChannel c;
    c.name = std::move(name);
    c.components = kXyz;
    for (int i = int(index); i >= 0; i = scene.objects[std::size_t(i)].parent) {
        const ObjectDesc& o = scene.objects[std::size_t(i)];
        c.animated |= o.position.isAnimated() || o.rotation.isAnimated() || o.scale.isAnimated() ||
                      (o.orientation && o.orientation->isAnimated()) || o.clipTracks;
    }
    c.evaluate = [&scene, index](double t) {
        const glm::dmat4 world = worldTransforms(scene, t)[index];
        return std::vector<double>{world[3].x, world[3].y, world[3].z};
    };
    return c;
}

/// An object whose model's clips mix: its position, orientation (when it has one; Euler angles stay its
/// rest value) and scale as mixed, keyed where the mix's weights are and where each clip starts
void mixedChannels(NamedChannel* pose, bool orientation, const ObjectClips& clips) {
    std::vector<double> times;
    for (const ClipLayer& layer : clips.mix->layers) {
        times.push_back(layer.offset);
        for (const auto& key : layer.weight.keys()) times.push_back(key.time);
    }
    std::sort(times.begin(), times.end());
    times.erase(std::unique(times.begin(), times.end()), times.end());
    for (int i : {0, 1, 2}) {
        if (i == 1 && !orientation) continue;
        pose[i].keyTimes = times;
        pose[i].animated = true;
        pose[i].evaluate = [&clips, i](double t) {
            const ClipPose p = mixedPose(clips, t);
            return i == 0 ? components(p.position) : i == 2 ? components(p.scale) : std::vector<double>{p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z};
        };
    }
}

}  // namespace

std::vector<NamedChannel> listChannels(const SceneDesc& scene) {
    std::vector<NamedChannel> out;
    const CameraDesc& camera = scene.camera;
    if (camera.rig == CameraRig::Free) {
        out.push_back(named("camera.position", camera.position, kXyz));
        if (camera.lookAtObject >= 0)
            out.push_back(worldPosition(scene, std::size_t(camera.lookAtObject), "camera.look_at"));
        else
            out.push_back(named("camera.look_at", camera.lookAt, kXyz));
        out.push_back(named("camera.up", camera.up, kXyz));
    } else {
        // The rig's results, evaluated as the renderer does: position, the point it looks at, the
        // camera's up after banking, and the bank (roll about the view, degrees)
        auto rigValue = [&scene](std::string name, std::vector<std::string> columns, auto get) {
            NamedChannel c;
            c.name = std::move(name);
            c.components = std::move(columns);
            c.animated = true;
            c.evaluate = [&scene, get](double t) { return get(scene, scene.render.frameOfTime(t)); };
            return c;
        };
        out.push_back(rigValue("camera.position", kXyz, [](const SceneDesc& s, double frame) {
            return components(evaluate(s, frame).camera.position);
        }));
        if (camera.rig == CameraRig::Path) out.push_back(named("camera.path.points", camera.path.points, kXyz));
        out.push_back(rigValue("camera.look_at", kXyz, [](const SceneDesc& s, double frame) {
            return components(evaluateRig(s, worldTransforms(s, s.render.timeOfFrame(frame)), frame).target);
        }));
        out.push_back(rigValue("camera.up", kXyz, [](const SceneDesc& s, double frame) {
            return components(evaluate(s, frame).camera.up);
        }));
        out.push_back(rigValue("camera.roll", kValue, [](const SceneDesc& s, double frame) {
            return components(glm::degrees(evaluateRig(s, worldTransforms(s, s.render.timeOfFrame(frame)), frame).roll));
        }));
    }
    out.push_back(named("camera.fov", camera.fov, kValue));
    if (camera.aperture) {
        out.push_back(named("camera.aperture", *camera.aperture, kValue));
        out.push_back(named("camera.focal_length", camera.focalLength, kValue));
    }
    if (camera.lensRadius) out.push_back(named("camera.lens_radius", *camera.lensRadius, kValue));
    if (camera.focusDistance) out.push_back(named("camera.focus_distance", *camera.focusDistance, kValue));
    if (camera.blades > 0) out.push_back(named("camera.blade_rotation", camera.bladeRotation, kValue));

    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
        const ObjectDesc& o = scene.objects[i];
        const std::string prefix = "objects." + o.name + ".";
        out.push_back(named(prefix + "position", o.position, kXyz));
        if (o.orientation) {
            NamedChannel c;
            c.name = prefix + "orientation";
            c.components = {"w", "x", "y", "z"};
            for (const auto& key : o.orientation->keys()) c.keyTimes.push_back(key.time);
            c.animated = o.orientation->isAnimated();
            const QuatChannel& q = *o.orientation;
            c.evaluate = [&q](double t) {
                const glm::dquat v = q.value(t);
                return std::vector<double>{v.w, v.x, v.y, v.z};
            };
            out.push_back(std::move(c));
        } else {
            out.push_back(named(prefix + "rotation", o.rotation, kXyz));
        }
        out.push_back(named(prefix + "scale", o.scale, kXyz));
        if (o.clipTracks) mixedChannels(&out[out.size() - 3], o.orientation.has_value(), *o.clipTracks);
        out.push_back(named(prefix + "visible", o.visible, kValue));
        std::visit([&](const auto& kind) { addParams(out, prefix, kind); }, o.material.kind);
        out.push_back(worldPosition(scene, i, prefix + "world_position"));
    }

    for (const LightDesc& light : scene.lights) {
        std::visit([&](const auto& kind) { addParams(out, "lights." + light.name + ".", kind); }, light.kind);
        // A light carried by an object (glTF): its parameters are in that object's space
        if (light.object >= 0) out.push_back(worldPosition(scene, std::size_t(light.object), "lights." + light.name + ".world_position"));
    }

    std::visit([&](const auto& kind) { addParams(out, "environment.", kind); }, scene.environment.kind);
    return out;
}

}  // namespace keyray::scene
