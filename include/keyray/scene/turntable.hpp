#pragma once
/// \file
/// The scene of `keyray turntable`: a model on a turning platform, framed from its bounds, under a
/// three-point light rig, on a ground plane that catches its shadows. Generated as scene-file text, so
/// that the user can keep and edit exactly what was rendered.

#include <keyray/scene/scene_desc.hpp>

#include <memory>
#include <string>

namespace keyray::scene {

struct TurntableOptions {
    std::string model;        ///< .obj or .bpt, absolute or relative to the scene's folder
    double seconds = 4, fps = 30;
    int width = 1280, height = 720, spp = 32;
    /// The model's up axis: "x", "y", "z", "-x", "-y", "-z"; "auto" guesses from the bounds
    /// (guessUpAxis); empty: z for .bpt (the format's), y for .obj
    std::string up;
    std::string output;       ///< the frame pattern
    int tessellation = 16;
    /// An equirectangular HDR map (absolute) that lights the model and shows behind it instead of the
    /// built-in studio (a gradient sky and three soft lights); empty: the studio
    std::string hdri;
};

/// The model of a turntable, read once, and the up axis chosen for it.
struct TurntableModel {
    std::shared_ptr<const MeshData> mesh;
    bool patches = false;     ///< a .bpt model (tessellated)
    std::string up;           ///< "x", "y", "z", "-x", "-y" or "-z"
    std::string upReason;     ///< why: "--up", "the .obj convention", or the guess's evidence
};

/// The up-axis guess of `--up auto`, from the model's bounds, starting from \p formatUp (the format's
/// convention, "y" or "z") and switching between y and z only on evidence, in this order:
/// 1. the model rests on one of the planes y = 0 and z = 0 (its lowest coordinate along that axis within
///    1 % of its size of 0) and not on the other: that axis is up (models are commonly authored standing
///    on the ground at the origin);
/// 2. one of the two extents, along Y and along Z, is more than 1.25 times the other: the longer one is
///    up (a standing model laid on its side by the wrong axis is what this catches).
/// Otherwise \p formatUp. Negative and x axes are never guessed. Returns the axis; \p reason says why.
std::string guessUpAxis(const MeshData& mesh, const std::string& formatUp, std::string& reason);

/// Reads the model (throws keyray::Error: Usage for an unknown format, or the reader's errors) and
/// resolves its up axis (throws Usage for an unknown --up).
TurntableModel readTurntableModel(const TurntableOptions& options);

/// The name of the folder a turntable's frames go to, made of its settings so that two turntables of
/// different settings never share frames: the model's stem, resolution, fps, seconds, spp and up axis,
/// then a hash of everything the frames depend on (the model's full path, size and modification time,
/// the tessellation, the scene generator's version, and the HDR map's path, size and modification time), e.g. "teapot_64x36_8fps_1s_1spp_upz_3fa9c2d1".
std::string turntableFolderName(const TurntableOptions& options, const TurntableModel& model);

/// The turntable scene as YAML (format 1) for \p model (read with readTurntableModel).
std::string turntableScene(const TurntableOptions& options, const TurntableModel& model);

/// The same, reading the model. Throws keyray::Error.
std::string turntableScene(const TurntableOptions& options);

}  // namespace keyray::scene
