#include "arrays.hpp"

#include <keyray/core/math.hpp>

#include <cmath>
#include <cstdint>
#include <utility>

namespace keyray::scene::loading {
namespace {

/// The channel with every key value (and handle) moved by \p offset
Vec3Channel shifted(const Vec3Channel& channel, const glm::dvec3& offset) {
    std::vector<anim::Key<glm::dvec3>> keys = channel.keys();
    for (auto& key : keys) {
        key.value += offset;
        if (key.handleIn) *key.handleIn += offset;
        if (key.handleOut) *key.handleOut += offset;
    }
    return Vec3Channel(keys, channel.options());
}

}  // namespace

void readArray(const Loader& L, const Node& node, const std::string& path, std::size_t index, const SceneDesc& scene,
               std::vector<ObjectDesc>& out, std::vector<std::optional<PendingName>>& parents, std::vector<const Node*>& nodes) {
    MapReader item(L, node, path);
    MapReader a(L, item.require("array"), item.path("array"));
    glm::dvec3 count(1), spacing(1), origin(0), jitter(0);
    if (const Node* n = a.get("count")) {
        count = vec3(L, *n, a.path("count"));
        for (int i = 0; i < 3; ++i)
            if (count[i] < 1 || count[i] != std::floor(count[i]) || count[i] > 1000)
                L.fail(*n->items[std::size_t(i)], indexPath(a.path("count"), std::size_t(i)), "expected a whole number from 1 to 1000, got " + n->items[std::size_t(i)]->text);
        if (count.x * count.y * count.z > 100000) L.fail(*n, a.path("count"), "expected at most 100,000 elements in all, got " + std::to_string(long(count.x * count.y * count.z)));
    }
    if (const Node* n = a.get("spacing")) spacing = vec3(L, *n, a.path("spacing"));
    if (const Node* n = a.get("origin")) origin = vec3(L, *n, a.path("origin"));
    else origin = -0.5 * (count - 1.0) * spacing;  // centred on the origin
    std::uint64_t seed = 0;
    if (const Node* n = a.get("seed")) seed = std::uint64_t(integer(L, *n, a.path("seed"), 0));
    if (const Node* n = a.get("scale_jitter")) jitter = vec3(L, *n, a.path("scale_jitter"));
    std::vector<glm::dvec3> colors;
    if (const Node* n = a.get("colors")) {
        if (n->kind != Kind::Sequence || n->items.empty()) L.fail(*n, a.path("colors"), "expected a list of colours, got " + describe(*n));
        for (std::size_t i = 0; i < n->items.size(); ++i) colors.push_back(color(L, *n->items[i], indexPath(a.path("colors"), i)));
    }
    a.finish();
    std::optional<PendingName> parent;
    const Node& templateNode = item.require("object");
    const ObjectDesc base = readObject(L, templateNode, item.path("object"), index, scene, parent);
    item.finish();
    auto random = [&](std::uint64_t i, std::uint64_t salt) {  // SplitMix64 of (seed, element, salt), in [0, 1)
        return unitInterval(splitMix64Finalize(seed * 0x9e3779b97f4a7c15ull + i * 0xbf58476d1ce4e5b9ull + salt * 0x94d049bb133111ebull + 1));
    };
    std::uint64_t element = 0;
    for (int i = 0; i < int(count.x); ++i)
        for (int j = 0; j < int(count.y); ++j)
            for (int k = 0; k < int(count.z); ++k, ++element) {
                ObjectDesc o = base;
                o.name = base.name + "_" + std::to_string(i) + "_" + std::to_string(j) + "_" + std::to_string(k);
                glm::dvec3 offset = origin + glm::dvec3(i, j, k) * spacing;
                if (jitter != glm::dvec3(0)) {
                    const glm::dvec3 grow(1 + jitter.x * random(element, 1), 1 + jitter.y * random(element, 2), 1 + jitter.z * random(element, 3));
                    std::vector<anim::Key<glm::dvec3>> keys = base.scale.keys();
                    for (auto& key : keys) key.value *= grow;
                    o.scale = Vec3Channel(keys, base.scale.options());
                    // Shapes are centred on their origin: raise a taller element so that it keeps its base
                    const double halfHeight = std::visit([](const auto& shape) { return shape.halfHeight(); }, base.shape.kind);
                    offset.y += halfHeight * base.scale.value(0).y * (grow.y - 1);
                }
                o.position = shifted(base.position, offset);
                if (!colors.empty())
                    if (ColorChannel* color = o.material.color()) *color = ColorChannel(colors[std::size_t(random(element, 4) * double(colors.size()))]);
                out.push_back(std::move(o));
                parents.push_back(parent);
                nodes.push_back(&node);
            }
}

}  // namespace keyray::scene::loading
