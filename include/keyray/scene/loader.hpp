#pragma once
/// \file
/// YAML scene files (format version 1, docs/scene-format.md) to SceneDesc.

#include <keyray/scene/scene_desc.hpp>

#include <string>

namespace keyray::scene {

/// Reads and checks a scene file. Every error throws keyray::Error with a message of the form
/// "<file>:<line>:<column>: <key path>: <what was expected>, got <what was found>", and the kind
/// MissingInput (the file, or a file it names, cannot be read) or Data (anything else).
SceneDesc loadScene(const std::string& path);

/// Parses scene text. \p name is used in messages; relative paths in the scene resolve against
/// \p baseDirectory.
SceneDesc parseScene(const std::string& text, const std::string& name, const std::string& baseDirectory);

}  // namespace keyray::scene
