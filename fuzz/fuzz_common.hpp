#pragma once
// Helpers shared by the libFuzzer targets: the loaders read files by path, so an input is written to a
// file of this process's own first (one per process: libFuzzer runs one input at a time per process).

#include <keyray/core/error.hpp>

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace keyray::fuzz {

/// A folder of this process's own under TMPDIR (or /tmp), created once.
inline const std::string& scratchFolder() {
    static const std::string folder = [] {
        const char* tmp = std::getenv("TMPDIR");
        std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/keyray-fuzz-XXXXXX";
        if (!mkdtemp(pattern.data())) std::abort();
        return pattern;
    }();
    return folder;
}

/// Writes the input to scratchFolder()/NAME and returns that path.
inline std::string writeInput(const std::uint8_t* data, std::size_t size, const std::string& name) {
    const std::string path = scratchFolder() + "/" + name;
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), std::streamsize(size));
    if (!out) std::abort();
    return path;
}

/// Runs \p body; keyray::Error is an answer (bad input refused), anything else escapes and is a finding.
template <typename Body>
void expectAnswer(const Body& body) {
    try {
        body();
    } catch (const Error&) {
    }
}

}  // namespace keyray::fuzz
