#pragma once
/// \file
/// Warnings for a valid scene whose frames come out degenerate: a camera at its look-at point or
/// looking along its up vector (the view direction or the roll is undefined), a field of view that
/// reaches 0 or 180 degrees between keys (a flat or flipped image), a scale that passes through 0 (the
/// object turns inside out), sizes and distances single-precision ray tracing cannot resolve (an
/// object that vanishes), and emission brighter than a half-float EXR holds. `keyray validate` and
/// `keyray render` print them; nothing here refuses a scene.

#include <keyray/scene/scene_desc.hpp>

#include <string>
#include <vector>

namespace keyray::scene {

/// Farther than this from the origin, or larger than this, single-precision ray tracing loses the
/// object (a float has 24 bits); the renderer refuses a camera farther out (Embree asserts on a ray
/// that starts beyond 1.8e18).
constexpr double kFarthestCoordinate = 1e15;
/// Smaller than this, an object is below what a float resolves at unit distances.
constexpr double kSmallestSize = 1e-7;
/// The largest half float: brighter pixels are stored as this in an EXR.
constexpr double kHalfFloatMax = 65504;

/// The warnings, each one line ("camera: frames 3-5: the camera is at its look-at point ..."). Frames
/// are sampled at every frame of the render range, or 2,000 evenly spaced ones for longer ranges
/// (objects' animated scales at 200).
std::vector<std::string> degenerateSceneWarnings(const SceneDesc& scene);

}  // namespace keyray::scene
