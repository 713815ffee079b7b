#pragma once
// What `keyray render` tells while it works and when it ends: the progress styles (a bar, a line per
// frame, JSON lines, Open Job Description's messages), the summary, and the --log-json file.

#include <chrono>
#include <cstddef>
#include <iosfwd>
#include <mutex>
#include <string>
#include <vector>

namespace keyray::cli {

enum class ProgressStyle {
    Bar,     ///< a line redrawn in place (a terminal)
    Plain,   ///< one line per frame (a log file)
    Json,    ///< one JSON object per line per event
    OpenJd,  ///< Open Job Description's `openjd_progress: N` and `openjd_status: ...` lines
};

/// The style named by --progress ("bar", "plain", "json", "openjd"); an empty name is a bar on a
/// terminal and plain otherwise. Throws keyray::Error (Usage) for another name.
ProgressStyle parseProgressStyle(const std::string& name, bool terminal);

/// \p text as a JSON string, quotes included.
std::string jsonString(const std::string& text);

/// "1.20 s", "3 min 4 s".
std::string duration(double seconds);

/// What happened to one frame of a task.
struct FrameRecord {
    int frame = 0;
    std::string path;
    std::string status;  ///< "rendered", "skipped", "failed", "stopped" (a signal came while it rendered), "not reached"
    std::string detail;  ///< why it was skipped or rendered again, or the error
    double renderSeconds = 0, writeSeconds = 0;
};

/// The totals of a task, for the summary line and the log.
struct TaskSummary {
    std::size_t rendered = 0, skipped = 0, failed = 0;
    double seconds = 0, renderSeconds = 0, writeSeconds = 0;
    int exitCode = 0;
};

/// A frame's JSON line of --progress=json: {"event": "frame", "frame": 3, ...}.
std::string jsonEvent(const FrameRecord& record);

/// Counts the records by status and adds their times; \p seconds is the task's wall time.
TaskSummary summarise(const std::vector<FrameRecord>& records, double seconds, int exitCode);

/// "rendered 3 frames in 1.20 s (render 1.10 s, write 0.02 s, 0.37 s a frame); 1 skipped, 0 failed".
std::string summaryLine(const TaskSummary& summary);

/// Progress of the frames being rendered, to \p err in the chosen style. Thread-safe (tiles report
/// from render threads).
class Progress {
public:
    Progress(std::ostream& err, ProgressStyle style, bool quiet, std::size_t framesToRender);

    /// \p done of \p total tiles of the \p index-th frame to render (0-based).
    void tile(std::size_t index, std::size_t done, std::size_t total, int spp);
    /// Before the \p index-th frame to render starts.
    void frameStarted(std::size_t index, int frame);
    /// After a frame was rendered and written (\p index-th of the frames to render).
    void frameDone(std::size_t index, const FrameRecord& record);
    /// At the end, when at least one frame was rendered.
    void summary(const TaskSummary& summary);

private:
    double percent(std::size_t index, double fraction) const;

    std::ostream& err_;
    ProgressStyle style_;
    bool quiet_;
    std::size_t frames_;
    std::chrono::steady_clock::time_point start_;
    std::mutex mutex_;
    double lastDraw_ = -1;
};

/// The --log-json document: the task (scene, output, frames asked for), one entry per frame and the
/// summary. Written atomically: a log is whole or absent.
void writeTaskLog(const std::string& path, const std::string& scene, const std::string& pattern, const std::vector<FrameRecord>& records,
                  const TaskSummary& summary);

}  // namespace keyray::cli
