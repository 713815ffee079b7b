#pragma once
// Runs the keyray command line in-process and captures its output, for the CLI tests.

#include <keyray/cli/app.hpp>

#include <algorithm>
#include <filesystem>
#include <iterator>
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

}  // namespace keyray::cli::testing
