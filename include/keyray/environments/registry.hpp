#pragma once
/// \file
/// The environment kinds (what a ray that leaves the scene sees). Adding one: write its header (see
/// constant.hpp: parameters, state with radiance()) and add it to the list below; the first is the
/// default.

#include <keyray/environments/constant.hpp>
#include <keyray/environments/gradient.hpp>
#include <keyray/environments/map.hpp>
#include <keyray/environments/sky.hpp>

namespace keyray::environments {

using EnvironmentKinds = scene::Kinds<Constant, Gradient, Map, Sky>;

}  // namespace keyray::environments
