#pragma once
// Runs the keyray command line in-process and captures its output, for the CLI tests; and runs a
// program (the keyray binary) as a child process, for the tests of signals, kills and file limits.

#include <keyray/cli/app.hpp>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <iterator>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace keyray::cli::testing {

struct Result {
    int code;
    std::string out, err;
};

inline Result runCli(std::vector<std::string> args) {
    args.insert(args.begin(), "keyray");
    std::vector<const char*> argv;
    for (const auto& a : args) argv.push_back(a.c_str());
    std::ostringstream out, err;
    const int code = run(int(argv.size()), argv.data(), out, err);
    return {code, out.str(), err.str()};
}

/// A fresh folder under the system temporary folder, removed with the object.
class TempFolder {
public:
    explicit TempFolder(const std::string& name)
        : path_(std::filesystem::temp_directory_path() / ("keyray-test-" + name + "-" + std::to_string(::getpid()))) {
        std::filesystem::remove_all(path_);
        std::filesystem::create_directories(path_);
    }
    ~TempFolder() { std::filesystem::remove_all(path_); }
    std::string file(const std::string& name) const { return (path_ / name).string(); }
    std::string write(const std::string& name, const std::string& text) const {
        std::ofstream(file(name)) << text;
        return file(name);
    }
    const std::filesystem::path& path() const { return path_; }

private:
    std::filesystem::path path_;
};

/// The whole file, as bytes (empty when it cannot be read).
inline std::string readBytes(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), {}};
}

/// The names of the entries of \p folder, sorted.
inline std::vector<std::string> names(const std::filesystem::path& folder) {
    std::vector<std::string> out;
    for (const auto& entry : std::filesystem::directory_iterator(folder)) out.push_back(entry.path().filename().string());
    std::sort(out.begin(), out.end());
    return out;
}

/// A program running as a child process; the read end of its standard error when captured.
struct Process {
    pid_t pid = -1;
    int stderrFd = -1;
};

/// Starts \p program with \p args, its standard error through a pipe when \p captureStderr (a pipe has
/// no file size limit). \p fileSizeLimit > 0: RLIMIT_FSIZE with SIGXFSZ ignored, so writes past it fail
/// with EFBIG, as on a full disk.
inline Process spawnProgram(const std::string& program, const std::vector<std::string>& args, bool captureStderr,
                            rlim_t fileSizeLimit = 0) {
    int pipeFds[2] = {-1, -1};
    if (captureStderr && pipe(pipeFds) != 0) return {};
    // The argument vector is made before fork: the child of a threaded process may only call
    // async-signal-safe functions (no allocation) until it execs
    std::vector<const char*> argv{program.c_str()};
    for (const std::string& a : args) argv.push_back(a.c_str());
    argv.push_back(nullptr);
    const pid_t pid = fork();
    if (pid == 0) {
        if (captureStderr) {
            dup2(pipeFds[1], STDERR_FILENO);
            close(pipeFds[0]);
            close(pipeFds[1]);
        }
        if (fileSizeLimit > 0) {
            std::signal(SIGXFSZ, SIG_IGN);  // ignored dispositions survive exec
            const rlimit limit{fileSizeLimit, fileSizeLimit};
            setrlimit(RLIMIT_FSIZE, &limit);
        }
        execv(program.c_str(), const_cast<char* const*>(argv.data()));
        _exit(127);
    }
    if (captureStderr) close(pipeFds[1]);
    return {pid, captureStderr ? pipeFds[0] : -1};
}

/// Reads the child's standard error into \p seen until \p text appears (true) or it closes (false).
inline bool waitForText(const Process& child, const std::string& text, std::string& seen) {
    char buffer[256];
    while (seen.find(text) == std::string::npos) {
        const ssize_t n = read(child.stderrFd, buffer, sizeof buffer);
        if (n <= 0) return false;
        seen.append(buffer, std::size_t(n));
    }
    return true;
}

/// Waits for the child \p pid to end; its wait status.
inline int waitStatus(pid_t pid) {
    int status = 0;
    waitpid(pid, &status, 0);
    return status;
}

/// Reads the rest of the child's standard error into \p seen, closes it, and returns its wait status.
inline int finish(const Process& child, std::string& seen) {
    char buffer[4096];
    for (ssize_t n; (n = read(child.stderrFd, buffer, sizeof buffer)) > 0;) seen.append(buffer, std::size_t(n));
    close(child.stderrFd);
    return waitStatus(child.pid);
}

/// A program run to its end: its wait status and standard error.
struct Finished {
    int status = 0;
    std::string err;
    int exitCode() const { return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status); }
};

/// Runs \p program with \p args to its end (see spawnProgram); with \p signal, sends it once
/// \p signalAfterText has appeared on its standard error (a progress line: a fixed delay raced the
/// start-up on a loaded machine).
inline Finished runProgram(const std::string& program, const std::vector<std::string>& args, rlim_t fileSizeLimit = 0, int signal = 0,
                           const std::string& signalAfterText = "") {
    const Process child = spawnProgram(program, args, true, fileSizeLimit);
    if (child.pid < 0) return {-1, "spawn failed"};
    Finished result;
    if (signal) {
        waitForText(child, signalAfterText, result.err);
        kill(child.pid, signal);
    }
    result.status = finish(child, result.err);
    return result;
}

}  // namespace keyray::cli::testing
