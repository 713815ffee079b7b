#include "yaml_document.hpp"

#include <keyray/core/error.hpp>

#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/exceptions.h>
#include <yaml-cpp/mark.h>
#include <yaml-cpp/parser.h>

#include <map>
#include <sstream>

namespace keyray::scene {

namespace {

std::string where(const std::string& name, int line, int column) {
    return name + ":" + std::to_string(line) + ":" + std::to_string(column) + ": ";
}

}  // namespace

class YamlTreeBuilder : public YAML::EventHandler {
public:
    YamlTreeBuilder(YamlDocument& document, const std::string& name, YamlLimits limits)
        : document_(document), name_(name), limits_(limits) {}

    void OnDocumentStart(const YAML::Mark&) override {}
    void OnDocumentEnd() override {}

    void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override {
        add(make(YamlNode::Kind::Null, mark), anchor);
    }

    void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
        const auto it = anchors_.find(anchor);
        if (it == anchors_.end()) fail(mark, "unknown alias");
        attach(it->second, mark.line + 1, mark.column + 1);
    }

    void OnScalar(const YAML::Mark& mark, const std::string& tag, YAML::anchor_t anchor,
                  const std::string& value) override {
        YamlNode* node = make(YamlNode::Kind::Scalar, mark);
        node->text = value;
        node->plain = tag != "!";  // yaml-cpp tags quoted and block scalars "!", plain ones "?"
        add(node, anchor);
    }

    void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                         YAML::EmitterStyle::value) override {
        open(make(YamlNode::Kind::Sequence, mark), anchor, mark);
    }
    void OnSequenceEnd() override { close(); }

    void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                    YAML::EmitterStyle::value) override {
        open(make(YamlNode::Kind::Map, mark), anchor, mark);
    }
    void OnMapEnd() override { close(); }

    const YamlNode* root() const { return root_; }

private:
    struct Open {
        YamlNode* node;
        YAML::anchor_t anchor;
        const YamlNode* pendingKey = nullptr;  // maps: the key waiting for its value
    };

    [[noreturn]] void fail(const YAML::Mark& mark, const std::string& message) const {
        throw Error(ErrorKind::Data, where(name_, mark.line + 1, mark.column + 1) + message);
    }

    YamlNode* make(YamlNode::Kind kind, const YAML::Mark& mark) {
        YamlNode& node = document_.nodes_.emplace_back();
        node.kind = kind;
        node.line = mark.line + 1;
        node.column = mark.column + 1;
        return &node;
    }

    void open(YamlNode* node, YAML::anchor_t anchor, const YAML::Mark& mark) {
        if (int(stack_.size()) >= limits_.maxDepth)
            fail(mark, "nesting deeper than " + std::to_string(limits_.maxDepth) + " levels (--max-depth)");
        stack_.push_back({node, anchor});
    }

    void close() {
        Open top = stack_.back();
        stack_.pop_back();
        add(top.node, top.anchor);
    }

    // A complete node: remember its anchor and attach it to its parent
    void add(YamlNode* node, YAML::anchor_t anchor) {
        if (anchor != YAML::NullAnchor) anchors_[anchor] = node;
        attach(node, node->line, node->column);
    }

    // line, column: where the node stands in the text (for an alias, the alias's own position)
    void attach(const YamlNode* node, int line, int column) {
        if (stack_.empty()) {
            root_ = node;
            return;
        }
        Open& parent = stack_.back();
        if (parent.node->kind == YamlNode::Kind::Sequence) {
            parent.node->items.push_back(node);
        } else if (!parent.pendingKey) {
            parent.pendingKey = node;
            return;  // the key's size is counted with its value
        } else {
            parent.node->entries.emplace_back(parent.pendingKey, node);
            grow(parent.node, parent.pendingKey->expandedSize, line, column);
            parent.pendingKey = nullptr;
        }
        grow(parent.node, node->expandedSize, line, column);
    }

    void grow(YamlNode* node, std::size_t size, int line, int column) {
        node->expandedSize += size;
        if (node->expandedSize > limits_.maxExpandedNodes) {
            std::ostringstream out;
            out << "the document expands to more than " << limits_.maxExpandedNodes
                << " nodes (aliases referring to aliases?)";
            throw Error(ErrorKind::Data, where(name_, line, column) + out.str());
        }
    }

    YamlDocument& document_;
    const std::string& name_;
    YamlLimits limits_;
    std::vector<Open> stack_;
    std::map<YAML::anchor_t, const YamlNode*> anchors_;
    const YamlNode* root_ = nullptr;
};

YamlDocument::YamlDocument(const std::string& text, const std::string& name, YamlLimits limits) {
    std::istringstream in(text);
    YamlTreeBuilder builder(*this, name, limits);
    try {
        YAML::Parser parser(in);
        parser.HandleNextDocument(builder);
    } catch (const YAML::DeepRecursion& e) {
        throw Error(ErrorKind::Data, where(name, e.mark.line + 1, e.mark.column + 1) + "nesting too deep");
    } catch (const YAML::ParserException& e) {
        throw Error(ErrorKind::Data, where(name, e.mark.line + 1, e.mark.column + 1) + e.msg);
    }
    root_ = builder.root();
    if (!root_) {
        YamlNode& empty = nodes_.emplace_back();
        empty.line = empty.column = 1;
        root_ = &empty;
    }
}

}  // namespace keyray::scene
