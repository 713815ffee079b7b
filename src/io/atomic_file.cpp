#include <keyray/io/atomic_file.hpp>

#include <keyray/core/error.hpp>
#include <keyray/core/paths.hpp>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <regex>

#include <fcntl.h>
#include <signal.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <unistd.h>

namespace keyray::io {
namespace {

namespace fs = std::filesystem;

std::function<void(const std::string&)>& beforeRenameHook() {
    static std::function<void(const std::string&)> hook;
    return hook;
}

std::string randomHex() {
    unsigned char bytes[8];
    std::size_t got = 0;
    while (got < sizeof bytes) {
        const ssize_t n = getrandom(bytes + got, sizeof bytes - got, 0);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) throw Error(ErrorKind::Internal, std::string("getrandom failed: ") + std::strerror(errno));
        got += std::size_t(n);
    }
    char text[17];
    for (std::size_t i = 0; i < sizeof bytes; ++i) std::snprintf(text + 2 * i, 3, "%02x", bytes[i]);
    return text;
}

/// This machine's tag in temporary names: 8 hex digits of an FNV-1a hash of its host name. On a shared
/// (NFS) folder a process ID means something only on the machine that wrote it.
const std::string& hostTag() {
    static const std::string tag = [] {
        char name[256] = {};
        if (::gethostname(name, sizeof name - 1) != 0) name[0] = '\0';
        std::uint32_t hash = 2166136261u;
        for (const char* c = name; *c; ++c) hash = (hash ^ std::uint8_t(*c)) * 16777619u;
        char text[9];
        std::snprintf(text, sizeof text, "%08x", unsigned(hash));
        return std::string(text);
    }();
    return tag;
}

/// Closes a descriptor and removes the temporary file unless released: every error path cleans up.
class Temporary {
public:
    Temporary(int fd, std::string path) : fd_(fd), path_(std::move(path)) {}
    ~Temporary() {
        if (fd_ >= 0) ::close(fd_);
        if (!path_.empty()) ::unlink(path_.c_str());
    }
    Temporary(const Temporary&) = delete;
    Temporary& operator=(const Temporary&) = delete;
    int fd() const { return fd_; }
    const std::string& path() const { return path_; }
    /// Closes the descriptor; returns close's result (errno set on failure).
    int close() {
        const int result = ::close(fd_);
        fd_ = -1;
        return result;
    }
    void release() { path_.clear(); }

private:
    int fd_;
    std::string path_;
};

[[noreturn]] void fail(const std::string& path, const std::string& what, int error) {
    throw Error(ErrorKind::Io, path + ": " + what + ": " + std::strerror(error) + " (the earlier file, if any, is unchanged)");
}

}  // namespace

std::string temporaryPath(const std::string& path) {
    const fs::path target(path);
    return (target.parent_path() / ("." + target.stem().string() + ".tmp" + std::to_string(getpid()) + "-h" + hostTag() + "-" + randomHex() +
                                    target.extension().string()))
        .string();
}

void setBeforeRenameHookForTesting(std::function<void(const std::string&)> hook) { beforeRenameHook() = std::move(hook); }

void writeFileAtomically(const std::string& path, const void* data, std::size_t size) {
    checkWrite(path);  // under --confine, inside the folder (the check resolves the folder's symlinks)
    // Create the temporary file exclusively: O_EXCL never opens an existing file, O_NOFOLLOW never
    // follows a symbolic link planted under the (random) name
    int fd = -1;
    std::string temporary;
    for (int attempt = 0; attempt < 16 && fd < 0; ++attempt) {
        temporary = temporaryPath(path);
        fd = ::open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0666);
        if (fd < 0 && errno != EEXIST)
            throw Error(ErrorKind::CannotCreate, path + ": cannot create a temporary file beside it: " + std::strerror(errno));
    }
    if (fd < 0) throw Error(ErrorKind::CannotCreate, path + ": cannot create a temporary file beside it: every name is taken");
    Temporary file(fd, temporary);

    // Every write is checked: a short write (a full disk, a file size limit) is an error
    const char* bytes = static_cast<const char*>(data);
    std::size_t written = 0;
    while (written < size) {
        const ssize_t n = ::write(file.fd(), bytes + written, size - written);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) fail(path, "write failed after " + std::to_string(written) + " of " + std::to_string(size) + " bytes", errno);
        if (n == 0) fail(path, "write failed after " + std::to_string(written) + " of " + std::to_string(size) + " bytes", ENOSPC);
        written += std::size_t(n);
    }
    // The data reaches the disk before the name does, so a power loss cannot leave a short final file
    if (::fsync(file.fd()) != 0) fail(path, "write failed (fsync)", errno);
    if (file.close() != 0) fail(path, "write failed (close)", errno);

    if (beforeRenameHook()) beforeRenameHook()(temporary);
    if (::rename(temporary.c_str(), path.c_str()) != 0) {
        const int error = errno;
        const bool folder = error == EISDIR || (error == EEXIST || error == ENOTEMPTY);
        throw Error(ErrorKind::Io, path + ": cannot rename the finished file into place: " +
                                       (folder ? std::string("a folder is in the way") : std::strerror(error)));
    }
    file.release();

    // And the rename itself is made durable (file systems that cannot sync a folder say EINVAL)
    const fs::path parent = fs::path(path).parent_path();
    const int dir = ::open(parent.empty() ? "." : parent.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dir >= 0) {
        const int synced = ::fsync(dir);
        const int error = errno;
        ::close(dir);
        if (synced != 0 && error != EINVAL && error != ENOTSUP) fail(path, "syncing its folder failed", error);
    }
}

std::vector<std::string> removeStaleTemporaries(const std::string& pattern, double minimumAgeSeconds) {
    const fs::path p(pattern);
    const std::string extension = p.extension().string(), stem = p.stem().string();
    const std::size_t end = stem.find_last_of('#') + 1;
    if (end == 0) return {};
    std::size_t begin = end - 1;
    while (begin > 0 && stem[begin - 1] == '#') --begin;
    auto escape = [](const std::string& s) { return std::regex_replace(s, std::regex(R"([.^$|()\[\]{}*+?\\])"), R"(\$&)"); };
    // The frame number, then ".tmp" PID, "-h" and the writer's host tag, "-" and the random part (hex;
    // earlier temporaries had no host tag, and keyray 0.1's a decimal counter for the random part:
    // both are matched too)
    const std::regex name("^\\." + escape(stem.substr(0, begin)) + "-?[0-9]+" + escape(stem.substr(end)) +
                          "\\.tmp([0-9]{1,9})(?:-h([0-9a-f]{8}))?-[0-9a-f]{1,32}" + escape(extension) + "$");
    const fs::path folder = p.parent_path().empty() ? fs::path(".") : p.parent_path();

    std::vector<std::string> removed;
    std::error_code ec;
    fs::directory_iterator it(folder, ec), endIt;
    for (; !ec && it != endIt; it.increment(ec)) {
        const std::string filename = it->path().filename().string();
        std::smatch m;
        if (!std::regex_match(filename, m, name)) continue;
        struct stat info {};
        if (::lstat(it->path().c_str(), &info) != 0 || !S_ISREG(info.st_mode)) continue;
        // The process is asked after only on the machine that made the file: another machine's
        // temporary in a shared folder is stale by age alone
        const bool here = !m[2].matched || m[2].str() == hostTag();
        const pid_t pid = pid_t(std::stol(m[1]));
        const bool gone = here && ::kill(pid, 0) != 0 && errno == ESRCH;
        const bool old = std::difftime(std::time(nullptr), info.st_mtime) > minimumAgeSeconds;
        if ((gone || old) && ::unlink(it->path().c_str()) == 0) removed.push_back(it->path().string());
    }
    return removed;
}

}  // namespace keyray::io
