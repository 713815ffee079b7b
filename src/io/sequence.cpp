#include <keyray/io/sequence.hpp>

#include <keyray/core/error.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <regex>
#include <sstream>

namespace keyray::io {

std::vector<int> parseFrameSelection(const std::string& text) {
    static const std::regex item(R"(^\s*(-?\d+)\s*(?:-\s*(-?\d+)\s*(?::\s*(\d+)\s*)?)?$)");
    std::vector<int> frames;
    std::istringstream in(text);
    std::string part;
    while (std::getline(in, part, ',')) {
        std::smatch m;
        if (!std::regex_match(part, m, item))
            throw Error(ErrorKind::Usage, "--frames: expected N, A-B or A-B:STEP separated by commas, got '" + part + "'");
        const long first = std::stol(m[1]);
        const long last = m[2].matched ? std::stol(m[2]) : first;
        const long step = m[3].matched ? std::stol(m[3]) : 1;
        if (last < first) throw Error(ErrorKind::Usage, "--frames: the range '" + part + "' ends before it starts");
        if (step < 1) throw Error(ErrorKind::Usage, "--frames: the step in '" + part + "' must be at least 1");
        if (last - first > 10'000'000) throw Error(ErrorKind::Usage, "--frames: the range '" + part + "' is too long");
        for (long f = first; f <= last; f += step) frames.push_back(int(f));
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
