// keyray render: renders a scene's frames to an image sequence.

#include "commands.hpp"
#include "provenance.hpp"

#include <keyray/cli/app.hpp>
#include <keyray/core/error.hpp>
#include <keyray/core/signals.hpp>
#include <keyray/core/text.hpp>
#include <keyray/io/atomic_file.hpp>
#include <keyray/io/image_file.hpp>
#include <keyray/io/sequence.hpp>
#include <keyray/render/renderer.hpp>
#include <keyray/scene/degenerate.hpp>
#include <keyray/scene/loader.hpp>

#include <tbb/global_control.h>

#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <map>
#include <memory>
#include <mutex>
#include <ostream>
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

std::string signalName(int signal) { return signal == SIGINT ? "SIGINT" : signal == SIGTERM ? "SIGTERM" : "signal " + std::to_string(signal); }

/// The stop message and exit code after a signal: 128 + the signal, as a shell reports it.
int stoppedBySignal(int signal, const std::string& where, std::size_t written, std::ostream& err) {
    err << "keyray: stopped by " << signalName(signal) << " " << where << "; " << count(written, "frame", "frames")
        << " written, none partly (run again to resume)\n";
    return 128 + signal;
}

}  // namespace

Resolution parseResolution(const std::string& text) {
    // The same parser as the scene's `resolution: WIDTHxHEIGHT`
    const auto size = parseWidthHeight(text);
    if (!size) throw Error(ErrorKind::Usage, "--resolution: expected WIDTHxHEIGHT, got '" + text + "'");
    const Resolution r{size->first, size->second};
    if (r.width < 1 || r.height < 1 || r.width > 32768 || r.height > 32768)
        throw Error(ErrorKind::Usage, "--resolution: sizes must be 1 to 32768, got '" + text + "'");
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

}  // namespace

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
    CLI::Option* overwrite =
        c->add_flag("--overwrite", o->overwrite, "Render every frame, also those whose file is up to date (default: skip them, resuming)");
    c->add_flag("--skip-existing", o->skipExisting, "Skip every frame whose file exists, without checking what made it")->excludes(overwrite);
    c->add_flag("--quiet", o->quiet, "Print errors only");
    c->add_flag("--stats", o->stats, "Print timings and ray counts per frame and in total");
    c->add_flag("--aovs", o->aovs, "EXR only: add depth (Z), normal (N) and albedo channels");
    c->add_flag("--fixed-noise", o->fixedNoise, "Use the same noise pattern for every frame (A/B tests)");
    c->add_option("--max-memory", o->maxMemoryGiB, "Refuse a frame whose film and images need more than this many GiB (default: the machine's memory)")
        ->check(CLI::PositiveNumber);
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

    checkFrameMemory(settings.width, settings.height, options.aovs, options.maxMemoryGiB);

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

    // Signals stop the render between tiles and frames, never in the middle of a file
    const StopOnSignals stopGuard;

    // Valid but degenerate (a camera at its look-at point, a fov past 180, an object too large to trace)
    if (!options.quiet)
        for (const auto& warning : scene::degenerateSceneWarnings(scene)) err << "keyray: warning: " << escapeControl(warning) << "\n";

    // Temporaries of runs that were killed (SIGKILL, a power loss) are removed first
    const std::vector<std::string> stale = io::removeStaleTemporaries(pattern);
    if (!stale.empty() && !options.quiet)
        err << "keyray: removed " << count(stale.size(), "temporary file", "temporary files") << " left by an interrupted run ("
            << fs::path(stale.front()).filename().string() << (stale.size() > 1 ? ", ..." : "") << ")\n";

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
    inputs.embreeIsa = options.embreeIsa;
    const std::string sceneHash = sceneContentHash(scene);
    std::vector<int> todo, skipped;
    std::vector<std::pair<std::string, std::vector<int>>> reasons;  // why frames are rendered again, in order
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
        const bool done = existing.state != io::ExistingImage::State::Missing && !options.overwrite && (options.skipExisting || reason.empty());
        if (done) {
            skipped.push_back(frame);
            continue;
        }
        todo.push_back(frame);
        if (reason.empty()) continue;
        auto same = std::find_if(reasons.begin(), reasons.end(), [&](const auto& entry) { return entry.first == reason; });
        if (same == reasons.end()) reasons.emplace_back(reason, std::vector<int>{frame});
        else same->second.push_back(frame);
    }
    if (!options.quiet) {
        if (!skipped.empty())
            err << "skipped " << count(skipped.size(), "frame", "frames")
                << (options.skipExisting ? (skipped.size() == 1 ? " that exists (--skip-existing)" : " that exist (--skip-existing)")
                                         : (skipped.size() == 1 ? " that is up to date" : " that are up to date"))
                << "\n";
        for (const auto& [reason, list] : reasons) err << frameList(list) << ": " << reason << "; rendering again\n";
    }

    if (todo.empty()) return int(kExitOk);

    render::Renderer renderer(scene, settings);
    const double buildSeconds = secondsSince(start);
    Progress progress(err, isatty(STDERR_FILENO) != 0, options.quiet, todo.size());
    render::FrameStats total;
    double totalWrite = 0;
    std::size_t rendered = 0;
    std::uint64_t dropped = 0;
    if (options.stats)
        out << "build " << std::fixed << std::setprecision(3) << buildSeconds * 1e3 << " ms for "
            << count(renderer.renderScene().prototypeCount(), "shape", "shapes") << "\n"
            << "frame,update_ms,commit_ms,render_s,camera_rays,bounce_rays,shadow_rays,mrays_per_s,write_ms\n";

    for (std::size_t i = 0; i < todo.size(); ++i) {
        const int frame = todo[i];
        const std::string path = io::framePath(pattern, frame);
        if (const int signal = stopSignal()) return stoppedBySignal(signal, "before frame " + std::to_string(frame), rendered, err);
        io::createParentFolder(path);
        render::FrameStats stats;
        const render::Film film = renderer.render(
            frame, stats, [&](std::size_t done, std::size_t tiles) { progress.tile(i, done, tiles, renderer.spp()); },
            [] { return stopSignal() != 0; });
        if (stats.stopped) return stoppedBySignal(stopSignal(), "while rendering frame " + std::to_string(frame), rendered, err);
        const auto writeStart = std::chrono::steady_clock::now();
        const std::map<std::string, std::string> metadata{{kProvenanceAttribute, formatProvenance(makeProvenance(inputs, sceneHash, frame))}};
        if (ext == ".png") io::writeImageAtomically(film.displayImage(r.exposure), path, OIIO::TypeDesc::UINT8, {}, metadata);
        else io::writeImageAtomically(film.exrImage(options.aovs), path, OIIO::TypeDesc::HALF, render::Film::exrChannelFormats(options.aovs), metadata);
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
        // A signal that came while the frame was written: the frame is whole and in place, stop now
        if (const int signal = stopSignal()) return stoppedBySignal(signal, "after frame " + std::to_string(frame), rendered, err);
    }
    if (options.stats && rendered > 0)
        out << "total," << total.update.updateSeconds * 1e3 << ',' << total.update.commitSeconds * 1e3 << ','
            << total.renderSeconds << ',' << total.rays.camera << ',' << total.rays.bounce << ',' << total.rays.shadow << ','
            << double(total.rays.total()) / total.renderSeconds / 1e6 << ',' << totalWrite * 1e3 << '\n';
    if (dropped > 0 && !options.quiet)
        err << "keyray: warning: " << count(std::size_t(dropped), "NaN or infinite sample was", "NaN or infinite samples were") << " dropped\n";
    if (!options.quiet)
        err << "rendered " << count(rendered, "frame", "frames") << " in " << duration(secondsSince(start)) << "\n";
    return int(kExitOk);
}

}  // namespace keyray::cli
