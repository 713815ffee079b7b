#pragma once
/// \file
/// A frame snapshot: every value of a scene evaluated at one time. Plain data for the render layer.

#include <keyray/scene/scene_desc.hpp>

#include <glm/mat4x4.hpp>

#include <memory>
#include <vector>

namespace keyray::scene {

struct CameraState {
    glm::dvec3 position{0};
    glm::dvec3 forward{0, 0, 1};  ///< unit, towards the look-at point
    glm::dvec3 up{0, 1, 0};       ///< unit, orthogonal to forward
    glm::dvec3 right{1, 0, 0};    ///< unit, forward x up: image x grows to the right
    double fovDegrees = 40;       ///< vertical
};

/// A material's values at one time: the State of its kind.
using MaterialState = materials::MaterialKinds::State;

/// Radiance a surface of this material emits (zero for all but emissive kinds).
glm::dvec3 emission(const MaterialState& material);

struct ObjectState {
    glm::dmat4 worldFromObject{1.0};
    bool visible = true;
    MaterialState material;
    /// The vertices of a deforming mesh at this time (objects with a Deformer; shared by the objects
    /// that share one), else null. worldFromObject then places these vertices.
    std::shared_ptr<const DeformedMesh> deformed;
};

/// A light's values at one time: the State of its kind.
using LightState = lights::LightKinds::State;

/// The environment at one time: the State of its kind.
using EnvironmentState = environments::EnvironmentKinds::State;

struct FrameSnapshot {
    double frame = 0;
    double time = 0;
    CameraState camera;
    std::vector<ObjectState> objects;  ///< parallel to SceneDesc::objects
    std::vector<LightState> lights;    ///< parallel to SceneDesc::lights
    EnvironmentState environment;
};

/// The object-from-local transform of one object at time t: translate x rotate x scale.
glm::dmat4 localTransform(const ObjectDesc& object, double time);
/// World-from-object transforms of every object at time t, parents applied.
std::vector<glm::dmat4> worldTransforms(const SceneDesc& scene, double time);
/// Evaluates every channel of \p scene at \p frame (time = scene.render.timeOfFrame(frame)).
FrameSnapshot evaluate(const SceneDesc& scene, double frame);

}  // namespace keyray::scene
