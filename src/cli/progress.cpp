#include "progress.hpp"

#include <keyray/core/error.hpp>
#include <keyray/core/version.hpp>
#include <keyray/io/atomic_file.hpp>

#include <cmath>
#include <cstdio>
#include <iomanip>
#include <ostream>
#include <sstream>

namespace keyray::cli {
namespace {

double secondsSince(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

/// A number for JSON: fixed, with enough digits for seconds.
std::string jsonNumber(double value) {
    std::ostringstream out;
    out << std::fixed << std::setprecision(4) << value;
    return out.str();
}

/// One frame's fields as a JSON object's members (without braces).
std::string frameMembers(const FrameRecord& r) {
    std::string text = "\"frame\": " + std::to_string(r.frame) + ", \"path\": " + jsonString(r.path) + ", \"status\": " + jsonString(r.status);
    if (!r.detail.empty()) text += ", \"detail\": " + jsonString(r.detail);
    if (r.status != "skipped" && r.status != "not reached") text += ", \"render_seconds\": " + jsonNumber(r.renderSeconds) + ", \"write_seconds\": " + jsonNumber(r.writeSeconds);
    return text;
}

std::string summaryMembers(const TaskSummary& s) {
    return "\"rendered\": " + std::to_string(s.rendered) + ", \"skipped\": " + std::to_string(s.skipped) + ", \"failed\": " +
           std::to_string(s.failed) + ", \"seconds\": " + jsonNumber(s.seconds) + ", \"render_seconds\": " + jsonNumber(s.renderSeconds) +
           ", \"write_seconds\": " + jsonNumber(s.writeSeconds) + ", \"exit_code\": " + std::to_string(s.exitCode);
}

}  // namespace

ProgressStyle parseProgressStyle(const std::string& name, bool terminal) {
    if (name.empty()) return terminal ? ProgressStyle::Bar : ProgressStyle::Plain;
    if (name == "bar") return ProgressStyle::Bar;
    if (name == "plain") return ProgressStyle::Plain;
    if (name == "json") return ProgressStyle::Json;
    if (name == "openjd") return ProgressStyle::OpenJd;
    throw Error(ErrorKind::Usage, "--progress: expected bar, plain, json or openjd, got '" + name + "'");
}

std::string jsonString(const std::string& text) {
    std::string out = "\"";
    for (const char c : text) {
        const auto u = static_cast<unsigned char>(c);
        if (c == '"' || c == '\\') out += std::string("\\") + c;
        else if (c == '\n') out += "\\n";
        else if (c == '\t') out += "\\t";
        else if (u < 0x20) {
            char escaped[8];
            std::snprintf(escaped, sizeof escaped, "\\u%04x", unsigned(u));
            out += escaped;
        } else out += c;
    }
    return out + "\"";
}

std::string duration(double seconds) {
    std::ostringstream out;
    if (seconds < 60) out << std::fixed << std::setprecision(seconds < 10 ? 2 : 1) << seconds << " s";
    else out << int(seconds / 60) << " min " << int(std::fmod(seconds, 60)) << " s";
    return out.str();
}

std::string jsonEvent(const FrameRecord& record) { return "{\"event\": \"frame\", " + frameMembers(record) + "}"; }

TaskSummary summarise(const std::vector<FrameRecord>& records, double seconds, int exitCode) {
    TaskSummary s;
    s.seconds = seconds;
    s.exitCode = exitCode;
    for (const FrameRecord& r : records) {
        if (r.status == "rendered") ++s.rendered;
        else if (r.status == "skipped") ++s.skipped;
        else if (r.status == "failed") ++s.failed;
        s.renderSeconds += r.renderSeconds;
        s.writeSeconds += r.writeSeconds;
    }
    return s;
}

std::string summaryLine(const TaskSummary& s) {
    std::string line = "rendered " + std::to_string(s.rendered) + (s.rendered == 1 ? " frame" : " frames") + " in " + duration(s.seconds) +
                       " (render " + duration(s.renderSeconds) + ", write " + duration(s.writeSeconds);
    if (s.rendered > 0) line += ", " + duration(s.renderSeconds / double(s.rendered)) + " a frame";
    return line + "); " + std::to_string(s.skipped) + " skipped, " + std::to_string(s.failed) + " failed";
}

Progress::Progress(std::ostream& err, ProgressStyle style, bool quiet, std::size_t framesToRender)
    : err_(err), style_(style), quiet_(quiet), frames_(framesToRender), start_(std::chrono::steady_clock::now()) {}

double Progress::percent(std::size_t index, double fraction) const {
    return frames_ == 0 ? 100.0 : 100.0 * (double(index) + fraction) / double(frames_);
}

void Progress::tile(std::size_t index, std::size_t done, std::size_t total, int spp) {
    if (quiet_ || (style_ != ProgressStyle::Bar && style_ != ProgressStyle::OpenJd)) return;
    if (style_ == ProgressStyle::OpenJd && done == total) return;  // frameDone reports the frame's end
    std::lock_guard<std::mutex> lock(mutex_);
    const double elapsed = secondsSince(start_);
    // A bar redraws ten times a second; a farm log gets a progress line every few seconds at most
    if (elapsed - lastDraw_ < (style_ == ProgressStyle::Bar ? 0.1 : 5.0) && done != total) return;
    lastDraw_ = elapsed;
    const double fraction = percent(index, double(done) / double(total)) / 100.0;
    if (style_ == ProgressStyle::OpenJd) {
        err_ << "openjd_progress: " << std::fixed << std::setprecision(1) << fraction * 100.0 << "\n" << std::flush;
        return;
    }
    constexpr int kWidth = 28;
    const int filled = int(fraction * kWidth);
    err_ << "\r[" << std::string(std::size_t(filled), '#') << std::string(std::size_t(kWidth - filled), ' ') << "] frame " << index + 1
         << "/" << frames_ << ", " << spp << " spp, " << duration(elapsed);
    if (fraction > 0.01) err_ << ", ETA " << duration(elapsed / fraction - elapsed);
    err_ << "   " << std::flush;
}

void Progress::frameStarted(std::size_t index, int frame) {
    if (quiet_ || style_ != ProgressStyle::OpenJd) return;
    std::lock_guard<std::mutex> lock(mutex_);
    err_ << "openjd_status: rendering frame " << frame << " (" << index + 1 << " of " << frames_ << ")\n" << std::flush;
}

void Progress::frameDone(std::size_t index, const FrameRecord& record) {
    if (quiet_) return;
    std::lock_guard<std::mutex> lock(mutex_);
    const std::string line = "frame " + std::to_string(record.frame) + ": " + record.path + " (" + duration(record.renderSeconds) + ")";
    switch (style_) {
        case ProgressStyle::Bar: err_ << "\r\033[K" << line << "\n"; break;
        case ProgressStyle::Plain: err_ << line << "\n"; break;
        case ProgressStyle::Json:
            err_ << "{\"event\": \"frame\", " << frameMembers(record) << ", \"done\": " << index + 1 << ", \"total\": " << frames_
                 << ", \"elapsed_seconds\": " << jsonNumber(secondsSince(start_)) << "}\n";
            break;
        case ProgressStyle::OpenJd:
            err_ << line << "\nopenjd_progress: " << std::fixed << std::setprecision(1) << percent(index + 1, 0) << "\n";
            break;
    }
    err_ << std::flush;
}

void Progress::summary(const TaskSummary& summary) {
    if (quiet_) return;
    std::lock_guard<std::mutex> lock(mutex_);
    switch (style_) {
        case ProgressStyle::Bar:
        case ProgressStyle::Plain: err_ << summaryLine(summary) << "\n"; break;
        case ProgressStyle::Json: err_ << "{\"event\": \"summary\", " << summaryMembers(summary) << "}\n"; break;
        case ProgressStyle::OpenJd: err_ << "openjd_status: " << summaryLine(summary) << "\n"; break;
    }
    err_ << std::flush;
}

void writeTaskLog(const std::string& path, const std::string& scene, const std::string& pattern, const std::vector<FrameRecord>& records,
                  const TaskSummary& summary) {
    std::string text = "{\n  \"keyray\": " + jsonString(KEYRAY_VERSION) + ",\n  \"scene\": " + jsonString(scene) + ",\n  \"output\": " +
                       jsonString(pattern) + ",\n  \"frames\": [";
    for (std::size_t i = 0; i < records.size(); ++i) text += std::string(i ? "," : "") + "\n    {" + frameMembers(records[i]) + "}";
    text += std::string(records.empty() ? "" : "\n  ") + "],\n  \"summary\": {" + summaryMembers(summary) + "}\n}\n";
    try {
        io::writeFileAtomically(path, text.data(), text.size());
    } catch (const Error& e) {
        throw Error(e.kind(), std::string("--log-json: ") + e.what());
    }
}

}  // namespace keyray::cli
