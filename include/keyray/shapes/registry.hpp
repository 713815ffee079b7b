#pragma once
/// \file
/// The shape kinds. Adding one: write its struct (see primitives.hpp: its numbers, its prototype) in a
/// header of its own and add it to the list below. Empty comes first: an object without a shape.

#include <keyray/shapes/mesh.hpp>
#include <keyray/shapes/primitives.hpp>

#include <variant>

namespace keyray::shapes {

using ShapeKinds = std::variant<Empty, Sphere, Box, Plane, Quad, Disk, Cylinder, Mesh, BezierPatches>;

}  // namespace keyray::shapes
