// keyray denoise: denoises an EXR sequence rendered with --aovs, each frame with its neighbours in time.

#include "commands.hpp"
#include "provenance.hpp"

#include <keyray/cli/app.hpp>
#include <keyray/core/error.hpp>
#include <keyray/core/text.hpp>
#include <keyray/io/image_file.hpp>
#include <keyray/io/sequence.hpp>
#include <keyray/render/denoise.hpp>

#include <OpenImageIO/imageio.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <map>
#include <memory>
#include <ostream>

namespace keyray::cli {
namespace {

namespace fs = std::filesystem;

struct DenoiseOptions {
    std::string input, output, backend = "nlm", view, look;
    double exposure = std::nan("");
    int window = 1;
    bool quiet = false, stats = false;
};

/// A frame read back: the denoiser's buffers, and every channel as stored (rewritten with the result).
struct StoredFrame {
    render::DenoiseFrame buffers;
    OIIO::ImageBuf image;
    std::vector<OIIO::TypeDesc> formats;
};

/// The channels the denoiser needs, as `keyray render --aovs` writes them.
constexpr const char* kNeeded[] = {"R",        "G",        "B",        "Z",          "N.X",        "N.Y",       "N.Z",
                                   "albedo.R", "albedo.G", "albedo.B", "variance.R", "variance.G", "variance.B"};

StoredFrame readFrame(const std::string& path) {
    auto in = OIIO::ImageInput::open(path);
    if (!in) throw Error(ErrorKind::MissingInput, path + ": cannot be read as an image: " + OIIO::geterror());
    const OIIO::ImageSpec spec = in->spec();
    std::map<std::string, int> channel;
    for (int c = 0; c < spec.nchannels; ++c) channel[spec.channelnames[std::size_t(c)]] = c;
    for (const char* name : kNeeded)
        if (!channel.count(name))
            throw Error(ErrorKind::Data, path + ": no " + name + " channel (denoise reads EXR frames rendered with --aovs, which add depth, normal, "
                                                "albedo and variance)");
    if (channel.count("noisy.R")) throw Error(ErrorKind::Data, path + ": already denoised (it has a noisy.R channel)");
    StoredFrame frame;
    frame.image.reset(spec);
    if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::FLOAT, frame.image.localpixels()) || in->has_error())
        throw Error(ErrorKind::MissingInput, path + ": cannot be decoded: " + in->geterror());
    frame.formats = spec.channelformats.empty() ? std::vector<OIIO::TypeDesc>(std::size_t(spec.nchannels), spec.format) : spec.channelformats;
    render::DenoiseFrame& b = frame.buffers;
    b.resize(spec.width, spec.height);
    const std::size_t n = std::size_t(spec.width) * std::size_t(spec.height);
    const float* v = static_cast<const float*>(frame.image.localpixels());
    const auto get = [&](std::size_t pixel, const char* name) { return v[pixel * std::size_t(spec.nchannels) + std::size_t(channel[name])]; };
    const auto vec = [&](std::size_t pixel, const char* a, const char* g, const char* c) { return glm::vec3(get(pixel, a), get(pixel, g), get(pixel, c)); };
    for (std::size_t i = 0; i < n; ++i) {
        b.color[i] = vec(i, "R", "G", "B");
        b.variance[i] = vec(i, "variance.R", "variance.G", "variance.B");
        b.albedo[i] = vec(i, "albedo.R", "albedo.G", "albedo.B");
        b.normal[i] = vec(i, "N.X", "N.Y", "N.Z");
        b.depth[i] = get(i, "Z");
    }
    return frame;
}

/// The stored frame with R, G, B replaced by \p denoised and the noisy values appended as noisy.R/G/B.
OIIO::ImageBuf denoisedExr(const StoredFrame& frame, const std::vector<glm::vec3>& denoised, std::vector<OIIO::TypeDesc>& formats) {
    const OIIO::ImageSpec& in = frame.image.spec();
    OIIO::ImageSpec spec = in;
    spec.nchannels = in.nchannels + 3;
    for (const char* name : {"noisy.R", "noisy.G", "noisy.B"}) spec.channelnames.emplace_back(name);
    OIIO::ImageBuf image(spec);
    const float* src = static_cast<const float*>(frame.image.localpixels());
    float* dst = static_cast<float*>(image.localpixels());
    const auto c = [&](const char* name) { return in.channelindex(name); };
    const int r = c("R"), g = c("G"), b = c("B");
    for (std::size_t i = 0; i < denoised.size(); ++i) {
        const float* s = src + i * std::size_t(in.nchannels);
        float* d = dst + i * std::size_t(spec.nchannels);
        std::copy(s, s + in.nchannels, d);
        d[in.nchannels] = s[r];
        d[in.nchannels + 1] = s[g];
        d[in.nchannels + 2] = s[b];
        d[r] = denoised[i].x;
        d[g] = denoised[i].y;
        d[b] = denoised[i].z;
    }
    formats = frame.formats;
    formats.insert(formats.end(), 3, OIIO::TypeDesc::HALF);
    return image;
}

/// The frame number a file's provenance records (keyray writes frame=N), or 0.
int recordedFrame(const std::string& path) {
    auto in = OIIO::ImageInput::open(path);
    if (!in) return 0;
    for (const auto& [field, value] : parseProvenance(in->spec().get_string_attribute(kProvenanceAttribute)))
        if (field == "frame") return std::atoi(value.c_str());
    return 0;
}

/// Every frame's size, read from the headers before anything is written: a sequence of mixed sizes is
/// refused whole, naming the first file that differs.
void checkSizes(const std::map<int, std::string>& frames) {
    int width = -1, height = -1;
    std::string first;
    for (const auto& [frame, path] : frames) {
        auto in = OIIO::ImageInput::open(path);
        if (!in) throw Error(ErrorKind::MissingInput, path + ": cannot be read as an image: " + OIIO::geterror());
        const OIIO::ImageSpec& spec = in->spec();
        if (width < 0) {
            width = spec.width;
            height = spec.height;
            first = path;
        } else if (spec.width != width || spec.height != height) {
            throw Error(ErrorKind::Data, path + ": " + std::to_string(spec.width) + "x" + std::to_string(spec.height) + ", but " + first + " is " +
                                             std::to_string(width) + "x" + std::to_string(height) + " (the frames of a sequence are denoised together: one size)");
        }
    }
}

int runDenoise(const DenoiseOptions& o, std::ostream& out, std::ostream& err) {
    const std::unique_ptr<render::Denoiser> denoiser = render::makeDenoiser(o.backend);
    // One file, or a sequence (a '#' pattern or a folder)
    const bool single = !io::isSequence(o.input);
    if (single && !fs::is_regular_file(o.input)) throw Error(ErrorKind::MissingInput, o.input + ": no such file");
    // One file is the frame its provenance names (0 without), written to a pattern as that frame
    const std::map<int, std::string> frames = single ? std::map<int, std::string>{{recordedFrame(o.input), o.input}} : io::listSequence(o.input);
    if (frames.empty()) throw Error(ErrorKind::MissingInput, o.input + ": no frames found");
    checkSizes(frames);
    // A gap in the sequence: its neighbours' windows lack it, which is worth a word
    if (o.window > 0 && !frames.empty()) {
        std::vector<int> missing;
        for (int f = frames.begin()->first; f < frames.rbegin()->first && missing.size() < 9; ++f)
            if (!frames.count(f)) missing.push_back(f);
        if (!missing.empty()) {
            std::string list;
            for (std::size_t i = 0; i < missing.size() && i < 8; ++i) list += (i ? ", " : "") + std::to_string(missing[i]);
            if (missing.size() > 8) list += ", ...";
            err << "keyray: warning: " << (missing.size() == 1 ? "frame " : "frames ") << list << (missing.size() == 1 ? " is" : " are")
                << " missing from the sequence: the frames beside " << (missing.size() == 1 ? "it" : "them") << " are denoised without " << (missing.size() == 1 ? "it" : "them") << "\n";
        }
    }
    const bool toPattern = !single || io::isSequence(o.output);
    const std::string pattern = toPattern ? io::normalisePattern(o.output) : o.output;
    const std::string ext = lowerExtension(pattern);
    if (ext != ".png" && ext != ".exr") throw Error(ErrorKind::Usage, pattern + ": unknown image format '" + ext + "' (use .png or .exr)");
    const ViewSettings view = viewSettings(scene::RenderSettings{}, o.view, o.look, o.exposure);
    for (const std::string& warning : viewOptionWarnings(ext, o.view, o.look, o.exposure)) err << "keyray: warning: " << warning << "\n";
    if (o.stats) out << "frame,frames_used,denoise_ms\n";
    // The frames in the window, read once each as the window slides
    std::map<int, StoredFrame> cache;
    for (const auto& [frame, path] : frames) {
        for (auto it = cache.begin(); it != cache.end();) it = it->first < frame - o.window ? cache.erase(it) : std::next(it);
        std::vector<const render::DenoiseFrame*> window;
        std::size_t center = 0;
        for (int f = frame - o.window; f <= frame + o.window; ++f) {
            const auto file = frames.find(f);
            if (file == frames.end()) continue;
            if (!cache.count(f)) cache.emplace(f, readFrame(file->second));
            if (f == frame) center = window.size();
            window.push_back(&cache.at(f).buffers);
        }
        const auto start = std::chrono::steady_clock::now();
        const std::vector<glm::vec3> denoised = denoiser->denoise(window, center);
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        const StoredFrame& stored = cache.at(frame);
        const std::string target = toPattern ? io::framePath(pattern, frame) : pattern;
        if (ext == ".png") {
            io::writeImageAtomically(io::displayImage(io::rgbImage(denoised, stored.buffers.width, stored.buffers.height), view), target,
                                     OIIO::TypeDesc::UINT8);
        } else {
            std::vector<OIIO::TypeDesc> formats;
            const OIIO::ImageBuf image = denoisedExr(stored, denoised, formats);
            io::writeImageAtomically(image, target, OIIO::TypeDesc::HALF, formats);
        }
        if (o.stats) out << frame << ',' << window.size() << ',' << std::fixed << std::setprecision(1) << seconds * 1e3 << '\n';
        if (!o.quiet) err << "denoised frame " << frame << " (" << window.size() << (window.size() == 1 ? " frame" : " frames") << "): " << target << "\n";
    }
    return int(kExitOk);
}

}  // namespace

Command addDenoise(CLI::App& app) {
    auto o = std::make_shared<DenoiseOptions>();
    CLI::App* c = app.add_subcommand("denoise", "Denoise an EXR sequence rendered with --aovs, each frame with its neighbours in time");
    c->add_option("input", o->input, "EXR frames rendered with --aovs: a pattern (frames/f_####.exr), a folder, or one file")->required();
    c->add_option("-o,--output", o->output, "Output pattern (.exr: denoised beauty, the noisy one as noisy.R/G/B, the AOVs; .png: through --view)")
        ->required();
    c->add_option("--window", o->window, "Frames on each side that take part (0: each frame alone; 1: frames t-1..t+1)")
        ->check(CLI::Range(0, 3))
        ->capture_default_str();
    c->add_option("--denoiser", o->backend, "Denoiser backend (keyray has: nlm)")->capture_default_str();
    addViewOptions(*c, o->view, o->look, o->exposure, false);
    c->add_flag("--stats", o->stats, "Print each frame's denoising time");
    c->add_flag("--quiet", o->quiet, "Print errors only");
    return {c, [o](std::ostream& out, std::ostream& err) { return runDenoise(*o, out, err); }};
}

}  // namespace keyray::cli
