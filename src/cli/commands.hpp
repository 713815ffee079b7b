#pragma once
// Registration of the subcommands; each command file adds one subcommand to the app.

#include <CLI/CLI.hpp>

#include <keyray/core/error.hpp>
#include <keyray/scene/scene_desc.hpp>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include <functional>
#include <iosfwd>

namespace keyray::cli {

/// Validators of a number's sign whose errors name the real range (CLI11's NonNegativeNumber and
/// PositiveNumber print DBL_MAX as their upper end).
inline CLI::Validator atLeastZero() {
    return CLI::Validator(
        [](std::string& text) {
            char* end = nullptr;
            const double value = std::strtod(text.c_str(), &end);
            return end != text.c_str() && value >= 0 ? std::string() : "expected a number of 0 or more, got " + text;
        },
        "NONNEGATIVE");
}
inline CLI::Validator aboveZero() {
    return CLI::Validator(
        [](std::string& text) {
            char* end = nullptr;
            const double value = std::strtod(text.c_str(), &end);
            return end != text.c_str() && value > 0 ? std::string() : "expected a number greater than 0, got " + text;
        },
        "POSITIVE");
}

/// What a subcommand does when it is chosen; returns the exit code.
using Action = std::function<int(std::ostream& out, std::ostream& err)>;

/// A registered subcommand and what it does when chosen.
struct Command {
    CLI::App* app;
    Action action;
};

/// The options of `keyray render`, shared by the commands that render.
struct RenderOptions {
    std::string scene, output, frames, resolution, embreeIsa;
    int spp = 0, threads = 0;
    double scale = 1;
    std::int64_t seed = -1;
    double maxMemoryGiB = 0;  ///< --max-memory: the most a frame's film may take; 0: the machine's memory
    double maxTimeHours = 168;  ///< --max-time: the most CPU time the task's samples may take, estimated (7 days)
    /// overwrite: render every frame; skipExisting: a regular file at a frame's path is enough to skip
    /// it; neither: skip a frame only when its file's provenance is the frame that would be rendered now
    bool overwrite = false, skipExisting = false, quiet = false, stats = false, aovs = false, fixedNoise = false;
    /// A farm task: block `chunk` (0-based, or from the scheduler's environment) of `chunkSize` frames
    std::int64_t chunk = -1, chunkSize = 0;
    bool chunkFromEnv = false;
    /// --check: report the task's frames and memory, render nothing
    bool check = false;
    /// --progress style name ("" chooses by terminal) and the --log-json file ("" for none)
    std::string progress, logJson;
    bool noTextures = false;
    /// --denoise, and --view, --look, --exposure over the scene's (empty, NaN: the scene's)
    bool denoise = false;
    std::string view, look;
    double exposure = std::nan("");
    std::string shutter;  ///< --shutter (empty: the scene's render.shutter)
    /// Sampling overrides of the scene's render settings ("" or < 0: the scene's)
    std::string sampler;
    std::string lightSampler;
    double noiseThreshold = -1, clampIndirect = -1, filterGlossy = -1;
    int minSpp = -1;
};

/// An image size given as WIDTHxHEIGHT on the command line.
struct Resolution {
    int width, height;
};
/// Parses --resolution WIDTHxHEIGHT (1 to --max-resolution each). Throws keyray::Error (Usage).
Resolution parseResolution(const std::string& text);

/// The exit code of an error of kind \p kind (the README's table).
int exitCode(ErrorKind kind);

/// Renders the frames of \p scene as `keyray render` does; returns the exit code.
int renderFrames(const scene::SceneDesc& scene, const RenderOptions& options, std::ostream& out, std::ostream& err);

/// Adds `keyray video`.
Command addVideo(CLI::App& app);
/// Adds `keyray turntable`.
Command addTurntable(CLI::App& app);
/// Adds `keyray compare`.
Command addCompare(CLI::App& app);
/// Adds `keyray render`.
Command addRender(CLI::App& app);
/// Adds `keyray spline-demo`.
Command addSplineDemo(CLI::App& app);
/// Adds `keyray validate`.
Command addValidate(CLI::App& app);
/// Adds `keyray eval`.
Command addEval(CLI::App& app);
/// Adds `keyray plot`.
Command addPlot(CLI::App& app);
/// Adds `keyray denoise`.
Command addDenoise(CLI::App& app);
/// The view settings of 8-bit output: the scene's, with the command line's --view, --look, --exposure
/// over them. Throws keyray::Error (Usage) for a look the view does not have.
ViewSettings viewSettings(const scene::RenderSettings& scene, const std::string& view, const std::string& look, double exposure);
/// Adds the --view, --look and --exposure options of 8-bit output to \p command (their defaults the
/// scene's with \p fromScene, else the scene format's own: denoise has no scene).
void addViewOptions(CLI::App& command, std::string& view, std::string& look, double& exposure, bool fromScene = true);
/// The warnings for those options given (non-empty, not NaN) with \p ext output: none but for .exr,
/// which they do not change.
std::vector<std::string> viewOptionWarnings(const std::string& ext, const std::string& view, const std::string& look, double exposure);
/// Adds `keyray help [TOPIC]` and `keyray help --man`; add it last, after the commands it describes.
Command addHelp(CLI::App& app);

}  // namespace keyray::cli
