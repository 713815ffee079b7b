#pragma once
// A YAML document as a tree of nodes that keep their source positions, built from yaml-cpp's event
// parser rather than YAML::Node: yaml-cpp 0.7's nodes drop duplicate keys silently, have no position for
// a missing key, and copy aliases on traversal (an alias bomb explodes). Here aliases share the anchored
// node, every node knows how many nodes it expands to, and a document that expands past a budget, or
// nests too deep, is refused while it is parsed.

#include <keyray/core/limits.hpp>

#include <cstddef>
#include <deque>
#include <string>
#include <utility>
#include <vector>

namespace keyray::scene {

struct YamlNode {
    enum class Kind { Null, Scalar, Sequence, Map };
    Kind kind = Kind::Null;
    int line = 0, column = 0;  // 1-based
    std::string text;          // scalars
    bool plain = true;         // scalars: unquoted (only plain scalars are numbers or booleans)
    std::vector<const YamlNode*> items;                                  // sequences
    std::vector<std::pair<const YamlNode*, const YamlNode*>> entries;   // maps, in source order
    std::size_t expandedSize = 1;  // nodes reached when aliases are followed, this one included
};

struct YamlLimits {
    std::size_t maxExpandedNodes = 1'000'000;
    int maxDepth = resourceLimits().maxNesting;  // --max-depth
};

class YamlDocument {
public:
    /// Parses \p text. Errors throw keyray::Error (Data) as "<name>:<line>:<column>: <message>".
    YamlDocument(const std::string& text, const std::string& name, YamlLimits limits = {});
    YamlDocument(const YamlDocument&) = delete;
    YamlDocument& operator=(const YamlDocument&) = delete;

    /// The root node; a Null node for an empty document.
    const YamlNode& root() const { return *root_; }

private:
    friend class YamlTreeBuilder;
    std::deque<YamlNode> nodes_;
    const YamlNode* root_ = nullptr;
};

}  // namespace keyray::scene
