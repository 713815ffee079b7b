#pragma once
/// \file
/// Every animatable value of a scene by name ("camera.fov", "objects.ball.position",
/// "objects.ball.world_position", "lights.key.intensity", ...), for the commands that print, plot or
/// summarise channels.

#include <keyray/scene/scene_desc.hpp>

#include <functional>
#include <string>
#include <vector>

namespace keyray::scene {

struct NamedChannel {
    std::string name;
    std::vector<std::string> components;  ///< column names: "value", or "x","y","z", "r","g","b", "w","x","y","z"
    std::vector<double> keyTimes;         ///< seconds; empty for derived values
    bool animated = false;
    /// The value at a time (seconds), one entry per component.
    std::function<std::vector<double>(double time)> evaluate;
};

/// Every named channel of \p scene, in a stable order. The entries refer to \p scene, which must
/// outlive them.
std::vector<NamedChannel> listChannels(const SceneDesc& scene);

}  // namespace keyray::scene
