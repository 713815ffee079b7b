#pragma once
/// \file
/// The scene of `keyray turntable`: a model on a turning platform, framed from its bounds, under a
/// three-point light rig, on a ground plane that catches its shadows. Generated as scene-file text, so
/// that the user can keep and edit exactly what was rendered.

#include <string>

namespace keyray::scene {

struct TurntableOptions {
    std::string model;        ///< .obj or .bpt, absolute or relative to the scene's folder
    double seconds = 4, fps = 30;
    int width = 1280, height = 720, spp = 32;
    char up = 0;              ///< 'y' or 'z': the model's up axis; 0: z for .bpt (the format's), y for .obj
    std::string output;       ///< the frame pattern
    int tessellation = 16;
};

/// The turntable scene as YAML (format 1). Reads the model to frame it; throws keyray::Error.
std::string turntableScene(const TurntableOptions& options);

}  // namespace keyray::scene
