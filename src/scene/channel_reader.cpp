#include "channel_reader.hpp"

#include <keyray/anim/key_rules.hpp>
#include <keyray/core/error.hpp>

#include <algorithm>
#include <filesystem>

#include <optional>
#include <sstream>
#include <tuple>
#include <utility>

namespace keyray::scene::loading {
namespace {

anim::Interpolation interpolation(const Loader& L, const Node& node, const std::string& path) {
    std::vector<std::pair<std::string_view, anim::Interpolation>> options;
    for (anim::Interpolation kind : anim::allInterpolations()) options.emplace_back(anim::toString(kind), kind);
    return choice(L, node, path, "interpolation", options);
}

anim::Extrapolation extrapolation(const Loader& L, const Node& node, const std::string& path) {
    std::vector<std::pair<std::string_view, anim::Extrapolation>> options;
    for (anim::Extrapolation mode : anim::allExtrapolations()) options.emplace_back(anim::toString(mode), mode);
    return choice(L, node, path, "extrapolation", options);
}

/// One mode for both ends or sides, or a list of two, \p names ("[before, after]") in the message.
template <typename T, typename Parse>
std::pair<T, T> oneOrTwoModes(const Loader& L, const Node& node, const std::string& path, const std::string& names, const Parse& parse) {
    if (node.kind != Kind::Sequence) {
        const T mode = parse(L, node, path);
        return {mode, mode};
    }
    if (node.items.size() != 2) L.fail(node, path, "expected a mode or a list of 2 modes " + names + ", got " + std::to_string(node.items.size()));
    return {parse(L, *node.items[0], indexPath(path, 0)), parse(L, *node.items[1], indexPath(path, 1))};
}

/// Options shared by every channel mapping: interpolation and extrapolate (one mode, or [before, after]).
anim::ChannelOptions channelOptions(const Loader& L, MapReader& map, anim::Interpolation defaultKind) {
    anim::ChannelOptions options;
    options.interpolation = defaultKind;
    if (const Node* node = map.get("interpolation")) options.interpolation = interpolation(L, *node, map.path("interpolation"));
    if (const Node* node = map.get("extrapolate"))
        std::tie(options.before, options.after) = oneOrTwoModes<anim::Extrapolation>(L, *node, map.path("extrapolate"), "[before, after]", extrapolation);
    return options;
}

/// The time of a key, in seconds from the first frame, and the factor that turns a slope per unit of
/// the key's own time (frames or seconds) into one per second.
struct KeyTime {
    double seconds;
    double slopeToPerSecond;
    std::string label;  // "frame 5" or "time 0.2 s", for messages
};

std::string frameLabel(double frame) { return "frame " + formatNumber(frame); }
std::string timeLabel(double seconds) { return "time " + formatNumber(seconds) + " s"; }

KeyTime keyTime(const Loader& L, MapReader& key) {
    const Node* frame = key.get("frame");
    const Node* time = key.get("time");
    if (frame && time) L.fail(*time, key.path(), "give either 'frame' or 'time', not both");
    if (time) {
        const double seconds = number(L, *time, key.path("time"));
        return {seconds, 1.0, timeLabel(seconds)};
    }
    if (!frame) L.fail(key.node(), key.path(), "missing required key 'frame' (or 'time' in seconds)");
    const double f = number(L, *frame, key.path("frame"));
    return {L.render.timeOfFrame(f), L.render.fps, frameLabel(f)};
}

/// Key order, checked in the units the keys were written in before the channel sees them
void checkKeyOrder(const Loader& L, const Node& keysNode, const std::string& keysPath, const std::vector<double>& times,
                   const std::vector<std::string>& labels) {
    // The channels own the rule; the loader names the keys in the file's own units
    for (std::size_t i = 1; i < times.size(); ++i)
        if (const std::optional<anim::KeyOrderProblem> problem = anim::keyOrderProblem(times, i))
            L.fail(*keysNode.items[i], indexPath(keysPath, i), anim::keyOrderDetail(*problem, labels[i], labels[i - 1]));
}

bool isChannel(const Node& node) {
    if (node.kind != Kind::Map) return false;
    for (const auto& [k, v] : node.entries)
        if (k->text == "keys") return true;
    return false;
}

/// How a channel's keys are written, for messages.
struct KeyForm {
    std::string_view list;   ///< a key as a list: "[frame, value]" or "[frame, [w, x, y, z]]"
    bool listLengthMessage;  ///< a list of the wrong length has its own message ("expected a key [frame, value]")
};

/// Tangents and handles of a mapping key; tangents are slopes per unit of the key's own time.
template <typename T, typename Parse>
void readCurveShape(const Loader& L, MapReader& k, const std::string& keyPath, const KeyTime& time, const Parse& parse,
                    anim::Key<T>& key) {
    auto slope = [&](std::string_view name) -> std::optional<T> {
        const Node* n = k.get(name);
        if (!n) return std::nullopt;
        return parse(L, *n, k.path(name)) * time.slopeToPerSecond;
    };
    if (auto both = slope("tangent")) key.inTangent = key.outTangent = both;
    if (auto in = slope("in_tangent")) {
        if (key.inTangent) L.fail(*k.get("in_tangent"), keyPath, "give either 'tangent' or 'in_tangent'/'out_tangent', not both");
        key.inTangent = in;
    }
    if (auto out = slope("out_tangent")) {
        if (key.outTangent && !key.inTangent) L.fail(*k.get("out_tangent"), keyPath, "give either 'tangent' or 'in_tangent'/'out_tangent', not both");
        key.outTangent = out;
    }
    if (const Node* n = k.get("handle_in")) key.handleIn = parse(L, *n, k.path("handle_in"));
    if (const Node* n = k.get("handle_out")) key.handleOut = parse(L, *n, k.path("handle_out"));
}

/// Orientations interpolate by slerp: their keys have no tangents or handles.
template <typename Parse>
void readCurveShape(const Loader&, MapReader&, const std::string&, const KeyTime&, const Parse&, anim::QuatKey&) {}

/// A channel mapping, for value and orientation channels alike: options, then keys written as
/// `[frame, value]` or `{frame: (or time:), value:, interpolation:, ...}`, checked for order in the
/// file's own units, then the channel, whose own errors name the key they are about.
template <typename ChannelType, typename KeyType, typename Parse>
ChannelType keyedChannel(const Loader& L, const Node& node, const std::string& path, const Parse& parse,
                         anim::Interpolation defaultKind, const KeyForm& form) {
    MapReader map(L, node, path);
    const anim::ChannelOptions options = channelOptions(L, map, defaultKind);
    const Node& keysNode = map.require("keys");
    const std::string keysPath = map.path("keys");
    map.finish();
    if (keysNode.kind != Kind::Sequence || keysNode.items.empty())
        L.fail(keysNode, keysPath, "expected a list of keys " + std::string(form.list) + ", got " + describe(keysNode));

    std::vector<KeyType> keys;
    std::vector<double> times;
    std::vector<std::string> labels;
    for (std::size_t i = 0; i < keysNode.items.size(); ++i) {
        const Node& item = *keysNode.items[i];
        const std::string keyPath = indexPath(keysPath, i);
        KeyType key;
        if (item.kind == Kind::Sequence && (item.items.size() == 2 || form.listLengthMessage)) {
            if (item.items.size() != 2)
                L.fail(item, keyPath, "expected a key " + std::string(form.list) + ", got a list of " + std::to_string(item.items.size()));
            const double frame = number(L, *item.items[0], indexPath(keyPath, 0));
            key.time = L.render.timeOfFrame(frame);
            labels.push_back(frameLabel(frame));
            key.value = parse(L, *item.items[1], indexPath(keyPath, 1));
        } else if (item.kind == Kind::Map) {
            MapReader k(L, item, keyPath);
            const KeyTime time = keyTime(L, k);
            key.time = time.seconds;
            labels.push_back(time.label);
            key.value = parse(L, k.require("value"), k.path("value"));
            if (const Node* n = k.get("interpolation")) key.interpolation = interpolation(L, *n, k.path("interpolation"));
            readCurveShape(L, k, keyPath, time, parse, key);
            k.finish();
        } else {
            L.fail(item, keyPath, "expected a key: " + std::string(form.list) + " or a mapping with frame and value, got " + describe(item));
        }
        times.push_back(key.time);
        keys.push_back(key);
    }
    checkKeyOrder(L, keysNode, keysPath, times, labels);
    try {
        return ChannelType(std::move(keys), options);
    } catch (const anim::ChannelError& e) {
        if (e.keyIndex() < 0) L.fail(node, path, e.detail());
        L.fail(*keysNode.items[std::size_t(e.keyIndex())], indexPath(keysPath, std::size_t(e.keyIndex())), e.detail());
    }
}

glm::dquat quaternion(const Loader& L, const Node& node, const std::string& path) {
    const glm::dvec4 q = numbers<4>(L, node, path);
    return glm::dquat(q[0], q[1], q[2], q[3]);  // [w, x, y, z]
}

const ValueParser<double> kNumber = number;
const ValueParser<glm::dvec3> kVec3 = vec3;
const ValueParser<glm::dvec3> kColor = color;

}  // namespace

template <typename T>
anim::Channel<T> channel(const Loader& L, const Node& node, const std::string& path, const ValueParser<T>& parse,
                         anim::Interpolation defaultKind) {
    if (!isChannel(node)) return anim::Channel<T>(parse(L, node, path));
    return keyedChannel<anim::Channel<T>, anim::Key<T>>(L, node, path, parse, defaultKind, {"[frame, value]", true});
}

template anim::Channel<double> channel(const Loader&, const Node&, const std::string&, const ValueParser<double>&, anim::Interpolation);
template anim::Channel<glm::dvec2> channel(const Loader&, const Node&, const std::string&, const ValueParser<glm::dvec2>&, anim::Interpolation);
template anim::Channel<glm::dvec3> channel(const Loader&, const Node&, const std::string&, const ValueParser<glm::dvec3>&, anim::Interpolation);

ScalarChannel scalarChannel(const Loader& L, const Node& node, const std::string& path) { return channel(L, node, path, kNumber); }
Vec2Channel channel2(const Loader& L, const Node& node, const std::string& path) { return channel<glm::dvec2>(L, node, path, numbers<2>); }
Vec3Channel vec3Channel(const Loader& L, const Node& node, const std::string& path) { return channel(L, node, path, kVec3); }
ColorChannel colorChannel(const Loader& L, const Node& node, const std::string& path) { return channel(L, node, path, kColor); }

QuatChannel orientationChannel(const Loader& L, const Node& node, const std::string& path) {
    try {
        if (!isChannel(node)) return QuatChannel(quaternion(L, node, path));
        return keyedChannel<QuatChannel, anim::QuatKey>(L, node, path, quaternion, anim::Interpolation::Linear,
                                                        {"[frame, [w, x, y, z]]", false});
    } catch (const anim::ChannelError& e) {
        L.fail(node, path, e.detail());
    }
}

bool isTexture(const Node& node) {
    if (node.kind != Kind::Map) return false;
    for (const auto& [k, v] : node.entries)
        if (k->text == "texture") return true;
    return false;
}

namespace {

TextureWrap wrapMode(const Loader& L, const Node& node, const std::string& path) {
    return choice<TextureWrap>(L, node, path, "wrap mode",
                               {{"repeat", TextureWrap::Repeat}, {"clamp", TextureWrap::Clamp}, {"mirror", TextureWrap::Mirror}, {"black", TextureWrap::Black}});
}

/// "scene.yaml:12:7: materials.wood.color", the prefix of a located message.
std::string location(const Loader& L, const Node& node, const std::string& path) {
    return L.name() + ":" + std::to_string(node.line) + ":" + std::to_string(node.column) + ": " + path;
}

}  // namespace

TexturedParam readTexture(const Loader& L, const Node& node, const std::string& path, std::string_view param, ParamType type,
                          const Node*& factor, double* normalScale) {
    MapReader map(L, node, path);
    TexturedParam out;
    out.param = std::string(param);
    TextureRef& t = out.texture;
    const Node& file = map.require("texture");
    const std::string name = text(L, file, map.path("texture"));
    if (name.empty()) L.fail(file, map.path("texture"), "expected a file path, got an empty string");
    t.path = L.resolve(name);
    t.where = location(L, file, map.path("texture")) + ": " + name;
    std::error_code ec;
    if (!std::filesystem::is_regular_file(t.path, ec)) throw Error(ErrorKind::MissingInput, t.where + ": no such file");
    // Colour images are sRGB-encoded unless they are float images (EXR, HDR); numbers are data
    const std::string ext = std::filesystem::path(t.path).extension().string();
    const bool floatImage = ext == ".exr" || ext == ".EXR" || ext == ".hdr" || ext == ".HDR";
    t.colorSpace = type == ParamType::Color && !floatImage ? TextureColorSpace::Srgb : TextureColorSpace::Linear;
    factor = nullptr;
    if (type == ParamType::Vector) {
        // A normal map: data, with the spec's scale of its x and y instead of a factor
        t.colorSpace = TextureColorSpace::Linear;
        if (const Node* n = map.get("scale")) *normalScale = number(L, *n, map.path("scale"));
    } else {
        factor = map.get("factor");
    }
    if (const Node* n = map.get("uv_scale")) t.transform.scale = numbers<2>(L, *n, map.path("uv_scale"));
    if (const Node* n = map.get("uv_offset")) t.transform.offset = numbers<2>(L, *n, map.path("uv_offset"));
    if (const Node* n = map.get("uv_rotation")) t.transform.rotation = number(L, *n, map.path("uv_rotation")) * 3.14159265358979323846 / 180;
    if (const Node* n = map.get("uv_set")) {
        t.texCoord = int(integer(L, *n, map.path("uv_set"), 0));
        if (t.texCoord > 1) L.fail(*n, map.path("uv_set"), "expected UV set 0 or 1, got " + n->text);
    }
    if (const Node* n = map.get("wrap")) std::tie(t.wrapS, t.wrapT) = oneOrTwoModes<TextureWrap>(L, *n, map.path("wrap"), "[s, t]", wrapMode);
    if (const Node* n = type == ParamType::Vector ? nullptr : map.get("colorspace"))
        t.colorSpace = choice<TextureColorSpace>(L, *n, map.path("colorspace"), "colour space",
                                                 {{"srgb", TextureColorSpace::Srgb}, {"linear", TextureColorSpace::Linear}});
    if (const Node* n = type == ParamType::Vector ? nullptr : map.get("channel")) {
        if (type == ParamType::Color) L.fail(*n, map.path("channel"), "a colour takes the texture's r, g and b: 'channel' is for numbers");
        t.channel = choice<int>(L, *n, map.path("channel"), "channel", {{"r", 0}, {"g", 1}, {"b", 2}, {"a", 3}});
    }
    map.finish();
    return out;
}

NormalMap readNormalMap(const Loader& L, const Node& node, const std::string& path) {
    if (!isTexture(node)) L.fail(node, path, "expected a mapping with 'texture' (and 'scale'), got " + describe(node));
    NormalMap map;
    const Node* unused = nullptr;
    map.texture = readTexture(L, node, path, "normal_map", ParamType::Vector, unused, &map.scale).texture;
    return map;
}

void readAlpha(const Loader& L, MapReader& map, Alpha& alpha) {
    if (const Node* n = map.get("alpha_mode"))
        alpha.mode = choice<AlphaMode>(L, *n, map.path("alpha_mode"), "alpha mode",
                                       {{"opaque", AlphaMode::Opaque}, {"mask", AlphaMode::Mask}, {"blend", AlphaMode::Blend}});
    auto unit = [&](const Node& n, const std::string& p) {
        const double v = number(L, n, p);
        if (!(v >= 0 && v <= 1)) L.fail(n, p, "expected a number in [0, 1], got " + n.text);
        return v;
    };
    if (const Node* n = map.get("alpha_cutoff")) alpha.cutoff = unit(*n, map.path("alpha_cutoff"));
    if (const Node* n = map.get("alpha")) {
        const std::string p = map.path("alpha");
        if (isTexture(*n)) {
            const Node* factor = nullptr;
            // The channel is the texture's alpha unless the mapping names another
            const bool channelGiven = std::any_of(n->entries.begin(), n->entries.end(), [](const auto& e) { return e.first->text == "channel"; });
            alpha.texture = readTexture(L, *n, p, "alpha", ParamType::Number, factor).texture;
            if (!channelGiven) alpha.texture->channel = 3;
            if (factor) alpha.factor = unit(*factor, p + ".factor");
        } else {
            alpha.factor = unit(*n, p);
        }
    }
}

void checkRange(const Loader& L, const Node& node, const std::string& path, const ScalarChannel& c, double lo, double hi,
                const std::string& what) {
    for (const auto& key : c.keys())
        if (!(key.value >= lo && key.value <= hi)) {
            std::ostringstream out;
            out << "expected " << what << ", got " << key.value;
            L.fail(node, path, out.str());
        }
}

}  // namespace keyray::scene::loading
