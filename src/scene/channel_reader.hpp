#pragma once
// The loader's channel reader: a value is a constant or a channel mapping (keys, interpolation,
// extrapolate); the parameters of a light or material kind are read from the kind's own parameter list.

#include "yaml_reader.hpp"

#include <keyray/anim/channel.hpp>
#include <keyray/anim/quaternion_channel.hpp>
#include <keyray/core/text.hpp>
#include <keyray/scene/params.hpp>
#include <keyray/scene/scene_desc.hpp>

#include <functional>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace keyray::scene::loading {

template <typename T>
using ValueParser = std::function<T(const Loader&, const Node&, const std::string&)>;

/// A constant (a plain value) or a channel (a mapping with keys, interpolation, extrapolate).
/// Instantiated in channel_reader.cpp for double, glm::dvec2 and glm::dvec3.
template <typename T>
anim::Channel<T> channel(const Loader& L, const Node& node, const std::string& path, const ValueParser<T>& parse,
                         anim::Interpolation defaultKind = anim::Interpolation::Linear);

ScalarChannel scalarChannel(const Loader& L, const Node& node, const std::string& path);
Vec2Channel channel2(const Loader& L, const Node& node, const std::string& path);
Vec3Channel vec3Channel(const Loader& L, const Node& node, const std::string& path);
ColorChannel colorChannel(const Loader& L, const Node& node, const std::string& path);

/// An orientation: a quaternion [w, x, y, z], or a channel of them.
QuatChannel orientationChannel(const Loader& L, const Node& node, const std::string& path);

/// Checks that every key of a scalar channel lies in [lo, hi].
void checkRange(const Loader& L, const Node& node, const std::string& path, const ScalarChannel& c, double lo, double hi,
                const std::string& what);

template <typename Assign>
void optionalChannel(const Loader&, MapReader& map, std::string_view key, Assign assign) {
    if (const Node* node = map.get(key)) assign(*node, map.path(key));
}

/// Whether \p node is a texture mapping (`{texture: file, ...}`) rather than a value or a channel.
bool isTexture(const Node& node);

/// A texture mapping for parameter \p param of type \p type: `{texture: file, factor: value,
/// uv_scale, uv_offset, uv_rotation, uv_set, wrap, colorspace, channel}`. The file is resolved against
/// the scene's folder and must exist (MissingInput, with the location). \p factor gets the factor's
/// node, or null when there is none.
TexturedParam readTexture(const Loader& L, const Node& node, const std::string& path, std::string_view param, ParamType type,
                          const Node*& factor, double* normalScale = nullptr);

/// A material's `normal_map: {texture: file, scale: 1, uv_scale, uv_offset, uv_rotation, uv_set, wrap}`:
/// a tangent-space normal map (linear data), its x and y scaled by `scale`.
NormalMap readNormalMap(const Loader& L, const Node& node, const std::string& path);

/// A material's `alpha_mode: opaque|mask|blend`, `alpha_cutoff` (mask) and `alpha` (a number in [0, 1],
/// or a texture mapping whose `channel` defaults to `a`), read from \p map.
void readAlpha(const Loader& L, MapReader& map, Alpha& alpha);

/// Reads every parameter of a kind that \p map gives, from the kind's own parameter list. With
/// \p textures, a parameter the kind lists in textureSlots() may be a texture mapping: its factor
/// becomes the channel (1 when none is given) and the texture is added to \p textures.
template <typename K>
void readParams(const Loader& L, MapReader& map, K& kind, MaterialTextures* textures = nullptr) {
    const Node* direction = nullptr;
    forEachParam<K>([&](const auto& param) {
        if (param.required) map.require(param.name);
        optionalChannel(L, map, param.name, [&](const Node& node, const std::string& p) {
            auto& channel = kind.*param.member;
            using C = std::decay_t<decltype(channel)>;
            const Node* factorNode = &node;
            if constexpr (std::is_same_v<C, ScalarChannel> || std::is_same_v<C, ColorChannel>) {
                if (textures && isTexture(node)) {
                    bool slot = false;
                    forEachTextureSlot<K>([&](const auto& s) { slot = slot || s.name == param.name; });
                    if (!slot) L.fail(node, p, "a " + std::string(K::kName) + " material's '" + std::string(param.name) + "' takes no texture");
                    textures->params.push_back(readTexture(L, node, p, param.name, param.type, factorNode));
                    if (!factorNode) {
                        channel = C(std::decay_t<decltype(channel.value(0.0))>(1));
                        return;
                    }
                }
            }
            const Node& n = *factorNode;
            const std::string factorPath = factorNode == &node ? p : p + ".factor";
            if constexpr (std::is_same_v<C, ScalarChannel>) {
                channel = scalarChannel(L, n, factorPath);
                if (param.range) checkRange(L, n, factorPath, channel, param.range->min, param.range->max, std::string(param.range->expected));
            } else if constexpr (std::is_same_v<C, Vec2Channel>) {
                channel = channel2(L, n, p);
                if (param.range)
                    for (const auto& key : channel.keys())
                        for (int i = 0; i < 2; ++i)
                            if (!(key.value[i] >= param.range->min && key.value[i] <= param.range->max))
                                L.fail(n, p, "expected " + std::string(param.range->expected) + ", got " + formatNumber(key.value[i]));
            } else if constexpr (std::is_same_v<C, std::optional<Vec3Channel>>) {
                // A target replaces the direction: the two together are a contradiction
                if (direction) L.fail(n, map.path(), "give either 'direction' or 'target', not both");
                channel = vec3Channel(L, n, p);
            } else {
                if (param.type == ParamType::Direction) direction = &n;
                channel = param.type == ParamType::Color ? colorChannel(L, n, factorPath) : vec3Channel(L, n, factorPath);
            }
        });
    });
}

/// The kind named by \p node (one of \p Variant's alternatives), default-constructed.
template <typename Variant>
Variant kindOf(const Loader& L, const Node& node, const std::string& path, const std::string& what) {
    const std::string name = text(L, node, path);
    if (auto kind = makeKind<Variant>(name)) return *kind;
    std::vector<std::string_view> names;
    forEachAlternative<Variant>([&](auto tag) {
        if (!decltype(tag)::type::kName.empty()) names.push_back(decltype(tag)::type::kName);
    });
    std::string message = "unknown " + what + " '" + name + "'";
    if (const auto s = closest(name, names)) message += " (did you mean '" + *s + "'?)";
    L.fail(node, path, message + "; expected one of " + join(names));
}

}  // namespace keyray::scene::loading
