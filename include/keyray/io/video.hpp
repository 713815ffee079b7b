#pragma once
/// \file
/// Encoding a frame sequence into a video with ffmpeg, run as a subprocess with an argument vector
/// (never a shell string).

#include <string>
#include <vector>

namespace keyray::io {

struct VideoOptions {
    double fps = 24;
    int crf = 18;  ///< H.264 quality: 0 lossless, 18 visually lossless, 23 ffmpeg's default
};

struct VideoResult {
    int firstFrame = 0, frames = 0;
};

/// Encodes every frame of \p pattern (a '#' pattern or a folder) into \p output: H.264 in yuv420p for
/// .mp4/.mov/.mkv (odd sizes padded to even), a palette-based looping GIF for .gif. The sequence must be
/// contiguous: ffmpeg silently ends a video at a gap. Written to a temporary file and renamed when
/// complete. Throws keyray::Error: MissingInput (no frames), Data (a gap), Usage (an unknown
/// container), Unavailable (no ffmpeg), Io (ffmpeg failed).
VideoResult encodeVideo(const std::string& pattern, const std::string& output, const VideoOptions& options);

/// The ffmpeg argument vector encodeVideo runs (without the program name), for tests and --dry-run.
std::vector<std::string> ffmpegArguments(const std::string& inputPattern, int firstFrame, const std::string& output,
                                         const VideoOptions& options);

/// The full path of \p program found on PATH, or empty.
std::string findProgram(const std::string& program);

/// Runs \p program with \p arguments (no shell); returns its exit status, its standard error in
/// \p errors.
int runProgram(const std::string& program, const std::vector<std::string>& arguments, std::string& errors);

}  // namespace keyray::io
