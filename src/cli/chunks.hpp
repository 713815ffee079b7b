#pragma once
// Farm tasks: the K-th block of N frames of a selection, and K from a scheduler's environment.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace keyray::cli {

/// Frames [chunk * size, (chunk + 1) * size) of \p selection (sorted, as parseFrameSelection returns
/// it): a block of the selected frames, not of frame numbers, so that a selection with a step or gaps
/// still splits into equal tasks. A chunk past the end is empty; the last one may be short.
/// Throws keyray::Error (Usage) for a negative chunk or a size below 1.
std::vector<int> chunkFrames(const std::vector<int>& selection, std::int64_t chunk, std::int64_t size);

/// The environment variables that carry a task's 0-based index, in the order they are looked at:
/// Slurm job arrays, then Kubernetes Indexed Jobs.
inline const std::vector<std::string>& chunkEnvironmentVariables() {
    static const std::vector<std::string> names{"SLURM_ARRAY_TASK_ID", "JOB_COMPLETION_INDEX"};
    return names;
}

/// The chunk index from the first of chunkEnvironmentVariables() that \p lookup finds set (lookup
/// returns nullptr for an unset variable, as std::getenv does). Throws keyray::Error (Usage) when none
/// is set, when a value is not a non-negative integer, or when both are set to different values.
std::int64_t chunkFromEnvironment(const std::function<const char*(const char*)>& lookup);

}  // namespace keyray::cli
