#include "yaml_reader.hpp"

#include <keyray/core/color.hpp>
#include <keyray/core/error.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <sstream>
#include <string_view>
#include <unordered_map>

namespace keyray::scene::loading {

namespace fs = std::filesystem;

std::string describe(const Node& node) {
    switch (node.kind) {
        case Kind::Null: return "nothing";
        case Kind::Scalar: {
            // At most 60 characters of a value, escaped: a message never repeats a megabyte line or raw bytes
            const bool cut = node.text.size() > 60;
            const std::string shown = escapeControl(std::string_view(node.text).substr(0, 60)) + (cut ? "..." : "");
            return node.plain ? shown : "\"" + shown + "\"";
        }
        case Kind::Sequence: return "a list of " + std::to_string(node.items.size());
        case Kind::Map: return "a mapping";
    }
    return "?";
}

std::string join(const std::vector<std::string_view>& names) {
    std::string out;
    for (std::size_t i = 0; i < names.size(); ++i) out += (i ? ", " : "") + std::string(names[i]);
    return out;
}

void Loader::fail(const Node& node, const std::string& path, const std::string& message) const {
    std::ostringstream out;
    out << name_ << ':' << node.line << ':' << node.column << ": ";
    if (!path.empty()) out << path << ": ";
    out << message;
    throw Error(ErrorKind::Data, out.str());
}

std::string Loader::resolve(const std::string& path) const {
    const fs::path p(path);
    return p.is_absolute() || base_.empty() ? p.lexically_normal().string() : (fs::path(base_) / p).lexically_normal().string();
}

MapReader::MapReader(const Loader& loader, const Node& node, std::string path)
    : loader_(loader), node_(node), path_(std::move(path)) {
    if (node.kind != Kind::Map) loader.fail(node, path_, "expected a mapping, got " + describe(node));
    // Linear in the number of keys: a mapping of 40,000 keys took 11.7 s when each was compared with all before it
    std::unordered_map<std::string_view, const Node*> keys;
    keys.reserve(node.entries.size());
    values_.reserve(node.entries.size());
    for (const auto& [keyNode, value] : node.entries) {
        const Node& key = *keyNode;
        if (key.kind != Kind::Scalar) loader.fail(key, path_, "expected a key name, got " + describe(key));
        const auto [earlier, added] = keys.emplace(key.text, &key);
        if (!added) loader.fail(key, path_, "duplicate key '" + key.text + "' (first at line " + std::to_string(earlier->second->line) + ")");
        values_.emplace(key.text, value);
    }
}

void MapReader::finish() const {
    for (const auto& [key, value] : node_.entries) {
        if (asked_.count(key->text)) continue;
        std::string message = "unknown key '" + key->text + "'";
        if (const auto suggestion = closest(key->text, known_)) message += " (did you mean '" + *suggestion + "'?)";
        loader_.fail(*key, path_, message);
    }
}

std::string indexPath(const std::string& path, std::size_t i) { return path + "[" + std::to_string(i) + "]"; }

// --- Scalar values ---

bool isNumber(const Node& node) {
    if (node.kind != Kind::Scalar || !node.plain || node.text.empty()) return false;
    char* end = nullptr;
    std::strtod(node.text.c_str(), &end);
    return *end == '\0' || node.text == ".nan" || node.text == ".inf" || node.text == "-.inf";
}

double number(const Loader& L, const Node& node, const std::string& path) {
    if (node.kind == Kind::Scalar && node.plain) {
        std::string lower = node.text;
        std::transform(lower.begin(), lower.end(), lower.begin(), [](unsigned char c) { return char(std::tolower(c)); });
        const std::string bare = lower.empty() || (lower[0] != '-' && lower[0] != '+') ? lower : lower.substr(1);
        if (bare == ".nan" || bare == ".inf" || bare == "nan" || bare == "inf" || bare == "infinity")
            L.fail(node, path, "expected a finite number, got " + node.text);
        const char* begin = node.text.c_str();
        char* end = nullptr;
        const double value = std::strtod(begin, &end);
        if (end != begin && *end == '\0') {
            if (!std::isfinite(value)) L.fail(node, path, "expected a finite number, got " + node.text);
            return value;
        }
    }
    L.fail(node, path, "expected a number, got " + describe(node));
}

long integer(const Loader& L, const Node& node, const std::string& path, long minimum) {
    const double value = number(L, node, path);
    if (value != std::floor(value) || std::fabs(value) > 9e15) L.fail(node, path, "expected a whole number, got " + node.text);
    if (value < double(minimum)) L.fail(node, path, "expected a whole number >= " + std::to_string(minimum) + ", got " + node.text);
    return long(value);
}

long integerIn(const Loader& L, const Node& node, const std::string& path, long minimum, long maximum) {
    const long value = integer(L, node, path, std::numeric_limits<long>::min());
    if (value < minimum || value > maximum)
        L.fail(node, path, "expected a whole number from " + std::to_string(minimum) + " to " + std::to_string(maximum) + ", got " + node.text);
    return value;
}

bool boolean(const Loader& L, const Node& node, const std::string& path) {
    if (node.kind == Kind::Scalar && node.plain) {
        if (node.text == "true" || node.text == "True" || node.text == "TRUE") return true;
        if (node.text == "false" || node.text == "False" || node.text == "FALSE") return false;
    }
    L.fail(node, path, "expected true or false, got " + describe(node));
}

std::string text(const Loader& L, const Node& node, const std::string& path) {
    if (node.kind != Kind::Scalar) L.fail(node, path, "expected a string, got " + describe(node));
    return node.text;
}

glm::dvec3 vec3(const Loader& L, const Node& node, const std::string& path) { return numbers<3>(L, node, path); }

glm::dvec3 scaleValue(const Loader& L, const Node& node, const std::string& path) {
    if (node.kind == Kind::Scalar) return glm::dvec3(number(L, node, path));
    return vec3(L, node, path);
}

glm::dvec3 color(const Loader& L, const Node& node, const std::string& path) {
    if (node.kind == Kind::Scalar && !node.text.empty() && node.text[0] == '#') {
        const std::string hex = node.text.substr(1);
        const bool shortForm = hex.size() == 3;
        if ((hex.size() != 6 && !shortForm) || hex.find_first_not_of("0123456789abcdefABCDEF") != std::string::npos)
            L.fail(node, path, "expected a colour \"#rrggbb\", got " + describe(node));
        glm::dvec3 c;
        for (int i = 0; i < 3; ++i) {
            const std::string digits = shortForm ? std::string(2, hex[std::size_t(i)]) : hex.substr(std::size_t(2 * i), 2);
            c[i] = srgbToLinear(std::stoi(digits, nullptr, 16) / 255.0);
        }
        return c;
    }
    if (node.kind != Kind::Sequence)
        L.fail(node, path, "expected a colour (a list of 3 numbers, linear RGB, or \"#rrggbb\"), got " + describe(node));
    const glm::dvec3 c = vec3(L, node, path);
    for (int i = 0; i < 3; ++i)
        if (c[i] < 0) L.fail(*node.items[std::size_t(i)], indexPath(path, std::size_t(i)), "expected a colour component >= 0, got " + node.items[std::size_t(i)]->text);
    return c;
}

double visibility(const Loader& L, const Node& node, const std::string& path) {
    if (node.kind == Kind::Scalar && node.plain && (node.text == "0" || node.text == "1")) return node.text == "1";
    return boolean(L, node, path) ? 1.0 : 0.0;
}

}  // namespace keyray::scene::loading
