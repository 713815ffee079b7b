#include <keyray/io/video.hpp>

#include <keyray/core/error.hpp>
#include <keyray/core/text.hpp>
#include <keyray/io/image_file.hpp>
#include <keyray/io/sequence.hpp>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

extern char** environ;

namespace keyray::io {
namespace {

namespace fs = std::filesystem;

/// ffmpeg's printf-style input pattern for a file of the sequence: its frame digits become %0Nd
std::string printfPattern(const std::string& file, int frame, int digits) {
    const fs::path p(file);
    std::string name = p.filename().string();
    char number[32];
    std::snprintf(number, sizeof number, "%0*d", digits, frame);
    const std::size_t at = name.rfind(number);
    std::string escaped;
    for (std::size_t i = 0; i < name.size(); ++i) {
        if (i == at) {
            escaped += "%0" + std::to_string(digits) + "d";
            i += std::string(number).size() - 1;
            continue;
        }
        escaped += name[i] == '%' ? std::string("%%") : std::string(1, name[i]);
    }
    return (p.parent_path() / escaped).string();
}

}  // namespace

std::string findProgram(const std::string& program) {
    const char* path = std::getenv("PATH");
    std::istringstream folders(path ? path : "/usr/bin:/bin");
    for (std::string folder; std::getline(folders, folder, ':');) {
        const fs::path candidate = fs::path(folder.empty() ? "." : folder) / program;
        if (access(candidate.c_str(), X_OK) == 0) return candidate.string();
    }
    return "";
}

int runProgram(const std::string& program, const std::vector<std::string>& arguments, std::string& errors) {
    std::vector<char*> argv;
    argv.push_back(const_cast<char*>(program.c_str()));
    for (const std::string& a : arguments) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    char logName[] = "/tmp/keyray-ffmpeg-XXXXXX";
    const int log = mkstemp(logName);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
    if (log >= 0) posix_spawn_file_actions_adddup2(&actions, log, STDERR_FILENO);
    pid_t pid = 0;
    const int spawned = posix_spawn(&pid, program.c_str(), &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    int status = 0;
    if (spawned == 0) waitpid(pid, &status, 0);
    if (log >= 0) {
        close(log);
        std::ifstream in(logName);
        std::ostringstream text;
        text << in.rdbuf();
        errors = text.str();
        unlink(logName);
    }
    if (spawned != 0) return 127;
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

std::vector<std::string> ffmpegArguments(const std::string& inputPattern, int firstFrame, const std::string& output,
                                         const VideoOptions& o) {
    std::ostringstream fps;
    fps << o.fps;
    std::vector<std::string> args{"-hide_banner", "-loglevel", "error", "-y", "-framerate", fps.str(),
                                  "-start_number", std::to_string(firstFrame), "-i", inputPattern};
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

VideoResult encodeVideo(const std::string& pattern, const std::string& output, const VideoOptions& options) {
    const std::string ext = lowerExtension(output);
    if (ext != ".mp4" && ext != ".mov" && ext != ".mkv" && ext != ".gif")
        throw Error(ErrorKind::Usage, output + ": unknown video format '" + ext + "' (use .mp4, .mov, .mkv or .gif)");
    const auto frames = listSequence(pattern);
    if (frames.empty()) throw Error(ErrorKind::MissingInput, pattern + ": no frames found");
    const int first = frames.begin()->first, last = frames.rbegin()->first;
    // ffmpeg's image2 input ends the video at the first gap, with exit status 0: refuse gaps here
    std::vector<int> missing;
    for (int f = first; f <= last && missing.size() < 11; ++f)
        if (!frames.count(f)) missing.push_back(f);
    if (!missing.empty()) {
        std::ostringstream out;
        out << pattern << ": frame" << (missing.size() == 1 ? " " : "s ");
        for (std::size_t i = 0; i < missing.size() && i < 10; ++i) out << (i ? ", " : "") << missing[i];
        if (missing.size() > 10) out << ", ...";
        out << (missing.size() == 1 ? " is" : " are") << " missing between " << first << " and " << last;
        throw Error(ErrorKind::Data, out.str());
    }
    // All files must use one naming: take the digits of the first
    const std::string firstFile = frames.begin()->second;
    const std::string stem = fs::path(firstFile).stem().string();
    std::size_t digits = 0;
    while (digits < stem.size() && std::isdigit(static_cast<unsigned char>(stem[stem.size() - 1 - digits]))) ++digits;
    const std::string input = printfPattern(firstFile, first, int(std::max<std::size_t>(1, digits)));

    const std::string ffmpeg = findProgram("ffmpeg");
    if (ffmpeg.empty()) throw Error(ErrorKind::Unavailable, "ffmpeg is not installed (Debian: apt-get install ffmpeg)");
    createParentFolder(output);
    const fs::path target(output);
    const std::string temporary = (target.parent_path() / ("." + target.stem().string() + ".tmp" + std::to_string(getpid()) + ext)).string();
    std::string errors;
    const int status = runProgram(ffmpeg, ffmpegArguments(input, first, temporary, options), errors);
    std::error_code ec;
    if (status != 0) {
        fs::remove(temporary, ec);
        throw Error(ErrorKind::Io, output + ": ffmpeg failed (exit " + std::to_string(status) + "): " + errors.substr(0, errors.find('\n')));
    }
    fs::rename(temporary, target, ec);
    if (ec) throw Error(ErrorKind::CannotCreate, output + ": cannot rename the finished video into place: " + ec.message());
    return {first, int(frames.size())};
}

}  // namespace keyray::io
