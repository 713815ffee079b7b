#pragma once
/// \file
/// Encoding a frame sequence into a video with ffmpeg, run as a subprocess with an argument vector
/// (never a shell string).

#include <keyray/core/view_transform.hpp>

#include <map>
#include <string>
#include <vector>

namespace keyray::io {

struct VideoOptions {
    double fps = 24;
    int crf = 18;  ///< H.264 quality: 0 lossless, 18 visually lossless, 23 ffmpeg's default
    ViewSettings view;  ///< how scene-linear frames (EXR, HDR) become the video's 8-bit frames
};

struct VideoResult {
    int firstFrame = 0, frames = 0;
    /// SIGINT or SIGTERM when one stopped the encoding: ffmpeg was stopped, nothing was written (no
    /// temporary video or folder left); the command exits 128 + the signal.
    int stoppedBySignal = 0;
};

/// Checks, before anything is rendered, that \p output can be encoded: a known container (.mp4, .mov,
/// .mkv, .gif; else Usage), ffmpeg on PATH, with the encoder and muxer the container needs (libx264 and
/// mp4/mov/matroska, or gif; else Unavailable). Returns ffmpeg's path.
std::string checkVideoOutput(const std::string& output);

/// Encodes every frame found for \p pattern (a '#' pattern or a folder) into \p output: H.264 in yuv420p
/// for .mp4/.mov/.mkv (odd sizes padded to even), a palette-based looping GIF for .gif. Throws
/// keyray::Error as encodeFrames does, and MissingInput when no frame is found.
VideoResult encodeVideo(const std::string& pattern, const std::string& output, const VideoOptions& options);

/// Encodes exactly the frames \p first to \p last of the '#' pattern \p pattern, whatever other frames
/// match it (a longer render's, say). Every one of them must exist.
VideoResult encodeVideo(const std::string& pattern, int first, int last, const std::string& output, const VideoOptions& options);

/// Encodes exactly \p frames (frame number -> file; \p label names the sequence in messages) into
/// \p output. Checks first: the container; the frames contiguous from \p first to \p last (ffmpeg
/// silently ends a video at a gap) and named alike; every frame of one size and channel count (ffmpeg
/// would silently scale them to the first); ffmpeg and its encoder (checkVideoOutput). Then ffmpeg reads exactly
/// last - first + 1 frames, and the count it encoded is checked. Written to a temporary file and
/// renamed when complete. Throws keyray::Error: Data (a gap, mixed names, mixed sizes), Usage (an
/// unknown container), Unavailable (no ffmpeg or encoder), MissingInput (an unreadable frame), Io
/// (ffmpeg failed or encoded another number of frames).
VideoResult encodeFrames(const std::string& label, int first, int last, const std::map<int, std::string>& frames,
                         const std::string& output, const VideoOptions& options);

/// The ffmpeg argument vector encodeFrames runs (without the program name and the -progress report),
/// reading \p frameCount frames from \p firstFrame of the printf-style \p inputPattern; for tests.
std::vector<std::string> ffmpegArguments(const std::string& inputPattern, int firstFrame, int frameCount,
                                         const std::string& output, const VideoOptions& options);

/// "1 frame", "3 frames": \p count and the noun, singular for 1.
std::string countOf(long long count, const std::string& noun);

/// The full path of \p program found on PATH, or empty.
std::string findProgram(const std::string& program);

/// Runs \p program with \p arguments (no shell); returns its exit status, its standard error in
/// \p errors.
int runProgram(const std::string& program, const std::vector<std::string>& arguments, std::string& errors);

/// As above, also returning its standard output in \p output.
int runProgram(const std::string& program, const std::vector<std::string>& arguments, std::string& output, std::string& errors);

}  // namespace keyray::io
