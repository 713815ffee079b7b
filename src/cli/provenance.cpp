#include "provenance.hpp"

#include <keyray/core/version.hpp>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <sys/stat.h>

namespace keyray::cli {
namespace {

/// FNV-1a, 64 bits: detects a change of the inputs (not an adversary's collision); no dependency.
class Fnv1a {
public:
    void add(const void* data, std::size_t size) {
        const auto* bytes = static_cast<const unsigned char*>(data);
        for (std::size_t i = 0; i < size; ++i) hash_ = (hash_ ^ bytes[i]) * 0x100000001b3ull;
    }
    void add(const std::string& text) { add(text.data(), text.size() + 1); }  // with the terminator, as a separator
    std::string hex() const {
        char text[17];
        std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(hash_));
        return text;
    }

private:
    std::uint64_t hash_ = 0xcbf29ce484222325ull;
};

std::string find(const Provenance& p, const std::string& name) {
    for (const auto& [key, value] : p)
        if (key == name) return value;
    return {};
}

bool has(const Provenance& p, const std::string& name) {
    return std::any_of(p.begin(), p.end(), [&](const auto& field) { return field.first == name; });
}

/// How a recorded value reads in a message: "rendered at 160x90", "2 spp".
std::string describe(const std::string& field, const std::string& value) {
    if (field == "keyray") return "made by keyray " + value;
    if (field == "frame") return "holds frame " + value;
    if (field == "resolution") return "rendered at " + value;
    if (field == "spp") return value + " spp";
    if (field == "seed") return "seed " + value;
    if (field == "max_bounces") return "max bounces " + value;
    if (field == "format") return "as " + value;
    if (field == "aovs") return value == "yes" ? "with AOVs" : "without AOVs";
    if (field == "noise") return "with " + value + " noise";
    if (field == "embree_isa") return value == "auto" ? "with Embree's default ISA" : "with Embree ISA " + value;
    if (field == "scene") return "from another version of the scene or its model files";
    if (field == "textures") return "without textures";
    if (field == "view") return "with view " + value;
    if (field == "denoise") return "denoised (" + value + ")";
    if (field == "shutter") return "with shutter " + value;
    if (field == "sampling") return "with sampling " + value;
    return field + " " + value;
}

/// The fields makeProvenance writes only away from their defaults: a frame without one was made with
/// the default, which is how such a frame is described.
std::string madeWithTheDefault(const std::string& field) {
    if (field == "textures") return "with textures";
    if (field == "view") return "with the standard view";
    if (field == "denoise") return "not denoised";
    if (field == "shutter") return "with the scene's shutter";
    if (field == "sampling") return "with the scene's sampling settings";
    return "";
}

}  // namespace

std::string sceneContentHash(const scene::SceneDesc& scene) {
    if (scene.sourcePath.empty()) return "unsaved";
    // Only a regular file can be read again: a scene read from a pipe (`render <(make-scene)`, a FIFO)
    // would block here for a writer that has gone
    struct stat source {};
    if (::stat(scene.sourcePath.c_str(), &source) != 0 || !S_ISREG(source.st_mode)) return "unsaved";
    Fnv1a hash;
    std::ifstream in(scene.sourcePath, std::ios::binary);
    if (!in) return "unsaved";  // parsed from text (a turntable): sourcePath is only its name
    std::ostringstream bytes;
    bytes << in.rdbuf();
    hash.add(bytes.str());

    // Model files by size and modification time: cheap, and a changed file changes one of them
    std::vector<std::string> files;
    for (const scene::ObjectDesc& object : scene.objects) {
        if (!object.gltf.empty()) files.push_back(object.gltf);
        std::visit(
            [&](const auto& kind) {
                if constexpr (std::decay_t<decltype(kind)>::kSource != shapes::MeshSource::None) files.push_back(kind.file);
            },
            object.shape.kind);
    }
    if (const auto* map = std::get_if<environments::Map>(&scene.environment.kind)) files.push_back(map->file);
    std::sort(files.begin(), files.end());
    files.erase(std::unique(files.begin(), files.end()), files.end());
    for (const std::string& file : files) {
        hash.add(file);
        struct stat info {};
        if (::stat(file.c_str(), &info) != 0) continue;  // a glTF mesh's name, not a file
        const long long numbers[3] = {static_cast<long long>(info.st_size), static_cast<long long>(info.st_mtim.tv_sec),
                                      static_cast<long long>(info.st_mtim.tv_nsec)};
        hash.add(numbers, sizeof numbers);
    }
    return "fnv1a64:" + hash.hex();
}

Provenance makeProvenance(const ProvenanceInputs& in, const std::string& sceneHash, int frame) {
    Provenance provenance{
        {"keyray", KEYRAY_VERSION},
        {"frame", std::to_string(frame)},
        {"resolution", std::to_string(in.width) + "x" + std::to_string(in.height)},
        {"spp", std::to_string(in.spp)},
        {"seed", std::to_string(in.seed)},
        {"max_bounces", std::to_string(in.maxBounces)},
        {"format", in.format},
        {"aovs", in.aovs ? "yes" : "no"},
        {"noise", in.fixedNoise ? "fixed" : "per-frame"},
        {"embree_isa", in.embreeIsa.empty() ? "auto" : in.embreeIsa},
        {"scene", sceneHash},
    };
    if (in.noTextures) provenance.insert(provenance.end() - 1, {"textures", "off"});  // only when off: earlier frames stay current
    if (in.display != "standard") provenance.insert(provenance.end() - 1, {"view", in.display});
    if (in.denoise) provenance.insert(provenance.end() - 1, {"denoise", "nlm"});
    if (!in.shutter.empty()) provenance.insert(provenance.end() - 1, {"shutter", in.shutter});  // only when given, likewise
    if (!in.sampling.empty()) provenance.insert(provenance.end() - 1, {"sampling", in.sampling});
    return provenance;
}

std::string formatProvenance(const Provenance& provenance) {
    std::string text;
    for (const auto& [key, value] : provenance) text += (text.empty() ? "" : "; ") + key + "=" + value;
    return text;
}

Provenance parseProvenance(const std::string& text) {
    Provenance fields;
    std::istringstream in(text);
    std::string item;
    while (std::getline(in, item, ';')) {
        const std::size_t start = item.find_first_not_of(' ');
        const std::size_t equals = item.find('=');
        if (start == std::string::npos || equals == std::string::npos || equals < start) continue;
        fields.emplace_back(item.substr(start, equals - start), item.substr(equals + 1));
    }
    return fields;
}

std::string provenanceDifference(const Provenance& wanted, const Provenance& recorded) {
    std::string reasons;
    const auto add = [&](const std::string& reason) { reasons += (reasons.empty() ? "" : ", ") + reason; };
    for (const auto& [field, value] : wanted) {
        if (!has(recorded, field)) {
            const std::string byDefault = madeWithTheDefault(field);
            add(byDefault.empty() ? "made without recording " + field : byDefault);
        } else if (find(recorded, field) != value || value == "unsaved") {
            add(describe(field, find(recorded, field)));
        }
    }
    // A setting away from its default then, at its default now (a clamped or denoised preview must not
    // pass for the master)
    for (const auto& [field, value] : recorded)
        if (!has(wanted, field) && !madeWithTheDefault(field).empty()) add(describe(field, value));
    return reasons;
}

}  // namespace keyray::cli
