#include <keyray/scene/loader.hpp>

#include "arrays.hpp"
#include "channel_reader.hpp"
#include "yaml_reader.hpp"

#include <keyray/core/error.hpp>
#include <keyray/core/limits.hpp>
#include <keyray/core/paths.hpp>
#include <keyray/core/text.hpp>
#include <keyray/scene/camera_rigs.hpp>
#include <keyray/scene/clips.hpp>
#include <keyray/scene/gltf_import.hpp>
#include <keyray/scene/assimp_import.hpp>
#include <keyray/scene/mesh_files.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <string_view>
#include <unordered_map>

namespace keyray::scene {

namespace fs = std::filesystem;

namespace loading {
namespace {

// The scene's whole numbers, read at full range and checked before they become ints (docs/SECURITY.md, "Limits")
constexpr long kFirstFrameNumber = -1'000'000, kLastFrameNumber = 100'000'000;
constexpr long kMaxSpp = 1'000'000'000;
constexpr long kMaxBounces = 10'000;
constexpr std::uintmax_t kMaxSceneFileBytes = std::uintmax_t(64) << 20;

// --- Sections ---

/// A shutter from its length and placement (start, center, end), or nullopt for an unknown placement.
std::optional<Shutter> placedShutter(double length, std::string_view placement) {
    if (placement == "start") return Shutter{0, length};
    if (placement == "center") return Shutter{-length / 2, length / 2};
    if (placement == "end") return Shutter{-length, 0};
    return std::nullopt;
}

/// Why a shutter is not one keyray takes, or empty.
std::string shutterProblem(const Shutter& s) {
    if (!(s.open >= -1 && s.open <= 1 && s.close >= -1 && s.close <= 1)) return "expected the shutter to open and close within a frame of the frame's time ([-1, 1])";
    if (s.close < s.open) return "the shutter closes (" + formatNumber(s.close) + ") before it opens (" + formatNumber(s.open) + ")";
    return "";
}

/// `render.shutter`: a length (centred), [open, close], or {length, placement}.
Shutter readShutter(Loader& L, const Node& node, const std::string& path) {
    Shutter shutter;
    const Node* at = &node;
    if (node.kind == Kind::Sequence) {
        if (node.items.size() != 2) L.fail(node, path, "expected [open, close] in frames, e.g. [-0.25, 0.25], got " + describe(node));
        shutter = {number(L, *node.items[0], indexPath(path, 0)), number(L, *node.items[1], indexPath(path, 1))};
    } else if (node.kind == Kind::Map) {
        MapReader map(L, node, path);
        const Node& length = map.require("length");
        at = &length;
        shutter = {0, number(L, length, map.path("length"))};
        if (shutter.close < 0) L.fail(length, map.path("length"), "expected a length of 0 to 1 frames, got " + length.text);
        std::string placement = "center";
        const Node* p = map.get("placement");
        if (p) placement = text(L, *p, map.path("placement"));
        const std::optional<Shutter> placed = placedShutter(shutter.close, placement);
        if (!placed) L.fail(*p, map.path("placement"), "expected start, center or end, got " + describe(*p));
        shutter = *placed;
        map.finish();
    } else {
        const double length = number(L, node, path);
        if (!(length >= 0 && length <= 1)) L.fail(node, path, "expected a length of 0 to 1 frames, got " + node.text);
        shutter = {-length / 2, length / 2};
    }
    const std::string problem = shutterProblem(shutter);
    if (!problem.empty()) L.fail(*at, path, problem);
    return shutter;
}

void readRender(Loader& L, const Node* node, const std::string& sceneStem) {
    RenderSettings& r = L.render;
    r.output = "output/" + sceneStem + "/frame_####.png";  // relative to the current folder
    if (!node) return;
    MapReader map(L, *node, "render");
    if (const Node* n = map.get("resolution")) {
        // [width, height], or WIDTHxHEIGHT as the command line's --resolution takes it
        const std::string path = map.path("resolution");
        const std::string form = "expected [width, height] or WIDTHxHEIGHT, e.g. [640, 360] or 640x360, got ";
        auto checkSize = [&](const Node& at, const std::string& p, long v) {
            const int largest = resourceLimits().maxResolution;
            if (v < 1 || v > largest)
                L.fail(at, p, "expected a size of 1 to " + std::to_string(largest) + " pixels (--max-resolution), got " + std::to_string(v));
            return int(v);
        };
        if (n->kind == Kind::Scalar && n->plain) {
            const auto size = parseWidthHeight(n->text);
            if (!size) L.fail(*n, path, form + describe(*n));
            r.width = checkSize(*n, path, size->first);
            r.height = checkSize(*n, path, size->second);
        } else {
            if (n->kind != Kind::Sequence || n->items.size() != 2) L.fail(*n, path, form + describe(*n));
            for (std::size_t i = 0; i < 2; ++i) {
                const Node& item = *n->items[i];
                const std::string p = indexPath(path, i);
                (i == 0 ? r.width : r.height) = checkSize(item, p, integer(L, item, p, 1));
            }
        }
    }
    if (const Node* n = map.get("frames")) {
        const std::string path = map.path("frames");
        const std::string form = "expected [first, last], e.g. [1, 48], or one frame, got ";
        if (n->kind == Kind::Scalar) {
            if (!isNumber(*n)) L.fail(*n, path, form + describe(*n));
            r.firstFrame = r.lastFrame = int(integerIn(L, *n, path, kFirstFrameNumber, kLastFrameNumber));
        } else {
            if (n->kind != Kind::Sequence || n->items.size() != 2) L.fail(*n, path, form + describe(*n));
            r.firstFrame = int(integerIn(L, *n->items[0], indexPath(path, 0), kFirstFrameNumber, kLastFrameNumber));
            r.lastFrame = int(integerIn(L, *n->items[1], indexPath(path, 1), kFirstFrameNumber, kLastFrameNumber));
            if (r.lastFrame < r.firstFrame)
                L.fail(*n->items[1], indexPath(path, 1), "the last frame " + std::to_string(r.lastFrame) + " is before the first " + std::to_string(r.firstFrame));
        }
    }
    if (const Node* n = map.get("fps")) {
        r.fps = number(L, *n, map.path("fps"));
        if (r.fps <= 0) L.fail(*n, map.path("fps"), "expected a positive number, got " + n->text);
    }
    if (const Node* n = map.get("spp")) r.spp = int(integerIn(L, *n, map.path("spp"), 1, kMaxSpp));
    if (const Node* n = map.get("max_bounces")) r.maxBounces = int(integerIn(L, *n, map.path("max_bounces"), 0, kMaxBounces));
    if (const Node* n = map.get("seed")) r.seed = std::uint64_t(integer(L, *n, map.path("seed"), 0));
    if (const Node* n = map.get("loop")) r.loop = boolean(L, *n, map.path("loop"));
    if (const Node* n = map.get("output")) {
        const std::string output = text(L, *n, map.path("output"));
        if (output.empty()) L.fail(*n, map.path("output"), "expected a file path, got an empty string");
        r.output = L.resolve(output);
        // Under --confine a scene writes only inside the folder (the command line's -o may go elsewhere)
        if (!confinement().empty() && !isInsideFolder(fs::path(r.output).parent_path().string(), confinement()))
            throw Error(ErrorKind::NotPermitted, L.name() + ":" + std::to_string(n->line) + ":" + std::to_string(n->column) + ": " +
                                                     map.path("output") + ": " + escapeControl(output) + " leaves the confinement folder " +
                                                     confinement() + " (--confine)");
    }
    if (const Node* n = map.get("filter"))
        r.filter = choice<PixelFilter>(L, *n, map.path("filter"), "filter", {{"box", PixelFilter::Box}, {"gaussian", PixelFilter::Gaussian}});
    if (const Node* n = map.get("exposure")) r.exposure = number(L, *n, map.path("exposure"));
    if (const Node* n = map.get("view")) r.view = choice<ViewTransform>(L, *n, map.path("view"), "view transform", viewTransformNames());
    if (const Node* n = map.get("look")) {
        r.look = choice<Look>(L, *n, map.path("look"), "look", lookNames());
        if (!lookFitsView(r.look, r.view))
            L.fail(*n, map.path("look"), "the look " + lookName(r.look) + " is one of the filmic view's, not of " + viewTransformName(r.view));
    }
    if (const Node* n = map.get("denoise")) r.denoise = boolean(L, *n, map.path("denoise"));
    if (const Node* n = map.get("textures")) r.textures = boolean(L, *n, map.path("textures"));
    if (const Node* n = map.get("shutter")) r.shutter = readShutter(L, *n, map.path("shutter"));
    if (const Node* n = map.get("motion_steps")) {
        if (!(n->kind == Kind::Scalar && n->text == "auto")) {
            // The error names auto too (integerIn's names only the numbers)
            char* end = nullptr;
            const double steps = n->kind == Kind::Scalar ? std::strtod(n->text.c_str(), &end) : 0;
            if (n->kind != Kind::Scalar || end == n->text.c_str() || *end != '\0' || !(steps >= 2 && steps <= RenderSettings::kMaxMotionSteps) ||
                steps != std::floor(steps))
                L.fail(*n, map.path("motion_steps"),
                       "expected auto or a whole number from 2 to " + std::to_string(RenderSettings::kMaxMotionSteps) + ", got " + describe(*n));
            r.motionSteps = int(steps);
        }
    }
    if (const Node* n = map.get("texture_cache_mb")) {
        r.textureCacheMb = number(L, *n, map.path("texture_cache_mb"));
        if (!(r.textureCacheMb >= 1)) L.fail(*n, map.path("texture_cache_mb"), "expected a cache size of at least 1 MiB, got " + n->text);
    }
    if (const Node* n = map.get("sampler"))
        r.sampler = choice<SamplerKind>(L, *n, map.path("sampler"), "sampler", {{"zsobol", SamplerKind::ZSobol}, {"independent", SamplerKind::Independent}});
    if (const Node* n = map.get("light_sampler"))
        r.lightSampler = choice<LightSamplerKind>(L, *n, map.path("light_sampler"), "light sampler", lightSamplerNames());
    if (const Node* n = map.get("noise_threshold")) {
        r.noiseThreshold = number(L, *n, map.path("noise_threshold"));
        if (!(r.noiseThreshold >= 0 && r.noiseThreshold < 1)) L.fail(*n, map.path("noise_threshold"), "expected a threshold in [0, 1) (0: off), got " + n->text);
    }
    if (const Node* n = map.get("min_spp")) r.minSpp = int(integerIn(L, *n, map.path("min_spp"), 0, kMaxSpp));
    if (const Node* n = map.get("clamp_indirect")) {
        r.clampIndirect = number(L, *n, map.path("clamp_indirect"));
        if (!(r.clampIndirect >= 0)) L.fail(*n, map.path("clamp_indirect"), "expected a number of at least 0 (0: off), got " + n->text);
    }
    // A roughness: the materials clamp theirs to [0, 1], so more would be 1 without a word
    if (const Node* n = map.get("filter_glossy")) {
        r.filterGlossy = number(L, *n, map.path("filter_glossy"));
        if (!(r.filterGlossy >= 0 && r.filterGlossy <= 1)) L.fail(*n, map.path("filter_glossy"), "expected a roughness from 0 to 1 (0: off), got " + n->text);
    }
    map.finish();
}

MaterialDesc readMaterial(const Loader& L, const Node& node, const std::string& path, const std::string& name) {
    MapReader map(L, node, path);
    MaterialDesc m;
    m.name = name;
    if (const Node* n = map.get("type")) m.kind = kindOf<materials::MaterialKinds::Desc>(L, *n, map.path("type"), "material type");
    std::visit([&](auto& kind) { readParams(L, map, kind, &m.textures); }, m.kind);
    if (const Node* n = map.get("normal_map")) m.textures.normalMap = readNormalMap(L, *n, map.path("normal_map"));
    readAlpha(L, map, m.textures.alpha);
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
            if (value[i] <= 0) L.fail(*n, p, "expected sizes > 0, got " + formatNumber(value[i]));
    } else if constexpr (std::is_same_v<T, std::string>) {
        value = L.resolve(text(L, *n, p));
    } else if constexpr (std::is_same_v<T, shapes::Smoothing>) {
        const bool word = n->kind == Kind::Scalar && n->plain && !n->text.empty() && std::isalpha(static_cast<unsigned char>(n->text[0]));
        if (word) {
            value = {boolean(L, *n, p), 180};
        } else {
            const double angle = number(L, *n, p);
            if (angle < 0 || angle > 180) L.fail(*n, p, "expected true, false or an angle in degrees in [0, 180], got " + n->text);
            value = {true, angle};
        }
    } else {
        static_assert(std::is_same_v<T, long>, "a shape parameter is a length, a size, a file, a count or a smoothing");
        value = integer(L, *n, p, param.min);
        if (value > param.max) L.fail(*n, p, "expected at most " + std::to_string(param.max) + ", got " + n->text);
    }
}

/// The triangles of a shape read from a file, read once per file and tessellation (patches) or smoothing
/// (OBJ): two objects that smooth one file differently get triangles of their own.
template <typename K>
void loadShapeMesh(const Loader& L, MapReader& map, K& shape) {
    if constexpr (K::kSource != shapes::MeshSource::None) {
        int variant = 0;  // the cache key's second half: the tessellation, or the smoothing in micro-degrees (-1: off)
        shapes::Smoothing smoothing;
        if constexpr (K::kSource == shapes::MeshSource::BezierPatches) variant = int(shape.tessellation);
        if constexpr (K::kSource == shapes::MeshSource::Obj) {
            smoothing = shape.smooth;
            variant = smoothing.on ? int(std::lround(smoothing.angle * 1e6)) : -1;
        }
        auto& cached = L.meshes[{shape.file, variant}];
        if (!cached) {
            try {
                if (K::kSource == shapes::MeshSource::Obj && isAssimpFormat(shape.file))
                    cached = loadAssimpMesh(shape.file, smoothing);  // FBX, PLY, STL, ... (docs/scene-format.md)
                else
                    cached = K::kSource == shapes::MeshSource::Obj ? loadObj(shape.file, smoothing, progressFromEnvironment())
                                                                   : tessellate(readBezierPatches(shape.file), variant);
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

/// A map environment's fixed settings: its image file (which must be there; the render layer reads it),
/// what the camera sees behind the scene, and how the map is sampled.
void readMapSettings(const Loader& L, MapReader& map, environments::Map& kind) {
    const Node& fileNode = map.require("file");
    const std::string filePath = map.path("file");
    const std::string file = text(L, fileNode, filePath);
    if (file.empty()) L.fail(fileNode, filePath, "expected an image file, got an empty string");
    kind.file = L.resolve(file);
    std::error_code ec;
    const auto missing = [&](const std::string& why) {
        std::ostringstream out;
        out << L.name() << ':' << fileNode.line << ':' << fileNode.column << ": " << filePath << ": " << kind.file << ": " << why;
        throw Error(ErrorKind::MissingInput, out.str());
    };
    if (!fs::exists(kind.file, ec)) missing("no such file");
    if (!fs::is_regular_file(kind.file, ec)) missing("not a file");
    if (!std::ifstream(kind.file, std::ios::binary)) missing("cannot be read");
    if (const Node* n = map.get("background")) {
        // true: the map itself; false: black; or a colour (animatable)
        const bool word = n->kind == Kind::Scalar && n->plain && !n->text.empty() && std::isalpha(static_cast<unsigned char>(n->text[0]));
        if (word) {
            kind.backgroundIsMap = boolean(L, *n, map.path("background"));
        } else {
            kind.backgroundIsMap = false;
            kind.backgroundColor = colorChannel(L, *n, map.path("background"));
        }
    }
    if (const Node* n = map.get("sampling"))
        kind.sampling = choice<environments::MapSampling>(L, *n, map.path("sampling"), "sampling",
                                                          {{"importance", environments::MapSampling::Importance},
                                                           {"uniform", environments::MapSampling::Uniform}});
}

EnvironmentDesc readEnvironment(const Loader& L, const Node& node) {
    MapReader map(L, node, "environment");
    EnvironmentDesc env;
    if (const Node* n = map.get("type")) env.kind = kindOf<environments::EnvironmentKinds::Desc>(L, *n, map.path("type"), "environment type");
    std::visit(
        [&](auto& kind) {
            readParams(L, map, kind);
            if constexpr (std::is_same_v<std::decay_t<decltype(kind)>, environments::Map>) readMapSettings(L, map, kind);
        },
        env.kind);
    map.finish();
    return env;
}

}  // namespace

namespace {

/// A clip's speed: a number above 0
double clipSpeed(const Loader& L, const Node& n, const std::string& path) {
    const double speed = number(L, n, path);
    if (!(speed > 0)) L.fail(n, path, "expected a number above 0");
    return speed;
}

/// A list's or blend's clip: `NAME`, or `{clip, speed, loop, blend}` (a list) or `{clip, weight, speed,
/// offset, loop}` (a blend); loop is true (forever), false (once) or a number of times
ClipLayer readClipLayer(const Loader& L, const Node& n, const std::string& path, bool blend) {
    ClipLayer layer;
    if (n.kind != Kind::Map) {
        layer.animation = text(L, n, path);
        return layer;
    }
    MapReader map(L, n, path);
    layer.animation = text(L, map.require("clip", " (the clip's name or index)"), map.path("clip"));
    if (const Node* v = map.get("speed")) layer.speed = clipSpeed(L, *v, map.path("speed"));
    if (const Node* v = map.get("loop")) {
        if (v->kind == Kind::Scalar && isNumber(*v)) layer.repeats = int(integerIn(L, *v, map.path("loop"), 1, 1'000'000));
        else layer.repeats = boolean(L, *v, map.path("loop")) ? 0 : 1;
    }
    if (blend) {
        if (const Node* v = map.get("offset")) layer.offset = number(L, *v, map.path("offset"));
        if (const Node* v = map.get("weight")) layer.weight = scalarChannel(L, *v, map.path("weight"));
    } else if (const Node* v = map.get("blend")) {
        layer.blend = number(L, *v, map.path("blend"));
        if (!(layer.blend >= 0)) L.fail(*v, map.path("blend"), "a blend is seconds of cross-fade: expected a number of 0 or more");
    }
    map.finish();
    return layer;
}

/// `animation` (a clip, a list of clips or `{blend: [...]}`), `speed`, `offset` and `loop` of a model
void readClipPlacement(const Loader& L, MapReader& map, ClipPlacement& clip) {
    if (const Node* v = map.get("speed")) clip.speed = clipSpeed(L, *v, map.path("speed"));
    if (const Node* v = map.get("offset")) clip.offset = number(L, *v, map.path("offset"));
    const Node* loop = map.get("loop");
    if (loop) clip.loop = boolean(L, *loop, map.path("loop"));
    const Node* a = map.get("animation");
    if (!a) return;
    const std::string path = map.path("animation");
    const Node* list = a;
    std::string listPath = path;
    if (a->kind == Kind::Map) {
        MapReader blend(L, *a, path);
        list = &blend.require("blend", " (a weighted blend: {blend: [{clip: NAME, weight: W}, ...]})");
        listPath = blend.path("blend");
        blend.finish();
        if (list->kind != Kind::Sequence) L.fail(*list, listPath, "expected a list of clips, got " + describe(*list));
        clip.mix = ClipPlacement::Mix::Blend;
    } else if (a->kind == Kind::Sequence) {
        clip.mix = ClipPlacement::Mix::Sequence;
    } else {
        clip.animation = text(L, *a, path);
        return;
    }
    if (list->items.empty()) L.fail(*list, listPath, "expected at least one clip");
    // Each clip imports the model once: a bound on the work a scene file can ask for
    constexpr std::size_t kMaxMixedClips = 64;
    if (list->items.size() > kMaxMixedClips)
        L.fail(*list, listPath, std::to_string(list->items.size()) + " clips is more than a list or blend may hold (" + std::to_string(kMaxMixedClips) + ")");
    if (loop) L.fail(*loop, map.path("loop"), "with a list or blend of clips, give 'loop' to each clip");
    const bool blend = clip.mix == ClipPlacement::Mix::Blend;
    for (std::size_t i = 0; i < list->items.size(); ++i) {
        ClipLayer layer = readClipLayer(L, *list->items[i], indexPath(listPath, i), blend);
        // The model's speed and offset place the whole list or blend
        layer.speed *= clip.speed;
        layer.offset = clip.offset + layer.offset;
        clip.layers.push_back(std::move(layer));
    }
    if (blend)
        if (const auto problem = checkBlendWeights(clip.layers)) {
            // At the weight at fault, or at the list when their sum is
            if (problem->key.empty()) L.fail(*list, listPath, problem->message);
            const Node& item = *list->items[problem->layer];
            const Node* at = &item;
            for (const auto& [k, v] : item.entries)
                if (k->text == problem->key) at = v;
            L.fail(*at, indexPath(listPath, problem->layer) + (at != &item ? "." + problem->key : ""), problem->message);
        }
}

}  // namespace

ObjectDesc readObject(const Loader& L, const Node& node, const std::string& path, std::size_t index,
                      const SceneDesc& scene, std::optional<PendingName>& parent) {
    MapReader map(L, node, path);
    ObjectDesc o;
    o.name = "object" + std::to_string(index);
    if (const Node* n = map.get("name")) o.name = text(L, *n, map.path("name"));
    if (const Node* n = map.get("shape")) o.shape = readShape(L, *n, map.path("shape"));
    else o.shape.kind = shapes::Empty{};  // a transform only: a pivot for children (and for a glTF import)
    if (const Node* n = map.get("up")) {
        // The model's up axis (OBJ, PLY and STL declare none): its triangles turned to Y up, once per file
        const std::string up = text(L, *n, map.path("up"));
        if (up != "x" && up != "y" && up != "z" && up != "-x" && up != "-y" && up != "-z")
            L.fail(*n, map.path("up"), "expected x, y, z, -x, -y or -z, got " + excerpt(up));
        auto* mesh = o.shape.as<shapes::Mesh>();
        if (!mesh) L.fail(*n, map.path("up"), "only an object with a mesh shape has a model to turn upright");
        auto& turned = L.meshes[{mesh->file + "#up=" + up, mesh->smooth.on ? int(std::lround(mesh->smooth.angle * 1e6)) : -1}];
        if (!turned) turned = uprightMesh(mesh->mesh, up);
        mesh->mesh = turned;
    }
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
    if (const auto mesh = o.shape.mesh(); !map.get("material") && mesh) {
        if (mesh->material) {
            o.material.kind = pbrMaterial(*mesh->material);  // the file's one material, with its textures
            o.material.textures = mesh->material->textures;
        } else if (mesh->defaultColor) {
            *o.material.color() = ColorChannel(*mesh->defaultColor);
        }
    }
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
        // `gltf: FILE`, or `gltf: {file, animation, speed, offset, loop}`; imported when the object has its index
        if (n->kind == Kind::Map) {
            MapReader clip(L, *n, map.path("gltf"));
            o.gltf = L.resolve(text(L, clip.require("file"), clip.path("file")));
            readClipPlacement(L, clip, o.clip);
            clip.finish();
        } else {
            o.gltf = L.resolve(text(L, *n, map.path("gltf")));
        }
    }
    if (const Node* n = map.get("model")) {
        // Any model file keyray reads, its hierarchy and animation imported as for 'gltf'
        if (!o.shape.isEmpty()) L.fail(*n, path, "an object with 'model' holds the imported nodes: give it no 'shape'");
        if (!o.gltf.empty()) L.fail(*n, path, "give either 'gltf' or 'model', not both");
        if (n->kind == Kind::Map) {
            MapReader model(L, *n, map.path("model"));
            o.gltf = L.resolve(text(L, model.require("file"), model.path("file")));
            readClipPlacement(L, model, o.clip);
            model.finish();
        } else {
            o.gltf = L.resolve(text(L, *n, map.path("model")));
        }
    }
    map.finish();
    return o;
}

namespace {

/// The value of map \p node's key \p key, or null
const Node* entry(const Node& node, std::string_view key) {
    for (const auto& [k, v] : node.entries)
        if (k->text == key) return v;
    return nullptr;
}

/// Where a model's clip error is: its `animation` value, or the key at fault of a list's or blend's clip
std::pair<const Node*, std::string> clipValue(const Node& item, const std::string& path, const ClipError& e) {
    std::pair<const Node*, std::string> at{&item, path};
    const char* keys[] = {"gltf", "model"};
    for (const char* key : keys) {
        const Node* model = entry(item, key);
        const Node* animation = model ? entry(*model, "animation") : nullptr;
        if (!animation) continue;
        at = {animation, path + "." + key + ".animation"};
        const Node* list = animation->kind == Kind::Map ? entry(*animation, "blend") : animation;
        if (!list || list->kind != Kind::Sequence || e.layer() >= list->items.size()) break;
        if (list != animation) at.second += ".blend";
        at = {list->items[e.layer()], indexPath(at.second, e.layer())};
        if (const Node* value = at.first->kind == Kind::Map ? entry(*at.first, e.key()) : nullptr) at = {value, at.second + "." + e.key()};
    }
    return at;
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

/// `camera: {gltf: MODEL/NAME}`: a camera of an imported glTF file, by the camera's name, its node's name or
/// its index, on its node; the file's yfov becomes the (vertical) fov
void readGltfCamera(const Loader& L, MapReader& map, const Node& n, SceneDesc& scene) {
    CameraDesc& c = scene.camera;
    const std::string path = map.path("gltf");
    for (const char* key : {"position", "look_at", "up", "orbit", "path"})
        if (const Node* other = map.get(key)) L.fail(*other, map.path(key), "a glTF camera is placed by its node: give no '" + std::string(key) + "'");
    const std::string wanted = text(L, n, path);
    // The model: the object with a model file whose name, then '/', starts the text (the longest such)
    const ObjectDesc* model = nullptr;
    std::string models;
    for (const ObjectDesc& o : scene.objects) {
        if (o.gltf.empty()) continue;
        models += (models.empty() ? "" : ", ") + ("'" + o.name + "'");
        if (wanted.size() > o.name.size() + 1 && wanted.compare(0, o.name.size(), o.name) == 0 && wanted[o.name.size()] == '/' &&
            (!model || o.name.size() > model->name.size()))
            model = &o;
    }
    if (!model) L.fail(n, path, "expected MODEL/CAMERA, MODEL an object with a model file (" + (models.empty() ? "the scene has none" : "the scene has " + models) + ")");
    const std::string name = wanted.substr(model->name.size() + 1);
    auto objectName = [&](int object) { return scene.objects[std::size_t(object)].name; };
    // The camera's name, else its node's, else its index
    const ModelCamera* camera = nullptr;
    int object = -1;
    for (const ModelCamera& m : model->cameras)
        if (!camera && m.name == name) camera = &m;
    for (const ModelCamera& m : model->cameras)
        for (int o : m.objects)
            if (!camera && objectName(o) == model->name + "/" + name) camera = &m, object = o;
    if (!camera && !name.empty() && std::all_of(name.begin(), name.end(), [](char ch) { return std::isdigit(static_cast<unsigned char>(ch)); }) &&
        name.size() < 9 && std::size_t(std::stoi(name)) < model->cameras.size())
        camera = &model->cameras[std::size_t(std::stoi(name))];
    if (!camera) {
        std::string list;
        for (const ModelCamera& m : model->cameras) {
            list += (list.empty() ? "'" : ", '") + m.name + "'";
            for (std::size_t k = 0; k < m.objects.size(); ++k) list += (k ? ", '" : " on '") + objectName(m.objects[k]) + "'";
            if (m.objects.empty()) list += " on no node";
        }
        L.fail(n, path, "no camera '" + name + "' in '" + model->name + "' (" + (list.empty() ? "its file has none" : "it has " + list) + ")");
    }
    const std::string which = "camera '" + camera->name + "' of '" + model->name + "'";
    if (camera->orthographic) L.fail(n, path, which + " is orthographic: keyray's camera is a perspective one");
    if (object < 0) {
        if (camera->objects.empty()) L.fail(n, path, which + " is on no node of the scene");
        if (camera->objects.size() > 1) {
            std::string list;
            for (int o : camera->objects) list += (list.empty() ? "'" : ", '") + objectName(o).substr(model->name.size() + 1) + "'";
            L.fail(n, path, which + " is on nodes " + list + ": name one of them");
        }
        object = camera->objects.front();
    }
    c.rig = CameraRig::Gltf;
    c.gltfObject = object;
    c.fov = ScalarChannel(glm::degrees(camera->yfov));
    // The vertical field of view is kept whatever the image's shape (as Blender's importer does)
    const double aspect = double(scene.render.width) / double(scene.render.height);
    if (camera->aspectRatio > 0 && std::fabs(camera->aspectRatio - aspect) > 0.01 * aspect) {
        std::ostringstream out;
        out << L.name() << ':' << n.line << ':' << n.column << ": " << path << ": " << which << " has aspect ratio " << camera->aspectRatio << ", the render "
            << scene.render.width << "x" << scene.render.height << " has " << aspect << ": its vertical field of view is kept";
        scene.warnings.push_back(out.str());
    }
}

void readCamera(const Loader& L, const Node& node, SceneDesc& scene) {
    MapReader map(L, node, "camera");
    CameraDesc& c = scene.camera;
    if (const Node* n = map.get("gltf")) readGltfCamera(L, map, *n, scene);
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
        // The open interval the docs promise: 179.9 was refused (the keys only; validate warns when the
        // curve between them leaves it)
        checkRange(L, n, p, c.fov, std::nextafter(0.0, 1.0), std::nextafter(180.0, 0.0), "a vertical field of view in degrees in (0, 180)");
    });
    // Depth of field: an f-number with a focal length, or a lens radius; a focus distance or an object
    const Node* aperture = map.get("aperture");
    const Node* lensRadius = map.get("lens_radius");
    if (aperture && lensRadius) L.fail(*lensRadius, map.path("lens_radius"), "give one of 'aperture' (an f-number) and 'lens_radius'");
    if (aperture) {
        c.aperture = scalarChannel(L, *aperture, map.path("aperture"));
        checkRange(L, *aperture, map.path("aperture"), *c.aperture, 0.1, 1e6, "an f-number of at least 0.1");
        const Node& focal = map.require("focal_length");
        c.focalLength = scalarChannel(L, focal, map.path("focal_length"));
        checkRange(L, focal, map.path("focal_length"), c.focalLength, 1e-3, 1e6, "a focal length in millimetres > 0");
    } else if (const Node* n = map.get("focal_length")) {
        L.fail(*n, map.path("focal_length"), "focal_length sets the lens size with 'aperture' (an f-number), which is missing");
    }
    if (lensRadius) {
        c.lensRadius = scalarChannel(L, *lensRadius, map.path("lens_radius"));
        checkRange(L, *lensRadius, map.path("lens_radius"), *c.lensRadius, 0, 1e12, "a lens radius >= 0");
    }
    const Node* focus = map.get("focus");
    const Node* focusDistance = map.get("focus_distance");
    if (focus && focusDistance) L.fail(*focusDistance, map.path("focus_distance"), "give one of 'focus' (an object's name) and 'focus_distance'");
    if (focusDistance) {
        c.focusDistance = scalarChannel(L, *focusDistance, map.path("focus_distance"));
        checkRange(L, *focusDistance, map.path("focus_distance"), *c.focusDistance, 1e-6, 1e12, "a focus distance > 0");
    }
    if (focus) {
        if (focus->kind != Kind::Scalar) L.fail(*focus, map.path("focus"), "expected an object's name, got " + describe(*focus));
        c.focusObject = resolveObject(L, scene, {focus, map.path("focus"), focus->text});
    }
    if (c.rig == CameraRig::Gltf && (aperture || lensRadius) && !focus && !focusDistance)
        L.fail(aperture ? *aperture : *lensRadius, map.path(aperture ? "aperture" : "lens_radius"),
               "a glTF camera has no look-at point to focus on: give 'focus' or 'focus_distance'");
    if (const Node* n = map.get("blades")) {
        c.blades = int(integerIn(L, *n, map.path("blades"), 0, 64));
        if (c.blades > 0 && c.blades < 3) L.fail(*n, map.path("blades"), "expected 0 (a round aperture) or 3 to 64 blades, got " + n->text);
    }
    optionalChannel(L, map, "blade_rotation", [&](const Node& n, const std::string& p) { c.bladeRotation = scalarChannel(L, n, p); });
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

/// The index of the first earlier item with the same name, for each item that repeats one: linear (a hash
/// map), where comparing each name with all before it took 432 s for two arrays of 100,000 objects
template <typename List, typename Report>
void findRepeatedNames(const List& list, const Report& report) {
    std::unordered_map<std::string_view, std::size_t> first;
    first.reserve(list.size());
    for (std::size_t i = 0; i < list.size(); ++i) {
        const auto [earlier, added] = first.emplace(list[i].name, i);
        if (!added) report(i, earlier->second);
    }
}

template <typename List>
void checkUniqueNames(const Loader& L, const Node& listNode, const std::string& path, const List& list) {
    findRepeatedNames(list, [&](std::size_t i, std::size_t j) {
        L.fail(*listNode.items[i], indexPath(path, i), "duplicate name '" + list[i].name + "' (also " + indexPath(path, j) + ")");
    });
}

}  // namespace
}  // namespace loading

using namespace loading;

Shutter parseShutter(const std::string& textValue) {
    const std::string usage = "--shutter: expected a length (0.5), a length and where it sits (0.5:start, 0.5:center, 0.5:end) or "
                              "open,close (-0.25,0.25), in frames, got '" + escapeControl(textValue) + "'";
    auto parse = [&](const std::string& part) {
        std::size_t used = 0;
        double value = 0;
        try {
            value = std::stod(part, &used);
        } catch (const std::exception&) {
            throw Error(ErrorKind::Usage, usage);
        }
        if (used != part.size() || !std::isfinite(value)) throw Error(ErrorKind::Usage, usage);
        return value;
    };
    Shutter shutter;
    const std::size_t comma = textValue.find(','), colon = textValue.find(':');
    if (comma != std::string::npos) {
        shutter = {parse(textValue.substr(0, comma)), parse(textValue.substr(comma + 1))};
    } else {
        const double length = parse(textValue.substr(0, colon));
        if (!(length >= 0 && length <= 1)) throw Error(ErrorKind::Usage, "--shutter: expected a length of 0 to 1 frames, got " + formatNumber(length));
        const std::optional<Shutter> placed = placedShutter(length, colon == std::string::npos ? "center" : std::string_view(textValue).substr(colon + 1));
        if (!placed) throw Error(ErrorKind::Usage, usage);
        shutter = *placed;
    }
    const std::string problem = shutterProblem(shutter);
    if (!problem.empty()) throw Error(ErrorKind::Usage, "--shutter: " + problem);
    return shutter;
}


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
        std::unordered_set<std::string> lightNames;  // the scene's lights and those models carried in so far
        for (const LightDesc& light : scene.lights) lightNames.insert(light.name);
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
            auto given = [&](const char* key) {
                return std::any_of(item.entries.begin(), item.entries.end(), [&](const auto& entry) { return entry.first->text == key; });
            };
            if (const auto mesh = scene.objects.back().shape.mesh(); mesh && mesh->parts.size() > 1 && !given("material") && !given("color")) {
                // A mesh file with several materials: a child object per material after the first
                for (ObjectDesc& part : splitByMaterial(scene.objects.back(), int(scene.objects.size()) - 1)) {
                    scene.objects.push_back(std::move(part));
                    parents.emplace_back();
                    nodes.push_back(&item);
                }
            }
            if (!scene.objects.back().gltf.empty()) {
                // A glTF import: its nodes become children of this object
                const std::string file = scene.objects.back().gltf;
                const int importRoot = int(scene.objects.size()) - 1;
                std::vector<ObjectDesc> imported;
                std::vector<LightDesc> carried;  // the file's KHR_lights_punctual lights
                try {
                    ObjectDesc& owner = scene.objects.back();
                    imported = importModel(file, owner.name, importRoot, importRoot + 1, owner.clip, &owner.clips, &scene.warnings, &carried, &owner.cameras);
                } catch (const ClipError& e) {
                    // At the scene's value: the animation, or the clip of a list or blend at fault
                    const auto [at, where] = clipValue(item, indexPath("objects", i), e);
                    L.fail(*at, where, e.what());
                } catch (const Error& e) {
                    // Where in the scene the file was named, then what is wrong with it (its kind kept)
                    std::ostringstream out;
                    out << L.name() << ':' << item.line << ':' << item.column << ": " << indexPath("objects", i) << (given("model") ? ".model: " : ".gltf: ") << e.what();
                    throw Error(e.kind(), out.str());
                }
                for (ObjectDesc& o : imported) {
                    scene.objects.push_back(std::move(o));
                    parents.emplace_back();
                    nodes.push_back(&item);
                }
                for (LightDesc& light : carried) {
                    if (!lightNames.insert(light.name).second)
                        L.fail(item, indexPath("objects", i), "the glTF light of node '" + light.name + "' has the name of another light");
                    scene.lights.push_back(std::move(light));
                }
            }
        }
        findRepeatedNames(scene.objects, [&](std::size_t i, std::size_t) {
            L.fail(*nodes[i], "objects", "duplicate object name '" + scene.objects[i].name + "'");
        });
        std::unordered_map<std::string_view, int> objectIndex;  // names are unique now
        objectIndex.reserve(scene.objects.size());
        for (std::size_t i = 0; i < scene.objects.size(); ++i) objectIndex.emplace(scene.objects[i].name, int(i));
        for (std::size_t i = 0; i < parents.size(); ++i) {
            if (!parents[i]) continue;
            const auto found = objectIndex.find(parents[i]->name);
            scene.objects[i].parent = found != objectIndex.end() ? found->second : resolveObject(L, scene, *parents[i]);
        }
        // Cycles in the hierarchy: each chain is walked until it reaches an object already known to be
        // acyclic, so the whole check is linear in the number of objects
        std::vector<char> acyclic(scene.objects.size(), 0);
        for (std::size_t i = 0; i < scene.objects.size(); ++i) {
            std::vector<std::size_t> chain;
            std::unordered_map<std::size_t, std::size_t> onChain;  // object -> its place in chain
            for (std::size_t c = i;;) {
                if (acyclic[c]) break;
                if (const auto at = onChain.find(c); at != onChain.end()) {
                    // A cycle: named from its first object in the file, and reported at that object's parent key
                    std::vector<std::size_t> cycle(chain.begin() + std::ptrdiff_t(at->second), chain.end());
                    std::rotate(cycle.begin(), std::min_element(cycle.begin(), cycle.end()), cycle.end());
                    std::string names;
                    for (std::size_t k : cycle) names += scene.objects[k].name + " -> ";
                    const std::size_t first = cycle.front();
                    const std::string message = "the parent hierarchy has a cycle: " + names + scene.objects[first].name;
                    // Imported glTF nodes have no parent key of their own: their object's place in the file
                    if (!parents[first]) L.fail(*nodes[first], "objects", message);
                    L.fail(*parents[first]->node, parents[first]->path, message);
                }
                onChain.emplace(c, chain.size());
                chain.push_back(c);
                const int p = scene.objects[c].parent;
                if (p < 0) break;
                c = std::size_t(p);
            }
            for (std::size_t c : chain) acyclic[c] = 1;
        }
    }
    if (const Node* n = top.get("camera")) readCamera(L, *n, scene);
    top.finish();
    return scene;
}

SceneDesc loadScene(const std::string& path) {
    checkRead(path);
    std::error_code ec;
    if (!fs::exists(path, ec)) {
        // A folder on the way that cannot be searched is not a missing file
        if (ec && ec != std::errc::no_such_file_or_directory && ec != std::errc::not_a_directory)
            throw Error(ErrorKind::MissingInput, path + ": cannot be read: " + ec.message());
        throw Error(ErrorKind::MissingInput, path + ": no such file");
    }
    if (fs::is_directory(path, ec)) throw Error(ErrorKind::MissingInput, path + ": is a folder, not a scene file");
    // Refused before it is read: a scene file is text a person writes (the largest example is a few kB)
    const std::uintmax_t bytes = fs::file_size(path, ec);
    if (!ec && bytes > kMaxSceneFileBytes)
        throw Error(ErrorKind::Data, path + ": " + std::to_string(bytes) + " bytes is more than a scene file may hold (" +
                                         std::to_string(kMaxSceneFileBytes >> 20) + " MiB)");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw Error(ErrorKind::MissingInput, path + ": cannot be read");
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad()) throw Error(ErrorKind::Io, path + ": read error");
    const std::string base = fs::path(path).parent_path().string();
    return parseScene(text.str(), path, base.empty() ? "." : base);
}

}  // namespace keyray::scene
