// keyray render: renders a scene's frames to an image sequence.

#include "chunks.hpp"
#include "commands.hpp"
#include "progress.hpp"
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
    const std::size_t after = residentBytes(), built = after > before ? after - before : 0;
    std::size_t triangles = 0, arrays = 0;
    for (std::size_t i = 0; i < renderer.renderScene().prototypeCount(); ++i) {
        const shapes::Prototype& p = renderer.renderScene().prototype(int(i));
        triangles += p.mesh.triangleCount();
        arrays += (p.mesh.positions.size() + p.mesh.normals.size()) * sizeof(glm::vec3) + p.mesh.indices.size() * sizeof(unsigned) +
                  p.areaCdf.size() * sizeof(float);
    }
    const std::size_t pixels = std::size_t(renderer.width()) * std::size_t(renderer.height());
    // The accumulation buffer, and the float image written from it (at most 11 channels: RGBA, Z, N, albedo)
    const std::size_t film = pixels * (sizeof(render::Pixel) + 11 * sizeof(float));
    out << "memory: geometry " << byteSize(arrays) << " (" << count(triangles, "triangle", "triangles") << " in "
        << count(renderer.renderScene().prototypeCount(), "shape", "shapes") << "; building it with Embree (device and BVHs) added " << byteSize(built)
        << " to the process), film " << byteSize(film) << " (" << renderer.width() << "x" << renderer.height()
        << "), total about " << byteSize(std::max(arrays, built) + film) << "\n";
    return int(kExitOk);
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
    c->add_option("--frames", o->frames, "Frames to render: N, A-B, A..B, A-B:STEP, comma-separated (default: all)");
    CLI::Option* chunk =
        c->add_option("--chunk", o->chunk, "Render only block K (0-based) of --chunk-size frames of the selection (a farm task)")
            ->check(CLI::NonNegativeNumber);
    CLI::Option* chunkFromEnv =
        c->add_flag("--chunk-from-env", o->chunkFromEnv, "Take --chunk from SLURM_ARRAY_TASK_ID or JOB_COMPLETION_INDEX")->excludes(chunk);
    CLI::Option* chunkSize =
        c->add_option("--chunk-size", o->chunkSize, "Frames per chunk (with --chunk or --chunk-from-env)")->check(CLI::PositiveNumber);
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
    c->add_option("--seed", o->seed, "Random seed (default: the scene's)")->check(CLI::NonNegativeNumber);
    CLI::Option* overwrite =
        c->add_flag("--overwrite", o->overwrite, "Render every frame, also those whose file is up to date (default: skip them, resuming)");
    c->add_flag("--skip-existing", o->skipExisting, "Skip every frame whose file exists, without checking what made it")->excludes(overwrite);
    c->add_flag("--quiet", o->quiet, "Print errors only");
    c->add_flag("--stats", o->stats, "Print timings and ray counts per frame and in total");
    c->add_flag("--aovs", o->aovs, "EXR only: add depth (Z), normal (N) and albedo channels");
    c->add_flag("--fixed-noise", o->fixedNoise, "Use the same noise pattern for every frame (A/B tests)");
    c->add_flag("--no-textures", o->noTextures, "Ignore image textures and vertex colours: materials keep their factors (timings)");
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
    settings.noTextures = options.noTextures;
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
    inputs.embreeIsa = options.embreeIsa;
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
            << "frame,update_ms,commit_ms,render_s,camera_rays,bounce_rays,shadow_rays,mrays_per_s,write_ms\n";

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
            if (ext == ".png") io::writeImageAtomically(film.displayImage(r.exposure), path, OIIO::TypeDesc::UINT8, {}, metadata);
            else io::writeImageAtomically(film.exrImage(options.aovs), path, OIIO::TypeDesc::HALF, render::Film::exrChannelFormats(options.aovs), metadata);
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
        total.update.updateSeconds += stats.update.updateSeconds;
        total.update.commitSeconds += stats.update.commitSeconds;
        total.renderSeconds += stats.renderSeconds;
        total.rays += stats.rays;
        progress.frameDone(i, record);
        if (options.stats)
            out << frame << ',' << std::setprecision(3) << (stats.evaluateSeconds + stats.update.updateSeconds) * 1e3 << ','
                << stats.update.commitSeconds * 1e3 << ',' << stats.renderSeconds << ',' << stats.rays.camera << ','
                << stats.rays.bounce << ',' << stats.rays.shadow << ',' << double(stats.rays.total()) / stats.renderSeconds / 1e6
                << ',' << record.writeSeconds * 1e3 << '\n';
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
            << double(total.rays.total()) / total.renderSeconds / 1e6 << ',' << summary.writeSeconds * 1e3 << '\n';
    if (dropped > 0 && !options.quiet)
        err << "keyray: warning: " << count(std::size_t(dropped), "NaN or infinite sample was", "NaN or infinite samples were") << " dropped\n";
    progress.summary(summary);
    return finish(int(kExitOk));
}

}  // namespace keyray::cli
