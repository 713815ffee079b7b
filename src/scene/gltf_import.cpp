#include <keyray/scene/gltf_import.hpp>

#include <keyray/core/error.hpp>
#include <keyray/core/math.hpp>
#include <keyray/core/paths.hpp>

#include <tiny_gltf.h>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <glm/gtx/matrix_decompose.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <optional>
#include <map>
#include <sstream>
#include <tuple>

namespace keyray::scene {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void fail(const std::string& path, const std::string& what) { throw Error(ErrorKind::Data, path + ": " + what); }

/// The buffer of a view, checked (a view naming a missing buffer was read past the list: found by fuzz_gltf)
const tinygltf::Buffer& bufferOf(const std::string& path, const tinygltf::Model& m, const tinygltf::BufferView& view) {
    if (view.buffer < 0 || std::size_t(view.buffer) >= m.buffers.size()) fail(path, "a buffer view names buffer " + std::to_string(view.buffer) + ", which does not exist");
    return m.buffers[std::size_t(view.buffer)];
}

/// The bytes of one element component of a glTF component type (0 for an unknown type).
int componentSize(int type) {
    switch (type) {
        case TINYGLTF_COMPONENT_TYPE_BYTE:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return 1;
        case TINYGLTF_COMPONENT_TYPE_SHORT:
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: return 2;
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
        case TINYGLTF_COMPONENT_TYPE_FLOAT: return 4;
        default: return 0;
    }
}

/// One component as a float: floats as they are, normalised integers as the spec maps them
/// (c / 127 and c / 32767 clamped at -1, c / 255, c / 65535), other integers as their value.
float componentValue(const unsigned char* at, int type, bool normalized) {
    switch (type) {
        case TINYGLTF_COMPONENT_TYPE_FLOAT: { float v; std::memcpy(&v, at, 4); return v; }
        case TINYGLTF_COMPONENT_TYPE_BYTE: { std::int8_t v; std::memcpy(&v, at, 1); return normalized ? std::max(float(v) / 127.0f, -1.0f) : float(v); }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return normalized ? float(*at) / 255.0f : float(*at);
        case TINYGLTF_COMPONENT_TYPE_SHORT: { std::int16_t v; std::memcpy(&v, at, 2); return normalized ? std::max(float(v) / 32767.0f, -1.0f) : float(v); }
        case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: { std::uint16_t v; std::memcpy(&v, at, 2); return normalized ? float(v) / 65535.0f : float(v); }
        default: { std::uint32_t v; std::memcpy(&v, at, 4); return float(v); }
    }
}

/// Which component types an accessor may have: floats, or also normalised integers (what the spec
/// allows for rotations, weights, colours, texture coordinates), or also plain integers (joints,
/// KHR_mesh_quantization's positions and offsets)
enum class Numbers { Floats, Normalized, Integers };

/// \p count elements of \p components at \p start of \p view, checked against the view and buffer
void readElements(const std::string& path, const tinygltf::Model& m, int viewIndex, std::size_t start, std::size_t count, int type, bool normalized,
                  int components, const std::string& what, float* out) {
    if (viewIndex < 0 || std::size_t(viewIndex) >= m.bufferViews.size()) fail(path, what + " has no buffer view");
    const tinygltf::BufferView& view = m.bufferViews[std::size_t(viewIndex)];
    const tinygltf::Buffer& buffer = bufferOf(path, m, view);
    const std::size_t element = std::size_t(components * componentSize(type)), stride = view.byteStride ? view.byteStride : element;
    const std::size_t begin = view.byteOffset + start;
    if (count > 0 && begin + stride * (count - 1) + element > std::min(buffer.data.size(), view.byteOffset + view.byteLength))
        fail(path, what + " reaches past its buffer");
    for (std::size_t i = 0; i < count; ++i)
        for (int c = 0; c < components; ++c)
            out[i * std::size_t(components) + std::size_t(c)] = componentValue(buffer.data.data() + begin + i * stride + std::size_t(c * componentSize(type)), type, normalized);
}

/// Reads accessor \p index as floats: count x components, sparse substitutions applied (an accessor
/// with no buffer view starts as zeros, as the spec says). Checks bounds, types and finiteness.
std::vector<float> readAccessor(const std::string& path, const tinygltf::Model& m, int index, int components, Numbers numbers) {
    const std::string what = "accessors[" + std::to_string(index) + "]";
    if (index < 0 || std::size_t(index) >= m.accessors.size()) fail(path, what + " does not exist");
    const tinygltf::Accessor& a = m.accessors[std::size_t(index)];
    const bool isFloat = a.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT;
    const bool integer = componentSize(a.componentType) > 0 && a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT && !isFloat;
    if (!isFloat) {
        if (numbers == Numbers::Floats || !integer) fail(path, what + ": expected floats");
        if (numbers == Numbers::Normalized && !a.normalized) fail(path, what + ": expected floats or normalised integers");
    }
    if (tinygltf::GetNumComponentsInType(std::uint32_t(a.type)) != components)
        fail(path, what + ": expected " + std::to_string(components) + " components");
    std::vector<float> out(a.count * std::size_t(components), 0.0f);
    if (a.bufferView >= 0 || !a.sparse.isSparse)
        readElements(path, m, a.bufferView, a.byteOffset, a.count, a.componentType, a.normalized, components, what, out.data());
    if (a.sparse.isSparse) {
        // Sparse: count (index, value) pairs replace elements of the dense data
        const auto count = std::size_t(std::max(a.sparse.count, 0));
        const int indexType = a.sparse.indices.componentType;
        if (indexType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE && indexType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT && indexType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
            fail(path, what + ".sparse.indices: expected unsigned integers");
        std::vector<float> indices(count), values(count * std::size_t(components));
        readElements(path, m, a.sparse.indices.bufferView, std::size_t(std::max(a.sparse.indices.byteOffset, 0)), count, indexType, false, 1,
                     what + ".sparse.indices", indices.data());
        readElements(path, m, a.sparse.values.bufferView, std::size_t(std::max(a.sparse.values.byteOffset, 0)), count, a.componentType, a.normalized,
                     components, what + ".sparse.values", values.data());
        for (std::size_t i = 0; i < count; ++i) {
            const double target = indices[i];
            if (!(target < double(a.count))) fail(path, what + ".sparse.indices: index " + std::to_string(std::uint64_t(target)) + " is out of range");
            std::copy_n(values.begin() + std::ptrdiff_t(i * std::size_t(components)), components, out.begin() + std::ptrdiff_t(std::size_t(target) * std::size_t(components)));
        }
    }
    for (float v : out)
        if (!std::isfinite(v)) fail(path, what + ": a number that is not finite");
    return out;
}

/// Reads accessor \p index as floats (or normalised integers, as the spec allows them nearly everywhere
/// beside positions, normals and times; with KHR_mesh_quantization those too).
std::vector<float> readFloats(const std::string& path, const tinygltf::Model& m, int index, int components) {
    return readAccessor(path, m, index, components, Numbers::Normalized);
}

/// A vertex attribute (POSITION, NORMAL, TANGENT, TEXCOORD_n): floats or normalised integers, and with
/// KHR_mesh_quantization plain integers too (a node's transform then scales them, as the extension says)
std::vector<float> readVertexAttribute(const std::string& path, const tinygltf::Model& m, int index, int components) {
    const bool quantized = std::find(m.extensionsUsed.begin(), m.extensionsUsed.end(), "KHR_mesh_quantization") != m.extensionsUsed.end();
    return readAccessor(path, m, index, components, quantized ? Numbers::Integers : Numbers::Normalized);
}

/// The vertex attributes of a primitive beside its positions: TEXCOORD_0 and _1, TANGENT, COLOR_0.
void readAttributes(const std::string& path, const tinygltf::Model& model, const tinygltf::Primitive& prim, MeshData& data) {
    const std::size_t count = data.positions.size();
    auto attribute = [&](const char* name) {
        const auto found = prim.attributes.find(name);
        return found == prim.attributes.end() ? -1 : found->second;
    };
    auto check = [&](std::size_t n, const char* name) {
        if (n != count) fail(path, std::string("a primitive's ") + name + " and positions differ in count");
    };
    for (int set = 0; set < 2; ++set) {
        const int index = attribute(set == 0 ? "TEXCOORD_0" : "TEXCOORD_1");
        if (index < 0) continue;
        const std::vector<float> uv = readVertexAttribute(path, model, index, 2);
        for (std::size_t i = 0; i < uv.size(); i += 2) data.attributes.uv[set].emplace_back(uv[i], uv[i + 1]);
        check(data.attributes.uv[set].size(), set == 0 ? "TEXCOORD_0" : "TEXCOORD_1");
    }
    if (const int index = attribute("TANGENT"); index >= 0) {
        const std::vector<float> t = readVertexAttribute(path, model, index, 4);
        for (std::size_t i = 0; i < t.size(); i += 4) {
            const glm::vec3 xyz(t[i], t[i + 1], t[i + 2]);
            const float length = glm::length(xyz);
            data.attributes.tangents.emplace_back(length > 0 ? xyz / length : glm::vec3(1, 0, 0), t[i + 3] < 0 ? -1.0f : 1.0f);
        }
        check(data.attributes.tangents.size(), "TANGENT");
    }
    if (const int index = attribute("COLOR_0"); index >= 0) {
        const int components = tinygltf::GetNumComponentsInType(std::uint32_t(model.accessors.at(std::size_t(index)).type));
        if (components != 3 && components != 4) fail(path, "COLOR_0: expected 3 or 4 components");
        const std::vector<float> c = readFloats(path, model, index, components);
        for (std::size_t i = 0; i < c.size(); i += std::size_t(components))
            data.attributes.colors.emplace_back(c[i], c[i + 1], c[i + 2], components == 4 ? c[i + 3] : 1.0f);
        check(data.attributes.colors.size(), "COLOR_0");
    }
}

/// The encoded bytes of the images embedded in a glTF (buffer views, data: URIs), by image index; the
/// images in files of their own are left to the texture system.
struct EmbeddedImages {
    std::map<int, std::shared_ptr<const std::vector<unsigned char>>> bytes;
};

bool keepEmbeddedImage(tinygltf::Image* image, const int index, std::string*, std::string*, int, int, const unsigned char* data, int size,
                       void* user) {
    // A file's own image has its uri kept; buffer views and data: URIs have none
    if (image->uri.empty()) static_cast<EmbeddedImages*>(user)->bytes[index] = std::make_shared<std::vector<unsigned char>>(data, data + size);
    return true;
}

TextureWrap wrapOf(int mode) {
    if (mode == TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE) return TextureWrap::Clamp;
    if (mode == TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT) return TextureWrap::Mirror;
    return TextureWrap::Repeat;
}

/// The texture a material's texture info names (index, texCoord, KHR_texture_transform), or nullopt
/// when it names none. Files must exist (MissingInput); embedded images carry their bytes.
template <typename Info>
std::optional<TextureRef> textureOf(const std::string& path, const tinygltf::Model& model, const EmbeddedImages& embedded, const Info& info,
                                    TextureColorSpace space, const std::string& what) {
    if (info.index < 0) return std::nullopt;
    if (std::size_t(info.index) >= model.textures.size()) fail(path, what + " names texture " + std::to_string(info.index) + ", which does not exist");
    const tinygltf::Texture& texture = model.textures[std::size_t(info.index)];
    if (texture.source < 0 || std::size_t(texture.source) >= model.images.size()) fail(path, what + ": texture " + std::to_string(info.index) + " has no image");
    const tinygltf::Image& image = model.images[std::size_t(texture.source)];
    TextureRef ref;
    ref.colorSpace = space;
    ref.texCoord = info.texCoord;
    if (ref.texCoord < 0 || ref.texCoord > 1) fail(path, what + ": texCoord " + std::to_string(info.texCoord) + " (only sets 0 and 1 are read)");
    const std::string imageName = "image " + std::to_string(texture.source);
    if (!image.uri.empty()) {
        ref.path = resolveModelTexture(path, image.uri, imageName);
        ref.where = path + ": " + imageName + " '" + image.uri + "'";
    } else {
        const auto found = embedded.bytes.find(texture.source);
        if (found == embedded.bytes.end()) fail(path, imageName + " has no data");
        ref.bytes = found->second;
        const std::vector<unsigned char>& b = *ref.bytes;
        const bool jpeg = b.size() > 2 && b[0] == 0xFF && b[1] == 0xD8;
        ref.path = path + "#image" + std::to_string(texture.source) + (jpeg ? ".jpg" : ".png");
        ref.where = path + ": " + imageName;
    }
    if (texture.sampler >= 0 && std::size_t(texture.sampler) < model.samplers.size()) {
        ref.wrapS = wrapOf(model.samplers[std::size_t(texture.sampler)].wrapS);
        ref.wrapT = wrapOf(model.samplers[std::size_t(texture.sampler)].wrapT);
    }
    const auto transform = info.extensions.find("KHR_texture_transform");
    if (transform != info.extensions.end()) {
        const tinygltf::Value& t = transform->second;
        auto pair = [&](const char* key, glm::dvec2& out) {
            if (!t.Has(key)) return;
            const tinygltf::Value& v = t.Get(key);
            if (v.IsArray() && v.ArrayLen() == 2 && v.Get(0).IsNumber() && v.Get(1).IsNumber()) out = {v.Get(0).GetNumberAsDouble(), v.Get(1).GetNumberAsDouble()};
        };
        pair("offset", ref.transform.offset);
        pair("scale", ref.transform.scale);
        if (t.Has("rotation") && t.Get("rotation").IsNumber()) ref.transform.rotation = t.Get("rotation").GetNumberAsDouble();
        if (t.Has("texCoord") && t.Get("texCoord").IsInt()) ref.texCoord = std::clamp(t.Get("texCoord").GetNumberAsInt(), 0, 1);
    }
    return ref;
}

/// The textures of glTF material \p index, in the pbr kind's parameter names: base colour (its A the
/// alpha, as alphaMode says), metallic (B) and roughness (G) of the metal-roughness texture, emission,
/// and the normal map with its scale. Each texture multiplies its factor (the kind's parameter).
MaterialTextures gltfTextures(const std::string& path, const tinygltf::Model& model, const EmbeddedImages& embedded, int index) {
    const tinygltf::Material& material = model.materials[std::size_t(index)];
    const auto& pbr = material.pbrMetallicRoughness;
    const std::string what = "material " + std::to_string(index);
    MaterialTextures textures;
    const auto base = textureOf(path, model, embedded, pbr.baseColorTexture, TextureColorSpace::Srgb, what + " baseColorTexture");
    if (base) textures.params.push_back({"base_color", *base});
    if (auto mr = textureOf(path, model, embedded, pbr.metallicRoughnessTexture, TextureColorSpace::Linear, what + " metallicRoughnessTexture")) {
        mr->channel = 2;  // metallic is B
        textures.params.push_back({"metallic", *mr});
        mr->channel = 1;  // roughness G
        textures.params.push_back({"roughness", *mr});
    }
    if (auto emissive = textureOf(path, model, embedded, material.emissiveTexture, TextureColorSpace::Srgb, what + " emissiveTexture"))
        textures.params.push_back({"emission", *emissive});
    if (auto normal = textureOf(path, model, embedded, material.normalTexture, TextureColorSpace::Linear, what + " normalTexture"))
        textures.normalMap = NormalMap{*normal, material.normalTexture.scale};
    // Alpha: the base colour's A (factor x texture), used as alphaMode says
    Alpha& alpha = textures.alpha;
    alpha.mode = material.alphaMode == "MASK" ? AlphaMode::Mask : material.alphaMode == "BLEND" ? AlphaMode::Blend : AlphaMode::Opaque;
    alpha.cutoff = material.alphaCutoff;
    alpha.factor = pbr.baseColorFactor.size() == 4 ? pbr.baseColorFactor[3] : 1.0;
    if (base && alpha.mode != AlphaMode::Opaque) {
        alpha.texture = *base;
        alpha.texture->channel = 3;
    }
    return textures;
}

std::vector<unsigned> readIndices(const std::string& path, const tinygltf::Model& m, int index) {
    // Every index checked (std::vector::at threw std::out_of_range: an internal error, not a message)
    if (index < 0 || std::size_t(index) >= m.accessors.size()) fail(path, "accessor " + std::to_string(index) + " does not exist");
    const tinygltf::Accessor& a = m.accessors[std::size_t(index)];
    if (a.bufferView < 0 || std::size_t(a.bufferView) >= m.bufferViews.size()) fail(path, "accessor " + std::to_string(index) + " has no buffer view");
    const tinygltf::BufferView& view = m.bufferViews[std::size_t(a.bufferView)];
    const tinygltf::Buffer& buffer = bufferOf(path, m, view);
    const int size = a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE ? 1 : a.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ? 2 : 4;
    if (size == 4 && a.componentType != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT) fail(path, "accessor " + std::to_string(index) + ": indices must be unsigned integers");
    const std::size_t stride = view.byteStride ? view.byteStride : std::size_t(size), start = view.byteOffset + a.byteOffset;
    if (a.count > 0 && start + stride * (a.count - 1) + std::size_t(size) > buffer.data.size()) fail(path, "accessor " + std::to_string(index) + " reaches past its buffer");
    std::vector<unsigned> out(a.count);
    for (std::size_t i = 0; i < a.count; ++i) {
        std::uint32_t v = 0;
        std::memcpy(&v, buffer.data.data() + start + i * stride, std::size_t(size));
        out[i] = v;
    }
    return out;
}

/// A number of a material extension's object, or \p otherwise when the extension or the number is absent.
double extensionNumber(const tinygltf::Material& material, const char* extension, const char* key, double otherwise) {
    const auto found = material.extensions.find(extension);
    if (found == material.extensions.end() || !found->second.IsObject() || !found->second.Has(key)) return otherwise;
    const tinygltf::Value& value = found->second.Get(key);
    return value.IsNumber() && std::isfinite(value.GetNumberAsDouble()) ? value.GetNumberAsDouble() : otherwise;
}

/// A glTF material as keyray's pbr kind: the metallic-roughness factors, the emissive factor times
/// KHR_materials_emissive_strength, KHR_materials_transmission, KHR_materials_ior and doubleSided, each
/// clamped into the kind's range. Other extensions are ignored.
materials::Pbr pbrMaterial(const tinygltf::Material& material) {
    const auto& factors = material.pbrMetallicRoughness;
    auto unit = [](double v) { return std::isfinite(v) ? std::clamp(v, 0.0, 1.0) : 1.0; };
    auto rgb = [](const std::vector<double>& v, double otherwise) {
        if (v.size() < 3) return glm::dvec3(otherwise);
        glm::dvec3 c(v[0], v[1], v[2]);
        for (int k = 0; k < 3; ++k) c[k] = std::isfinite(c[k]) ? std::max(0.0, c[k]) : otherwise;
        return c;
    };
    materials::Pbr pbr;
    pbr.baseColor = ColorChannel(glm::min(rgb(factors.baseColorFactor, 1), glm::dvec3(1)));
    pbr.metallic = ScalarChannel(unit(factors.metallicFactor));
    pbr.roughness = ScalarChannel(unit(factors.roughnessFactor));
    pbr.emission = ColorChannel(glm::min(rgb(material.emissiveFactor, 0), glm::dvec3(1)));
    pbr.emissionStrength = ScalarChannel(std::clamp(extensionNumber(material, "KHR_materials_emissive_strength", "emissiveStrength", 1), 0.0, 1e9));
    pbr.transmission = ScalarChannel(unit(extensionNumber(material, "KHR_materials_transmission", "transmissionFactor", 0)));
    pbr.ior = ScalarChannel(std::clamp(extensionNumber(material, "KHR_materials_ior", "ior", 1.5), 1.0, 10.0));
    pbr.doubleSided = ScalarChannel(material.doubleSided ? 1.0 : 0.0);
    return pbr;
}

anim::Interpolation interpolationOf(const std::string& path, const std::string& name) {
    if (name == "STEP") return anim::Interpolation::Step;
    if (name == "LINEAR") return anim::Interpolation::Linear;
    if (name == "CUBICSPLINE") return anim::Interpolation::Hermite;
    fail(path, "unknown animation interpolation '" + name + "'");
}

/// Where the playing clip sits in the scene's timeline (ClipPlacement, with the clip's length)
struct ClipTiming {
    double offset = 0, speed = 1, length = 0;
    bool loop = false;
    anim::ChannelOptions options(anim::Interpolation kind) const {
        return {kind, anim::Extrapolation::Hold, loop ? anim::Extrapolation::Cycle : anim::Extrapolation::Hold};
    }
};

/// Moves a channel's keys into the scene's timeline: t -> offset + t / speed, slopes x speed. A looping
/// channel is first held from time 0 and up to the clip's end (step keys), so that every channel of the
/// clip repeats with the clip's period, not its own.
template <typename K>
void placeKeys(std::vector<K>& keys, const ClipTiming& timing) {
    if (timing.loop && !keys.empty()) {
        if (keys.front().time > 0) {
            K first = keys.front();
            first.time = 0;
            first.interpolation = anim::Interpolation::Step;
            keys.insert(keys.begin(), first);
        }
        if (keys.back().time < timing.length) {
            keys.back().interpolation = anim::Interpolation::Step;
            K last = keys.back();
            last.time = timing.length;
            keys.push_back(last);
        }
    }
    for (K& key : keys) {
        key.time = timing.offset + key.time / timing.speed;
        if (key.inTangent) *key.inTangent *= timing.speed;
        if (key.outTangent) *key.outTangent *= timing.speed;
    }
}

/// A vec3 channel from a sampler: CUBICSPLINE outputs are (in-tangent, value, out-tangent) triples, the
/// tangents per second, which keyray's Hermite keys take as they are (it scales them by the segment)
Vec3Channel vec3Channel(const std::string& path, const tinygltf::Model& m, const tinygltf::AnimationSampler& s, const ClipTiming& timing) {
    const std::vector<float> times = readFloats(path, m, s.input, 1), values = readFloats(path, m, s.output, 3);
    const anim::Interpolation kind = interpolationOf(path, s.interpolation);
    const std::size_t per = kind == anim::Interpolation::Hermite ? 3 : 1;
    if (values.size() != times.size() * 3 * per) fail(path, "an animation sampler's output does not match its input");
    std::vector<anim::Key<glm::dvec3>> keys;
    for (std::size_t k = 0; k < times.size(); ++k) {
        auto at = [&](std::size_t i) { return glm::dvec3(values[3 * i], values[3 * i + 1], values[3 * i + 2]); };
        anim::Key<glm::dvec3> key;
        key.time = times[k];
        if (per == 3) {
            key.inTangent = at(3 * k);
            key.value = at(3 * k + 1);
            key.outTangent = at(3 * k + 2);
        } else {
            key.value = at(k);
        }
        keys.push_back(key);
    }
    try {
        placeKeys(keys, timing);
        return Vec3Channel(keys, timing.options(kind));
    } catch (const anim::ChannelError& e) {
        fail(path, std::string("animation: ") + e.what());
    }
}

/// The morph weight channels of a sampler: one scalar channel per target (\p targets values per key,
/// CUBICSPLINE as (in-tangents, values, out-tangents) blocks of \p targets)
std::vector<ScalarChannel> weightChannels(const std::string& path, const tinygltf::Model& m, const tinygltf::AnimationSampler& s, std::size_t targets,
                                          const ClipTiming& timing) {
    const std::vector<float> times = readFloats(path, m, s.input, 1), values = readFloats(path, m, s.output, 1);
    const anim::Interpolation kind = interpolationOf(path, s.interpolation);
    const std::size_t per = kind == anim::Interpolation::Hermite ? 3 : 1;
    if (values.size() != times.size() * targets * per) fail(path, "a morph weights sampler's output does not match its input and the mesh's targets");
    std::vector<ScalarChannel> channels;
    for (std::size_t target = 0; target < targets; ++target) {
        std::vector<anim::Key<double>> keys;
        for (std::size_t k = 0; k < times.size(); ++k) {
            auto at = [&](std::size_t block) { return double(values[(k * per + block) * targets + target]); };
            anim::Key<double> key;
            key.time = times[k];
            key.value = at(per == 3 ? 1 : 0);
            if (per == 3) {
                key.inTangent = at(0);
                key.outTangent = at(2);
            }
            keys.push_back(key);
        }
        try {
            placeKeys(keys, timing);
            channels.emplace_back(keys, timing.options(kind));
        } catch (const anim::ChannelError& e) {
            fail(path, std::string("animation: ") + e.what());
        }
    }
    return channels;
}

QuatChannel quatChannel(const std::string& path, const tinygltf::Model& m, const tinygltf::AnimationSampler& s, const ClipTiming& timing) {
    const std::vector<float> times = readFloats(path, m, s.input, 1), values = readFloats(path, m, s.output, 4);
    const anim::Interpolation kind = interpolationOf(path, s.interpolation);
    const std::size_t per = kind == anim::Interpolation::Hermite ? 3 : 1;
    if (values.size() != times.size() * 4 * per) fail(path, "an animation sampler's output does not match its input");
    auto q = [&](std::size_t i) { return glm::dquat(values[4 * i + 3], values[4 * i], values[4 * i + 1], values[4 * i + 2]); };  // x y z w
    std::vector<anim::QuatKey> keys;
    for (std::size_t k = 0; k < times.size(); ++k) {
        anim::QuatKey key;
        key.time = times[k];
        key.value = q(per * k + per / 2);
        if (per == 3) {  // the spec's cubic Hermite of the components, normalised: exact in the channel
            key.inTangent = q(3 * k);
            key.outTangent = q(3 * k + 2);
        }
        keys.push_back(key);
    }
    try {
        placeKeys(keys, timing);
        return QuatChannel(keys, timing.options(kind));
    } catch (const anim::ChannelError& e) {
        fail(path, std::string("animation: ") + e.what());
    }
}

/// The morph targets of a primitive (POSITION, NORMAL, TANGENT displacements) and the mesh's default
/// weights, or null when it has none
std::shared_ptr<const MorphTargets> readMorphTargets(const std::string& path, const tinygltf::Model& model, const tinygltf::Mesh& mesh,
                                                     const tinygltf::Primitive& prim, std::size_t vertices, const std::string& where) {
    if (prim.targets.empty()) return nullptr;
    auto morph = std::make_shared<MorphTargets>();
    for (std::size_t k = 0; k < prim.targets.size(); ++k) {
        MorphTarget target;
        for (const auto& [name, accessor] : prim.targets[k]) {
            std::vector<glm::vec3>* list = name == "POSITION" ? &target.positions : name == "NORMAL" ? &target.normals : name == "TANGENT" ? &target.tangents : nullptr;
            if (!list) continue;  // other attributes (TEXCOORD_n, COLOR_n) do not move the surface
            const std::vector<float> xyz = readAccessor(path, model, accessor, 3, Numbers::Integers);
            for (std::size_t i = 0; i < xyz.size(); i += 3) list->emplace_back(xyz[i], xyz[i + 1], xyz[i + 2]);
            if (list->size() != vertices) fail(path, where + ".targets[" + std::to_string(k) + "]." + name + ": " + std::to_string(list->size()) +
                                                         " displacements for " + std::to_string(vertices) + " vertices");
        }
        morph->targets.push_back(std::move(target));
    }
    morph->defaultWeights.assign(morph->targets.size(), 0.0);
    if (!mesh.weights.empty()) {
        if (mesh.weights.size() != morph->targets.size()) fail(path, where + ": the mesh has " + std::to_string(mesh.weights.size()) + " weights for " +
                                                                     std::to_string(morph->targets.size()) + " morph targets");
        for (std::size_t k = 0; k < mesh.weights.size(); ++k)
            if (!std::isfinite(mesh.weights[k])) fail(path, where + ": a weight that is not finite");
        morph->defaultWeights = mesh.weights;
    }
    return morph;
}

/// JOINTS_n and WEIGHTS_n of a skinned primitive (sets 0 and 1: 4 or 8 influences), weights normalised
std::shared_ptr<const SkinWeights> readSkinWeights(const std::string& path, const tinygltf::Model& model, const tinygltf::Primitive& prim,
                                                   std::size_t vertices, std::size_t jointCount, const std::string& where) {
    auto weights = std::make_shared<SkinWeights>();
    const bool eight = prim.attributes.count("JOINTS_1") && prim.attributes.count("WEIGHTS_1");
    weights->influences = eight ? 8 : 4;
    std::vector<std::vector<float>> joints, amounts;
    for (int set = 0; set < (eight ? 2 : 1); ++set) {
        const auto j = prim.attributes.find("JOINTS_" + std::to_string(set)), w = prim.attributes.find("WEIGHTS_" + std::to_string(set));
        if (j == prim.attributes.end() || w == prim.attributes.end()) fail(path, where + ": a skinned primitive without JOINTS_0 and WEIGHTS_0");
        joints.push_back(readAccessor(path, model, j->second, 4, Numbers::Integers));
        amounts.push_back(readFloats(path, model, w->second, 4));
        if (joints.back().size() != vertices * 4 || amounts.back().size() != vertices * 4)
            fail(path, where + ": JOINTS_" + std::to_string(set) + " or WEIGHTS_" + std::to_string(set) + " and POSITION differ in count");
    }
    const auto n = std::size_t(weights->influences);
    weights->joints.resize(vertices * n);
    weights->weights.resize(vertices * n);
    for (std::size_t v = 0; v < vertices; ++v) {
        double total = 0;
        for (std::size_t k = 0; k < n; ++k) {
            const float joint = joints[k / 4][4 * v + k % 4], amount = amounts[k / 4][4 * v + k % 4];
            if (amount < 0) fail(path, where + ": vertex " + std::to_string(v) + " has a negative joint weight");
            if (amount > 0 && !(joint < float(jointCount)))
                fail(path, where + ": vertex " + std::to_string(v) + " names joint " + std::to_string(long(joint)) + " of a skin with " + std::to_string(jointCount));
            weights->joints[v * n + k] = amount > 0 ? std::uint16_t(joint) : 0;
            weights->weights[v * n + k] = amount;
            total += amount;
        }
        // Normalised (the spec asks exporters for sums of 1; rounding and quantised weights miss it)
        if (total > 0) for (std::size_t k = 0; k < n; ++k) weights->weights[v * n + k] = float(weights->weights[v * n + k] / total);
        else weights->weights[v * n] = 1;
    }
    return weights;
}

/// A skin's joints (as the objects of their nodes) and inverse bind matrices
std::shared_ptr<const Skin> readSkin(const std::string& path, const tinygltf::Model& model, int index, const std::map<int, int>& objectOfNode) {
    const std::string where = "skins[" + std::to_string(index) + "]";
    if (index < 0 || std::size_t(index) >= model.skins.size()) fail(path, where + " does not exist");
    const tinygltf::Skin& gltfSkin = model.skins[std::size_t(index)];
    auto skin = std::make_shared<Skin>();
    if (gltfSkin.joints.empty()) fail(path, where + ".joints: a skin without joints");
    if (gltfSkin.joints.size() > 65536) fail(path, where + ".joints: more than 65536 joints");
    for (std::size_t j = 0; j < gltfSkin.joints.size(); ++j) {
        const auto found = objectOfNode.find(gltfSkin.joints[j]);
        if (found == objectOfNode.end()) fail(path, where + ".joints[" + std::to_string(j) + "]: node " + std::to_string(gltfSkin.joints[j]) + " does not exist");
        skin->joints.push_back(found->second);
    }
    skin->inverseBind.assign(skin->joints.size(), glm::dmat4(1.0));
    if (gltfSkin.inverseBindMatrices >= 0) {
        const std::vector<float> m = readFloats(path, model, gltfSkin.inverseBindMatrices, 16);
        if (m.size() != 16 * skin->joints.size()) fail(path, where + ".inverseBindMatrices: " + std::to_string(m.size() / 16) + " matrices for " +
                                                        std::to_string(skin->joints.size()) + " joints");
        for (std::size_t j = 0; j < skin->joints.size(); ++j) skin->inverseBind[j] = glm::dmat4(glm::make_mat4(m.data() + 16 * j));
    }
    return skin;
}

/// The files a glTF file refers to (buffers, images), each resolved by resolveModelReference: inside the
/// model's folder tree, or the first refusal is kept (tinygltf's callbacks cannot throw through it)
struct ContainedFiles {
    std::string model;
    std::optional<Error> error;
};

/// tinygltf joins the model's folder and the URI: the URI again, for messages
std::string referenceOf(const ContainedFiles& files, const std::string& joined) {
    const std::string folder = fs::path(files.model).parent_path().string();
    return !folder.empty() && joined.rfind(folder + "/", 0) == 0 ? joined.substr(folder.size() + 1) : joined;
}

tinygltf::FsCallbacks containedFileSystem(ContainedFiles& files) {
    tinygltf::FsCallbacks callbacks{};
    callbacks.user_data = &files;
    callbacks.ExpandFilePath = [](const std::string& path, void*) { return path; };
    callbacks.FileExists = [](const std::string& path, void* data) {
        auto& state = *static_cast<ContainedFiles*>(data);
        if (state.error) return false;
        try {
            resolveModelReference(state.model, referenceOf(state, path), "file");
            return true;
        } catch (const Error& e) {
            state.error = e;
            return false;
        }
    };
    callbacks.ReadWholeFile = [](std::vector<unsigned char>* out, std::string* err, const std::string& path, void* data) {
        auto& state = *static_cast<ContainedFiles*>(data);
        try {
            const bool model = path == state.model;
            const std::string file = model ? path : resolveModelReference(state.model, referenceOf(state, path), "file");
            std::ifstream in(file, std::ios::binary);
            out->assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
            if (in.bad()) throw Error(ErrorKind::Io, file + ": read error");
            return true;
        } catch (const Error& e) {
            if (!state.error) state.error = e;
            if (err) *err = e.what();
            return false;
        }
    };
    callbacks.WriteWholeFile = [](std::string* err, const std::string&, const std::vector<unsigned char>&, void*) {
        if (err) *err = "keyray writes no glTF files";
        return false;
    };
    return callbacks;
}

/// Finds what tinygltf lets pass silently: a node's `translation`, `rotation`, `scale`, `matrix` or `weights`
/// with an element that is not a number (`["NaN", 0, 0]` is read as no translation at all). A small scan of
/// the JSON text, which tinygltf has already parsed (so it is well formed).
class NodeNumberScan {
public:
    NodeNumberScan(const std::string& path, const std::string& json) : path_(path), json_(json) {}

    void run() {
        space();
        if (peek() != '{') return;
        object([&](const std::string& key) {
            if (key != "nodes" || peek() != '[') return skip();
            array([&](std::size_t n) {
                if (peek() != '{') return skip();
                object([&](const std::string& property) {
                    const bool numeric = property == "translation" || property == "rotation" || property == "scale" || property == "matrix" ||
                                         property == "weights";
                    if (!numeric || peek() != '[') return skip();
                    array([&](std::size_t e) {
                        const std::size_t start = i_;
                        const bool number = peek() == '-' || (peek() >= '0' && peek() <= '9');
                        skip();
                        if (!number)
                            fail(path_, "nodes[" + std::to_string(n) + "]." + property + "[" + std::to_string(e) + "]: expected a number, got " +
                                            json_.substr(start, std::min<std::size_t>(i_ - start, 40)));
                    });
                });
            });
        });
    }

private:
    char peek() const { return i_ < json_.size() ? json_[i_] : '\0'; }
    void space() {
        while (i_ < json_.size() && (json_[i_] == ' ' || json_[i_] == '\n' || json_[i_] == '\r' || json_[i_] == '\t')) ++i_;
    }
    std::string string() {
        std::string out;
        for (++i_; i_ < json_.size() && json_[i_] != '"'; ++i_) {
            if (json_[i_] == '\\') ++i_;
            else out += json_[i_];
        }
        ++i_;
        return out;
    }
    template <typename F>
    void object(F&& member) {
        ++i_;
        for (space(); i_ < json_.size() && peek() != '}'; space()) {
            if (peek() == ',') { ++i_; space(); }
            if (peek() != '"') return;
            const std::string key = string();
            space();
            ++i_;  // ':'
            space();
            member(key);
        }
        ++i_;
        space();
    }
    template <typename F>
    void array(F&& element) {
        ++i_;
        std::size_t index = 0;
        for (space(); i_ < json_.size() && peek() != ']'; space()) {
            if (peek() == ',') { ++i_; space(); }
            element(index++);
        }
        ++i_;
        space();
    }
    void skip() {
        const char c = peek();
        if (c == '{') return object([&](const std::string&) { skip(); });
        if (c == '[') return array([&](std::size_t) { skip(); });
        if (c == '"') { string(); space(); return; }
        while (i_ < json_.size() && json_[i_] != ',' && json_[i_] != '}' && json_[i_] != ']') ++i_;
    }

    const std::string& path_;
    const std::string& json_;
    std::size_t i_ = 0;
};

/// The JSON text of a .gltf, or of a .glb's first chunk
std::string jsonText(const std::string& path, bool binary) {
    std::ifstream in(path, std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (!binary) return bytes;
    if (bytes.size() < 20) return {};
    std::uint32_t length = 0;
    std::memcpy(&length, bytes.data() + 12, 4);
    return bytes.substr(20, std::min<std::size_t>(length, bytes.size() - 20));
}

/// A message of tinygltf's, at most 200 characters (a broken data: URI is quoted whole otherwise)
std::string shortMessage(const std::string& message) {
    return message.size() <= 200 ? message : message.substr(0, 120) + "... (" + std::to_string(message.size()) + " characters)";
}

/// The extensions keyray reads (the others are ignored, with one warning each, or refused when required)
const std::vector<std::string>& supportedExtensions() {
    static const std::vector<std::string> names{"KHR_materials_emissive_strength", "KHR_materials_transmission", "KHR_materials_ior",
                                                "KHR_texture_transform", "KHR_mesh_quantization", "KHR_lights_punctual"};
    return names;
}

/// asset.version must be 2.x; an unsupported required extension is an error, an unsupported used one a warning
void checkVersionAndExtensions(const std::string& path, const tinygltf::Model& model, std::vector<std::string>* warnings) {
    const std::string& version = model.asset.version;
    if (version.size() < 2 || version[0] != '2' || version[1] != '.') fail(path, "asset.version: '" + shortMessage(version) + "' (keyray reads glTF 2.x)");
    auto supported = [](const std::string& name) {
        return std::find(supportedExtensions().begin(), supportedExtensions().end(), name) != supportedExtensions().end();
    };
    for (std::size_t i = 0; i < model.extensionsRequired.size(); ++i)
        if (!supported(model.extensionsRequired[i]))
            fail(path, "extensionsRequired[" + std::to_string(i) + "]: '" + shortMessage(model.extensionsRequired[i]) + "' is not supported");
    if (warnings)
        for (const std::string& name : model.extensionsUsed)
            if (!supported(name)) warnings->push_back(path + ": extension '" + shortMessage(name) + "' is not supported and is ignored");
}

/// The nodes to import: those under the file's `scene` (else its first scene; with no scenes, under every
/// root). A node with two parents, or a cycle, is an error naming the node.
std::vector<char> nodesInScene(const std::string& path, const tinygltf::Model& model) {
    const std::size_t count = model.nodes.size();
    std::vector<int> parents(count, -1);
    for (std::size_t n = 0; n < count; ++n)
        for (std::size_t c = 0; c < model.nodes[n].children.size(); ++c) {
            const int child = model.nodes[n].children[c];
            const std::string where = "nodes[" + std::to_string(n) + "].children[" + std::to_string(c) + "]";
            if (child < 0 || std::size_t(child) >= count) fail(path, where + ": node " + std::to_string(child) + " does not exist");
            if (parents[std::size_t(child)] >= 0) fail(path, where + ": node " + std::to_string(child) + " already has a parent (node " + std::to_string(parents[std::size_t(child)]) + ")");
            parents[std::size_t(child)] = int(n);
        }
    // Every node reaches a root unless it is on a cycle (each node has at most one parent now)
    for (std::size_t n = 0; n < count; ++n) {
        std::size_t steps = 0;
        for (int p = parents[n]; p >= 0; p = parents[std::size_t(p)])
            if (++steps > count) fail(path, "nodes[" + std::to_string(n) + "]: its parents form a cycle");
    }
    std::vector<int> roots;
    if (!model.scenes.empty()) {
        const int chosen = model.defaultScene >= 0 ? model.defaultScene : 0;
        if (std::size_t(chosen) >= model.scenes.size()) fail(path, "scene: scene " + std::to_string(chosen) + " does not exist");
        roots = model.scenes[std::size_t(chosen)].nodes;
        for (std::size_t r = 0; r < roots.size(); ++r)
            if (roots[r] < 0 || std::size_t(roots[r]) >= count || parents[std::size_t(roots[r])] >= 0)
                fail(path, "scenes[" + std::to_string(chosen) + "].nodes[" + std::to_string(r) + "]: node " + std::to_string(roots[r]) + " is not a root node");
    } else {
        for (std::size_t n = 0; n < count; ++n)
            if (parents[n] < 0) roots.push_back(int(n));
    }
    std::vector<char> in(count, 0);
    std::vector<int> stack(roots);
    while (!stack.empty()) {
        const int n = stack.back();
        stack.pop_back();
        in[std::size_t(n)] = 1;
        for (int child : model.nodes[std::size_t(n)].children) stack.push_back(child);
    }
    return in;
}

/// A primitive mode's name, for the warning about modes that are not imported
std::string modeName(int mode) {
    static const char* names[] = {"POINTS", "LINES", "LINE_LOOP", "LINE_STRIP"};
    return mode >= 0 && mode < 4 ? names[mode] : std::to_string(mode);
}

/// Triangle strips and fans as a triangle list (a strip's odd triangles turned to keep the winding)
std::vector<unsigned> triangleList(const std::vector<unsigned>& indices, int mode) {
    if (mode != TINYGLTF_MODE_TRIANGLE_STRIP && mode != TINYGLTF_MODE_TRIANGLE_FAN) return indices;
    std::vector<unsigned> out;
    for (std::size_t i = 2; i < indices.size(); ++i) {
        if (mode == TINYGLTF_MODE_TRIANGLE_FAN) out.insert(out.end(), {indices[0], indices[i - 1], indices[i]});
        else if (i % 2 == 0) out.insert(out.end(), {indices[i - 2], indices[i - 1], indices[i]});
        else out.insert(out.end(), {indices[i - 1], indices[i - 2], indices[i]});
    }
    return out;
}

/// The animation \p wanted names (its name, else its index; empty: the first; "none": none), or -1
int chooseClip(const std::string& path, const tinygltf::Model& model, const std::string& wanted) {
    if (wanted == "none" || (wanted.empty() && model.animations.empty())) return -1;
    if (wanted.empty()) return 0;
    for (std::size_t a = 0; a < model.animations.size(); ++a)
        if (model.animations[a].name == wanted) return int(a);
    if (!wanted.empty() && wanted.size() < 9 && std::all_of(wanted.begin(), wanted.end(), [](char c) { return c >= '0' && c <= '9'; })) {
        const int index = std::stoi(wanted);
        if (std::size_t(index) < model.animations.size()) return index;
    }
    std::string names;
    for (std::size_t a = 0; a < model.animations.size(); ++a)
        names += (a ? ", " : "") + (model.animations[a].name.empty() ? "animation " + std::to_string(a) + " (unnamed: choose it by its index)"
                                                                   : "'" + model.animations[a].name + "'");
    throw ClipError(path + ": no animation '" + wanted + "' (" + (names.empty() ? "the file has none" : "it has " + names) + ")");
}

/// Lumens per watt: the candela's definition (monochromatic 555 nm light), and what Blender's glTF importer
/// divides by in its default, physically based mode
constexpr double kLumensPerWatt = 683;

/// A number of a glTF file as text: an integer as one, else as it is
std::string numberText(double v) {
    if (v == std::floor(v) && std::fabs(v) < 1e15) return std::to_string(std::int64_t(v));
    std::ostringstream out;
    out << v;
    return out.str();
}

/// The light node \p n carries (its extensions.KHR_lights_punctual.light), or -1 when it carries none
int nodeLight(const std::string& path, const tinygltf::Model& model, std::size_t n) {
    const auto found = model.nodes[n].extensions.find("KHR_lights_punctual");
    if (found == model.nodes[n].extensions.end()) return -1;
    const std::string where = "nodes[" + std::to_string(n) + "].extensions.KHR_lights_punctual.light";
    const tinygltf::Value& extension = found->second;
    if (!extension.IsObject() || !extension.Has("light") || !extension.Get("light").IsNumber()) fail(path, where + ": expected the index of a light");
    const double index = extension.Get("light").GetNumberAsDouble();
    if (!(index >= 0 && index < double(model.lights.size()) && index == std::floor(index)))
        fail(path, where + ": light " + numberText(index) + " does not exist (the file has " + std::to_string(model.lights.size()) + ")");
    return int(index);
}

/// KHR_lights_punctual light \p index as a keyray light in its node's space (at the origin, pointing down
/// -Z), its photometric intensity (candela; lux for directional lights) turned into keyray's radiometric
/// units (W/sr; W/m^2) at 683 lm/W. Spot cones: the outer angle is keyray's half-angle, and the inner one
/// its blend, 1 - inner / outer (as Blender's importer does).
lights::LightKinds::Desc punctualLight(const std::string& path, const tinygltf::Model& model, int index) {
    const tinygltf::Light& light = model.lights[std::size_t(index)];
    const std::string where = "extensions.KHR_lights_punctual.lights[" + std::to_string(index) + "]";
    glm::dvec3 color(1);
    if (!light.color.empty()) {
        if (light.color.size() != 3) fail(path, where + ".color: expected 3 numbers, got " + std::to_string(light.color.size()));
        for (int c = 0; c < 3; ++c) {
            if (!(light.color[std::size_t(c)] >= 0) || !std::isfinite(light.color[std::size_t(c)])) fail(path, where + ".color: expected numbers >= 0");
            color[c] = light.color[std::size_t(c)];
        }
    }
    if (!(light.intensity >= 0) || !std::isfinite(light.intensity)) fail(path, where + ".intensity: expected a number >= 0");
    const double intensity = light.intensity / kLumensPerWatt;
    const glm::dvec3 down(0, 0, -1);
    if (light.type == "point") {
        lights::Point p;
        p.position = Vec3Channel(glm::dvec3(0));
        p.color = ColorChannel(color);
        p.intensity = ScalarChannel(intensity);
        return p;
    }
    if (light.type == "spot") {
        const double outer = light.spot.outerConeAngle, inner = light.spot.innerConeAngle;
        if (!(outer > 0 && outer <= pi<double> / 2 + 1e-9 && inner >= 0 && inner < outer))
            fail(path, where + ".spot: expected 0 <= innerConeAngle < outerConeAngle <= pi/2, got " + numberText(inner) + " and " + numberText(outer));
        lights::Spot s;
        s.position = Vec3Channel(glm::dvec3(0));
        s.direction = Vec3Channel(down);
        s.color = ColorChannel(color);
        s.intensity = ScalarChannel(intensity);
        s.angle = ScalarChannel(std::min(glm::degrees(outer), 90.0));
        s.blend = ScalarChannel(1 - inner / outer);
        return s;
    }
    if (light.type == "directional") {
        lights::Directional d;
        d.direction = Vec3Channel(down);
        d.color = ColorChannel(color);
        d.intensity = ScalarChannel(intensity);
        return d;
    }
    fail(path, where + ".type: '" + shortMessage(light.type) + "' is not a punctual light type (expected directional, point or spot)");
}

/// The lights the scene's nodes carry, each named after its node's object and carried by it; one warning
/// names the lights whose range is ignored
std::vector<LightDesc> punctualLights(const std::string& path, const tinygltf::Model& model, const std::vector<char>& inScene,
                                      const std::map<int, int>& objectOfNode, const std::vector<ObjectDesc>& objects, int firstIndex,
                                      std::vector<std::string>* warnings) {
    std::vector<LightDesc> out;
    std::vector<int> ranged;
    for (std::size_t n = 0; n < model.nodes.size(); ++n) {
        if (!inScene[n]) continue;
        const int index = nodeLight(path, model, n);
        if (index < 0) continue;
        LightDesc light;
        light.object = objectOfNode.at(int(n));
        light.name = objects[std::size_t(light.object - firstIndex)].name;
        light.kind = punctualLight(path, model, index);
        out.push_back(light);
        if (model.lights[std::size_t(index)].range > 0 && std::find(ranged.begin(), ranged.end(), index) == ranged.end()) ranged.push_back(index);
    }
    if (!ranged.empty() && warnings) {
        std::string names;
        for (int i : ranged) {
            const std::string& name = model.lights[std::size_t(i)].name;
            names += (names.empty() ? "" : ", ") + ("lights[" + std::to_string(i) + "]") + (name.empty() ? "" : " ('" + shortMessage(name) + "')");
        }
        warnings->push_back(path + ": KHR_lights_punctual: the range of " + names +
                            " is ignored (keyray's point and spot lights fall off as 1/d^2 with no cut-off)");
    }
    return out;
}

/// The file's cameras, each with the objects of the scene's nodes that carry it
std::vector<ModelCamera> modelCameras(const std::string& path, const tinygltf::Model& model, const std::vector<char>& inScene,
                                      const std::map<int, int>& objectOfNode) {
    std::vector<ModelCamera> out;
    for (std::size_t c = 0; c < model.cameras.size(); ++c) {
        const tinygltf::Camera& camera = model.cameras[c];
        ModelCamera m;
        m.name = camera.name.empty() ? "camera " + std::to_string(c) : camera.name;
        m.index = int(c);
        m.orthographic = camera.type == "orthographic";
        if (!m.orthographic) {
            const std::string where = "cameras[" + std::to_string(c) + "].perspective";
            m.yfov = camera.perspective.yfov;
            m.aspectRatio = camera.perspective.aspectRatio;
            if (!(m.yfov > 0 && m.yfov < pi<double>)) fail(path, where + ".yfov: expected an angle in (0, pi) radians, got " + numberText(m.yfov));
            if (!(m.aspectRatio >= 0) || !std::isfinite(m.aspectRatio)) fail(path, where + ".aspectRatio: expected a number > 0");
        }
        out.push_back(m);
    }
    for (std::size_t n = 0; n < model.nodes.size(); ++n) {
        const int camera = model.nodes[n].camera;
        if (camera < 0) continue;
        if (std::size_t(camera) >= out.size())
            fail(path, "nodes[" + std::to_string(n) + "].camera: camera " + std::to_string(camera) + " does not exist (the file has " + std::to_string(out.size()) + ")");
        if (inScene[n]) out[std::size_t(camera)].objects.push_back(objectOfNode.at(int(n)));
    }
    return out;
}

}  // namespace

std::vector<ObjectDesc> importGltf(const std::string& path, const std::string& prefix, int parentIndex, int firstIndex, const ClipPlacement& clip,
                                   std::vector<ClipInfo>* clips, std::vector<std::string>* warnings, std::vector<LightDesc>* lights,
                                   std::vector<ModelCamera>* cameras) {
    requireReadableFile(path);
    tinygltf::Model model;
    tinygltf::TinyGLTF reader;
    EmbeddedImages embedded;
    reader.SetImageLoader(keepEmbeddedImage, &embedded);  // images are decoded by the texture system, not here
    ContainedFiles files{path, std::nullopt};
    reader.SetFsCallbacks(containedFileSystem(files));
    std::string err, warn;
    const bool binary = fs::path(path).extension() == ".glb";
    // tinygltf reads an empty .glb with vector::at (std::out_of_range, found by fuzz_gltf): refused first,
    // and whatever else it throws is an answer about the file
    std::error_code ec;
    if (fs::file_size(path, ec) == 0 && !ec) fail(path, "is empty (0 bytes)");
    bool loaded = false;
    try {
        loaded = binary ? reader.LoadBinaryFromFile(&model, &err, &warn, path) : reader.LoadASCIIFromFile(&model, &err, &warn, path);
    } catch (const std::exception& e) {
        fail(path, std::string("cannot be read as glTF: ") + e.what());
    }
    if (files.error) throw *files.error;  // a buffer or image outside the model's folder, missing or unreadable
    if (!loaded) fail(path, err.empty() ? "cannot be read as glTF" : shortMessage(err.substr(0, err.find('\n'))));
    checkVersionAndExtensions(path, model, warnings);
    NodeNumberScan(path, jsonText(path, binary)).run();
    const std::vector<char> inScene = nodesInScene(path, model);

    std::vector<ObjectDesc> objects;
    std::map<int, int> objectOfNode;  // glTF node -> index into the scene's objects
    std::map<int, std::vector<std::shared_ptr<const MeshData>>> meshCache;
    struct DeformingPart {
        std::size_t object;  // into objects
        int node, mesh;
        std::size_t primitive;
    };
    std::vector<DeformingPart> deforming;  // primitives with morph targets or a skin
    std::vector<int> skippedModes;  // primitive modes that are not surfaces, warned about once
    // Nodes of the scene in order; parents resolved after
    for (std::size_t n = 0; n < model.nodes.size(); ++n) {
        if (!inScene[n]) continue;
        const tinygltf::Node& node = model.nodes[n];
        ObjectDesc o;
        o.name = prefix + "/" + (node.name.empty() ? "node" + std::to_string(n) : node.name);
        o.shape.kind = shapes::Empty{};
        glm::dvec3 t(0), s(1);
        glm::dquat r(1, 0, 0, 0);
        if (node.matrix.size() == 16) {
            glm::dmat4 m = glm::make_mat4(node.matrix.data());
            glm::dvec3 skew;
            glm::dvec4 perspective;
            glm::decompose(m, s, r, t, skew, perspective);
        } else {
            if (node.translation.size() == 3) t = glm::dvec3(node.translation[0], node.translation[1], node.translation[2]);
            if (node.rotation.size() == 4) r = glm::dquat(node.rotation[3], node.rotation[0], node.rotation[1], node.rotation[2]);
            if (node.scale.size() == 3) s = glm::dvec3(node.scale[0], node.scale[1], node.scale[2]);
        }
        // A rotation of length 0 (or a matrix that does not decompose) made QuatChannel throw its own
        // error through the import (found by fuzz_gltf): the node is named instead
        try {
            o.position = Vec3Channel(t);
            o.orientation = QuatChannel(r);
            o.scale = Vec3Channel(s);
        } catch (const anim::ChannelError& e) {
            fail(path, "nodes[" + std::to_string(n) + "]." + (node.matrix.size() == 16 ? "matrix" : node.rotation.size() == 4 ? "rotation" : "scale") + ": " + e.what());
        }
        objectOfNode[int(n)] = firstIndex + int(objects.size());
        objects.push_back(o);
        if (node.mesh < 0) continue;
        if (std::size_t(node.mesh) >= model.meshes.size()) fail(path, "node " + std::to_string(n) + " names mesh " + std::to_string(node.mesh) + ", which does not exist");
        // One child object per primitive, each with its mesh and base colour
        const tinygltf::Mesh& mesh = model.meshes[std::size_t(node.mesh)];
        auto& built = meshCache[node.mesh];
        for (std::size_t p = 0; p < mesh.primitives.size(); ++p) {
            const tinygltf::Primitive& prim = mesh.primitives[p];
            if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != TINYGLTF_MODE_TRIANGLE_STRIP && prim.mode != TINYGLTF_MODE_TRIANGLE_FAN &&
                prim.mode != -1) {
                // Points and lines are not surfaces
                if (std::find(skippedModes.begin(), skippedModes.end(), prim.mode) == skippedModes.end()) skippedModes.push_back(prim.mode);
                continue;
            }
            if (built.size() <= p) {
                auto data = std::make_shared<MeshData>();
                const auto position = prim.attributes.find("POSITION");
                if (position == prim.attributes.end()) fail(path, "mesh " + std::to_string(node.mesh) + " has a primitive without positions");
                const std::vector<float> xyz = readVertexAttribute(path, model, position->second, 3);
                for (std::size_t i = 0; i < xyz.size(); i += 3) data->positions.emplace_back(xyz[i], xyz[i + 1], xyz[i + 2]);
                const auto normal = prim.attributes.find("NORMAL");
                if (normal != prim.attributes.end()) {
                    const std::vector<float> n3 = readVertexAttribute(path, model, normal->second, 3);
                    for (std::size_t i = 0; i < n3.size(); i += 3) data->normals.push_back(glm::normalize(glm::vec3(n3[i], n3[i + 1], n3[i + 2])));
                    if (data->normals.size() != data->positions.size()) fail(path, "a primitive's normals and positions differ in count");
                }
                readAttributes(path, model, prim, *data);
                if (prim.indices >= 0) data->indices = readIndices(path, model, prim.indices);
                else for (unsigned i = 0; i < data->positions.size(); ++i) data->indices.push_back(i);
                data->indices = triangleList(data->indices, prim.mode);
                for (unsigned i : data->indices)
                    if (i >= data->positions.size()) fail(path, "mesh " + std::to_string(node.mesh) + ": index " + std::to_string(i) + " is out of range");
                if (data->indices.size() % 3) fail(path, "mesh " + std::to_string(node.mesh) + ": the index count is not a multiple of 3");
                built.resize(p + 1);
                built[p] = data;
            }
            ObjectDesc part;
            part.name = o.name + (mesh.primitives.size() > 1 ? "#" + std::to_string(p) : "#mesh");
            shapes::Mesh shape;
            shape.file = path + "#" + std::to_string(node.mesh) + "." + std::to_string(p);
            shape.mesh = built[p];
            part.shape.kind = shape;
            part.parent = objectOfNode[int(n)];
            // A primitive without a material gets the spec's default one (tinygltf's Material defaults)
            const bool hasMaterial = prim.material >= 0 && std::size_t(prim.material) < model.materials.size();
            part.material.kind = pbrMaterial(hasMaterial ? model.materials[std::size_t(prim.material)] : tinygltf::Material());
            if (hasMaterial) part.material.textures = gltfTextures(path, model, embedded, prim.material);
            if (!prim.targets.empty() || node.skin >= 0) deforming.push_back({objects.size(), int(n), node.mesh, p});
            objects.push_back(part);
        }
    }
    if (!skippedModes.empty() && warnings) {
        std::string names;
        for (int mode : skippedModes) names += (names.empty() ? "" : ", ") + modeName(mode);
        warnings->push_back(path + ": primitives of mode " + names + " are not surfaces and were not imported");
    }
    for (std::size_t n = 0; n < model.nodes.size(); ++n)
        if (inScene[n])
            for (int child : model.nodes[n].children) objects[std::size_t(objectOfNode[child] - firstIndex)].parent = objectOfNode[int(n)];
    for (std::size_t n = 0; n < model.nodes.size(); ++n) {
        if (!inScene[n]) continue;
        ObjectDesc& o = objects[std::size_t(objectOfNode[int(n)] - firstIndex)];
        if (o.parent < 0) o.parent = parentIndex;
    }
    // KHR_lights_punctual lights and cameras, carried by their nodes' objects
    std::vector<LightDesc> carried = punctualLights(path, model, inScene, objectOfNode, objects, firstIndex, warnings);
    if (lights) *lights = std::move(carried);
    std::vector<ModelCamera> fileCameras = modelCameras(path, model, inScene, objectOfNode);
    if (cameras) *cameras = std::move(fileCameras);
    std::map<int, std::vector<ScalarChannel>> nodeWeights;  // animated morph weights by node
    // The clips and their lengths; only the chosen one plays, each of its channels on its node's object
    std::vector<ClipInfo> infos;
    for (std::size_t a = 0; a < model.animations.size(); ++a) {
        ClipInfo info;
        info.name = model.animations[a].name.empty() ? "animation " + std::to_string(a) : model.animations[a].name;
        for (const tinygltf::AnimationSampler& sampler : model.animations[a].samplers)
            for (float t : readFloats(path, model, sampler.input, 1)) info.length = std::max(info.length, double(t));
        infos.push_back(info);
    }
    const int playing = chooseClip(path, model, clip.animation);
    if (playing >= 0) infos[std::size_t(playing)].playing = true;
    if (!(clip.speed > 0) || !std::isfinite(clip.speed) || !std::isfinite(clip.offset)) fail(path, "a clip's speed must be above 0 and its offset finite");
    const ClipTiming timing{clip.offset, clip.speed, playing >= 0 ? infos[std::size_t(playing)].length : 0, clip.loop};
    if (clips) *clips = infos;
    for (std::size_t a = 0; a < model.animations.size(); ++a) {
        if (int(a) != playing) continue;
        const tinygltf::Animation& animation = model.animations[a];
        for (const tinygltf::AnimationChannel& channel : animation.channels) {
            if (channel.sampler < 0 || std::size_t(channel.sampler) >= animation.samplers.size()) fail(path, "an animation channel names a sampler that does not exist");
            if (channel.target_node < 0 || std::size_t(channel.target_node) >= model.nodes.size())
                fail(path, "animations[" + std::to_string(a) + "]: a channel targets node " + std::to_string(channel.target_node) + ", which does not exist");
            if (!inScene[std::size_t(channel.target_node)]) continue;  // a node of another scene
            ObjectDesc& o = objects[std::size_t(objectOfNode[channel.target_node] - firstIndex)];
            const tinygltf::AnimationSampler& sampler = animation.samplers[std::size_t(channel.sampler)];
            if (channel.target_path == "translation") o.position = vec3Channel(path, model, sampler, timing);
            else if (channel.target_path == "scale") o.scale = vec3Channel(path, model, sampler, timing);
            else if (channel.target_path == "rotation") o.orientation = quatChannel(path, model, sampler, timing);
            else if (channel.target_path == "weights") {
                const tinygltf::Node& node = model.nodes[std::size_t(channel.target_node)];
                std::size_t targets = 0;
                if (node.mesh >= 0 && std::size_t(node.mesh) < model.meshes.size())
                    for (const tinygltf::Primitive& prim : model.meshes[std::size_t(node.mesh)].primitives) targets = std::max(targets, prim.targets.size());
                if (targets == 0) fail(path, "an animation of morph weights targets node " + std::to_string(channel.target_node) + ", whose mesh has no morph targets");
                nodeWeights[channel.target_node] = weightChannels(path, model, sampler, targets, timing);
            }
        }
    }

    // Deforming primitives: morph targets and skins, shared where nothing of a node's own animates them
    std::map<int, std::shared_ptr<const Skin>> skins;
    std::map<std::tuple<int, std::size_t, int>, std::shared_ptr<const Deformer>> shared;
    for (const DeformingPart& d : deforming) {
        const tinygltf::Node& node = model.nodes[std::size_t(d.node)];
        const tinygltf::Mesh& mesh = model.meshes[std::size_t(d.mesh)];
        const tinygltf::Primitive& prim = mesh.primitives[d.primitive];
        const std::string where = "meshes[" + std::to_string(d.mesh) + "].primitives[" + std::to_string(d.primitive) + "]";
        ObjectDesc& part = objects[d.object];
        const auto animated = nodeWeights.find(d.node);
        const bool own = animated != nodeWeights.end() || !node.weights.empty();
        const auto key = std::make_tuple(d.mesh, d.primitive, node.skin);
        if (!own && shared.count(key)) {
            part.deformer = shared[key];
            continue;
        }
        auto deformer = std::make_shared<Deformer>();
        deformer->base = part.shape.mesh();
        const std::size_t vertices = deformer->base->positions.size();
        deformer->morph = readMorphTargets(path, model, mesh, prim, vertices, where);
        if (deformer->morph) {
            const std::size_t targets = deformer->morph->targets.size();
            if (animated != nodeWeights.end()) {
                deformer->weights.assign(animated->second.begin(), animated->second.begin() + std::ptrdiff_t(std::min(targets, animated->second.size())));
                deformer->weights.resize(targets, ScalarChannel(0.0));
            } else if (!node.weights.empty()) {
                if (node.weights.size() != targets) fail(path, "nodes[" + std::to_string(d.node) + "].weights: " + std::to_string(node.weights.size()) +
                                                                " weights for " + std::to_string(targets) + " morph targets");
                for (double w : node.weights) {
                    if (!std::isfinite(w)) fail(path, "nodes[" + std::to_string(d.node) + "].weights: a weight that is not finite");
                    deformer->weights.emplace_back(w);
                }
            }
        }
        if (node.skin >= 0) {
            auto& skin = skins[node.skin];
            if (!skin) skin = readSkin(path, model, node.skin, objectOfNode);
            deformer->skin = skin;
            deformer->skinWeights = readSkinWeights(path, model, prim, vertices, skin->joints.size(), where);
            deformer->space = parentIndex;  // the joints place the mesh, in the import root's space
        }
        if (!deformer->morph && !deformer->skin) continue;
        checkDeformer(*deformer, std::size_t(firstIndex) + objects.size(), path + ": " + where);
        part.deformer = deformer;
        if (!own) shared[key] = deformer;
    }
    return objects;
}

}  // namespace keyray::scene
