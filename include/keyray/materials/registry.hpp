#pragma once
/// \file
/// The material kinds. Adding one: write its header (see diffuse.hpp: parameters, state, BSDF) and add
/// it to the list below; the loader, `validate --channels`, the renderer and the reference table in
/// docs/scene-format.md follow from the list. Order matters only for the docs; the first is the default.

#include <keyray/materials/diffuse.hpp>
#include <keyray/materials/emissive.hpp>
#include <keyray/materials/glass.hpp>
#include <keyray/materials/metal.hpp>
#include <keyray/materials/pbr.hpp>

namespace keyray::materials {

using MaterialKinds = scene::Kinds<Diffuse, Metal, Glass, Emissive, Pbr>;

}  // namespace keyray::materials
