// keyray video and keyray turntable: from frames (or a scene, or a model) to a video.

#include "commands.hpp"

#include <keyray/cli/app.hpp>
#include <keyray/core/error.hpp>
#include <keyray/io/image_file.hpp>
#include <keyray/io/sequence.hpp>
#include <keyray/io/video.hpp>
#include <keyray/scene/loader.hpp>
#include <keyray/scene/turntable.hpp>

#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <memory>
#include <ostream>

namespace keyray::cli {
namespace {

namespace fs = std::filesystem;

struct VideoCommandOptions {
    std::string input, output;
    double fps = 0;
    int crf = 18;
    bool quiet = false;
    std::string view, look;  ///< for EXR frames; a scene's frames use its own render.view
    double exposure = std::nan("");
};

struct TurntableCommandOptions {
    std::string model, output = "output/turntable.mp4", resolution = "1280x720", sceneOut, up, hdri, animation;
    double seconds = 0, fps = 30;
    int spp = 32;
    bool quiet = false;
    bool denoise = false;
    std::string view, look;
    double exposure = std::nan("");
};

bool isScene(const std::string& path) {
    const std::string ext = fs::path(path).extension().string();
    return ext == ".yaml" || ext == ".yml";
}

/// The summary line, or the stop message after a signal; returns the exit code (128 + the signal then)
int report(const io::VideoResult& result, const std::string& output, double fps, bool quiet, std::ostream& err) {
    if (result.stoppedBySignal) {
        err << "keyray: stopped by " << (result.stoppedBySignal == SIGINT ? "SIGINT" : "SIGTERM") << " while encoding " << output
            << "; ffmpeg stopped, no video written\n";
        return 128 + result.stoppedBySignal;
    }
    if (!quiet)
        err << "wrote " << output << ": " << io::countOf(result.frames, "frame") << " from frame " << result.firstFrame << " at " << fps
            << " fps (" << double(result.frames) / fps << " s)\n";
    return int(kExitOk);
}

io::VideoOptions videoOptions(double fps, int crf) {
    io::VideoOptions v;
    v.fps = fps;
    v.crf = crf;
    return v;
}

}  // namespace

Command addVideo(CLI::App& app) {
    auto o = std::make_shared<VideoCommandOptions>();
    CLI::App* command = app.add_subcommand("video", "Encode a frame sequence (or render a scene first) into .mp4 or .gif with ffmpeg");
    command->add_option("input", o->input, "A frame pattern (frame_####.png), a folder of frames, or a scene (.yaml)")->required();
    command->add_option("-o,--output", o->output, "The video: .mp4, .mov, .mkv (H.264, yuv420p) or .gif")->required();
    command->add_option("--fps", o->fps, "Frames per second (default: the scene's, or 24)")->check(CLI::Range(0.1, 1000.0));
    command->add_option("--crf", o->crf, "H.264 quality, 0 (lossless) to 51")->check(CLI::Range(0, 51))->capture_default_str();
    addViewOptions(*command, o->view, o->look, o->exposure);
    command->add_flag("--quiet", o->quiet, "Print errors only");
    return {command, [o](std::ostream& out, std::ostream& err) {
                double fps = o->fps > 0 ? o->fps : 24;
                if (!isScene(o->input)) {
                    io::VideoOptions options = videoOptions(fps, o->crf);
                    options.view = viewSettings(scene::RenderSettings{}, o->view, o->look, o->exposure);
                    return report(io::encodeVideo(o->input, o->output, options), o->output, fps, o->quiet, err);
                }
                // A scene: check that the video can be made before rendering anything, render what is
                // missing, then encode exactly the scene's frames (not others that match its pattern)
                io::checkVideoOutput(o->output);
                const scene::SceneDesc scene = scene::loadScene(o->input);
                RenderOptions render;
                render.quiet = o->quiet;
                render.view = o->view;
                render.look = o->look;
                render.exposure = o->exposure;
                const int code = renderFrames(scene, render, out, err);
                if (code != kExitOk) return code;
                if (o->fps <= 0) fps = scene.render.fps;
                io::VideoOptions options = videoOptions(fps, o->crf);
                options.view = viewSettings(scene.render, o->view, o->look, o->exposure);
                const io::VideoResult result = io::encodeVideo(scene.render.output, scene.render.firstFrame, scene.render.lastFrame,
                                                               o->output, options);
                return report(result, o->output, fps, o->quiet, err);
            }};
}

Command addTurntable(CLI::App& app) {
    auto o = std::make_shared<TurntableCommandOptions>();
    CLI::App* command = app.add_subcommand("turntable", "Render a seamless 360-degree turntable video of a model (.obj, .bpt, .gltf, .glb, .fbx, .dae, .ply, .stl, ...)");
    command->add_option("model", o->model, "The model: .obj, .bpt (Bezier patches), .gltf, .glb, or any format Assimp reads (.fbx, .dae, .ply, .stl, .3ds, ...)")->required();
    command->add_option("-o,--output", o->output, "The video: .mp4, .mov, .mkv (H.264, yuv420p) or .gif; its PNG frames go beside it, in a folder NAME_frames")->capture_default_str();
    command->add_option("--seconds", o->seconds, "Length of one turn (default: the model's animation's length when it has one, else 4)")
        ->check(CLI::Range(0.05, 3600.0));
    command->add_option("--animation", o->animation,
                        "The model's clip that plays across the turn, by name (or a glTF clip's index), or none (default: the first)");
    command->add_option("--fps", o->fps, "Frames per second")->check(CLI::Range(1.0, 240.0))->capture_default_str();
    command->add_option("--resolution", o->resolution, "WIDTHxHEIGHT")->capture_default_str();
    command->add_option("--spp", o->spp, "Samples per pixel")->check(CLI::Range(1, 1 << 16))->capture_default_str();
    command->add_option("--up", o->up,
                        "The model's up axis: x, y, z, -x, -y, -z (write --up=-z), or auto to guess it from the bounds "
                        "(default: z for .bpt and .stl, y for the others)")
        ->check(CLI::IsMember({"x", "y", "z", "-x", "-y", "-z", "auto"}));
    command->add_option("--scene-out", o->sceneOut, "Also write the generated scene here, for editing");
    command->add_option("--hdri", o->hdri,
                        "Light the model by this equirectangular HDR map (.exr, .hdr; e.g. scenes/hdri/studio.exr), seen behind "
                        "it, instead of the built-in studio");
    command->add_flag("--denoise", o->denoise, "Denoise every frame (NL-means with the albedo, normal and depth features)");
    addViewOptions(*command, o->view, o->look, o->exposure);
    command->add_flag("--quiet", o->quiet, "Print errors only");
    return {command, [o](std::ostream& out, std::ostream& err) {
                // Everything that can fail before the frames are rendered fails first
                io::checkVideoOutput(o->output);
                const Resolution size = parseResolution(o->resolution);
                if (!fs::exists(o->model)) throw Error(ErrorKind::MissingInput, o->model + ": no such file");
                const fs::path video(o->output);
                scene::TurntableOptions t;
                t.model = fs::absolute(o->model).lexically_normal().string();
                t.seconds = o->seconds;
                t.animation = o->animation;
                t.fps = o->fps;
                t.width = size.width;
                t.height = size.height;
                t.spp = o->spp;
                t.up = o->up;
                if (!o->hdri.empty()) {
                    if (!fs::is_regular_file(o->hdri)) throw Error(ErrorKind::MissingInput, "--hdri: " + o->hdri + ": no such file");
                    t.hdri = fs::absolute(o->hdri).lexically_normal().string();
                }
                const scene::TurntableModel model = scene::readTurntableModel(t);
                // The frames go to a folder named for the settings: turntables of other settings never mix
                const fs::path folder = fs::absolute(video.parent_path() / (video.stem().string() + "_frames") / scene::turntableFolderName(t, model));
                t.output = (folder.lexically_normal() / "frame_####.png").string();
                if (!o->quiet)
                    err << "turntable: " << fs::path(o->model).filename().string() << " with " << model.up << " up ("
                        << (o->up == "auto" ? "auto: " : "") << model.upReason << "), frames in " << folder.lexically_normal().string() << "\n";
                if (const std::string warning = scene::turntableRoundingWarning(t, model); !warning.empty()) err << "keyray: warning: " << warning << "\n";
                const std::string yaml = scene::turntableScene(t, model);
                if (!o->sceneOut.empty()) {
                    io::createParentFolder(o->sceneOut);
                    std::ofstream file(o->sceneOut);
                    file << yaml;
                    if (!file) throw Error(ErrorKind::CannotCreate, o->sceneOut + ": cannot be written");
                }
                const scene::SceneDesc scene = scene::parseScene(yaml, "turntable.yaml", "");
                RenderOptions render;
                render.quiet = o->quiet;
                render.denoise = o->denoise;
                render.view = o->view;
                render.look = o->look;
                render.exposure = o->exposure;
                // The folder is this turntable's own: its frames are re-rendered (identically: fixed seed)
                render.overwrite = true;
                const int code = renderFrames(scene, render, out, err);
                if (code != kExitOk) return code;
                const io::VideoResult result = io::encodeVideo(t.output, scene.render.firstFrame, scene.render.lastFrame, o->output,
                                                               videoOptions(o->fps, 18));
                return report(result, o->output, o->fps, o->quiet, err);
            }};
}

}  // namespace keyray::cli
