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

/// A shutter as the command line's --shutter gives it: a length centred on the frame (`0.5`), a length
/// and its placement (`0.5:start`, `0.5:center`, `0.5:end`), or open and close (`-0.25,0.25`); frames,
/// each end in [-1, 1]. Throws keyray::Error (Usage) with what was wrong.
Shutter parseShutter(const std::string& text);

}  // namespace keyray::scene
