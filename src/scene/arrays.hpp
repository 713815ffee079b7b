#pragma once
// Object arrays: an object repeated on a grid, and what the array reader shares with the sections.

#include "yaml_reader.hpp"

#include <keyray/scene/scene_desc.hpp>

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace keyray::scene::loading {

/// Where each object's parent and the camera's look_at target were named, resolved once all objects
/// are read.
struct PendingName {
    const Node* node;
    std::string path;
    std::string name;
};

/// One object of the objects section (defined in loader.cpp); \p parent is set when it names one.
ObjectDesc readObject(const Loader& L, const Node& node, const std::string& path, std::size_t index,
                      const SceneDesc& scene, std::optional<PendingName>& parent);

/// `- array: {count, spacing, origin, seed, scale_jitter, colors}` with `object: {...}`: the object
/// repeated on a grid. Elements are named NAME_I_J_K; jitter and colours are drawn from the seed.
void readArray(const Loader& L, const Node& node, const std::string& path, std::size_t index, const SceneDesc& scene,
               std::vector<ObjectDesc>& out, std::vector<std::optional<PendingName>>& parents, std::vector<const Node*>& nodes);

}  // namespace keyray::scene::loading
