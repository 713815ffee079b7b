// keyray render: renders a scene's frames to an image sequence.

#include "commands.hpp"

#include <keyray/cli/app.hpp>
#include <keyray/core/error.hpp>
#include <keyray/core/text.hpp>
#include <keyray/io/image_file.hpp>
#include <keyray/io/sequence.hpp>
#include <keyray/render/renderer.hpp>
#include <keyray/scene/loader.hpp>

#include <tbb/global_control.h>

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <memory>
#include <mutex>
#include <ostream>
#include <regex>
#include <sstream>

namespace keyray::cli {
namespace {

namespace fs = std::filesystem;

double secondsSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::string duration(double seconds) {
    std::ostringstream out;
    if (seconds < 60) out << std::fixed << std::setprecision(seconds < 10 ? 2 : 1) << seconds << " s";
    else out << int(seconds / 60) << " min " << int(std::fmod(seconds, 60)) << " s";
    return out.str();
}

/// The progress line on a terminal: frames, samples, elapsed time and ETA, redrawn in place.
class Progress {
public:
    Progress(std::ostream& err, bool terminal, bool quiet, std::size_t frames)
        : err_(err), terminal_(terminal), quiet_(quiet), frames_(frames), start_(std::chrono::steady_clock::now()) {}

    void tile(std::size_t frameIndex, std::size_t done, std::size_t total, int spp) {
        if (quiet_ || !terminal_) return;
        std::lock_guard<std::mutex> lock(mutex_);
        const double elapsed = secondsSince(start_);
        const double fraction = (double(frameIndex) + double(done) / double(total)) / double(frames_);
        if (elapsed - lastDraw_ < 0.1 && done != total) return;
        lastDraw_ = elapsed;
        constexpr int kWidth = 28;
        const int filled = int(fraction * kWidth);
        err_ << "\r[" << std::string(std::size_t(filled), '#') << std::string(std::size_t(kWidth - filled), ' ') << "] frame "
             << frameIndex + 1 << "/" << frames_ << ", " << spp << " spp, " << duration(elapsed);
        if (fraction > 0.01) err_ << ", ETA " << duration(elapsed / fraction - elapsed);
        err_ << "   " << std::flush;
    }
    void frameDone(const std::string& line) {
        if (quiet_) return;
        std::lock_guard<std::mutex> lock(mutex_);
        if (terminal_) err_ << "\r\033[K";
        err_ << line << "\n" << std::flush;
    }

private:
    std::ostream& err_;
    bool terminal_, quiet_;
    std::size_t frames_;
    std::chrono::steady_clock::time_point start_;
    std::mutex mutex_;
    double lastDraw_ = -1;
};

}  // namespace

Resolution parseResolution(const std::string& text) {
    static const std::regex pattern(R"(^(\d{1,5})x(\d{1,5})$)");
    std::smatch m;
    if (!std::regex_match(text, m, pattern)) throw Error(ErrorKind::Usage, "--resolution: expected WIDTHxHEIGHT, got '" + text + "'");
    const Resolution r{std::stoi(m[1]), std::stoi(m[2])};
    if (r.width < 1 || r.height < 1 || r.width > 32768 || r.height > 32768)
        throw Error(ErrorKind::Usage, "--resolution: sizes must be 1 to 32768, got '" + text + "'");
    return r;
}

Command addRender(CLI::App& app) {
    auto o = std::make_shared<RenderOptions>();
    CLI::App* c = app.add_subcommand("render", "Render a scene's frames to a PNG or EXR sequence");
    c->add_option("scene", o->scene, "Scene file (.yaml)")->required();
    c->add_option("-o,--output", o->output, "Output pattern, e.g. out/frame_####.png (default: the scene's render.output)");
    c->add_option("--frames", o->frames, "Frames to render: N, A-B, A-B:STEP, comma-separated (default: all)");
    c->add_option("--spp", o->spp, "Samples per pixel (default: the scene's)")->check(CLI::Range(1, 1 << 20));
    c->add_option("--resolution", o->resolution, "WIDTHxHEIGHT (default: the scene's)");
    c->add_option("--scale", o->scale, "Scale the resolution, e.g. 0.5")->check(CLI::Range(0.01, 16.0));
    c->add_option("--threads", o->threads, "Render threads (default: all cores)")->check(CLI::Range(1, 1024));
    c->add_option("--seed", o->seed, "Random seed (default: the scene's)")->check(CLI::NonNegativeNumber);
    c->add_flag("--overwrite", o->overwrite, "Render frames whose file exists (default: skip them, resuming)");
    c->add_flag("--quiet", o->quiet, "Print errors only");
    c->add_flag("--stats", o->stats, "Print timings and ray counts per frame and in total");
    c->add_flag("--aovs", o->aovs, "EXR only: add depth (Z), normal (N) and albedo channels");
    c->add_flag("--fixed-noise", o->fixedNoise, "Use the same noise pattern for every frame (A/B tests)");
    c->add_option("--embree-isa", o->embreeIsa, "Pin Embree's instruction set (golden references use sse4.2)")
        ->check(CLI::IsMember({"sse2", "sse4.2", "avx", "avx2", "avx512"}));
    return {c, [o](std::ostream& out, std::ostream& err) { return renderFrames(scene::loadScene(o->scene), *o, out, err); }};
}

int renderFrames(const scene::SceneDesc& scene, const RenderOptions& options, std::ostream& out, std::ostream& err) {
    const scene::RenderSettings& r = scene.render;

    render::RenderSettingsOverride settings;
    settings.spp = options.spp;
    settings.seed = options.seed;
    settings.aovs = options.aovs;
    settings.fixedNoise = options.fixedNoise;
    settings.embreeIsa = options.embreeIsa;
    if (!options.resolution.empty()) {
        const Resolution size = parseResolution(options.resolution);
        settings.width = size.width;
        settings.height = size.height;
    }
    const int baseW = settings.width ? settings.width : r.width, baseH = settings.height ? settings.height : r.height;
    settings.width = std::max(1, int(std::lround(baseW * options.scale)));
    settings.height = std::max(1, int(std::lround(baseH * options.scale)));

    const std::string pattern = io::normalisePattern(options.output.empty() ? r.output : options.output);
    const std::string ext = lowerExtension(pattern);
    if (ext != ".png" && ext != ".exr")
        throw Error(ErrorKind::Usage, pattern + ": unknown image format '" + ext + "' (use .png or .exr)");
    if (options.aovs && ext != ".exr") throw Error(ErrorKind::Usage, "--aovs needs an .exr output, got " + pattern);

    // The frames: the selection within the scene's range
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

    std::unique_ptr<tbb::global_control> threads;
    if (options.threads > 0) threads = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism, std::size_t(options.threads));

    const auto start = std::chrono::steady_clock::now();
    render::Renderer renderer(scene, settings);
    const double buildSeconds = secondsSince(start);
    Progress progress(err, isatty(STDERR_FILENO) != 0, options.quiet, frames.size());
    render::FrameStats total;
    double totalWrite = 0;
    std::size_t rendered = 0, skipped = 0;
    std::uint64_t dropped = 0;
    if (options.stats)
        out << "build " << std::fixed << std::setprecision(3) << buildSeconds * 1e3 << " ms for "
            << renderer.renderScene().prototypeCount() << " shapes\n"
            << "frame,update_ms,commit_ms,render_s,camera_rays,bounce_rays,shadow_rays,mrays_per_s,write_ms\n";

    for (std::size_t i = 0; i < frames.size(); ++i) {
        const int frame = frames[i];
        const std::string path = io::framePath(pattern, frame);
        if (!options.overwrite && fs::exists(path)) {
            ++skipped;
            progress.frameDone("frame " + std::to_string(frame) + ": " + path + " exists, skipped (--overwrite renders it again)");
            continue;
        }
        io::createParentFolder(path);
        render::FrameStats stats;
        const render::Film film = renderer.render(frame, stats, [&](std::size_t done, std::size_t count) {
            progress.tile(i, done, count, renderer.spp());
        });
        const auto writeStart = std::chrono::steady_clock::now();
        if (ext == ".png") io::writeImageAtomically(film.displayImage(r.exposure), path, OIIO::TypeDesc::UINT8);
        else io::writeImageAtomically(film.exrImage(options.aovs), path, OIIO::TypeDesc::HALF, render::Film::exrChannelFormats(options.aovs));
        const double writeSeconds = secondsSince(writeStart);
        ++rendered;
        dropped += stats.droppedSamples;
        total.update.updateSeconds += stats.update.updateSeconds;
        total.update.commitSeconds += stats.update.commitSeconds;
        total.renderSeconds += stats.renderSeconds;
        total.rays += stats.rays;
        totalWrite += writeSeconds;
        progress.frameDone("frame " + std::to_string(frame) + ": " + path + " (" + duration(stats.renderSeconds) + ")");
        if (options.stats)
            out << frame << ',' << std::setprecision(3) << (stats.evaluateSeconds + stats.update.updateSeconds) * 1e3 << ','
                << stats.update.commitSeconds * 1e3 << ',' << stats.renderSeconds << ',' << stats.rays.camera << ','
                << stats.rays.bounce << ',' << stats.rays.shadow << ',' << double(stats.rays.total()) / stats.renderSeconds / 1e6
                << ',' << writeSeconds * 1e3 << '\n';
    }
    if (options.stats && rendered > 0)
        out << "total," << total.update.updateSeconds * 1e3 << ',' << total.update.commitSeconds * 1e3 << ','
            << total.renderSeconds << ',' << total.rays.camera << ',' << total.rays.bounce << ',' << total.rays.shadow << ','
            << double(total.rays.total()) / total.renderSeconds / 1e6 << ',' << totalWrite * 1e3 << '\n';
    if (dropped > 0 && !options.quiet) err << "keyray: warning: " << dropped << " NaN or infinite samples were dropped\n";
    if (!options.quiet)
        err << "rendered " << rendered << " frame" << (rendered == 1 ? "" : "s") << (skipped ? ", skipped " + std::to_string(skipped) : "")
            << " in " << duration(secondsSince(start)) << "\n";
    return int(kExitOk);
}

}  // namespace keyray::cli
