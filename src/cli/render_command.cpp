// keyray render: renders a scene's frames to an image sequence.

#include "chunks.hpp"
#include "commands.hpp"
#include "progress.hpp"
#include "provenance.hpp"

#include <keyray/cli/app.hpp>
#include <keyray/core/error.hpp>
#include <keyray/core/limits.hpp>
#include <keyray/core/signals.hpp>
#include <keyray/core/text.hpp>
#include <keyray/io/atomic_file.hpp>
#include <keyray/io/image_file.hpp>
#include <keyray/io/sequence.hpp>
#include <keyray/render/denoise.hpp>
#include <keyray/render/renderer.hpp>
#include <keyray/render/texturing.hpp>
#include <keyray/scene/assimp_import.hpp>
#include <keyray/scene/degenerate.hpp>
#include <keyray/scene/loader.hpp>

#include <tbb/global_control.h>

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <map>
#include <memory>
#include <optional>
#include <ostream>
#include <sstream>

namespace keyray::cli {
namespace {

namespace fs = std::filesystem;

double secondsSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

/// "1 frame", "2 frames".
std::string count(std::size_t n, const std::string& singular, const std::string& plural) {
    return std::to_string(n) + " " + (n == 1 ? singular : plural);
}

/// "frame 2", "frames 1-3, 7": a sorted list with its consecutive runs shortened.
std::string frameList(const std::vector<int>& frames) {
    std::string text = frames.size() == 1 ? "frame " : "frames ";
    for (std::size_t i = 0; i < frames.size();) {
        std::size_t j = i;
        while (j + 1 < frames.size() && frames[j + 1] == frames[j] + 1) ++j;
        text += (i ? ", " : "") + std::to_string(frames[i]) + (j > i ? "-" + std::to_string(frames[j]) : "");
        i = j + 1;
    }
    return text;
}

std::string signalName(int signal) {
    return signal == SIGINT ? "SIGINT" : signal == SIGTERM ? "SIGTERM" : signal == SIGUSR1 ? "SIGUSR1" : "signal " + std::to_string(signal);
}

/// The stop message and exit code after a signal: 128 + the signal, as a shell reports it.
int stoppedBySignal(int signal, const std::string& where, std::size_t written, std::ostream& err) {
    err << "keyray: stopped by " << signalName(signal) << " " << where << "; " << count(written, "frame", "frames")
        << " written, none partly (run again to resume)\n";
    return 128 + signal;
}

/// The process's resident memory in bytes, from /proc/self/statm (0 where it cannot be read).
std::size_t residentBytes() {
    std::FILE* file = std::fopen("/proc/self/statm", "r");
    if (file == nullptr) return 0;
    unsigned long size = 0, resident = 0;
    const int read = std::fscanf(file, "%lu %lu", &size, &resident);
    std::fclose(file);
    return read == 2 ? std::size_t(resident) * std::size_t(sysconf(_SC_PAGESIZE)) : 0;
}

/// "12.3 MiB", "4.5 KiB".
std::string byteSize(std::size_t bytes) {
    std::ostringstream out;
    const bool small = bytes < 1024 * 1024;
    out << std::fixed << std::setprecision(1) << double(bytes) / (small ? 1024.0 : 1024.0 * 1024.0) << (small ? " KiB" : " MiB");
    return out.str();
}

/// One frame of a task and what is on disk for it.
struct PlannedFrame {
    int frame;
    std::string path;
    enum class State { Missing, UpToDate, Stale, Forced } state;
    std::string reason;  ///< why a stale frame is rendered again
};

const char* stateName(PlannedFrame::State state) {
    switch (state) {
        case PlannedFrame::State::Missing: return "missing";
        case PlannedFrame::State::UpToDate: return "up to date";
        case PlannedFrame::State::Stale: return "stale";
        case PlannedFrame::State::Forced: return "rendered again (--overwrite)";
    }
    return "unknown";
}

/// `keyray render --check`: the task's frames and files, which are up to date, and the memory a render
/// would take, measured by building the scene's geometry (nothing is rendered or written).
int printCheck(const scene::SceneDesc& scene, const render::RenderSettingsOverride& settings, const std::string& task,
               const std::vector<PlannedFrame>& plan, std::ostream& out) {
    out << "task: " << task << "\n";
    std::vector<int> todo, upToDate;
    for (const PlannedFrame& f : plan) {
        out << "frame " << f.frame << ": " << f.path << ": " << stateName(f.state) << (f.reason.empty() ? "" : " (" + f.reason + ")") << "\n";
        (f.state == PlannedFrame::State::UpToDate ? upToDate : todo).push_back(f.frame);
    }
    out << "to render: " << (todo.empty() ? "no frames" : frameList(todo)) << "; up to date: " << upToDate.size() << " of " << plan.size()
        << "\n";
    if (todo.empty()) {
        out << "nothing to do (exit " << int(kExitNothingToDo) << ")\n";
        return int(kExitNothingToDo);
    }

    // Memory: the geometry as built (its arrays, and what building it with Embree's BVH added to the
    // process), the film (the accumulation buffer and the image written from it)
    const std::size_t before = residentBytes();
    const render::Renderer renderer(scene, settings);
    const std::size_t after = residentBytes();
    // An environment map: its texels and the distribution that samples them, held whole (read while the
    // renderer was made: not part of what building the geometry added)
    const render::EnvironmentMap* map = renderer.environmentMap();
    const std::size_t environmentBytes = map ? map->image.rgb.size() * sizeof(float) + map->distribution.bytes() : 0;
    const std::size_t grown = after > before ? after - before : 0, built = grown > environmentBytes ? grown - environmentBytes : 0;
    std::size_t triangles = 0, arrays = 0;
    for (std::size_t i = 0; i < renderer.renderScene().prototypeCount(); ++i) {
        const shapes::Prototype& p = renderer.renderScene().prototype(int(i));
        triangles += p.mesh.triangleCount();
        arrays += (p.mesh.positions.size() + p.mesh.normals.size()) * sizeof(glm::vec3) + p.mesh.indices.size() * sizeof(unsigned) +
                  p.areaCdf.size() * sizeof(float);
    }
    // The accumulation buffer and the float images written from it: the film's own estimate, the one
    // --max-memory checks
    const std::size_t film = render::Film::bytesNeeded(renderer.width(), renderer.height(), settings.aovs);
    out << "memory: geometry " << byteSize(arrays) << " (" << count(triangles, "triangle", "triangles") << " in "
        << count(renderer.renderScene().prototypeCount(), "shape", "shapes") << "; building it with Embree (device and BVHs) added " << byteSize(built)
        << " to the process), film " << byteSize(film) << " (" << renderer.width() << "x" << renderer.height() << ")";
    // Textures: their tiles are read as lookups need them, into a cache of render.texture_cache_mb, so
    // they take at most the smaller of the cache and all their pixels with the MIP levels made on
    // demand (a third more than the images)
    std::size_t textureBytes = 0;
    if (scene.render.textures && !settings.noTextures) {
        const render::SceneTextures textures(scene, true, scene.render.textureCacheMb);
        const std::size_t images = std::size_t(std::max<std::int64_t>(0, textures.system().stats().imageBytes)) * 4 / 3;
        const std::size_t cache = std::size_t(scene.render.textureCacheMb * 1024 * 1024);
        textureBytes = std::min(images, cache);
        if (images > 0)
            out << ", textures up to " << byteSize(textureBytes) << " (" << byteSize(images) << " with their MIP levels, a cache of "
                << byteSize(cache) << ": render.texture_cache_mb)";
    }
    if (map) out << ", environment map " << byteSize(environmentBytes) << " (" << map->image.width << "x" << map->image.height << ")";
    out << ", total about " << byteSize(std::max(arrays, built) + film + textureBytes + environmentBytes) << "\n";
    return int(kExitOk);
}

}  // namespace

Resolution parseResolution(const std::string& text) {
    // The same parser as the scene's `resolution: WIDTHxHEIGHT`
    const auto size = parseWidthHeight(text);
    if (!size) throw Error(ErrorKind::Usage, "--resolution: expected WIDTHxHEIGHT, got '" + text + "'");
    const Resolution r{size->first, size->second};
    const int largest = resourceLimits().maxResolution;
    if (r.width < 1 || r.height < 1 || r.width > largest || r.height > largest)
        throw Error(ErrorKind::Usage, "--resolution: sizes must be 1 to " + std::to_string(largest) + " (--max-resolution), got '" + text + "'");
    return r;
}

namespace {

/// A frame's film is allocated whole: one that cannot fit is refused before anything is allocated (a
/// 32768x32768 frame ended in "internal error: std::bad_alloc")
void checkFrameMemory(int width, int height, bool aovs, double maxMemoryGiB) {
    constexpr double kGiB = 1024.0 * 1024.0 * 1024.0;
    const double machine = double(sysconf(_SC_PHYS_PAGES)) * double(sysconf(_SC_PAGE_SIZE));
    const double allowed = maxMemoryGiB > 0 ? maxMemoryGiB * kGiB : machine;
    const double needed = double(render::Film::bytesNeeded(width, height, aovs));
    if (needed <= allowed) return;
    std::ostringstream message;
    message << std::fixed << std::setprecision(1) << "a " << width << "x" << height << " frame needs about " << needed / kGiB
            << " GiB of memory (its film and images), more than the " << allowed / kGiB << " GiB allowed ("
            << (maxMemoryGiB > 0 ? "--max-memory" : "the machine's memory; --max-memory allows more") << ")";
    throw Error(ErrorKind::Data, message.str());
}

/// "36.0 hours", "12.5 days", "3.2 years".
std::string duration(double seconds) {
    std::ostringstream text;
    text << std::fixed << std::setprecision(1);
    const double hours = seconds / 3600, days = hours / 24;
    if (hours < 48) text << hours << " hours";
    else if (days < 730) text << days << " days";
    else text << days / 365.25 << " years";
    return text.str();
}

/// A task that would take days or years is refused before anything is built (a scene asking for
/// 1e9 spp was a legitimate-looking job that never ended): its samples at a fast rate of keyray's,
/// kSamplesPerCoreSecond, against --max-time. The rate is a constant, not a measurement, so the answer is
/// the same on every machine and under any load; it is five times the benchmark turntable's (about 2
/// million a second per core, docs/PERFORMANCE.md), so the real time of a lit scene is usually longer.
void checkTaskTime(int width, int height, int spp, std::size_t frames, double maxTimeHours) {
    constexpr double kSamplesPerCoreSecond = 1e7;
    const double samples = double(width) * double(height) * double(spp) * double(frames);
    const double seconds = samples / kSamplesPerCoreSecond;
    if (seconds <= maxTimeHours * 3600) return;
    std::ostringstream message;
    message << count(frames, "frame", "frames") << " of " << width << "x" << height << " pixels at " << spp << " spp ("
            << std::setprecision(3) << samples << " samples) would take about " << duration(seconds)
            << " of CPU time at 10 million samples a second per core, more than the " << duration(maxTimeHours * 3600)
            << " allowed (--max-time HOURS allows more)";
    throw Error(ErrorKind::Data, message.str());
}

/// The mean samples per pixel of \p samples over a frame (adaptive sampling takes fewer than spp).
double meanSpp(std::uint64_t samples, const render::RenderSettingsOverride& settings) {
    return double(samples) / (double(settings.width) * double(settings.height));
}

/// Settings that are valid but do nothing, each a warning (the render goes on): blades without a lens,
/// --view (or --look, --exposure) for EXR output, which stays linear, and --min-spp above the spp.
std::vector<std::string> optionWarnings(const scene::SceneDesc& scene, const RenderOptions& o, const std::string& ext) {
    std::vector<std::string> warnings;
    const scene::CameraDesc& camera = scene.camera;
    const auto zero = [](const anim::ScalarChannel& c) {
        return std::all_of(c.keys().begin(), c.keys().end(), [](const auto& key) { return key.value == 0; });
    };
    if (camera.blades > 0 && !camera.aperture && (!camera.lensRadius || zero(*camera.lensRadius)))
        warnings.push_back("camera.blades: " + std::to_string(camera.blades) +
                           " blades, but the camera has no lens (no aperture or lens_radius above 0): everything is sharp, the blades change nothing");
    for (const std::string& warning : viewOptionWarnings(ext, o.view, o.look, o.exposure)) warnings.push_back(warning);
    if (ext == ".exr" && o.view.empty() && scene.render.view != ViewTransform::Standard)
        warnings.push_back("render.view " + viewTransformName(scene.render.view) +
                           " does not apply to .exr output (EXR frames stay linear; it sets how PNG frames look)");
    const int spp = o.spp > 0 ? o.spp : scene.render.spp;
    const int minSpp = o.minSpp > 0 ? o.minSpp : scene.render.minSpp;
    const double threshold = o.noiseThreshold >= 0 ? o.noiseThreshold : scene.render.noiseThreshold;
    if (minSpp > 0 && !(threshold > 0))
        warnings.push_back((o.minSpp > 0 ? "--min-spp " : "render.min_spp ") + std::to_string(minSpp) +
                           " changes nothing without a noise threshold (adaptive sampling is off: every pixel takes " + std::to_string(spp) + " samples)");
    else if (minSpp > spp)
        warnings.push_back((o.minSpp > 0 ? "--min-spp " : "render.min_spp ") + std::to_string(minSpp) + " is more than the " + std::to_string(spp) +
                           " spp: every pixel takes " + std::to_string(spp) + " samples");
    if ((o.denoise || scene.render.denoise) && spp < 2)
        warnings.push_back(std::string(o.denoise ? "--denoise" : "render.denoise") +
                           " with 1 sample per pixel changes nothing: the denoiser weighs pixels by their variance, which one sample does not give (use 2 or more)");
    return warnings;
}

/// The sampling options given on the command line, for the provenance ("" when none).
std::string samplingOverrides(const RenderOptions& o) {
    std::string text;
    const auto add = [&](const char* name, double value) {
        if (value >= 0) text += std::string(text.empty() ? "" : ",") + name + "=" + formatNumber(value);
    };
    if (!o.sampler.empty()) text += "sampler=" + o.sampler;
    if (!o.lightSampler.empty()) text += std::string(text.empty() ? "" : ",") + "light_sampler=" + o.lightSampler;
    add("noise_threshold", o.noiseThreshold);
    add("min_spp", o.minSpp);
    add("clamp_indirect", o.clampIndirect);
    add("filter_glossy", o.filterGlossy);
    return text;
}

}  // namespace

Command addRender(CLI::App& app) {
    auto o = std::make_shared<RenderOptions>();
    CLI::App* c = app.add_subcommand("render", "Render a scene's frames to a PNG or EXR sequence");
    c->add_option("scene", o->scene, "Scene file (.yaml)")->required();
    c->add_option("-o,--output", o->output, "Output pattern, e.g. out/frame_####.png (default: the scene's render.output)");
    c->add_option("--frames", o->frames, "Frames to render: N, A-B, A..B, A-B:STEP, comma-separated (default: all)");
    CLI::Option* chunk =
        c->add_option("--chunk", o->chunk, "Render only block K (0-based) of --chunk-size frames of the selection (a farm task)")
            ->check(atLeastZero());
    CLI::Option* chunkFromEnv =
        c->add_flag("--chunk-from-env", o->chunkFromEnv, "Take --chunk from SLURM_ARRAY_TASK_ID or JOB_COMPLETION_INDEX")->excludes(chunk);
    CLI::Option* chunkSize =
        c->add_option("--chunk-size", o->chunkSize, "Frames per chunk (with --chunk or --chunk-from-env)")->check(aboveZero());
    chunk->needs(chunkSize);
    chunkFromEnv->needs(chunkSize);
    c->add_flag("--check", o->check,
                "Render nothing: list the task's frames and files, which are up to date, and the memory it needs; exit 0 when "
                "there is work, 3 when every frame is up to date");
    c->add_option("--progress", o->progress, "bar (a terminal's default), plain (one line per frame), json (JSON lines) or openjd")
        ->check(CLI::IsMember({"bar", "plain", "json", "openjd"}));
    c->add_option("--log-json", o->logJson, "Write the task's frames (rendered, skipped, failed, times) and summary to this JSON file");
    c->add_option("--spp", o->spp, "Samples per pixel (default: the scene's)")->check(CLI::Range(1, 1 << 20));
    c->add_option("--resolution", o->resolution, "WIDTHxHEIGHT (default: the scene's)");
    c->add_option("--scale", o->scale, "Scale the resolution, e.g. 0.5")->check(CLI::Range(0.01, 16.0));
    c->add_option("--threads", o->threads, "Render threads (default: all cores)")->check(CLI::Range(1, 1024));
    // A whole number of render.seed's range: CLI11 saturated a larger one to 2^63 - 1 without a word
    const CLI::Validator seedRange(
        [](std::string& text) {
            errno = 0;
            char* end = nullptr;
            const long long value = std::strtoll(text.c_str(), &end, 10);
            const bool whole = end != text.c_str() && *end == '\0' && errno != ERANGE && value >= 0;
            return whole ? std::string() : "expected a whole number from 0 to 9223372036854775807, got " + text;
        },
        "INT");
    c->add_option("--seed", o->seed, "Random seed (default: the scene's)")->check(seedRange);
    CLI::Option* overwrite =
        c->add_flag("--overwrite", o->overwrite, "Render every frame, also those whose file is up to date (default: skip them, resuming)");
    c->add_flag("--skip-existing", o->skipExisting, "Skip every frame whose file exists, without checking what made it")->excludes(overwrite);
    c->add_flag("--quiet", o->quiet, "Print errors only");
    c->add_flag("--stats", o->stats, "Print timings and ray counts per frame and in total");
    c->add_flag("--aovs", o->aovs, "EXR only: add depth (Z), normal (N), albedo, variance and motion-vector channels (what keyray denoise needs)");
    c->add_flag("--fixed-noise", o->fixedNoise, "Use the same noise pattern for every frame (A/B tests)");
    c->add_option("--shutter", o->shutter, "Motion blur: shutter length in frames, centred (0.5), placed (0.5:start, 0.5:end) or OPEN,CLOSE (-0.25,0.25); 0: off (default: the scene's render.shutter)");
    c->add_flag("--no-textures", o->noTextures, "Ignore image textures and vertex colours: materials keep their factors (timings)");
    c->add_option("--sampler", o->sampler, "zsobol or independent (default: the scene's render.sampler)")->check(CLI::IsMember({"zsobol", "independent"}));
    c->add_option("--light-sampler", o->lightSampler, "auto, tree, uniform or all: how lights are chosen (default: the scene's render.light_sampler)")
        ->check(CLI::IsMember({"auto", "tree", "uniform", "all"}));
    c->add_option("--noise-threshold", o->noiseThreshold, "Adaptive sampling: a pixel stops below this estimated error; 0 turns it off (default: the scene's)")
        ->check(CLI::Range(0.0, 0.999999));
    c->add_option("--min-spp", o->minSpp, "Adaptive sampling: samples every pixel takes first (default: the scene's; 0: automatic)")->check(CLI::Range(0, 1 << 20));
    c->add_option("--clamp-indirect", o->clampIndirect, "Clamp each sample's indirect light to this (biased; 0: off; default: the scene's)")
        ->check(atLeastZero());
    const CLI::Validator roughness(
        [](std::string& text) {
            char* end = nullptr;
            const double value = std::strtod(text.c_str(), &end);
            return end != text.c_str() && value >= 0 && value <= 1 ? std::string() : "expected a roughness from 0 to 1 (0: off), got " + text;
        },
        "0..1");
    c->add_option("--filter-glossy", o->filterGlossy, "Roughen glossy lobes after a non-specular bounce to at least this roughness (biased; 0: off)")
        ->check(roughness);
    c->add_option("--max-memory", o->maxMemoryGiB, "Refuse a frame whose film and images need more than this many GiB (default: the machine's memory)")
        ->check(aboveZero());
    c->add_option("--max-time", o->maxTimeHours,
                  "Refuse a task whose samples would take more than this many hours of CPU time at 10 million samples a second per core "
                  "(default 168: 7 days)")
        ->check(aboveZero());
    c->add_flag("--denoise", o->denoise, "Denoise the beauty pass (NL-means with the albedo, normal and depth features; EXR keeps the noisy one as noisy.R/G/B)");
    addViewOptions(*c, o->view, o->look, o->exposure);
    c->add_option("--embree-isa", o->embreeIsa, "Pin Embree's instruction set (golden references use sse4.2)")
        ->check(CLI::IsMember({"sse2", "sse4.2", "avx", "avx2", "avx512"}));
    return {c, [o](std::ostream& out, std::ostream& err) {
                // --max-memory also bounds the child process that parses Assimp models (docs/SECURITY.md)
                scene::ImporterLimits importer = scene::currentImporterLimits();
                importer.memoryBytes = o->maxMemoryGiB * 1024.0 * 1024.0 * 1024.0;
                scene::setImporterLimits(importer);
                return renderFrames(scene::loadScene(o->scene), *o, out, err);
            }};
}

ViewSettings viewSettings(const scene::RenderSettings& scene, const std::string& view, const std::string& look, double exposure) {
    ViewSettings settings{scene.view, scene.look, scene.exposure};
    for (const auto& [name, value] : viewTransformNames())
        if (name == view) settings.view = value;
    for (const auto& [name, value] : lookNames())
        if (name == look) settings.look = value;
    if (!std::isnan(exposure)) settings.exposure = exposure;
    if (!lookFitsView(settings.look, settings.view))
        throw Error(ErrorKind::Usage, "--look: the look " + lookName(settings.look) + " is one of the filmic view's, not of " +
                                          viewTransformName(settings.view));
    return settings;
}

void addViewOptions(CLI::App& command, std::string& view, std::string& look, double& exposure, bool fromScene) {
    std::vector<std::string> views, looks;
    for (const auto& entry : viewTransformNames()) views.emplace_back(entry.first);
    for (const auto& entry : lookNames()) looks.emplace_back(entry.first);
    // denoise has no scene: its defaults are the scene format's own (standard, none, 0)
    const std::string of = fromScene ? "the scene's render." : "";
    command.add_option("--view", view, "View transform of 8-bit output: standard, filmic, agx, khronos-neutral (default: " +
                                           (fromScene ? of + "view" : std::string("standard")) + ")")
        ->check(CLI::IsMember(views));
    command.add_option("--look", look, "Look: none, punchy, high-contrast, low-contrast (the last two: filmic only; default: " +
                                           (fromScene ? std::string("the scene's") : std::string("none")) + ")")
        ->check(CLI::IsMember(looks));
    command.add_option("--exposure", exposure, "Exposure of 8-bit output in stops (default: " + (fromScene ? of + "exposure" : std::string("0")) + ")")
        ->check(CLI::Range(-64.0, 64.0));
}

std::vector<std::string> viewOptionWarnings(const std::string& ext, const std::string& view, const std::string& look, double exposure) {
    std::vector<std::string> warnings;
    if (ext == ".exr")
        for (const auto& [option, given] : {std::pair<std::string, bool>{"--view " + view, !view.empty()},
                                            {"--look " + look, !look.empty()},
                                            {"--exposure " + formatNumber(exposure), !std::isnan(exposure)}})
            if (given) warnings.push_back(option + " does not apply to .exr output (EXR frames stay linear; it sets how PNG frames look)");
    return warnings;
}

int renderFrames(const scene::SceneDesc& scene, const RenderOptions& options, std::ostream& out, std::ostream& err) {
    const scene::RenderSettings& r = scene.render;

    render::RenderSettingsOverride settings;
    settings.spp = options.spp;
    settings.seed = options.seed;
    settings.aovs = options.aovs;
    settings.fixedNoise = options.fixedNoise;
    settings.noTextures = options.noTextures;
    settings.embreeIsa = options.embreeIsa;
    if (!options.shutter.empty()) settings.shutter = scene::parseShutter(options.shutter);
    if (!options.sampler.empty()) settings.sampler = options.sampler == "independent" ? scene::SamplerKind::Independent : scene::SamplerKind::ZSobol;
    for (const auto& [name, kind] : scene::lightSamplerNames())
        if (name == options.lightSampler) settings.lightSampler = kind;
    settings.noiseThreshold = options.noiseThreshold;
    settings.minSpp = options.minSpp;
    settings.clampIndirect = options.clampIndirect;
    settings.filterGlossy = options.filterGlossy;
    if (!options.resolution.empty()) {
        const Resolution size = parseResolution(options.resolution);
        settings.width = size.width;
        settings.height = size.height;
    }
    const int baseW = settings.width ? settings.width : r.width, baseH = settings.height ? settings.height : r.height;
    settings.width = std::max(1, int(std::lround(baseW * options.scale)));
    settings.height = std::max(1, int(std::lround(baseH * options.scale)));

    // --scale can take a frame past the largest side a scene may ask for
    const int largest = resourceLimits().maxResolution;
    if (settings.width > largest || settings.height > largest)
        throw Error(ErrorKind::Usage, "--scale: " + std::to_string(settings.width) + "x" + std::to_string(settings.height) +
                                          " is larger than " + std::to_string(largest) + " pixels a side (--max-resolution)");
    checkFrameMemory(settings.width, settings.height, options.aovs, options.maxMemoryGiB);
    const ViewSettings view = viewSettings(r, options.view, options.look, options.exposure);
    const bool denoise = options.denoise || r.denoise;

    const std::string pattern = io::normalisePattern(options.output.empty() ? r.output : options.output);
    const std::string ext = lowerExtension(pattern);
    if (ext != ".png" && ext != ".exr")
        throw Error(ErrorKind::Usage, pattern + ": unknown image format '" + ext + "' (use .png or .exr)");
    if (options.aovs && ext != ".exr") throw Error(ErrorKind::Usage, "--aovs needs an .exr output, got " + pattern);

    // The frames: the selection within the scene's range, then the task's chunk of it
    std::vector<int> frames;
    if (options.frames.empty()) {
        for (int f = r.firstFrame; f <= r.lastFrame; ++f) frames.push_back(f);
    } else {
        std::vector<int> outside;
        for (int f : io::parseFrameSelection(options.frames)) (f >= r.firstFrame && f <= r.lastFrame ? frames : outside).push_back(f);
        if (!outside.empty() && !options.quiet)
            err << "keyray: warning: " << outside.size() << " selected frame" << (outside.size() == 1 ? " is" : "s are")
                << " outside the scene's frames " << r.firstFrame << "-" << r.lastFrame << " and skipped\n";
        if (frames.empty()) throw Error(ErrorKind::Usage, "--frames: no selected frame is inside the scene's frames");
    }
    std::string task = frames.empty() ? "no frames" : frameList(frames);
    if (options.chunkSize > 0 || options.chunk >= 0 || options.chunkFromEnv) {
        if (options.chunkSize < 1) throw Error(ErrorKind::Usage, "--chunk-size: needs --chunk K or --chunk-from-env");
        if (options.chunk < 0 && !options.chunkFromEnv) throw Error(ErrorKind::Usage, "--chunk-size: needs --chunk K or --chunk-from-env");
        const std::int64_t k = options.chunkFromEnv ? chunkFromEnvironment([](const char* name) { return std::getenv(name); }) : options.chunk;
        const std::size_t selected = frames.size();
        frames = chunkFrames(frames, k, options.chunkSize);
        task = "chunk " + std::to_string(k) + " (" + count(std::size_t(options.chunkSize), "frame", "frames") + " a chunk) of " +
               count(selected, "selected frame", "selected frames") + ": " + (frames.empty() ? "no frames" : frameList(frames));
        if (frames.empty()) {
            if (!options.quiet)
                err << "chunk " << k << " is past the end of the " << count(selected, "selected frame", "selected frames") << " ("
                    << (selected + std::size_t(options.chunkSize) - 1) / std::size_t(options.chunkSize) << " chunks of "
                    << options.chunkSize << "): nothing to render\n";
            if (options.check) {
                out << "task: " << task << "\nnothing to do (exit " << int(kExitNothingToDo) << ")\n";
                return int(kExitNothingToDo);
            }
            if (!options.logJson.empty()) writeTaskLog(options.logJson, options.scene, pattern, {}, summarise({}, 0, int(kExitOk)));
            return int(kExitOk);
        }
    }

    // Signals stop the render between tiles and frames, never in the middle of a file
    const StopOnSignals stopGuard;

    // Valid but degenerate (a camera at its look-at point, a fov past 180, an object too large to trace)
    if (!options.quiet)
        for (const auto& warning : scene::degenerateSceneWarnings(scene)) err << "keyray: warning: " << escapeControl(warning) << "\n";
    if (!options.quiet)
        for (const auto& warning : scene.warnings) err << "keyray: warning: " << escapeControl(warning) << "\n";
    if (!options.quiet)
        for (const auto& warning : optionWarnings(scene, options, ext)) err << "keyray: warning: " << warning << "\n";

    // Temporaries of runs that were killed (SIGKILL, a power loss) are removed first
    if (!options.check) {
        const std::vector<std::string> stale = io::removeStaleTemporaries(pattern);
        if (!stale.empty() && !options.quiet)
            err << "keyray: removed " << count(stale.size(), "temporary file", "temporary files") << " left by an interrupted run ("
                << fs::path(stale.front()).filename().string() << (stale.size() > 1 ? ", ..." : "") << ")\n";
    }

    std::unique_ptr<tbb::global_control> threads;
    if (options.threads > 0) threads = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, std::size_t(options.threads));

    const auto start = std::chrono::steady_clock::now();

    // Which frames are done: by default a file counts only when its provenance is the frame that
    // would be rendered now; a folder or anything else that is not a regular file is an error
    ProvenanceInputs inputs;
    inputs.width = settings.width;
    inputs.height = settings.height;
    inputs.spp = settings.spp > 0 ? settings.spp : r.spp;
    inputs.seed = settings.seed >= 0 ? std::uint64_t(settings.seed) : r.seed;
    inputs.maxBounces = r.maxBounces;
    inputs.format = ext.substr(1);
    inputs.aovs = options.aovs;
    inputs.fixedNoise = options.fixedNoise;
    inputs.noTextures = options.noTextures;
    inputs.sampling = samplingOverrides(options);
    inputs.embreeIsa = options.embreeIsa;
    if (ext == ".png" && (view.view != ViewTransform::Standard || view.look != Look::None || view.exposure != 0))
        inputs.display = viewTransformName(view.view) + ", look " + lookName(view.look) + ", exposure " + formatNumber(view.exposure);
    inputs.denoise = denoise;
    if (settings.shutter) inputs.shutter = formatNumber(settings.shutter->open) + "," + formatNumber(settings.shutter->close);
    const std::string sceneHash = sceneContentHash(scene);
    std::vector<PlannedFrame> plan;
    for (const int frame : frames) {
        const std::string path = io::framePath(pattern, frame);
        const bool checkProvenance = !options.overwrite && !options.skipExisting;
        const io::ExistingImage existing = io::inspectImage(path, kProvenanceAttribute, checkProvenance);
        if (existing.state == io::ExistingImage::State::NotAFile)
            throw Error(ErrorKind::CannotCreate, path + ": " + existing.what + " is in the way of frame " + std::to_string(frame) +
                                                     " (only a regular file is a finished frame); move it away or choose another -o");
        std::string reason;
        if (checkProvenance && existing.state == io::ExistingImage::State::Unreadable)
            reason = "the file cannot be read (" + existing.what + ")";
        else if (checkProvenance && existing.state == io::ExistingImage::State::Image)
            reason = existing.attribute.empty()
                         ? "no keyray provenance in the file (made by an older keyray or another tool)"
                         : provenanceDifference(makeProvenance(inputs, sceneHash, frame), parseProvenance(existing.attribute));
        using State = PlannedFrame::State;
        const State state = existing.state == io::ExistingImage::State::Missing ? State::Missing
                            : options.overwrite                                   ? State::Forced
                            : options.skipExisting || reason.empty()              ? State::UpToDate
                                                                                  : State::Stale;
        plan.push_back({frame, path, state, reason});
    }
    const std::size_t toRender = std::size_t(
        std::count_if(plan.begin(), plan.end(), [](const PlannedFrame& f) { return f.state != PlannedFrame::State::UpToDate; }));
    checkTaskTime(settings.width, settings.height, inputs.spp, toRender, options.maxTimeHours);
    if (options.check) return printCheck(scene, settings, task, plan, out);

    std::vector<FrameRecord> records;
    std::vector<int> todo;
    std::vector<std::string> todoReasons;  // why each frame to render is rendered again ("" when missing)
    std::vector<std::pair<std::string, std::vector<int>>> reasons;  // why frames are rendered again, in order
    for (const PlannedFrame& f : plan) {
        if (f.state == PlannedFrame::State::UpToDate) {
            records.push_back({f.frame, f.path, "skipped", options.skipExisting ? "exists" : "up to date", 0, 0});
            continue;
        }
        todo.push_back(f.frame);
        todoReasons.push_back(f.reason);
        if (f.reason.empty()) continue;
        auto same = std::find_if(reasons.begin(), reasons.end(), [&](const auto& entry) { return entry.first == f.reason; });
        if (same == reasons.end()) reasons.emplace_back(f.reason, std::vector<int>{f.frame});
        else same->second.push_back(f.frame);
    }
    const std::size_t skipped = records.size();
    const ProgressStyle style = parseProgressStyle(options.progress, isatty(STDERR_FILENO) != 0);
    if (style == ProgressStyle::Json && !options.quiet) {
        for (const FrameRecord& record : records) err << jsonEvent(record) << "\n";
    } else if (!options.quiet) {
        if (skipped > 0)
            err << "skipped " << count(skipped, "frame", "frames")
                << (options.skipExisting ? (skipped == 1 ? " that exists (--skip-existing)" : " that exist (--skip-existing)")
                                         : (skipped == 1 ? " that is up to date" : " that are up to date"))
                << "\n";
        for (const auto& [reason, list] : reasons) err << frameList(list) << ": " << reason << "; rendering again\n";
    }

    // The log gets every frame of the task, also when the task ends early (a signal, an error)
    const auto finish = [&](int code) {
        for (std::size_t i = records.size() - skipped; i < todo.size(); ++i)
            records.push_back({todo[i], io::framePath(pattern, todo[i]), "not reached", "", 0, 0});
        std::sort(records.begin(), records.end(), [](const FrameRecord& a, const FrameRecord& b) { return a.frame < b.frame; });
        if (!options.logJson.empty()) writeTaskLog(options.logJson, options.scene, pattern, records, summarise(records, secondsSince(start), code));
        return code;
    };
    if (todo.empty()) return finish(int(kExitOk));

    std::optional<render::Renderer> renderer;
    try {
        renderer.emplace(scene, settings);
    } catch (const Error& e) {
        finish(exitCode(e.kind()));
        throw;
    }
    if (const render::EnvironmentMap* map = renderer->environmentMap(); map && !options.quiet)
        if (const std::string w = map->warning(std::get<environments::Map>(scene.environment.kind).file); !w.empty())
            err << "keyray: warning: " << w << "\n";
    const double buildSeconds = secondsSince(start);
    Progress progress(err, style, options.quiet, todo.size());
    render::FrameStats total;
    std::size_t rendered = 0;
    std::uint64_t dropped = 0;
    if (options.stats)
        out << "build " << std::fixed << std::setprecision(3) << buildSeconds * 1e3 << " ms for "
            << count(renderer->renderScene().prototypeCount(), "shape", "shapes") << "\n"
            << "frame,update_ms,commit_ms,render_s,camera_rays,bounce_rays,shadow_rays,mrays_per_s,write_ms,embree_mib,moving,motion_steps,mean_spp\n";

    for (std::size_t i = 0; i < todo.size(); ++i) {
        const int frame = todo[i];
        const std::string path = io::framePath(pattern, frame);
        if (const int signal = stopSignal()) return finish(stoppedBySignal(signal, "before frame " + std::to_string(frame), rendered, err));
        // SIGUSR1 (a time limit is near): the frames so far are whole, the rest is for the requeued task
        if (const int signal = finishSignal()) {
            stoppedBySignal(signal, "before frame " + std::to_string(frame), rendered, err);
            return finish(int(kExitStoppedToResume));
        }
        progress.frameStarted(i, frame);
        render::FrameStats stats;
        FrameRecord record{frame, path, "rendered", todoReasons[i], 0, 0};
        try {
            io::createParentFolder(path);
            const render::Film film = renderer->render(
                frame, stats, [&](std::size_t done, std::size_t tiles) { progress.tile(i, done, tiles, renderer->spp()); },
                [] { return stopSignal() != 0; });
            if (stats.stopped) {
                records.push_back({frame, path, "stopped", signalName(stopSignal()), stats.renderSeconds, 0});
                return finish(stoppedBySignal(stopSignal(), "while rendering frame " + std::to_string(frame), rendered, err));
            }
            const auto writeStart = std::chrono::steady_clock::now();
            const std::map<std::string, std::string> metadata{{kProvenanceAttribute, formatProvenance(makeProvenance(inputs, sceneHash, frame))}};
            std::vector<glm::vec3> denoised;
            if (denoise) {
                const render::DenoiseFrame input = render::denoiseFrame(film);
                denoised = render::makeDenoiser("nlm")->denoise({&input}, 0);
            }
            const std::vector<glm::vec3>* beauty = denoise ? &denoised : nullptr;
            if (ext == ".png") io::writeImageAtomically(film.displayImage(view, beauty), path, OIIO::TypeDesc::UINT8, {}, metadata);
            else
                io::writeImageAtomically(film.exrImage(options.aovs, beauty), path, OIIO::TypeDesc::HALF,
                                         render::Film::exrChannelFormats(options.aovs, denoise), metadata);
            record.renderSeconds = stats.renderSeconds;
            record.writeSeconds = secondsSince(writeStart);
        } catch (const Error& e) {
            records.push_back({frame, path, "failed", e.what(), stats.renderSeconds, 0});
            finish(exitCode(e.kind()));
            throw;
        }
        records.push_back(record);
        ++rendered;
        dropped += stats.droppedSamples;
        total.update.updateSeconds += stats.evaluateSeconds + stats.update.updateSeconds;  // as the frame rows count it
        total.update.commitSeconds += stats.update.commitSeconds;
        total.renderSeconds += stats.renderSeconds;
        total.rays += stats.rays;
        total.samples += stats.samples;
        progress.frameDone(i, record);
        if (options.stats)
            out << frame << ',' << std::setprecision(3) << (stats.evaluateSeconds + stats.update.updateSeconds) * 1e3 << ','
                << stats.update.commitSeconds * 1e3 << ',' << stats.renderSeconds << ',' << stats.rays.camera << ','
                << stats.rays.bounce << ',' << stats.rays.shadow << ',' << double(stats.rays.total()) / stats.renderSeconds / 1e6
                << ',' << record.writeSeconds * 1e3 << ',' << double(stats.embreeBytes) / (1024.0 * 1024.0) << ','
                << stats.movingInstances << ',' << stats.motionSteps << ',' << meanSpp(stats.samples, settings) << '\n';
        // A signal that came while the frame was written: the frame is whole and in place, stop now
        if (const int signal = stopSignal()) return finish(stoppedBySignal(signal, "after frame " + std::to_string(frame), rendered, err));
        if (const int signal = finishSignal(); signal && i + 1 < todo.size()) {
            stoppedBySignal(signal, "after frame " + std::to_string(frame), rendered, err);
            return finish(int(kExitStoppedToResume));
        }
    }
    const TaskSummary summary = summarise(records, secondsSince(start), int(kExitOk));
    if (options.stats && rendered > 0)
        out << "total," << total.update.updateSeconds * 1e3 << ',' << total.update.commitSeconds * 1e3 << ','
            << total.renderSeconds << ',' << total.rays.camera << ',' << total.rays.bounce << ',' << total.rays.shadow << ','
            << double(total.rays.total()) / total.renderSeconds / 1e6 << ',' << summary.writeSeconds * 1e3 << ",,,,"  // embree_mib, moving, motion_steps: per frame only
            << meanSpp(total.samples, settings) / double(rendered) << '\n';
    if (dropped > 0 && !options.quiet)
        err << "keyray: warning: " << count(std::size_t(dropped), "NaN or infinite sample was", "NaN or infinite samples were") << " dropped\n";
    progress.summary(summary);
    return finish(int(kExitOk));
}

}  // namespace keyray::cli
