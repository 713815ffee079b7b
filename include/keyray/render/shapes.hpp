#pragma once
/// \file
/// The prototype of a shape: what each shape kind builds (shapes/), triangle meshes with shading
/// normals or an analytic sphere, built once per distinct shape and instanced by every object using it.

#include <keyray/scene/scene_desc.hpp>
#include <keyray/shapes/geometry.hpp>

namespace keyray::render {

using shapes::computeAreas;
using shapes::Prototype;
using shapes::TriangleMesh;

/// The prototype of a shape. Throws keyray::Error for an empty.
Prototype makePrototype(const scene::ShapeDesc& shape);

}  // namespace keyray::render
