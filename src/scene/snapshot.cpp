#include <keyray/scene/camera_rigs.hpp>
#include <keyray/scene/snapshot.hpp>

#include <keyray/core/math.hpp>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <type_traits>

namespace keyray::scene {
namespace {

CameraState evaluateCamera(const SceneDesc& scene, const std::vector<glm::dmat4>& world, double frame, double time) {
    const CameraDesc& desc = scene.camera;
    CameraState camera;
    glm::dvec3 target, upHint;
    double roll = 0;
    if (desc.rig == CameraRig::Free) {
        camera.position = desc.position.value(time);
        target = desc.lookAtObject >= 0 ? glm::dvec3(world[std::size_t(desc.lookAtObject)][3]) : desc.lookAt.value(time);
        upHint = desc.up.value(time);
    } else {
        const RigPose pose = evaluateRig(scene, world, frame);
        camera.position = pose.position;
        target = pose.target;
        upHint = pose.up;
        roll = pose.roll;
    }
    camera.forward = safeNormalize(target - camera.position, glm::dvec3(0, 0, 1));
    glm::dvec3 up = safeNormalize(upHint, glm::dvec3(0, 1, 0));
    if (std::fabs(glm::dot(up, camera.forward)) > 1 - 1e-9)  // looking along up: any perpendicular will do
        up = std::fabs(camera.forward.y) < 0.9 ? glm::dvec3(0, 1, 0) : glm::dvec3(0, 0, 1);
    camera.right = glm::normalize(glm::cross(camera.forward, up));
    camera.up = glm::cross(camera.right, camera.forward);
    if (roll != 0) {  // positive roll tilts up towards the left: banking into a left turn
        const glm::dvec3 right = camera.right, upright = camera.up;
        camera.right = std::cos(roll) * right + std::sin(roll) * upright;
        camera.up = std::cos(roll) * upright - std::sin(roll) * right;
    }
    camera.fovDegrees = desc.fov.value(time);
    // The thin lens: a radius given, or the focal length over twice the f-number (millimetres to metres)
    if (desc.lensRadius) camera.lensRadius = std::max(0.0, desc.lensRadius->value(time));
    else if (desc.aperture) camera.lensRadius = desc.focalLength.value(time) / (2000 * std::max(desc.aperture->value(time), 1e-6));
    const glm::dvec3 focusPoint = desc.focusObject >= 0 ? glm::dvec3(world[std::size_t(desc.focusObject)][3]) : target;
    camera.focusDistance = desc.focusDistance && desc.focusObject < 0 ? desc.focusDistance->value(time)
                                                                      : glm::dot(focusPoint - camera.position, camera.forward);
    camera.focusDistance = std::max(camera.focusDistance, 1e-6);
    camera.blades = desc.blades;
    camera.bladeRotation = desc.bladeRotation.value(time);
    return camera;
}

/// Whether a light kind's State has a position, and a direction (what an object carrying it moves and turns)
template <typename State, typename = void>
struct HasPosition : std::false_type {};
template <typename State>
struct HasPosition<State, std::void_t<decltype(State::position)>> : std::true_type {};
template <typename State, typename = void>
struct HasDirection : std::false_type {};
template <typename State>
struct HasDirection<State, std::void_t<decltype(State::direction)>> : std::true_type {};

/// A light at \p time; one carried by an object is placed by its world transform and is dark while the
/// object is hidden
LightState evaluateLight(const LightDesc& desc, const std::vector<glm::dmat4>& world, const std::vector<ObjectState>& objects, double time) {
    return std::visit([&](const auto& kind) -> LightState {
        auto state = kind.evaluate(time);
        if (desc.object < 0) return state;
        // Carried by an object: its position and direction are in the object's space
        using State = std::decay_t<decltype(state)>;
        if (!objects[std::size_t(desc.object)].visible) state.radiance = glm::dvec3(0);
        const glm::dmat4& worldFromObject = world[std::size_t(desc.object)];
        if constexpr (HasPosition<State>::value) state.position = glm::dvec3(worldFromObject * glm::dvec4(state.position, 1.0));
        if constexpr (HasDirection<State>::value)
            state.direction = safeNormalize(glm::dvec3(worldFromObject * glm::dvec4(state.direction, 0.0)), glm::dvec3(0, -1, 0));
        return state;
    }, desc.kind);
}

}  // namespace

MaterialState evaluateMaterial(const MaterialDesc& desc, double time) {
    return std::visit([time](const auto& kind) -> MaterialState { return kind.evaluate(time); }, desc.kind);
}

CameraState evaluateCamera(const SceneDesc& scene, const std::vector<glm::dmat4>& world, double frame) {
    return evaluateCamera(scene, world, frame, scene.render.timeOfFrame(frame));
}

glm::dvec3 emission(const MaterialState& material) {
    return std::visit([](const auto& state) { return state.emission(); }, material);
}

ColorChannel* MaterialDesc::color() {
    ColorChannel* out = nullptr;
    std::visit(
        [&out](auto& k) {
            forEachParam<std::decay_t<decltype(k)>>([&](const auto& p) {
                if constexpr (std::is_same_v<std::decay_t<decltype(k.*p.member)>, ColorChannel>)
                    if (p.name == "color" || p.name == "base_color") out = &(k.*p.member);
            });
        },
        kind);
    return out;
}

int SceneDesc::findObject(const std::string& name) const {
    for (std::size_t i = 0; i < objects.size(); ++i)
        if (objects[i].name == name) return int(i);
    return -1;
}

glm::dmat4 localTransform(const ObjectDesc& object, double time) {
    if (object.clipTracks) {
        const ClipPose pose = mixedPose(*object.clipTracks, time);
        return glm::translate(glm::dmat4(1.0), pose.position) * glm::mat4_cast(pose.rotation) * glm::scale(glm::dmat4(1.0), pose.scale);
    }
    const glm::dmat4 translate = glm::translate(glm::dmat4(1.0), object.position.value(time));
    glm::dmat4 rotate(1.0);
    if (object.orientation) {
        rotate = glm::mat4_cast(object.orientation->value(time));
    } else {
        // X, then Y, then Z, about the parent's (fixed) axes: R = Rz Ry Rx
        const glm::dvec3 degrees = object.rotation.value(time);
        rotate = glm::rotate(glm::dmat4(1.0), glm::radians(degrees.z), glm::dvec3(0, 0, 1)) *
                 glm::rotate(glm::dmat4(1.0), glm::radians(degrees.y), glm::dvec3(0, 1, 0)) *
                 glm::rotate(glm::dmat4(1.0), glm::radians(degrees.x), glm::dvec3(1, 0, 0));
    }
    const glm::dmat4 scale = glm::scale(glm::dmat4(1.0), object.scale.value(time));
    return translate * rotate * scale;
}

std::vector<glm::dmat4> worldTransforms(const SceneDesc& scene, double time) {
    // Parents may come after their children in the list; resolve by walking up (the loader rejects cycles)
    const std::size_t count = scene.objects.size();
    std::vector<glm::dmat4> world(count);
    std::vector<char> done(count, 0);
    std::vector<std::size_t> chain;
    for (std::size_t i = 0; i < count; ++i) {
        chain.clear();
        for (std::size_t j = i; !done[j];) {
            chain.push_back(j);
            const int parent = scene.objects[j].parent;
            if (parent < 0) break;
            j = std::size_t(parent);
        }
        for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
            const ObjectDesc& object = scene.objects[*it];
            const glm::dmat4 local = localTransform(object, time);
            world[*it] = object.parent < 0 ? local : world[std::size_t(object.parent)] * local;
            done[*it] = 1;
        }
    }
    return world;
}

FrameSnapshot evaluate(const SceneDesc& scene, double frame) {
    FrameSnapshot snapshot;
    snapshot.frame = frame;
    snapshot.time = scene.render.timeOfFrame(frame);
    const double time = snapshot.time;
    const std::vector<glm::dmat4> world = worldTransforms(scene, time);

    snapshot.objects.reserve(scene.objects.size());
    std::map<const Deformer*, std::shared_ptr<const DeformedMesh>> deformedMeshes;
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
        const ObjectDesc& desc = scene.objects[i];
        ObjectState object;
        object.worldFromObject = world[i];
        // Visibility is inherited: a hidden parent hides its children
        object.visible = desc.visible.value(time) >= 0.5;
        for (int p = desc.parent; p >= 0 && object.visible; p = scene.objects[std::size_t(p)].parent)
            object.visible = scene.objects[std::size_t(p)].visible.value(time) >= 0.5;
        object.material = evaluateMaterial(desc.material, time);
        if (desc.deformer) {
            // Each distinct deformer once; a skinned mesh is placed by its space, not by its own node
            auto& deformed = deformedMeshes[desc.deformer.get()];
            if (!deformed) deformed = std::make_shared<const DeformedMesh>(deformMesh(*desc.deformer, world, time));
            object.deformed = deformed;
            if (desc.deformer->skin) object.worldFromObject = desc.deformer->space >= 0 ? world[std::size_t(desc.deformer->space)] : glm::dmat4(1.0);
        }
        snapshot.objects.push_back(object);
    }
    snapshot.camera = evaluateCamera(scene, world, frame, time);
    for (const LightDesc& light : scene.lights) snapshot.lights.push_back(evaluateLight(light, world, snapshot.objects, time));

    snapshot.environment = std::visit([time](const auto& kind) -> EnvironmentState { return kind.evaluate(time); }, scene.environment.kind);
    return snapshot;
}

}  // namespace keyray::scene
