#pragma once
/// \file
/// Animation clips of imported models, format-neutral: which clip of a model plays, and where it sits in
/// the scene's timeline. An importer (glTF, Assimp) maps a clip's key times t to the scene's
/// offset + t / speed (tangents, per second, times speed) and, with loop, repeats it with the clip's
/// length as the period.

#include <string>
#include <vector>

namespace keyray::scene {

/// How one animation clip of a model is placed in the scene's timeline (`gltf: {file, animation, speed,
/// offset, loop}`).
struct ClipPlacement {
    std::string animation;  ///< the clip's name, or its index as text; empty: the first; "none": no animation
    double speed = 1;       ///< clip seconds per scene second (> 0)
    double offset = 0;      ///< scene time (seconds from the first frame) at which the clip's time 0 plays
    bool loop = false;      ///< repeat the clip after its end, period = its length
};

/// A clip of a model, as `keyray validate` lists it.
struct ClipInfo {
    std::string name;     ///< the file's name for it, or "animation N"
    double length = 0;    ///< seconds: the latest key time of any of its channels
    bool playing = false; ///< the clip the scene plays
};

}  // namespace keyray::scene
