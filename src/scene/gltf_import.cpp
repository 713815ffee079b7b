#include <keyray/scene/gltf_import.hpp>

#include <keyray/core/error.hpp>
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
        const std::vector<float> uv = readFloats(path, model, index, 2);
        for (std::size_t i = 0; i < uv.size(); i += 2) data.attributes.uv[set].emplace_back(uv[i], uv[i + 1]);
        check(data.attributes.uv[set].size(), set == 0 ? "TEXCOORD_0" : "TEXCOORD_1");
    }
    if (const int index = attribute("TANGENT"); index >= 0) {
        const std::vector<float> t = readFloats(path, model, index, 4);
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

/// A vec3 channel from a sampler: CUBICSPLINE outputs are (in-tangent, value, out-tangent) triples, the
/// tangents per second, which keyray's Hermite keys take as they are (it scales them by the segment)
Vec3Channel vec3Channel(const std::string& path, const tinygltf::Model& m, const tinygltf::AnimationSampler& s) {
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
        return Vec3Channel(keys, {kind, anim::Extrapolation::Hold, anim::Extrapolation::Hold});
    } catch (const anim::ChannelError& e) {
        fail(path, std::string("animation: ") + e.what());
    }
}

/// The morph weight channels of a sampler: one scalar channel per target (\p targets values per key,
/// CUBICSPLINE as (in-tangents, values, out-tangents) blocks of \p targets)
std::vector<ScalarChannel> weightChannels(const std::string& path, const tinygltf::Model& m, const tinygltf::AnimationSampler& s, std::size_t targets) {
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
            channels.emplace_back(keys, anim::ChannelOptions{kind, anim::Extrapolation::Hold, anim::Extrapolation::Hold});
        } catch (const anim::ChannelError& e) {
            fail(path, std::string("animation: ") + e.what());
        }
    }
    return channels;
}

QuatChannel quatChannel(const std::string& path, const tinygltf::Model& m, const tinygltf::AnimationSampler& s) {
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
        return QuatChannel(keys, {kind, anim::Extrapolation::Hold, anim::Extrapolation::Hold});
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

}  // namespace

std::vector<ObjectDesc> importGltf(const std::string& path, const std::string& prefix, int parentIndex, int firstIndex) {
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
    if (!loaded) fail(path, err.empty() ? "cannot be read as glTF" : err.substr(0, err.find('\n')));

    std::vector<ObjectDesc> objects;
    std::map<int, int> objectOfNode;  // glTF node -> index into the scene's objects
    std::map<int, std::vector<std::shared_ptr<const MeshData>>> meshCache;
    struct DeformingPart {
        std::size_t object;  // into objects
        int node, mesh;
        std::size_t primitive;
    };
    std::vector<DeformingPart> deforming;  // primitives with morph targets or a skin
    // Nodes in order; parents resolved after
    for (std::size_t n = 0; n < model.nodes.size(); ++n) {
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
            fail(path, "node " + std::to_string(n) + ": " + e.what());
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
            if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != -1) continue;  // points and lines are not surfaces
            if (built.size() <= p) {
                auto data = std::make_shared<MeshData>();
                const auto position = prim.attributes.find("POSITION");
                if (position == prim.attributes.end()) fail(path, "mesh " + std::to_string(node.mesh) + " has a primitive without positions");
                const std::vector<float> xyz = readFloats(path, model, position->second, 3);
                for (std::size_t i = 0; i < xyz.size(); i += 3) data->positions.emplace_back(xyz[i], xyz[i + 1], xyz[i + 2]);
                const auto normal = prim.attributes.find("NORMAL");
                if (normal != prim.attributes.end()) {
                    const std::vector<float> n3 = readFloats(path, model, normal->second, 3);
                    for (std::size_t i = 0; i < n3.size(); i += 3) data->normals.push_back(glm::normalize(glm::vec3(n3[i], n3[i + 1], n3[i + 2])));
                    if (data->normals.size() != data->positions.size()) fail(path, "a primitive's normals and positions differ in count");
                }
                readAttributes(path, model, prim, *data);
                if (prim.indices >= 0) data->indices = readIndices(path, model, prim.indices);
                else for (unsigned i = 0; i < data->positions.size(); ++i) data->indices.push_back(i);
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
    for (std::size_t n = 0; n < model.nodes.size(); ++n)
        for (int child : model.nodes[n].children) {
            if (child < 0 || std::size_t(child) >= model.nodes.size()) fail(path, "node " + std::to_string(n) + " names child " + std::to_string(child) + ", which does not exist");
            objects[std::size_t(objectOfNode[child] - firstIndex)].parent = objectOfNode[int(n)];
        }
    for (std::size_t n = 0; n < model.nodes.size(); ++n) {
        ObjectDesc& o = objects[std::size_t(objectOfNode[int(n)] - firstIndex)];
        if (o.parent < 0) o.parent = parentIndex;
    }
    std::map<int, std::vector<ScalarChannel>> nodeWeights;  // animated morph weights by node
    // Animations: every channel of every animation, on its node's object
    for (const tinygltf::Animation& animation : model.animations)
        for (const tinygltf::AnimationChannel& channel : animation.channels) {
            if (channel.sampler < 0 || std::size_t(channel.sampler) >= animation.samplers.size()) fail(path, "an animation channel names a sampler that does not exist");
            if (!objectOfNode.count(channel.target_node)) fail(path, "an animation channel targets a node that does not exist");
            ObjectDesc& o = objects[std::size_t(objectOfNode[channel.target_node] - firstIndex)];
            const tinygltf::AnimationSampler& sampler = animation.samplers[std::size_t(channel.sampler)];
            if (channel.target_path == "translation") o.position = vec3Channel(path, model, sampler);
            else if (channel.target_path == "scale") o.scale = vec3Channel(path, model, sampler);
            else if (channel.target_path == "rotation") o.orientation = quatChannel(path, model, sampler);
            else if (channel.target_path == "weights") {
                const tinygltf::Node& node = model.nodes[std::size_t(channel.target_node)];
                std::size_t targets = 0;
                if (node.mesh >= 0 && std::size_t(node.mesh) < model.meshes.size())
                    for (const tinygltf::Primitive& prim : model.meshes[std::size_t(node.mesh)].primitives) targets = std::max(targets, prim.targets.size());
                if (targets == 0) fail(path, "an animation of morph weights targets node " + std::to_string(channel.target_node) + ", whose mesh has no morph targets");
                nodeWeights[channel.target_node] = weightChannels(path, model, sampler, targets);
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
