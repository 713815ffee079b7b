#include <keyray/core/paths.hpp>

#include <keyray/core/error.hpp>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <vector>

namespace keyray {
namespace {

namespace fs = std::filesystem;

// The process-wide confinement. A policy of the whole process, like its umask: the command line sets it
// once, before any work starts, and every later read and write is checked against it; threads only read it.
struct Confinement {
    std::string root;                  // resolved; empty: none
    std::vector<std::string> writable;  // resolved folders writes may also go to (the command line's -o)
};

Confinement& state() {
    static Confinement confinement;
    return confinement;
}

/// The path with every symlink and `..` of its existing part resolved, absolute
fs::path resolved(const std::string& path) {
    std::error_code ec;
    fs::path absolute = fs::absolute(path, ec);
    if (ec) absolute = path;
    fs::path result = fs::weakly_canonical(absolute, ec);
    return ec ? absolute.lexically_normal() : result;
}

bool inside(const fs::path& path, const fs::path& root) {
    auto p = path.begin();
    for (auto r = root.begin(); r != root.end(); ++r, ++p) {
        if (r->empty()) continue;  // a trailing separator
        if (p == path.end() || *p != *r) return false;
    }
    return true;
}

[[noreturn]] void refuse(const std::string& path, const char* what) {
    throw Error(ErrorKind::NotPermitted, path + ": " + what + " outside the confinement folder " + state().root + " (--confine)");
}

}  // namespace

bool isInsideFolder(const std::string& path, const std::string& root) { return inside(resolved(path), resolved(root)); }

void setConfinement(const std::string& folder) {
    Confinement& c = state();
    c.writable.clear();
    if (folder.empty()) {
        c.root.clear();
        return;
    }
    std::error_code ec;
    if (!fs::is_directory(folder, ec)) throw Error(ErrorKind::MissingInput, folder + ": no such folder (--confine)");
    c.root = resolved(folder).string();
}

const std::string& confinement() { return state().root; }

void allowWrites(const std::string& folder) {
    if (!state().root.empty()) state().writable.push_back(resolved(folder).string());
}

namespace {

/// Inside the confinement folder, or one of the folders the command line's -o opened (whose files may
/// be read back too: the frames already rendered)
bool permitted(const std::string& path) {
    const Confinement& c = state();
    if (c.root.empty()) return true;
    const fs::path target = resolved(path);
    if (inside(target, c.root)) return true;
    for (const std::string& folder : c.writable)
        if (inside(target, folder)) return true;
    return false;
}

}  // namespace

void checkRead(const std::string& path) {
    if (!permitted(path)) refuse(path, "reading");
}

void checkWrite(const std::string& path) {
    if (!permitted(path)) refuse(path, "writing");
}

void requireReadableFile(const std::string& path) {
    checkRead(path);
    std::error_code ec;
    const fs::file_status status = fs::status(path, ec);
    if (ec && ec != std::errc::no_such_file_or_directory && ec != std::errc::not_a_directory)
        throw Error(ErrorKind::MissingInput, path + ": cannot be read: " + ec.message());
    if (!fs::exists(status)) throw Error(ErrorKind::MissingInput, path + ": no such file");
    if (fs::is_directory(status)) throw Error(ErrorKind::MissingInput, path + ": is a folder, not a file");
    if (!fs::is_regular_file(status)) throw Error(ErrorKind::MissingInput, path + ": is not a regular file");
    std::FILE* file = std::fopen(path.c_str(), "rb");
    if (!file) throw Error(ErrorKind::MissingInput, path + ": cannot be read: " + std::strerror(errno));
    std::fclose(file);
}

std::string resolveModelReference(const std::string& modelFile, const std::string& reference, const std::string& what) {
    const fs::path folder = fs::path(modelFile).parent_path();
    const fs::path named = fs::path(reference).is_absolute() ? fs::path(reference) : folder / reference;
    const fs::path target = resolved(named.string());
    const std::string quoted = what + " '" + reference + "'";
    if (!inside(target, resolved(folder.empty() ? "." : folder.string())))
        throw Error(ErrorKind::Data, modelFile + ": " + quoted + " is outside the model's folder (references stay inside it)");
    try {
        requireReadableFile(target.string());
    } catch (const Error& e) {
        // The reference as the model names it, then the reason (its kind kept)
        const std::string message = e.what();
        const std::size_t colon = message.find(": ", target.string().size());
        throw Error(e.kind(), modelFile + ": " + quoted + (colon == std::string::npos ? ": " + message : message.substr(colon)));
    }
    return target.string();
}

}  // namespace keyray
