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
    std::string model;        ///< any model keyray reads (.obj, .bpt, .gltf, .glb, and Assimp's formats), absolute or relative to the scene's folder
    /// Length of the turn; 0: the model's clip's length when it has one, else 4
    double seconds = 4, fps = 30;
    /// The clip that plays across the turn (Assimp formats): empty the first, "none" none, else its name
    std::string animation;
    int width = 1280, height = 720, spp = 32;
    /// The model's up axis: "x", "y", "z", "-x", "-y", "-z"; "auto" guesses from the bounds
    /// (guessUpAxis); empty: z for .bpt and .stl (the formats' convention), y for the others
    std::string up;
    std::string output;       ///< the frame pattern
    int tessellation = 16;
    /// An equirectangular HDR map (absolute) that lights the model and shows behind it instead of the
    /// built-in studio (a gradient sky and three soft lights); empty: the studio
    std::string hdri;
};

/// The model of a turntable, read once, and the up axis chosen for it.
struct TurntableModel {
    /// .obj and .bpt: the model's triangles; other formats: positions only, the model's vertices at every
    /// sampled time of its animation (its bounds over the whole turn)
    std::shared_ptr<const MeshData> mesh;
    bool imported = false;    ///< read as a hierarchy (`model:` in the scene), not as a mesh shape
    double clipSeconds = 0;   ///< the length of the animation that plays (0: none)
    double seconds = 4;       ///< the turn's length (TurntableOptions::seconds, or the clip's)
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
/// resolves its up axis (throws Usage for an unknown --up). An imported model's animation is sampled at
/// 64 times across the turn (and at its ends), and every sample's vertices make its bounds.
TurntableModel readTurntableModel(const TurntableOptions& options);

/// The name of the folder a turntable's frames go to, made of its settings so that two turntables of
/// different settings never share frames: the model's stem, resolution, fps, seconds, spp and up axis,
/// then a hash of everything the frames depend on (the model's full path, size and modification time,
/// the tessellation, the scene generator's version, and the HDR map's path, size and modification time), e.g. "teapot_64x36_8fps_1s_1spp_upz_3fa9c2d1".
std::string turntableFolderName(const TurntableOptions& options, const TurntableModel& model);

/// The frames of one turn: the turn's seconds times the fps, rounded to a whole number (at least 1).
int turntableFrames(const TurntableOptions& options, const TurntableModel& model);
/// A warning when the turn is not a whole number of frames (it is then rounded: the turn, and a clip that
/// plays across it, take that many frames' time instead), else empty.
std::string turntableRoundingWarning(const TurntableOptions& options, const TurntableModel& model);
/// The turntable scene as YAML (format 1) for \p model (read with readTurntableModel).
std::string turntableScene(const TurntableOptions& options, const TurntableModel& model);

/// The same, reading the model. Throws keyray::Error.
std::string turntableScene(const TurntableOptions& options);

}  // namespace keyray::scene
