#pragma once
// The loader's typed YAML reader: the state of one load (messages, paths), a mapping reader that refuses
// unknown and duplicate keys, and readers for the scalar values of the format (numbers, names, colours).

#include "yaml_document.hpp"

#include <keyray/core/text.hpp>
#include <keyray/scene/scene_desc.hpp>

#include <cstddef>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

namespace keyray::scene::loading {

using Node = YamlNode;
using Kind = YamlNode::Kind;

/// What a node is, for "got ..." in messages.
std::string describe(const Node& node);

std::string join(const std::vector<std::string_view>& names);

/// The state of one load: the file name for messages, where relative paths resolve, and the frame
/// rate and first frame that convert key frames to seconds.
class Loader {
public:
    Loader(const std::string& name, const std::string& baseDirectory) : name_(name), base_(baseDirectory) {}

    [[noreturn]] void fail(const Node& node, const std::string& path, const std::string& message) const;

    const std::string& name() const { return name_; }

    std::string resolve(const std::string& path) const;

    RenderSettings render;
    /// Mesh files read so far, by path and tessellation: each is read and built once
    mutable std::map<std::pair<std::string, int>, std::shared_ptr<const MeshData>> meshes;

private:
    std::string name_;
    std::string base_;
};

/// Reads one mapping: marks the keys asked for, so that finish() can refuse the rest.
class MapReader {
public:
    MapReader(const Loader& loader, const Node& node, std::string path);

    const Node* get(std::string_view key) {
        if (asked_.insert(key).second) known_.push_back(key);
        const auto found = values_.find(key);
        return found == values_.end() ? nullptr : found->second;
    }

    const Node& require(std::string_view key, const std::string& hint = "") {
        const Node* value = get(key);
        if (!value) loader_.fail(node_, path_, "missing required key '" + std::string(key) + "'" + hint);
        return *value;
    }

    std::string path(std::string_view key) const { return path_.empty() ? std::string(key) : path_ + "." + std::string(key); }
    const std::string& path() const { return path_; }
    const Node& node() const { return node_; }

    /// Refuses every key that was not asked for, suggesting a close known key.
    void finish() const;

private:
    const Loader& loader_;
    const Node& node_;
    std::string path_;
    std::vector<std::string_view> known_;  // the keys asked for, in order (for suggestions)
    // Lookups by hash, so that reading a mapping is linear in its keys (a mapping of materials asks for all of them)
    std::unordered_set<std::string_view> asked_;
    std::unordered_map<std::string_view, const Node*> values_;
};

std::string indexPath(const std::string& path, std::size_t i);

// --- Scalar values ---

/// Whether \p node is written as a number (a plain scalar that reads as one, NaN and infinity included:
/// number() refuses those with their own message).
bool isNumber(const Node& node);
double number(const Loader& L, const Node& node, const std::string& path);
long integer(const Loader& L, const Node& node, const std::string& path, long minimum);
/// A whole number in [minimum, maximum], read at full (64-bit) range and checked before any narrowing:
/// 4294967298 is refused, not wrapped to 2.
long integerIn(const Loader& L, const Node& node, const std::string& path, long minimum, long maximum);
bool boolean(const Loader& L, const Node& node, const std::string& path);
std::string text(const Loader& L, const Node& node, const std::string& path);

/// A name from a fixed set: a string, with a suggestion when it is close to one.
template <typename Enum>
Enum choice(const Loader& L, const Node& node, const std::string& path, const std::string& what,
            const std::vector<std::pair<std::string_view, Enum>>& options) {
    const std::string name = text(L, node, path);
    std::vector<std::string_view> names;
    for (const auto& [n, e] : options) {
        if (n == name) return e;
        names.push_back(n);
    }
    std::string message = "unknown " + what + " '" + name + "'";
    if (const auto suggestion = closest(name, names)) message += " (did you mean '" + *suggestion + "'?)";
    L.fail(node, path, message + "; expected one of " + join(names));
}

template <int N>
glm::vec<N, double> numbers(const Loader& L, const Node& node, const std::string& path) {
    if (node.kind != Kind::Sequence)
        L.fail(node, path, "expected a list of " + std::to_string(N) + " numbers, got " + describe(node));
    if (node.items.size() != std::size_t(N))
        L.fail(node, path, "expected a list of " + std::to_string(N) + " numbers, got " + std::to_string(node.items.size()));
    glm::vec<N, double> v;
    for (int i = 0; i < N; ++i) v[i] = number(L, *node.items[std::size_t(i)], indexPath(path, std::size_t(i)));
    return v;
}

glm::dvec3 vec3(const Loader& L, const Node& node, const std::string& path);

/// A scale: one number for all three axes, or three.
glm::dvec3 scaleValue(const Loader& L, const Node& node, const std::string& path);

/// A colour: linear RGB as a list of 3 numbers, or an sRGB hex string "#rrggbb" / "#rgb".
glm::dvec3 color(const Loader& L, const Node& node, const std::string& path);

/// Visibility: true or false (or 1 and 0).
double visibility(const Loader& L, const Node& node, const std::string& path);

}  // namespace keyray::scene::loading
