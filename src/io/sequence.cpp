#include <keyray/io/sequence.hpp>

#include <keyray/core/error.hpp>
#include <keyray/core/text.hpp>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <climits>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <regex>
#include <sstream>

namespace keyray::io {

namespace {

constexpr std::int64_t kMaxSelectedFrames = 1'000'000;

/// A frame number of a selection, parsed into 64 bits so that no value overflows, then refused
/// when outside the scene's int frame numbers.
int frameNumber(const std::string& digits, const std::string& part) {
    std::int64_t value = 0;
    const bool negative = digits[0] == '-';
    for (std::size_t i = negative ? 1 : 0; i < digits.size(); ++i) {
        value = value * 10 + (digits[i] - '0');
        if (value > std::int64_t(1) << 40) break;  // far outside int already: stop before 64 bits overflow
    }
    if (negative) value = -value;
    if (value < std::numeric_limits<int>::min() || value > std::numeric_limits<int>::max())
        throw Error(ErrorKind::Usage, "--frames: " + digits + " in '" + part + "' is outside the frame numbers keyray renders (" +
                                          std::to_string(std::numeric_limits<int>::min()) + " to " +
                                          std::to_string(std::numeric_limits<int>::max()) + ")");
    return int(value);
}

}  // namespace

std::vector<int> parseFrameSelection(const std::string& text) {
    // "A-B" (keyray's), "A..B" (Blender's), each with an optional ":STEP"
    static const std::regex item(R"(^\s*(-?\d+)\s*(?:(?:-|\.\.)\s*(-?\d+)\s*(?::\s*(\d+)\s*)?)?$)");
    std::vector<int> frames;
    std::istringstream in(text);
    std::string part;
    while (std::getline(in, part, ',')) {
        std::smatch m;
        if (!std::regex_match(part, m, item))
            throw Error(ErrorKind::Usage, "--frames: expected N, A-B, A..B or A-B:STEP separated by commas, got '" + part + "'");
        const std::int64_t first = frameNumber(m[1], part);
        const std::int64_t last = m[2].matched ? frameNumber(m[2], part) : first;
        const std::int64_t step = m[3].matched ? frameNumber(m[3], part) : 1;
        if (last < first) throw Error(ErrorKind::Usage, "--frames: the range '" + part + "' ends before it starts");
        if (step < 1) throw Error(ErrorKind::Usage, "--frames: the step in '" + part + "' must be at least 1");
        // One limit on the whole selection, counted before it is made (so also before a long range is
        // filled): "1-6000130" took over 10 s to fill and sort under the sanitizers (fuzz_frames), and
        // a million frames is 11 hours of video at 24 fps
        if (std::int64_t(frames.size()) + (last - first) / step + 1 > kMaxSelectedFrames)
            throw Error(ErrorKind::Usage, "--frames: more than " + std::to_string(kMaxSelectedFrames) + " frames selected");
        for (std::int64_t f = first; f <= last; f += step) frames.push_back(int(f));
    }
    if (frames.empty()) throw Error(ErrorKind::Usage, "--frames: no frames selected");
    std::sort(frames.begin(), frames.end());
    frames.erase(std::unique(frames.begin(), frames.end()), frames.end());
    return frames;
}

std::string normalisePattern(const std::string& pattern) {
    const std::filesystem::path p(pattern);
    if (p.filename().string().find('#') != std::string::npos) return pattern;
    return (p.parent_path() / (p.stem().string() + "_####" + p.extension().string())).string();
}

std::string framePath(const std::string& pattern, int frame) {
    const std::string normalised = normalisePattern(pattern);
    const std::size_t end = normalised.find_last_of('#') + 1;
    std::size_t begin = end - 1;
    while (begin > 0 && normalised[begin - 1] == '#') --begin;
    char number[32];
    std::snprintf(number, sizeof number, "%0*d", int(end - begin), frame);
    return normalised.substr(0, begin) + number + normalised.substr(end);
}

}  // namespace keyray::io

namespace keyray::io {
namespace {

namespace fs = std::filesystem;

bool isImageFile(const fs::path& p) {
    const std::string ext = lowerExtension(p.string());
    return ext == ".png" || ext == ".exr" || ext == ".tif" || ext == ".tiff" || ext == ".jpg" || ext == ".jpeg" || ext == ".hdr";
}

}  // namespace

bool isSequence(const std::string& spec) {
    return fs::is_directory(spec) || fs::path(spec).filename().string().find('#') != std::string::npos;
}

std::map<int, std::string> listSequence(const std::string& spec) {
    std::map<int, std::string> frames;
    const bool folderGiven = fs::is_directory(spec);
    fs::path folder;
    std::regex name;
    if (folderGiven) {
        folder = spec;
        name = std::regex(R"(^.*?(-?\d+)\D*$)");
    } else {
        const fs::path p(spec);
        folder = p.parent_path().empty() ? fs::path(".") : p.parent_path();
        const std::string file = p.filename().string();
        const std::size_t end = file.find_last_of('#') + 1;
        std::size_t begin = end - 1;
        while (begin > 0 && file[begin - 1] == '#') --begin;
        auto escape = [](const std::string& s) { return std::regex_replace(s, std::regex(R"([.^$|()\[\]{}*+?\\])"), R"(\$&)"); };
        name = std::regex("^" + escape(file.substr(0, begin)) + "(-?\\d{" + std::to_string(end - begin) + ",})" + escape(file.substr(end)) + "$");
        if (!fs::is_directory(folder)) throw Error(ErrorKind::MissingInput, spec + ": no such folder " + folder.string());
    }
    for (const auto& entry : fs::directory_iterator(folder)) {
        if (!entry.is_regular_file() || !isImageFile(entry.path())) continue;
        const std::string filename = entry.path().filename().string();
        if (filename[0] == '.') continue;  // keyray's temporary files
        std::smatch m;
        const std::string subject = folderGiven ? entry.path().stem().string() : filename;
        if (!std::regex_match(subject, m, name)) continue;
        // A number past the int range is refused by name (std::stoi threw out_of_range: "internal error: stoi")
        long long number = 0;
        const std::string digits = m[1];
        const auto [end, error] = std::from_chars(digits.data(), digits.data() + digits.size(), number);
        if (error != std::errc() || end != digits.data() + digits.size() || number < INT_MIN || number > INT_MAX)
            throw Error(ErrorKind::Data, entry.path().string() + ": the frame number " + digits + " is out of range (at most " + std::to_string(INT_MAX) + ")");
        frames[int(number)] = entry.path().string();
    }
    return frames;
}

int sequencePadding(const std::string& spec) {
    if (!fs::is_directory(spec)) {
        const std::string file = fs::path(spec).filename().string();
        const std::size_t end = file.find_last_of('#') + 1;
        if (end == 0) return 1;
        std::size_t begin = end - 1;
        while (begin > 0 && file[begin - 1] == '#') --begin;
        return int(end - begin);
    }
    static const std::regex number(R"(^.*?-?(\d+)\D*$)");
    int padding = 0;
    for (const auto& [frame, path] : listSequence(spec)) {
        std::smatch m;
        const std::string stem = fs::path(path).stem().string();
        if (std::regex_match(stem, m, number)) padding = padding == 0 ? int(m[1].length()) : std::min(padding, int(m[1].length()));
    }
    return std::max(padding, 1);
}

}  // namespace keyray::io
