#include <keyray/io/video.hpp>

#include <keyray/core/error.hpp>
#include <keyray/core/signals.hpp>
#include <keyray/core/text.hpp>
#include <keyray/io/image_file.hpp>
#include <keyray/io/sequence.hpp>

#include <OpenImageIO/imageio.h>

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <optional>
#include <thread>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <tuple>
#include <utility>

extern char** environ;

namespace keyray::io {
namespace {

namespace fs = std::filesystem;

/// A folder of our own under the system temporary folder, removed with the object: ffmpeg's reports
/// go there, never to a name another process could guess or share.
class PrivateFolder {
public:
    PrivateFolder() {
        std::string name = (fs::temp_directory_path() / "keyray-video-XXXXXX").string();
        if (!mkdtemp(name.data())) throw Error(ErrorKind::CannotCreate, "cannot create a temporary folder in " + fs::temp_directory_path().string());
        path_ = name;
    }
    ~PrivateFolder() {
        std::error_code ec;
        fs::remove_all(path_, ec);
    }
    PrivateFolder(const PrivateFolder&) = delete;
    PrivateFolder& operator=(const PrivateFolder&) = delete;
    std::string file(const std::string& name) const { return (path_ / name).string(); }

private:
    fs::path path_;
};

std::string readWholeFile(const std::string& path) {
    std::ifstream in(path);
    std::ostringstream text;
    text << in.rdbuf();
    return text.str();
}

/// How the frames of a sequence are named, taken from one of its files: the last run of digits in the
/// file name is the frame number, zero-padded to at least that run's width (ffmpeg's %0Nd).
struct FrameNaming {
    fs::path folder;
    std::string prefix, suffix;
    int digits = 1;

    static FrameNaming of(const std::string& file) {
        const fs::path p(file);
        const std::string name = p.filename().string(), stem = p.stem().string();
        std::size_t end = stem.size();
        while (end > 0 && !std::isdigit(static_cast<unsigned char>(stem[end - 1]))) --end;
        std::size_t begin = end;
        while (begin > 0 && std::isdigit(static_cast<unsigned char>(stem[begin - 1]))) --begin;
        FrameNaming n;
        n.folder = p.parent_path();
        n.prefix = name.substr(0, begin);
        n.suffix = name.substr(end);
        n.digits = int(std::max<std::size_t>(1, end - begin));
        return n;
    }
    std::string number(int frame) const {
        char text[32];
        std::snprintf(text, sizeof text, "%0*d", digits, frame);
        return text;
    }
    std::string file(int frame) const { return (folder / (prefix + number(frame) + suffix)).string(); }
    /// ffmpeg's image2 input pattern: '%' escaped, the number as %0Nd
    std::string ffmpegPattern() const {
        auto escape = [](const std::string& s) {
            std::string e;
            for (char c : s) e += c == '%' ? std::string("%%") : std::string(1, c);
            return e;
        };
        return (folder / (escape(prefix) + "%0" + std::to_string(digits) + "d" + escape(suffix))).string();
    }
};

/// "1-3, 6, 9-12" for sorted frame numbers, at most \p items items
std::string frameRanges(const std::vector<int>& frames, std::size_t items = 10) {
    std::ostringstream out;
    std::size_t written = 0;
    for (std::size_t i = 0; i < frames.size();) {
        std::size_t j = i;
        while (j + 1 < frames.size() && frames[j + 1] == frames[j] + 1) ++j;
        if (written == items) {
            out << ", ...";
            break;
        }
        out << (written ? ", " : "") << frames[i];
        if (j > i) out << "-" << frames[j];
        ++written;
        i = j + 1;
    }
    return out.str();
}

std::string framesWord(const std::vector<int>& frames) { return frames.size() == 1 ? "frame " : "frames "; }

/// Every frame must have the first one's size and channel count: ffmpeg would silently scale the
/// others to the first frame's size
void checkFramesAlike(const std::string& label, const std::map<int, std::string>& frames) {
    struct Group {
        int width, height, channels;
        std::vector<int> frames;
    };
    std::vector<Group> groups;
    for (const auto& [frame, file] : frames) {
        auto input = OIIO::ImageInput::open(file);
        if (!input) throw Error(ErrorKind::MissingInput, file + ": cannot be read: " + OIIO::geterror());
        const OIIO::ImageSpec& spec = input->spec();
        auto same = [&](const Group& g) { return std::tie(g.width, g.height, g.channels) == std::tie(spec.width, spec.height, spec.nchannels); };
        auto group = std::find_if(groups.begin(), groups.end(), same);
        if (group == groups.end()) group = groups.insert(groups.end(), Group{spec.width, spec.height, spec.nchannels, {}});
        group->frames.push_back(frame);
    }
    if (groups.size() <= 1) return;
    std::ostringstream out;
    out << label << ": the frames differ in size or channels (ffmpeg would scale them to the first): ";
    for (std::size_t i = 0; i < groups.size(); ++i)
        out << (i ? "; " : "") << framesWord(groups[i].frames) << frameRanges(groups[i].frames) << ": " << groups[i].width << "x"
            << groups[i].height << ", " << countOf(groups[i].channels, "channel");
    throw Error(ErrorKind::Data, out.str());
}

/// True when a line of `ffmpeg -encoders` or `-muxers` lists \p name (its second word)
bool listsName(const std::string& listing, const std::string& name) {
    std::istringstream lines(listing);
    for (std::string line; std::getline(lines, line);) {
        std::istringstream words(line);
        std::string flags, word;
        if (words >> flags >> word && word == name) return true;
    }
    return false;
}

/// The last frame count in an ffmpeg -progress report ("frame=N" lines), or -1
long long progressFrames(const std::string& report) {
    std::istringstream lines(report);
    long long frames = -1;
    for (std::string line; std::getline(lines, line);)
        if (line.rfind("frame=", 0) == 0) frames = std::atoll(line.c_str() + 6);
    return frames;
}

/// The ffmpeg encoder and muxer \p output needs, from its extension; throws Usage for an unknown one
std::pair<std::string, std::string> containerOf(const std::string& output) {
    const std::string ext = lowerExtension(output);
    if (ext == ".mp4" || ext == ".mov") return {"libx264", ext.substr(1)};
    if (ext == ".mkv") return {"libx264", "matroska"};
    if (ext == ".gif") return {"gif", "gif"};
    throw Error(ErrorKind::Usage, output + ": unknown video format '" + ext + "' (use .mp4, .mov, .mkv or .gif)");
}

}  // namespace

std::string countOf(long long count, const std::string& noun) { return std::to_string(count) + " " + noun + (count == 1 ? "" : "s"); }

std::string findProgram(const std::string& program) {
    const char* path = std::getenv("PATH");
    std::istringstream folders(path ? path : "/usr/bin:/bin");
    for (std::string folder; std::getline(folders, folder, ':');) {
        const fs::path candidate = fs::path(folder.empty() ? "." : folder) / program;
        if (access(candidate.c_str(), X_OK) == 0) return candidate.string();
    }
    return "";
}

/// Waits for the child \p pid. With \p stoppable (a StopOnSignals guard lives) and a SIGINT or SIGTERM
/// come, the child gets SIGTERM (then SIGKILL after 5 s): it must not go on writing after keyray has
/// stopped. Without, a signal recorded by an earlier guard is no reason to stop.
void waitFor(pid_t pid, int& status, bool stoppable) {
    using namespace std::chrono_literals;
    const auto poll = 20ms;
    std::optional<std::chrono::steady_clock::time_point> stopped;
    for (;;) {
        const pid_t done = waitpid(pid, &status, WNOHANG);
        if (done == pid) return;
        if (done < 0 && errno != EINTR) {
            status = W_EXITCODE(127, 0);  // no status to be had: never a success
            return;
        }
        if (stoppable && stopSignal() && !stopped) {
            ::kill(pid, SIGTERM);
            stopped = std::chrono::steady_clock::now();
        } else if (stopped && std::chrono::steady_clock::now() - *stopped > 5s) {
            ::kill(pid, SIGKILL);
        }
        std::this_thread::sleep_for(poll);
    }
}

namespace {

/// runProgram, and with \p stoppable a SIGINT or SIGTERM (while a StopOnSignals guard lives) stops the program
int spawnAndWait(const std::string& program, const std::vector<std::string>& arguments, std::string& output, std::string& errors,
                 bool stoppable) {
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(program.c_str()));
    for (const std::string& a : arguments) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    const PrivateFolder logs;
    const std::string outName = logs.file("stdout"), errName = logs.file("stderr");
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, outName.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, errName.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    pid_t pid = 0;
    const KeepChildStatus keep;  // the program's status must reach waitpid
    const int spawned = posix_spawn(&pid, program.c_str(), &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    int status = 0;
    if (spawned == 0) waitFor(pid, status, stoppable);
    output = readWholeFile(outName);
    errors = readWholeFile(errName);
    if (spawned != 0) return 127;
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

}  // namespace

int runProgram(const std::string& program, const std::vector<std::string>& arguments, std::string& output, std::string& errors) {
    return spawnAndWait(program, arguments, output, errors, false);
}

int runProgram(const std::string& program, const std::vector<std::string>& arguments, std::string& errors) {
    std::string output;
    return runProgram(program, arguments, output, errors);
}

std::string checkVideoOutput(const std::string& output) {
    const auto [encoder, muxer] = containerOf(output);
    const std::string ext = lowerExtension(output);
    const std::string ffmpeg = findProgram("ffmpeg");
    if (ffmpeg.empty()) throw Error(ErrorKind::Unavailable, "ffmpeg is not installed (Debian: apt-get install ffmpeg)");
    std::string listing, errors;
    if (runProgram(ffmpeg, {"-hide_banner", "-encoders"}, listing, errors) != 0 || !listsName(listing, encoder))
        throw Error(ErrorKind::Unavailable, ffmpeg + " has no " + encoder + " encoder, needed for " + ext + " (Debian's ffmpeg package has it)");
    if (runProgram(ffmpeg, {"-hide_banner", "-muxers"}, listing, errors) != 0 || !listsName(listing, muxer))
        throw Error(ErrorKind::Unavailable, ffmpeg + " has no " + muxer + " muxer, needed for " + ext + " (Debian's ffmpeg package has it)");
    return ffmpeg;
}

std::vector<std::string> ffmpegArguments(const std::string& inputPattern, int firstFrame, int frameCount, const std::string& output,
                                         const VideoOptions& o) {
    std::ostringstream fps;
    fps << o.fps;
    std::vector<std::string> args{"-hide_banner", "-loglevel", "error", "-y", "-framerate", fps.str(), "-start_number",
                                  std::to_string(firstFrame), "-i", inputPattern, "-frames:v", std::to_string(frameCount)};
    if (lowerExtension(output) == ".gif") {
        // One palette for the whole clip, then dithered to it; loop forever
        args.insert(args.end(), {"-filter_complex", "[0:v]split[a][b];[a]palettegen=stats_mode=full[p];[b][p]paletteuse=dither=sierra2_4a",
                                 "-loop", "0"});
    } else {
        args.insert(args.end(), {"-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-c:v", "libx264", "-pix_fmt", "yuv420p", "-crf",
                                 std::to_string(o.crf), "-movflags", "+faststart"});
    }
    args.push_back(output);
    return args;
}

VideoResult encodeFrames(const std::string& label, int first, int last, const std::map<int, std::string>& frames,
                         const std::string& output, const VideoOptions& options) {
    containerOf(output);
    const std::string ext = lowerExtension(output);
    if (last < first) throw Error(ErrorKind::Usage, label + ": no frames to encode (" + std::to_string(first) + " to " + std::to_string(last) + ")");

    // ffmpeg's image2 input ends the video at the first gap, with exit status 0: refuse gaps here
    std::vector<int> missing;
    for (int f = first; f <= last; ++f)
        if (!frames.count(f)) missing.push_back(f);
    if (!missing.empty()) {
        std::ostringstream out;
        out << label << ": " << framesWord(missing) << frameRanges(missing, 10) << (missing.size() == 1 ? " is" : " are")
            << " missing between " << first << " and " << last;
        throw Error(ErrorKind::Data, out.str());
    }
    std::map<int, std::string> chosen(frames.find(first), frames.upper_bound(last));
    // ffmpeg reads one printf-style name: every frame must be named as the first
    const FrameNaming naming = FrameNaming::of(chosen.begin()->second);
    for (const auto& [frame, file] : chosen)
        if (fs::path(file) != fs::path(naming.file(frame)))
            throw Error(ErrorKind::Data, label + ": the frames are not named alike: " + chosen.begin()->second + " and " + file +
                                             " (rename them to one pattern)");
    checkFramesAlike(label, chosen);
    const std::string ffmpeg = checkVideoOutput(output);

    createParentFolder(output);
    const fs::path target(output);
    const std::string temporary = (target.parent_path() / ("." + target.stem().string() + ".tmp" + std::to_string(getpid()) + ext)).string();
    const PrivateFolder work;
    const std::string report = work.file("progress");
    const int count = last - first + 1;
    // Scene-linear frames (EXR, HDR) go through the view transform into 8-bit PNGs first: ffmpeg would
    // take their linear values for display values
    std::string input = naming.ffmpegPattern();
    if (const std::string frameExt = lowerExtension(chosen.begin()->second); frameExt == ".exr" || frameExt == ".hdr") {
        input = work.file("frame_%09d.png");
        for (const auto& [frame, file] : chosen) {
            FloatImage linear = readFloatRgb(file);
            const OIIO::ImageBuf image(OIIO::ImageSpec(linear.width, linear.height, 3, OIIO::TypeDesc::FLOAT), linear.rgb.data());
            char name[32];
            std::snprintf(name, sizeof name, "frame_%09d.png", frame);
            writeImageAtomically(displayImage(image, options.view), work.file(name), OIIO::TypeDesc::UINT8);
        }
    }
    std::vector<std::string> args = ffmpegArguments(input, first, count, temporary, options);
    args.insert(args.begin() + 4, {"-progress", report});
    std::string errors;
    int status = 0;
    int signal = 0;
    {
        // A SIGINT or SIGTERM stops ffmpeg too; its unfinished video and our folder are removed below
        const StopOnSignals stopGuard;
        std::string printed;
        status = spawnAndWait(ffmpeg, args, printed, errors, true);
        signal = stopSignal();
    }
    std::error_code ec;
    if (signal) {
        fs::remove(temporary, ec);
        VideoResult stopped{first, 0};
        stopped.stoppedBySignal = signal;
        return stopped;
    }
    if (status != 0) {
        fs::remove(temporary, ec);
        throw Error(ErrorKind::Io, output + ": ffmpeg failed (exit " + std::to_string(status) + "): " + errors.substr(0, errors.find('\n')));
    }
    // The count ffmpeg encoded, from its own report: never a video with other frames than asked for
    const long long encoded = progressFrames(readWholeFile(report));
    if (encoded != count) {
        fs::remove(temporary, ec);
        throw Error(ErrorKind::Io, output + ": ffmpeg encoded " + (encoded < 0 ? std::string("an unknown number of frames") : countOf(encoded, "frame")) +
                                       " of the " + std::to_string(count) + " asked for; nothing written");
    }
    fs::rename(temporary, target, ec);
    if (ec) throw Error(ErrorKind::CannotCreate, output + ": cannot rename the finished video into place: " + ec.message());
    return {first, count};
}

VideoResult encodeVideo(const std::string& pattern, const std::string& output, const VideoOptions& options) {
    containerOf(output);
    const auto frames = listSequence(pattern);
    if (frames.empty()) throw Error(ErrorKind::MissingInput, pattern + ": no frames found");
    return encodeFrames(pattern, frames.begin()->first, frames.rbegin()->first, frames, output, options);
}

VideoResult encodeVideo(const std::string& pattern, int first, int last, const std::string& output, const VideoOptions& options) {
    const std::string normalised = normalisePattern(pattern);
    std::map<int, std::string> frames;
    for (int f = first; f <= last; ++f) {
        const std::string file = framePath(normalised, f);
        if (fs::exists(file)) frames.emplace(f, file);
    }
    return encodeFrames(normalised, first, last, frames, output, options);
}

}  // namespace keyray::io
