#pragma once
/// \file
/// Camera rigs: the orbit (turntable) and the path (flythrough), evaluated at a frame.

#include <keyray/scene/scene_desc.hpp>

#include <memory>

namespace keyray::scene {

/// Samples the path channel by arc length between its first and last key, with a rotation-minimising
/// frame (double reflection, Wang et al. 2008) started from \\p up.
std::shared_ptr<const PathTable> buildPathTable(const Vec3Channel& points, const glm::dvec3& up);

/// The channel time at which the path has covered \\p length.
double timeAtLength(const PathTable& table, double length);
/// The arc length covered at channel time \\p time.
double lengthAtTime(const PathTable& table, double time);
/// The rotation-minimising up vector at arc length \\p length.
glm::dvec3 upAtLength(const PathTable& table, double length);

/// Progress through the frame range in [0, 1]: 0 at the first frame, 1 at the last, or one step
/// short of 1 at the last frame when the animation loops (so the loop does not repeat a frame).
double rangeProgress(const RenderSettings& render, double frame);

/// Distance fraction covered at progress p with a trapezoidal speed profile: speeding up over the
/// first \\p ease of the range, slowing down over the last, constant in between (C1).
double easeInOut(double p, double ease);

/// The camera's position, look-at point, up and roll (radians, about the view direction) at \\p frame.
struct RigPose {
    glm::dvec3 position, target, up;
    double roll = 0;
};
RigPose evaluateRig(const SceneDesc& scene, const std::vector<glm::dmat4>& world, double frame);

}  // namespace keyray::scene
