#include "chunks.hpp"

#include <keyray/core/error.hpp>

#include <algorithm>
#include <optional>

namespace keyray::cli {
namespace {

/// A task index as schedulers write it: decimal digits only, at most 18 of them (no overflow).
std::optional<std::int64_t> parseIndex(const std::string& text) {
    if (text.empty() || text.size() > 18) return std::nullopt;
    std::int64_t value = 0;
    for (const char c : text) {
        if (c < '0' || c > '9') return std::nullopt;
        value = value * 10 + (c - '0');
    }
    return value;
}

}  // namespace

std::vector<int> chunkFrames(const std::vector<int>& selection, std::int64_t chunk, std::int64_t size) {
    if (chunk < 0) throw Error(ErrorKind::Usage, "--chunk: expected a chunk index of 0 or more, got " + std::to_string(chunk));
    if (size < 1) throw Error(ErrorKind::Usage, "--chunk-size: expected 1 or more frames, got " + std::to_string(size));
    const auto count = std::int64_t(selection.size());
    // Counted by division, so that no product or sum overflows for absurd indices or sizes
    const std::int64_t chunks = count == 0 ? 0 : (count - 1) / size + 1;
    if (chunk >= chunks) return {};
    const std::int64_t begin = chunk * size, length = std::min(size, count - begin);
    return {selection.begin() + begin, selection.begin() + begin + length};
}

std::int64_t chunkFromEnvironment(const std::function<const char*(const char*)>& lookup) {
    std::optional<std::int64_t> found;
    std::string foundName;
    for (const std::string& name : chunkEnvironmentVariables()) {
        const char* value = lookup(name.c_str());
        if (value == nullptr) continue;
        const std::optional<std::int64_t> index = parseIndex(value);
        if (!index)
            throw Error(ErrorKind::Usage, "--chunk-from-env: " + name + " is '" + value + "', not a task index (0, 1, 2, ...)");
        if (found && *found != *index)
            throw Error(ErrorKind::Usage, "--chunk-from-env: " + foundName + " (" + std::to_string(*found) + ") and " + name + " (" +
                                              std::to_string(*index) + ") are both set and disagree");
        if (!found) foundName = name;
        found = index;
    }
    if (!found)
        throw Error(ErrorKind::Usage, "--chunk-from-env: neither SLURM_ARRAY_TASK_ID (a Slurm job array) nor JOB_COMPLETION_INDEX "
                                      "(a Kubernetes Indexed Job) is set");
    return *found;
}

}  // namespace keyray::cli
