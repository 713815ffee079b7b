#pragma once
/// \file
/// The light kinds. Adding one: write its header (see point.hpp: parameters, state, emitter; an area
/// light also names its unit shape and its transform) and add it to the list below.

#include <keyray/lights/directional.hpp>
#include <keyray/lights/point.hpp>
#include <keyray/lights/quad.hpp>
#include <keyray/lights/sphere.hpp>
#include <keyray/lights/spot.hpp>

namespace keyray::lights {

using LightKinds = scene::Kinds<Point, Spot, Directional, Quad, Sphere>;

}  // namespace keyray::lights
