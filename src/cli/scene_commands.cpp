// keyray validate, keyray eval, keyray plot: the commands that look at a scene without rendering it.

#include "commands.hpp"

#include <keyray/cli/app.hpp>
#include <keyray/core/error.hpp>
#include <keyray/core/text.hpp>
#include <keyray/scene/camera_clearance.hpp>
#include <keyray/scene/channels.hpp>
#include <keyray/scene/degenerate.hpp>
#include <keyray/scene/loader.hpp>
#include <keyray/scene/snapshot.hpp>
#include <keyray/io/plot.hpp>

#include <cmath>
#include <iomanip>
#include <memory>
#include <ostream>
#include <regex>

namespace keyray::cli {
namespace {

struct FrameRange {
    double first, last;
};

/// "A-B" or "A" (fractional and negative frames allowed), or the scene's range when empty.
FrameRange parseFrameRange(const std::string& text, const scene::RenderSettings& render) {
    if (text.empty()) return {double(render.firstFrame), double(render.lastFrame)};
    static const std::regex pattern(R"(^\s*(-?[0-9]+(?:\.[0-9]*)?)\s*(?:-\s*(-?[0-9]+(?:\.[0-9]*)?))?\s*$)");
    std::smatch m;
    if (!std::regex_match(text, m, pattern))
        throw Error(ErrorKind::Usage, "--frames: expected FIRST-LAST or FRAME, got '" + text + "'");
    const double first = std::stod(m[1]);
    const double last = m[2].matched ? std::stod(m[2]) : first;
    if (last < first) throw Error(ErrorKind::Usage, "--frames: the last frame is before the first in '" + text + "'");
    return {first, last};
}

const scene::NamedChannel& findChannel(const std::vector<scene::NamedChannel>& channels, const std::string& name) {
    std::vector<std::string_view> names;
    for (const auto& c : channels) {
        if (c.name == name) return c;
        names.push_back(c.name);
    }
    std::string message = "unknown channel '" + name + "'";
    if (const auto s = closest(name, names)) message += " (did you mean '" + *s + "'?)";
    message += "; 'keyray validate SCENE --channels' lists them";
    throw Error(ErrorKind::Usage, message);
}

/// The sample frames first, first + step, ..., last (last included when the step lands on it).
std::vector<double> sampleFrames(FrameRange range, double step) {
    std::vector<double> frames;
    const auto count = static_cast<long>(std::floor((range.last - range.first) / step + 1e-9));
    if (count > 10'000'000) throw Error(ErrorKind::Usage, "--step: more than 10 million samples");
    for (long i = 0; i <= count; ++i) frames.push_back(range.first + double(i) * step);
    return frames;
}

struct ValidateOptions {
    std::string scene;
    bool channels = false;
};

struct EvalOptions {
    std::string scene, channel, frames;
    double step = 1;
};

struct PlotOptions {
    std::string scene, channel, frames, output;
    double step = 0;
    int width = 960, height = 540;
};

void printSummary(const scene::SceneDesc& scene, const std::vector<scene::NamedChannel>& channels, std::ostream& out) {
    const scene::RenderSettings& r = scene.render;
    const int frames = r.lastFrame - r.firstFrame + 1;
    out << scene.sourcePath << ": valid (keyray format 1)\n";
    out << "  frames      " << r.firstFrame << "-" << r.lastFrame << " (" << frames << " frame" << (frames == 1 ? "" : "s")
        << " at " << formatNumber(r.fps) << " fps, " << std::fixed << std::setprecision(3) << (frames / r.fps)
        << " s" << (r.loop ? ", looping" : "") << ")\n"
        << std::defaultfloat;
    out << "  image       " << r.width << "x" << r.height << ", " << r.spp << " spp, " << r.maxBounces << " bounces, seed "
        << r.seed << "\n";
    out << "  output      " << r.output << "\n";
    auto list = [&](const char* label, const auto& items) {
        out << "  " << label << std::string(12 - std::string(label).size(), ' ') << items.size();
        for (std::size_t i = 0; i < items.size() && i < 8; ++i) out << (i ? ", " : " (") << items[i].name;
        if (items.size() > 8) out << ", ...";
        out << (items.empty() ? "" : ")") << "\n";
    };
    list("objects", scene.objects);
    list("lights", scene.lights);
    // Emissive objects light the scene too (next-event estimation samples them as lights): named apart,
    // as they are at the first frame
    struct Named {
        std::string name;
    };
    std::vector<Named> emitters;
    const scene::FrameSnapshot first = scene::evaluate(scene, r.firstFrame);
    for (std::size_t i = 0; i < scene.objects.size() && i < first.objects.size(); ++i)
        if (first.objects[i].visible && !scene.objects[i].shape.isEmpty() && glm::dot(scene::emission(first.objects[i].material), glm::dvec3(1)) > 0)
            emitters.push_back({scene.objects[i].name});
    if (!emitters.empty()) list("emitters", emitters);
    list("materials", scene.materials);
    std::vector<std::string> animated;
    for (const auto& c : channels)
        if (c.animated && !c.keyTimes.empty()) animated.push_back(c.name);
    out << "  animated    " << animated.size() << " channel" << (animated.size() == 1 ? "" : "s");
    for (std::size_t i = 0; i < animated.size(); ++i) out << (i ? ", " : ": ") << animated[i];
    out << "\n";
}

}  // namespace

Command addValidate(CLI::App& app) {
    auto o = std::make_shared<ValidateOptions>();
    CLI::App* command = app.add_subcommand("validate", "Load and check a scene; print a summary, render nothing");
    command->add_option("scene", o->scene, "Scene file (.yaml)")->required();
    command->add_flag("--channels", o->channels, "List every channel name (for eval and plot)");
    return {command, [o](std::ostream& out, std::ostream& err) {
                const scene::SceneDesc scene = scene::loadScene(o->scene);
                const auto channels = scene::listChannels(scene);
                printSummary(scene, channels, out);
                for (const scene::ObjectDesc& object : scene.objects) {
                    // A model's animation clips, with their lengths, and the one that plays
                    if (object.clips.empty()) continue;
                    out << "clips of " << escapeControl(object.name) << ":\n";
                    for (const scene::ClipInfo& clip : object.clips)
                        // To a tenth of a millisecond (2.0417 s, not 2.041666666666667 s), and in frames at the scene's rate
                        out << "  " << escapeControl(clip.name) << "  " << formatNumber(std::round(clip.length * 1e4) / 1e4) << " s, "
                            << formatNumber(std::round(clip.length * scene.render.fps * 100) / 100) << " frames" << (clip.playing ? "  (playing)" : "") << "\n";
                }
                if (o->channels)
                    for (const auto& c : channels) out << "  " << c.name << (c.animated && !c.keyTimes.empty() ? "  (animated)" : "") << "\n";
                // Valid, but a frame would show the inside of an object or one surface filling the view
                for (const auto& problem : scene::checkCameraClearance(scene)) err << "keyray: warning: " << problem.message() << "\n";
                for (const auto& warning : scene::degenerateSceneWarnings(scene)) err << "keyray: warning: " << escapeControl(warning) << "\n";
                for (const auto& warning : scene.warnings) err << "keyray: warning: " << escapeControl(warning) << "\n";
                return int(kExitOk);
            }};
}

Command addEval(CLI::App& app) {
    auto o = std::make_shared<EvalOptions>();
    CLI::App* command = app.add_subcommand("eval", "Print a channel's value per frame as CSV");
    command->add_option("scene", o->scene, "Scene file (.yaml)")->required();
    command->add_option("channel", o->channel, "Channel, e.g. camera.position, objects.ball.world_position")->required();
    command->add_option("--frames", o->frames, "FIRST-LAST (default: the scene's frames)");
    command->add_option("--step", o->step, "Frame step; fractional steps give fractional frames")->capture_default_str()->check(aboveZero());
    return {command, [o](std::ostream& out, std::ostream&) {
                const scene::SceneDesc scene = scene::loadScene(o->scene);
                const auto channels = scene::listChannels(scene);
                const scene::NamedChannel& channel = findChannel(channels, o->channel);
                const auto frames = sampleFrames(parseFrameRange(o->frames, scene.render), o->step);
                out << "frame";
                for (const auto& c : channel.components) out << ',' << c;
                out << '\n';
                for (double frame : frames) {
                    out << formatNumber(frame);
                    for (double v : channel.evaluate(scene.render.timeOfFrame(frame))) out << ',' << formatNumber(v);
                    out << '\n';
                }
                return int(kExitOk);
            }};
}

Command addPlot(CLI::App& app) {
    auto o = std::make_shared<PlotOptions>();
    CLI::App* command = app.add_subcommand("plot", "Plot a channel's components over the frames as a PNG");
    command->add_option("scene", o->scene, "Scene file (.yaml)")->required();
    command->add_option("channel", o->channel, "Channel, e.g. objects.ball.position")->required();
    command->add_option("-o,--output", o->output, "PNG file to write")->required();
    command->add_option("--frames", o->frames, "FIRST-LAST (default: the scene's frames)");
    command->add_option("--size", o->width, "Width in pixels (the height is 9/16 of it)")->capture_default_str()->check(CLI::Range(320, 8192));
    return {command, [o](std::ostream& out, std::ostream&) {
                const scene::SceneDesc scene = scene::loadScene(o->scene);
                const auto channels = scene::listChannels(scene);
                const scene::NamedChannel& channel = findChannel(channels, o->channel);
                const FrameRange range = parseFrameRange(o->frames, scene.render);
                io::PlotRequest request;
                request.title = channel.name + "  (" + scene.sourcePath + ")";
                request.firstFrame = range.first;
                request.lastFrame = range.last;
                request.width = o->width;
                request.height = o->width * 9 / 16;
                request.components = channel.components;
                const int samples = std::max(2, request.width);
                for (int i = 0; i < samples; ++i) {
                    const double frame = range.first + (range.last - range.first) * i / (samples - 1);
                    request.frames.push_back(frame);
                    request.values.push_back(channel.evaluate(scene.render.timeOfFrame(frame)));
                }
                for (double t : channel.keyTimes) {
                    const double frame = scene.render.frameOfTime(t);
                    if (frame < range.first - 1e-9 || frame > range.last + 1e-9) continue;
                    request.keyFrames.push_back(frame);
                    request.keyValues.push_back(channel.evaluate(t));
                }
                io::writePlot(request, o->output);
                out << "wrote " << o->output << "\n";
                return int(kExitOk);
            }};
}

}  // namespace keyray::cli
