#include <keyray/core/text.hpp>

#include <algorithm>
#include <cctype>
#include <charconv>
#include <filesystem>
#include <numeric>

namespace keyray {

std::size_t editDistance(std::string_view a, std::string_view b) {
    std::vector<std::size_t> row(b.size() + 1);
    std::iota(row.begin(), row.end(), 0);
    for (std::size_t i = 1; i <= a.size(); ++i) {
        std::size_t diagonal = row[0];
        row[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j) {
            const std::size_t above = row[j];
            row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (a[i - 1] == b[j - 1] ? 0 : 1)});
            diagonal = above;
        }
    }
    return row[b.size()];
}

std::optional<std::string> closest(std::string_view word, const std::vector<std::string_view>& candidates) {
    std::optional<std::string> best;
    std::size_t bestDistance = std::min<std::size_t>(2, (word.size() + 1) / 2 - (word.size() > 1 ? 0 : 1));
    for (std::string_view candidate : candidates) {
        const std::size_t d = editDistance(word, candidate);
        if (d <= bestDistance && d > 0 && (!best || d < bestDistance)) {
            best = std::string(candidate);
            bestDistance = d;
        }
    }
    return best;
}

std::string lowerExtension(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    for (char& c : ext) c = char(std::tolower(static_cast<unsigned char>(c)));
    return ext;
}

std::string escapeControl(std::string_view text, bool keepLines) {
    static const char* const kHex = "0123456789abcdef";
    std::string out;
    out.reserve(text.size());
    for (const char c : text) {
        const auto byte = static_cast<unsigned char>(c);
        if ((byte >= 0x20 && byte < 0x7f) || (keepLines && (c == '\n' || c == '\t'))) {
            out += c;
        } else {
            out += "\\x";
            out += kHex[byte >> 4];
            out += kHex[byte & 15];
        }
    }
    return out;
}

std::string excerpt(std::string_view text, std::size_t maxLength) {
    if (!text.empty() && text.back() == '\r') text.remove_suffix(1);  // a CRLF line end
    for (const char c : text) {
        const auto byte = static_cast<unsigned char>(c);
        if (byte < 0x20 && c != '\t') return "binary data";
    }
    const bool cut = text.size() > maxLength;
    return "'" + escapeControl(text.substr(0, maxLength)) + (cut ? "...'" : "'");
}

std::string formatNumber(double value) {
    char buffer[64];
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, value);
    return std::string(buffer, result.ptr);
}

std::optional<std::pair<int, int>> parseWidthHeight(std::string_view text) {
    auto digits = [](std::string_view part) {
        return !part.empty() && part.size() <= 5 && part.find_first_not_of("0123456789") == std::string_view::npos;
    };
    const std::size_t x = text.find('x');
    if (x == std::string_view::npos || !digits(text.substr(0, x)) || !digits(text.substr(x + 1))) return std::nullopt;
    return std::pair<int, int>(std::stoi(std::string(text.substr(0, x))), std::stoi(std::string(text.substr(x + 1))));
}

}  // namespace keyray
