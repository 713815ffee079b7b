#include <keyray/scene/loader.hpp>

#include "yaml_document.hpp"

#include <keyray/core/color.hpp>
#include <keyray/core/error.hpp>
#include <keyray/core/math.hpp>
#include <keyray/core/text.hpp>
#include <keyray/scene/camera_rigs.hpp>
#include <keyray/scene/gltf_import.hpp>
#include <keyray/scene/mesh_files.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>

namespace keyray::scene {
namespace {

namespace fs = std::filesystem;
using Node = YamlNode;
using Kind = YamlNode::Kind;

/// What a node is, for "got ..." in messages.
std::string describe(const Node& node) {
    switch (node.kind) {
        case Kind::Null: return "nothing";
        case Kind::Scalar: return node.plain ? node.text : "\"" + node.text + "\"";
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

/// The state of one load: the file name for messages, where relative paths resolve, and the frame
/// rate and first frame that convert key frames to seconds.
class Loader {
public:
    Loader(const std::string& name, const std::string& baseDirectory) : name_(name), base_(baseDirectory) {}

    [[noreturn]] void fail(const Node& node, const std::string& path, const std::string& message) const {
        std::ostringstream out;
        out << name_ << ':' << node.line << ':' << node.column << ": ";
        if (!path.empty()) out << path << ": ";
        out << message;
        throw Error(ErrorKind::Data, out.str());
    }

    const std::string& name() const { return name_; }

    std::string resolve(const std::string& path) const {
        const fs::path p(path);
        return p.is_absolute() || base_.empty() ? p.lexically_normal().string() : (fs::path(base_) / p).lexically_normal().string();
    }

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
    MapReader(const Loader& loader, const Node& node, std::string path)
        : loader_(loader), node_(node), path_(std::move(path)) {
        if (node.kind != Kind::Map) loader.fail(node, path_, "expected a mapping, got " + describe(node));
        for (std::size_t i = 0; i < node.entries.size(); ++i) {
            const Node& key = *node.entries[i].first;
            if (key.kind != Kind::Scalar) loader.fail(key, path_, "expected a key name, got " + describe(key));
            for (std::size_t j = 0; j < i; ++j) {
                const Node& earlier = *node.entries[j].first;
                if (earlier.text == key.text)
                    loader.fail(key, path_, "duplicate key '" + key.text + "' (first at line " + std::to_string(earlier.line) + ")");
            }
        }
    }

    const Node* get(std::string_view key) {
        known_.push_back(key);
        for (const auto& [k, v] : node_.entries)
            if (k->text == key) return v;
        return nullptr;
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
    void finish() const {
        for (const auto& [key, value] : node_.entries) {
            if (std::find(known_.begin(), known_.end(), key->text) != known_.end()) continue;
            std::string message = "unknown key '" + key->text + "'";
            if (const auto suggestion = closest(key->text, known_)) message += " (did you mean '" + *suggestion + "'?)";
            loader_.fail(*key, path_, message);
        }
    }

private:
    const Loader& loader_;
    const Node& node_;
    std::string path_;
    std::vector<std::string_view> known_;
};

std::string indexPath(const std::string& path, std::size_t i) { return path + "[" + std::to_string(i) + "]"; }

// --- Scalar values ---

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

glm::dvec3 vec3(const Loader& L, const Node& node, const std::string& path) { return numbers<3>(L, node, path); }

/// A scale: one number for all three axes, or three.
glm::dvec3 scaleValue(const Loader& L, const Node& node, const std::string& path) {
    if (node.kind == Kind::Scalar) return glm::dvec3(number(L, node, path));
    return vec3(L, node, path);
}

/// A colour: linear RGB as a list of 3 numbers, or an sRGB hex string "#rrggbb" / "#rgb".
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
        if (c[i] < 0) L.fail(*node.items[std::size_t(i)], indexPath(path, std::size_t(i)), "colour components must be >= 0");
    return c;
}

/// Visibility: true or false (or 1 and 0).
double visibility(const Loader& L, const Node& node, const std::string& path) {
    if (node.kind == Kind::Scalar && node.plain && (node.text == "0" || node.text == "1")) return node.text == "1";
    return boolean(L, node, path) ? 1.0 : 0.0;
}

// --- Channels ---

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

/// Options shared by every channel mapping: interpolation and extrapolate (one mode, or [before, after]).
anim::ChannelOptions channelOptions(const Loader& L, MapReader& map, anim::Interpolation defaultKind) {
    anim::ChannelOptions options;
    options.interpolation = defaultKind;
    if (const Node* node = map.get("interpolation")) options.interpolation = interpolation(L, *node, map.path("interpolation"));
    if (const Node* node = map.get("extrapolate")) {
        const std::string path = map.path("extrapolate");
        if (node->kind == Kind::Sequence) {
            if (node->items.size() != 2) L.fail(*node, path, "expected a mode or a list of 2 modes [before, after], got " + std::to_string(node->items.size()));
            options.before = extrapolation(L, *node->items[0], indexPath(path, 0));
            options.after = extrapolation(L, *node->items[1], indexPath(path, 1));
        } else {
            options.before = options.after = extrapolation(L, *node, path);
        }
    }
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

template <typename T>
using ValueParser = std::function<T(const Loader&, const Node&, const std::string&)>;

/// A constant (a plain value) or a channel (a mapping with keys, interpolation, extrapolate).
template <typename T>
anim::Channel<T> channel(const Loader& L, const Node& node, const std::string& path, const ValueParser<T>& parse,
                         anim::Interpolation defaultKind = anim::Interpolation::Linear) {
    if (!isChannel(node)) return anim::Channel<T>(parse(L, node, path));
    MapReader map(L, node, path);
    const anim::ChannelOptions options = channelOptions(L, map, defaultKind);
    const Node& keysNode = map.require("keys");
    const std::string keysPath = map.path("keys");
    map.finish();
    if (keysNode.kind != Kind::Sequence || keysNode.items.empty())
        L.fail(keysNode, keysPath, "expected a list of keys, got " + describe(keysNode));

    std::vector<anim::Key<T>> keys;
    std::vector<double> times;
    std::vector<std::string> labels;
    for (std::size_t i = 0; i < keysNode.items.size(); ++i) {
        const Node& item = *keysNode.items[i];
        const std::string keyPath = indexPath(keysPath, i);
        anim::Key<T> key;
        if (item.kind == Kind::Sequence) {
            if (item.items.size() != 2) L.fail(item, keyPath, "expected a key [frame, value], got a list of " + std::to_string(item.items.size()));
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
            k.finish();
        } else {
            L.fail(item, keyPath, "expected a key: [frame, value] or a mapping with frame and value, got " + describe(item));
        }
        times.push_back(key.time);
        keys.push_back(key);
    }
    checkKeyOrder(L, keysNode, keysPath, times, labels);
    try {
        return anim::Channel<T>(std::move(keys), options);
    } catch (const anim::ChannelError& e) {
        if (e.keyIndex() < 0) L.fail(node, path, e.detail());
        L.fail(*keysNode.items[std::size_t(e.keyIndex())], indexPath(keysPath, std::size_t(e.keyIndex())), e.detail());
    }
}

const ValueParser<double> kNumber = number;
const ValueParser<glm::dvec3> kVec3 = vec3;
const ValueParser<glm::dvec3> kColor = color;

ScalarChannel scalarChannel(const Loader& L, const Node& node, const std::string& path) { return channel(L, node, path, kNumber); }
Vec2Channel channel2(const Loader& L, const Node& node, const std::string& path) { return channel<glm::dvec2>(L, node, path, numbers<2>); }
Vec3Channel vec3Channel(const Loader& L, const Node& node, const std::string& path) { return channel(L, node, path, kVec3); }
ColorChannel colorChannel(const Loader& L, const Node& node, const std::string& path) { return channel(L, node, path, kColor); }

/// Checks that every key of a scalar channel lies in [lo, hi].
void checkRange(const Loader& L, const Node& node, const std::string& path, const ScalarChannel& c, double lo, double hi,
                const std::string& what) {
    for (const auto& key : c.keys())
        if (!(key.value >= lo && key.value <= hi)) {
            std::ostringstream out;
            out << "expected " << what << ", got " << key.value;
            L.fail(node, path, out.str());
        }
}

template <typename Assign>
void optionalChannel(const Loader&, MapReader& map, std::string_view key, Assign assign) {
    if (const Node* node = map.get(key)) assign(*node, map.path(key));
}

QuatChannel orientationChannel(const Loader& L, const Node& node, const std::string& path) {
    auto quat = [&](const Node& n, const std::string& p) {
        const glm::dvec4 q = numbers<4>(L, n, p);
        return glm::dquat(q[0], q[1], q[2], q[3]);  // [w, x, y, z]
    };
    try {
        if (!isChannel(node)) return QuatChannel(quat(node, path));
        MapReader map(L, node, path);
        const anim::ChannelOptions options = channelOptions(L, map, anim::Interpolation::Linear);
        const Node& keysNode = map.require("keys");
        map.finish();
        if (keysNode.kind != Kind::Sequence || keysNode.items.empty())
            L.fail(keysNode, map.path("keys"), "expected a list of keys, got " + describe(keysNode));
        std::vector<anim::QuatKey> keys;
        std::vector<double> times;
        std::vector<std::string> labels;
        for (std::size_t i = 0; i < keysNode.items.size(); ++i) {
            const Node& item = *keysNode.items[i];
            const std::string keyPath = indexPath(map.path("keys"), i);
            anim::QuatKey key;
            if (item.kind == Kind::Sequence && item.items.size() == 2) {
                const double frame = number(L, *item.items[0], indexPath(keyPath, 0));
                key.time = L.render.timeOfFrame(frame);
                labels.push_back(frameLabel(frame));
                key.value = quat(*item.items[1], indexPath(keyPath, 1));
            } else if (item.kind == Kind::Map) {
                MapReader k(L, item, keyPath);
                const KeyTime time = keyTime(L, k);
                key.time = time.seconds;
                labels.push_back(time.label);
                key.value = quat(k.require("value"), k.path("value"));
                if (const Node* n = k.get("interpolation")) key.interpolation = interpolation(L, *n, k.path("interpolation"));
                k.finish();
            } else {
                L.fail(item, keyPath, "expected a key: [frame, [w, x, y, z]] or a mapping with frame and value, got " + describe(item));
            }
            times.push_back(key.time);
            keys.push_back(key);
        }
        checkKeyOrder(L, keysNode, map.path("keys"), times, labels);
        try {
            return QuatChannel(std::move(keys), options);
        } catch (const anim::ChannelError& e) {
            if (e.keyIndex() < 0) L.fail(node, path, e.detail());
            L.fail(*keysNode.items[std::size_t(e.keyIndex())], indexPath(map.path("keys"), std::size_t(e.keyIndex())), e.detail());
        }
    } catch (const anim::ChannelError& e) {
        L.fail(node, path, e.detail());
    }
}

// --- Sections ---

void readRender(Loader& L, const Node* node, const std::string& sceneStem) {
    RenderSettings& r = L.render;
    r.output = "output/" + sceneStem + "/frame_####.png";  // relative to the current folder
    if (!node) return;
    MapReader map(L, *node, "render");
    if (const Node* n = map.get("resolution")) {
        const glm::dvec2 size = numbers<2>(L, *n, map.path("resolution"));
        for (int i = 0; i < 2; ++i) {
            const Node& item = *n->items[std::size_t(i)];
            const long v = integer(L, item, indexPath(map.path("resolution"), std::size_t(i)), 1);
            if (v > 32768) L.fail(item, indexPath(map.path("resolution"), std::size_t(i)), "expected at most 32768 pixels, got " + item.text);
            (i == 0 ? r.width : r.height) = int(v);
        }
        (void)size;
    }
    if (const Node* n = map.get("frames")) {
        const std::string path = map.path("frames");
        if (n->kind == Kind::Scalar) {
            r.firstFrame = r.lastFrame = int(integer(L, *n, path, -1'000'000));
        } else {
            numbers<2>(L, *n, path);
            r.firstFrame = int(integer(L, *n->items[0], indexPath(path, 0), -1'000'000));
            r.lastFrame = int(integer(L, *n->items[1], indexPath(path, 1), -1'000'000));
            if (r.lastFrame < r.firstFrame)
                L.fail(*n->items[1], indexPath(path, 1), "the last frame " + std::to_string(r.lastFrame) + " is before the first " + std::to_string(r.firstFrame));
        }
    }
    if (const Node* n = map.get("fps")) {
        r.fps = number(L, *n, map.path("fps"));
        if (r.fps <= 0) L.fail(*n, map.path("fps"), "expected a positive number, got " + n->text);
    }
    if (const Node* n = map.get("spp")) r.spp = int(integer(L, *n, map.path("spp"), 1));
    if (const Node* n = map.get("max_bounces")) r.maxBounces = int(integer(L, *n, map.path("max_bounces"), 0));
    if (const Node* n = map.get("seed")) r.seed = std::uint64_t(integer(L, *n, map.path("seed"), 0));
    if (const Node* n = map.get("loop")) r.loop = boolean(L, *n, map.path("loop"));
    if (const Node* n = map.get("output")) {
        const std::string output = text(L, *n, map.path("output"));
        if (output.empty()) L.fail(*n, map.path("output"), "expected a file path, got an empty string");
        r.output = L.resolve(output);
    }
    if (const Node* n = map.get("filter"))
        r.filter = choice<PixelFilter>(L, *n, map.path("filter"), "filter", {{"box", PixelFilter::Box}, {"gaussian", PixelFilter::Gaussian}});
    if (const Node* n = map.get("exposure")) r.exposure = number(L, *n, map.path("exposure"));
    map.finish();
}

/// Reads every parameter of a kind that \p map gives, from the kind's own parameter list.
template <typename K>
void readParams(const Loader& L, MapReader& map, K& kind) {
    const Node* direction = nullptr;
    forEachParam<K>([&](const auto& param) {
        optionalChannel(L, map, param.name, [&](const Node& n, const std::string& p) {
            auto& channel = kind.*param.member;
            using C = std::decay_t<decltype(channel)>;
            if constexpr (std::is_same_v<C, ScalarChannel>) {
                channel = scalarChannel(L, n, p);
                if (param.range) checkRange(L, n, p, channel, param.range->min, param.range->max, std::string(param.range->expected));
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
                channel = param.type == ParamType::Color ? colorChannel(L, n, p) : vec3Channel(L, n, p);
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

MaterialDesc readMaterial(const Loader& L, const Node& node, const std::string& path, const std::string& name) {
    MapReader map(L, node, path);
    MaterialDesc m;
    m.name = name;
    if (const Node* n = map.get("type")) m.kind = kindOf<materials::MaterialKinds::Desc>(L, *n, map.path("type"), "material type");
    std::visit([&](auto& kind) { readParams(L, map, kind); }, m.kind);
    map.finish();
    return m;
}

/// Reads one of a shape kind's fixed numbers, from the kind's own parameter list.
template <typename K, typename T>
void readShapeParam(const Loader& L, MapReader& map, K& shape, const shapes::ShapeParam<K, T>& param) {
    const Node* n = param.required ? &map.require(param.name) : map.get(param.name);
    if (!n) return;
    const std::string p = map.path(param.name);
    T& value = shape.*param.member;
    if constexpr (std::is_same_v<T, double>) {
        value = number(L, *n, p);
        if (value <= 0) L.fail(*n, p, "expected a positive number, got " + n->text);
    } else if constexpr (std::is_same_v<T, glm::dvec3>) {
        if (n->kind == Kind::Scalar) {
            value = glm::dvec3(number(L, *n, p));
        } else if (param.type == shapes::ShapeParamType::Size2) {
            const glm::dvec2 v = numbers<2>(L, *n, p);
            value = glm::dvec3(v.x, 1, v.y);
        } else {
            value = vec3(L, *n, p);
        }
        for (int i = 0; i < 3; ++i)
            if (value[i] <= 0) L.fail(*n, p, "sizes must be positive");
    } else if constexpr (std::is_same_v<T, std::string>) {
        value = L.resolve(text(L, *n, p));
    } else {
        static_assert(std::is_same_v<T, long>, "a shape parameter is a length, a size, a file or a count");
        value = integer(L, *n, p, param.min);
        if (value > param.max) L.fail(*n, p, "expected at most " + std::to_string(param.max) + ", got " + n->text);
    }
}

/// The triangles of a shape read from a file, read once per file (and tessellation).
template <typename K>
void loadShapeMesh(const Loader& L, MapReader& map, K& shape) {
    if constexpr (K::kSource != shapes::MeshSource::None) {
        int tessellation = 0;
        if constexpr (K::kSource == shapes::MeshSource::BezierPatches) tessellation = int(shape.tessellation);
        auto& cached = L.meshes[{shape.file, tessellation}];
        if (!cached) {
            try {
                cached = K::kSource == shapes::MeshSource::Obj ? loadObj(shape.file) : tessellate(readBezierPatches(shape.file), tessellation);
            } catch (const Error& e) {
                // Where in the scene the file was named, then what is wrong with it
                const Node& file = *map.get("file");
                std::ostringstream out;
                out << L.name() << ':' << file.line << ':' << file.column << ": " << map.path("file") << ": " << e.what();
                throw Error(e.kind(), out.str());
            }
        }
        shape.mesh = cached;
    }
}

ShapeDesc readShape(const Loader& L, const Node& node, const std::string& path) {
    MapReader map(L, node, path);
    ShapeDesc s;
    s.kind = kindOf<shapes::ShapeKinds>(L, map.require("type"), map.path("type"), "shape type");
    std::visit(
        [&](auto& shape) {
            using K = std::decay_t<decltype(shape)>;
            std::apply([&](const auto&... param) { (readShapeParam(L, map, shape, param), ...); }, K::parameters());
            loadShapeMesh(L, map, shape);
        },
        s.kind);
    map.finish();
    return s;
}

LightDesc readLight(const Loader& L, const Node& node, const std::string& path, std::size_t index) {
    MapReader map(L, node, path);
    LightDesc light;
    light.name = "light" + std::to_string(index);
    if (const Node* n = map.get("name")) light.name = text(L, *n, map.path("name"));
    light.kind = kindOf<lights::LightKinds::Desc>(L, map.require("type"), map.path("type"), "light type");
    std::visit([&](auto& kind) { readParams(L, map, kind); }, light.kind);
    map.finish();
    return light;
}

EnvironmentDesc readEnvironment(const Loader& L, const Node& node) {
    MapReader map(L, node, "environment");
    EnvironmentDesc env;
    if (const Node* n = map.get("type"))
        env.type = choice<EnvironmentType>(L, *n, map.path("type"), "environment type",
                                           {{"constant", EnvironmentType::Constant}, {"gradient", EnvironmentType::Gradient}});
    if (env.type == EnvironmentType::Constant) {
        optionalChannel(L, map, "color", [&](const Node& n, const std::string& p) { env.color = colorChannel(L, n, p); });
    } else {
        env.top = colorChannel(L, map.require("top"), map.path("top"));
        env.bottom = colorChannel(L, map.require("bottom"), map.path("bottom"));
    }
    optionalChannel(L, map, "intensity", [&](const Node& n, const std::string& p) {
        env.intensity = scalarChannel(L, n, p);
        checkRange(L, n, p, env.intensity, 0, 1e12, "an intensity >= 0");
    });
    map.finish();
    return env;
}

/// Where each object's parent and the camera's look_at target were named, resolved once all objects
/// are read.
struct PendingName {
    const Node* node;
    std::string path;
    std::string name;
};

ObjectDesc readObject(const Loader& L, const Node& node, const std::string& path, std::size_t index,
                      const SceneDesc& scene, std::optional<PendingName>& parent) {
    MapReader map(L, node, path);
    ObjectDesc o;
    o.name = "object" + std::to_string(index);
    if (const Node* n = map.get("name")) o.name = text(L, *n, map.path("name"));
    if (const Node* n = map.get("shape")) o.shape = readShape(L, *n, map.path("shape"));
    else o.shape.kind = shapes::Empty{};  // a transform only: a pivot for children (and for a glTF import)
    if (const Node* n = map.get("material")) {
        if (n->kind == Kind::Map) {
            o.material = readMaterial(L, *n, map.path("material"), o.name);
        } else {
            const std::string name = text(L, *n, map.path("material"));
            std::vector<std::string_view> names;
            for (const MaterialDesc& m : scene.materials) names.push_back(m.name);
            const auto found = std::find_if(scene.materials.begin(), scene.materials.end(), [&](auto& m) { return m.name == name; });
            if (found == scene.materials.end()) {
                std::string message = "unknown material '" + name + "'";
                if (const auto s = closest(name, names)) message += " (did you mean '" + *s + "'?)";
                L.fail(*n, map.path("material"), message);
            }
            o.material = *found;
        }
    }
    if (const auto mesh = o.shape.mesh(); !map.get("material") && mesh && mesh->defaultColor) *o.material.color() = ColorChannel(*mesh->defaultColor);
    optionalChannel(L, map, "color", [&](const Node& n, const std::string& p) {
        ColorChannel* color = o.material.color();
        if (!color) L.fail(n, p, "a " + std::string(kindName(o.material.kind)) + " material has no colour to override");
        *color = colorChannel(L, n, p);
    });
    optionalChannel(L, map, "position", [&](const Node& n, const std::string& p) { o.position = vec3Channel(L, n, p); });
    const Node* rotation = map.get("rotation");
    const Node* orientation = map.get("orientation");
    if (rotation && orientation) L.fail(*orientation, path, "give either 'rotation' (Euler degrees) or 'orientation' (quaternion), not both");
    if (rotation) o.rotation = vec3Channel(L, *rotation, map.path("rotation"));
    if (orientation) o.orientation = orientationChannel(L, *orientation, map.path("orientation"));
    optionalChannel(L, map, "scale", [&](const Node& n, const std::string& p) {
        o.scale = channel<glm::dvec3>(L, n, p, scaleValue);
        for (const auto& key : o.scale.keys())
            if (key.value.x == 0 || key.value.y == 0 || key.value.z == 0) L.fail(n, p, "a scale of 0 makes the object degenerate; hide it with visible: false");
    });
    optionalChannel(L, map, "visible", [&](const Node& n, const std::string& p) {
        o.visible = channel<double>(L, n, p, visibility, anim::Interpolation::Step);
        if (o.visible.keys().size() > 1)
            for (const auto& key : o.visible.keys())
                if (key.interpolation.value_or(o.visible.options().interpolation) != anim::Interpolation::Step)
                    L.fail(n, p, "visibility switches at keys: only step interpolation is allowed");
    });
    if (const Node* n = map.get("parent")) parent = PendingName{n, map.path("parent"), text(L, *n, map.path("parent"))};
    if (const Node* n = map.get("gltf")) {
        if (!o.shape.isEmpty()) L.fail(*n, path, "an object with 'gltf' holds the imported nodes: give it no 'shape'");
        o.gltf = L.resolve(text(L, *n, map.path("gltf")));  // imported when the object has its index
    }
    map.finish();
    return o;
}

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

/// `- array: {count, spacing, origin, seed, scale_jitter, colors}` with `object: {...}`: the object
/// repeated on a grid. Elements are named NAME_I_J_K; jitter and colours are drawn from the seed.
void readArray(const Loader& L, const Node& node, const std::string& path, std::size_t index, const SceneDesc& scene,
               std::vector<ObjectDesc>& out, std::vector<std::optional<PendingName>>& parents, std::vector<const Node*>& nodes) {
    MapReader item(L, node, path);
    MapReader a(L, item.require("array"), item.path("array"));
    glm::dvec3 count(1), spacing(1), origin(0), jitter(0);
    if (const Node* n = a.get("count")) {
        count = vec3(L, *n, a.path("count"));
        for (int i = 0; i < 3; ++i)
            if (count[i] < 1 || count[i] != std::floor(count[i]) || count[i] > 1000)
                L.fail(*n->items[std::size_t(i)], indexPath(a.path("count"), std::size_t(i)), "expected a whole number from 1 to 1000");
        if (count.x * count.y * count.z > 100000) L.fail(*n, a.path("count"), "more than 100,000 elements");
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

/// Resolves an object name, with a suggestion when it is close to one.
int resolveObject(const Loader& L, const SceneDesc& scene, const PendingName& pending) {
    const int index = scene.findObject(pending.name);
    if (index >= 0) return index;
    std::vector<std::string_view> names;
    for (const ObjectDesc& o : scene.objects) names.push_back(o.name);
    std::string message = "unknown object '" + pending.name + "'";
    if (const auto s = closest(pending.name, names)) message += " (did you mean '" + *s + "'?)";
    L.fail(*pending.node, pending.path, message);
}

/// A point or an object's name: sets \p object (an index) or \p point (a channel)
void pointOrObject(const Loader& L, const SceneDesc& scene, const Node& n, const std::string& path, Vec3Channel& point, int& object) {
    if (n.kind == Kind::Scalar && !(n.plain && (std::isdigit(static_cast<unsigned char>(n.text[0])) || n.text[0] == '-')))
        object = resolveObject(L, scene, {&n, path, n.text});
    else
        point = vec3Channel(L, n, path);
}

void readCamera(const Loader& L, const Node& node, SceneDesc& scene) {
    MapReader map(L, node, "camera");
    CameraDesc& c = scene.camera;
    const Node* orbit = map.get("orbit");
    const Node* path = map.get("path");
    const Node* position = map.get("position");
    if ((orbit != nullptr) + (path != nullptr) + (position != nullptr) > 1)
        L.fail(node, "camera", "give one of 'position', 'orbit' and 'path'");
    if (position) c.position = vec3Channel(L, *position, map.path("position"));
    if (const Node* n = map.get("look_at")) {
        pointOrObject(L, scene, *n, map.path("look_at"), c.lookAt, c.lookAtObject);
        c.lookAtGiven = true;
    }
    optionalChannel(L, map, "up", [&](const Node& n, const std::string& p) { c.up = vec3Channel(L, n, p); });
    optionalChannel(L, map, "fov", [&](const Node& n, const std::string& p) {
        c.fov = scalarChannel(L, n, p);
        checkRange(L, n, p, c.fov, 0.01, 179, "a vertical field of view in degrees in (0, 180)");
    });
    if (orbit) {
        c.rig = CameraRig::Orbit;
        MapReader o(L, *orbit, map.path("orbit"));
        if (const Node* n = o.get("center")) pointOrObject(L, scene, *n, o.path("center"), c.orbit.center, c.orbit.centerObject);
        optionalChannel(L, o, "radius", [&](const Node& n, const std::string& p) {
            c.orbit.radius = scalarChannel(L, n, p);
            checkRange(L, n, p, c.orbit.radius, 1e-6, 1e12, "a radius > 0");
        });
        optionalChannel(L, o, "height", [&](const Node& n, const std::string& p) { c.orbit.height = scalarChannel(L, n, p); });
        optionalChannel(L, o, "start_angle", [&](const Node& n, const std::string& p) { c.orbit.startAngle = scalarChannel(L, n, p); });
        optionalChannel(L, o, "turns", [&](const Node& n, const std::string& p) { c.orbit.turns = scalarChannel(L, n, p); });
        o.finish();
    }
    if (path) {
        c.rig = CameraRig::Path;
        MapReader p(L, *path, map.path("path"));
        const Node& points = p.require("points");
        c.path.points = vec3Channel(L, points, p.path("points"));
        if (c.path.points.keys().size() < 2 || !(c.path.points.lastTime() > c.path.points.firstTime()))
            L.fail(points, p.path("points"), "expected a channel of at least two waypoints at different frames");
        if (const Node* n = p.get("constant_speed")) c.path.constantSpeed = boolean(L, *n, p.path("constant_speed"));
        optionalChannel(L, p, "ease", [&](const Node& n, const std::string& q) {
            c.path.ease = scalarChannel(L, n, q);
            checkRange(L, n, q, c.path.ease, 0, 0.5, "an ease fraction in [0, 0.5]");
        });
        optionalChannel(L, p, "look_ahead", [&](const Node& n, const std::string& q) {
            c.path.lookAhead = scalarChannel(L, n, q);
            checkRange(L, n, q, c.path.lookAhead, 1e-6, 1e12, "a distance > 0");
        });
        optionalChannel(L, p, "bank", [&](const Node& n, const std::string& q) {
            c.path.bank = scalarChannel(L, n, q);
            checkRange(L, n, q, c.path.bank, 0, 89, "a bank limit in degrees in [0, 89]");
        });
        p.finish();
        c.path.table = buildPathTable(c.path.points, c.up.value(0));
    }
    map.finish();
}

template <typename List>
void checkUniqueNames(const Loader& L, const Node& listNode, const std::string& path, const List& list) {
    for (std::size_t i = 0; i < list.size(); ++i)
        for (std::size_t j = 0; j < i; ++j)
            if (list[i].name == list[j].name)
                L.fail(*listNode.items[i], indexPath(path, i), "duplicate name '" + list[i].name + "' (also " + indexPath(path, j) + ")");
}

}  // namespace

SceneDesc parseScene(const std::string& source, const std::string& name, const std::string& baseDirectory) {
    const YamlDocument document(source, name);
    Loader L(name, baseDirectory);
    SceneDesc scene;
    scene.sourcePath = name;

    const Node& root = document.root();
    if (root.kind != Kind::Map) L.fail(root, "", "expected a scene (a mapping with keyray: 1 and its sections), got " + describe(root));
    MapReader top(L, root, "");
    const Node& version = top.require("keyray", " (the format version: write 'keyray: 1' first)");
    if (integer(L, version, "keyray", 0) != 1) L.fail(version, "keyray", "unsupported format version " + version.text + " (this keyray reads version 1)");

    // The render section first: key frames convert to seconds with its fps and first frame
    readRender(L, top.get("render"), fs::path(name).stem().string());
    scene.render = L.render;

    if (const Node* n = top.get("materials")) {
        MapReader materials(L, *n, "materials");
        for (const auto& [key, value] : n->entries) {
            materials.get(key->text);
            scene.materials.push_back(readMaterial(L, *value, materials.path(key->text), key->text));
        }
    }
    if (const Node* n = top.get("environment")) scene.environment = readEnvironment(L, *n);
    if (const Node* n = top.get("lights")) {
        if (n->kind != Kind::Sequence) L.fail(*n, "lights", "expected a list of lights, got " + describe(*n));
        for (std::size_t i = 0; i < n->items.size(); ++i) scene.lights.push_back(readLight(L, *n->items[i], indexPath("lights", i), i));
        checkUniqueNames(L, *n, "lights", scene.lights);
    }
    if (const Node* n = top.get("objects")) {
        if (n->kind != Kind::Sequence) L.fail(*n, "objects", "expected a list of objects, got " + describe(*n));
        std::vector<std::optional<PendingName>> parents;
        std::vector<const Node*> nodes;  // the list item each object came from, for messages
        for (std::size_t i = 0; i < n->items.size(); ++i) {
            const Node& item = *n->items[i];
            bool isArray = false;
            if (item.kind == Kind::Map)
                for (const auto& [k, v] : item.entries) isArray |= k->text == "array";
            if (isArray) {
                readArray(L, item, indexPath("objects", i), i, scene, scene.objects, parents, nodes);
                continue;
            }
            parents.emplace_back();
            scene.objects.push_back(readObject(L, item, indexPath("objects", i), i, scene, parents.back()));
            nodes.push_back(&item);
            if (!scene.objects.back().gltf.empty()) {
                // A glTF import: its nodes become children of this object
                const std::string file = scene.objects.back().gltf;
                const int importRoot = int(scene.objects.size()) - 1;
                std::vector<ObjectDesc> imported;
                try {
                    imported = importGltf(file, scene.objects.back().name, importRoot, importRoot + 1);
                } catch (const Error& e) {
                    // Where in the scene the file was named, then what is wrong with it (its kind kept)
                    std::ostringstream out;
                    out << L.name() << ':' << item.line << ':' << item.column << ": " << indexPath("objects", i) << ".gltf: " << e.what();
                    throw Error(e.kind(), out.str());
                }
                for (ObjectDesc& o : imported) {
                    scene.objects.push_back(std::move(o));
                    parents.emplace_back();
                    nodes.push_back(&item);
                }
            }
        }
        for (std::size_t i = 0; i < scene.objects.size(); ++i)
            for (std::size_t j = 0; j < i; ++j)
                if (scene.objects[i].name == scene.objects[j].name)
                    L.fail(*nodes[i], "objects", "duplicate object name '" + scene.objects[i].name + "'");
        for (std::size_t i = 0; i < parents.size(); ++i)
            if (parents[i]) scene.objects[i].parent = resolveObject(L, scene, *parents[i]);
        // Cycles in the hierarchy
        for (std::size_t i = 0; i < scene.objects.size(); ++i) {
            std::vector<std::size_t> chain{i};
            for (int p = scene.objects[i].parent; p >= 0; p = scene.objects[std::size_t(p)].parent) {
                if (std::size_t(p) == i) {
                    std::string names;
                    for (std::size_t c : chain) names += scene.objects[c].name + " -> ";
                    L.fail(*parents[i]->node, parents[i]->path, "the parent hierarchy has a cycle: " + names + scene.objects[i].name);
                }
                if (chain.size() > scene.objects.size()) break;  // a cycle not through i: found from its own members
                chain.push_back(std::size_t(p));
            }
        }
    }
    if (const Node* n = top.get("camera")) readCamera(L, *n, scene);
    top.finish();
    return scene;
}

SceneDesc loadScene(const std::string& path) {
    std::error_code ec;
    if (!fs::exists(path, ec)) throw Error(ErrorKind::MissingInput, path + ": no such file");
    if (fs::is_directory(path, ec)) throw Error(ErrorKind::MissingInput, path + ": is a folder, not a scene file");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(ErrorKind::MissingInput, path + ": cannot be read");
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad()) throw Error(ErrorKind::Io, path + ": read error");
    const std::string base = fs::path(path).parent_path().string();
    return parseScene(text.str(), path, base.empty() ? "." : base);
}

}  // namespace keyray::scene
