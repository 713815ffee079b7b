#pragma once
/// \file
/// Whether the camera stays clear of the scene's geometry: inside a closed object, or so close to
/// one that it fills the view, at some frame. Computed from the scene description alone (no Embree):
/// the camera position per frame against each visible object's world-space bounds, with exact
/// inside tests in object space for spheres, boxes and cylinders and the bounds for meshes.

#include <keyray/scene/scene_desc.hpp>

#include <string>
#include <utility>
#include <vector>

namespace keyray::scene {

/// How close the camera may come to an object's bounds before it is reported (scene units).
constexpr double kCameraClearance = 0.05;

/// One object the camera enters or comes too close to, with the frames where it does.
struct CameraClearanceProblem {
    std::string object;
    std::vector<std::pair<int, int>> inside;  ///< frames with the camera inside it: inclusive ranges, in order
    std::vector<std::pair<int, int>> near;    ///< frames with the camera outside it but within the clearance
    /// "frames 40-44: the camera is inside object 'house_3_0_7'", then "; within 0.05 of it at frames
    /// 39, 45" when it also comes close at other frames; or "frame 12: the camera is within 0.05 of
    /// object 'ball'"
    std::string message(double clearance = kCameraClearance) const;
};

/// Every object the camera is inside of, or within \p clearance of, at any frame of the render range,
/// one entry per object in the scene's order. Ranges longer than 20 million / objects frames (at least
/// 100) are checked at evenly spaced frames.
std::vector<CameraClearanceProblem> checkCameraClearance(const SceneDesc& scene, double clearance = kCameraClearance);

}  // namespace keyray::scene
