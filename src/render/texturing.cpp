#include <keyray/render/texturing.hpp>

#include <keyray/core/color.hpp>
#include <keyray/core/error.hpp>
#include <keyray/render/render_scene.hpp>

#include <glm/geometric.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

namespace keyray::render {
namespace {

io::TextureWrap ioWrap(scene::TextureWrap wrap) {
    switch (wrap) {
    case scene::TextureWrap::Repeat: return io::TextureWrap::Repeat;
    case scene::TextureWrap::Clamp: return io::TextureWrap::Clamp;
    case scene::TextureWrap::Mirror: return io::TextureWrap::Mirror;
    case scene::TextureWrap::Black: return io::TextureWrap::Black;
    }
    return io::TextureWrap::Repeat;
}

bool finite(float v) { return std::isfinite(v); }

/// The index of kind K's texture slot named \p name, or -1.
template <typename K>
int slotIndex(const std::string& name) {
    int index = -1, i = 0;
    scene::forEachTextureSlot<K>([&](const auto& slot) {
        if (index < 0 && slot.name == name) index = i;
        ++i;
    });
    return index;
}

/// Multiplies slot \p slot of \p state by \p value (rgb for colours, channel \p channel for numbers).
template <typename K, typename S>
void scaleSlot(S& state, int slot, const glm::vec4& value, int channel) {
    int i = 0;
    scene::forEachTextureSlot<K>([&](const auto& s) {
        if (i++ != slot) return;
        auto& member = state.*s.member;
        using T = std::decay_t<decltype(member)>;
        if constexpr (std::is_same_v<T, double>) member *= double(value[channel]);
        else member *= glm::dvec3(value.r, value.g, value.b);
    });
}

}  // namespace

void generateTangents(shapes::TriangleMesh& mesh) {
    shapes::VertexAttributes& a = mesh.attributes;
    if (a.uv[0].size() != mesh.positions.size() || !a.tangents.empty()) return;
    const std::size_t triangles = mesh.triangleCount();
    // Each triangle's handedness: whether (dp/du, -dp/dv, face normal) is right-handed
    std::vector<TriangleDerivatives> derivatives(triangles);
    std::vector<signed char> handedness(triangles);
    for (std::size_t t = 0; t < triangles; ++t) {
        const unsigned* v = &mesh.indices[3 * t];
        derivatives[t] = triangleDerivatives(mesh.positions[v[0]], mesh.positions[v[1]], mesh.positions[v[2]], a.uv[0][v[0]], a.uv[0][v[1]],
                                             a.uv[0][v[2]]);
        const glm::vec3 n = glm::cross(mesh.positions[v[1]] - mesh.positions[v[0]], mesh.positions[v[2]] - mesh.positions[v[0]]);
        handedness[t] = glm::dot(glm::cross(n, derivatives[t].dpdu), -derivatives[t].dpdv) < 0 ? -1 : 1;
    }
    // Split the vertices that both handednesses share: the left-handed triangles get a copy
    std::vector<unsigned char> seen(mesh.positions.size(), 0);  // bit 1: right-handed use, bit 2: left-handed
    for (std::size_t t = 0; t < triangles; ++t)
        for (int k = 0; k < 3; ++k) seen[mesh.indices[3 * t + std::size_t(k)]] |= static_cast<unsigned char>(handedness[t] > 0 ? 1 : 2);
    std::vector<unsigned> copyOf(mesh.positions.size(), ~0u);
    for (std::size_t t = 0; t < triangles; ++t) {
        if (handedness[t] > 0) continue;
        for (int k = 0; k < 3; ++k) {
            unsigned& index = mesh.indices[3 * t + std::size_t(k)];
            if (seen[index] != 3) continue;
            if (copyOf[index] == ~0u) {
                copyOf[index] = unsigned(mesh.positions.size());
                mesh.positions.push_back(mesh.positions[index]);
                mesh.normals.push_back(mesh.normals[index]);
                a.appendFrom(a, index);  // push_back of an element of the same vector is safe
            }
            index = copyOf[index];
        }
    }
    // Accumulate dp/du per vertex, weighted by the corner's angle; orthogonalise against the normal
    std::vector<glm::vec3> sum(mesh.positions.size(), glm::vec3(0));
    std::vector<signed char> sign(mesh.positions.size(), 1);
    for (std::size_t t = 0; t < triangles; ++t) {
        const unsigned* v = &mesh.indices[3 * t];
        for (int k = 0; k < 3; ++k) {
            const glm::vec3 e1 = mesh.positions[v[(k + 1) % 3]] - mesh.positions[v[k]], e2 = mesh.positions[v[(k + 2) % 3]] - mesh.positions[v[k]];
            const float lengths = glm::length(e1) * glm::length(e2);
            const float angle = lengths > 0 ? std::acos(std::clamp(glm::dot(e1, e2) / lengths, -1.0f, 1.0f)) : 0.0f;
            sum[v[k]] += angle * derivatives[t].dpdu;
            sign[v[k]] = handedness[t];
        }
    }
    a.tangents.resize(mesh.positions.size());
    for (std::size_t i = 0; i < mesh.positions.size(); ++i) {
        const glm::vec3 n = mesh.normals[i];
        glm::vec3 t = sum[i] - n * glm::dot(n, sum[i]);
        if (!(glm::dot(t, t) > 1e-20f)) {
            // No UV gradient here: any tangent perpendicular to the normal
            t = std::fabs(n.x) > 0.9f ? glm::cross(n, glm::vec3(0, 1, 0)) : glm::cross(n, glm::vec3(1, 0, 0));
        }
        a.tangents[i] = glm::vec4(glm::normalize(t), float(sign[i]));
    }
}

TriangleDerivatives triangleDerivatives(const glm::vec3& p0, const glm::vec3& p1, const glm::vec3& p2, const glm::vec2& uv0,
                                        const glm::vec2& uv1, const glm::vec2& uv2) {
    const glm::vec2 duv02 = uv0 - uv2, duv12 = uv1 - uv2;
    const glm::vec3 dp02 = p0 - p2, dp12 = p1 - p2;
    const float determinant = duv02.x * duv12.y - duv02.y * duv12.x;
    TriangleDerivatives d;
    if (!(std::fabs(determinant) > 1e-12f)) return d;
    const float inverse = 1 / determinant;
    d.dpdu = (duv12.y * dp02 - duv02.y * dp12) * inverse;
    d.dpdv = (duv02.x * dp12 - duv12.x * dp02) * inverse;
    if (!finite(d.dpdu.x + d.dpdu.y + d.dpdu.z + d.dpdv.x + d.dpdv.y + d.dpdv.z)) return {};
    return d;
}

UvDerivatives uvDerivatives(const glm::vec3& dpdu, const glm::vec3& dpdv, const glm::vec3& dpdx, const glm::vec3& dpdy) {
    const float ata00 = glm::dot(dpdu, dpdu), ata01 = glm::dot(dpdu, dpdv), ata11 = glm::dot(dpdv, dpdv);
    const float determinant = ata00 * ata11 - ata01 * ata01;
    UvDerivatives d;
    if (!(determinant > 0) || !finite(determinant)) return d;
    const float inverse = 1 / determinant;
    const float atb0x = glm::dot(dpdu, dpdx), atb1x = glm::dot(dpdv, dpdx);
    const float atb0y = glm::dot(dpdu, dpdy), atb1y = glm::dot(dpdv, dpdy);
    auto clamp = [](float v) { return finite(v) ? std::clamp(v, -1e8f, 1e8f) : 0.0f; };
    d.dudx = clamp((ata11 * atb0x - ata01 * atb1x) * inverse);
    d.dvdx = clamp((ata00 * atb1x - ata01 * atb0x) * inverse);
    d.dudy = clamp((ata11 * atb0y - ata01 * atb1y) * inverse);
    d.dvdy = clamp((ata00 * atb1y - ata01 * atb0y) * inverse);
    return d;
}

CameraFootprint::CameraFootprint(const glm::vec3& origin, float pixelAngle, int spp)
    : origin_(origin), spread_(pixelAngle * std::max(0.125f, 1 / std::sqrt(float(std::max(spp, 1))))) {}

void CameraFootprint::at(const glm::vec3& p, const glm::vec3& n, glm::vec3& dpdx, glm::vec3& dpdy) const {
    dpdx = dpdy = glm::vec3(0);
    const glm::vec3 toP = p - origin_;
    const float distance = glm::length(toP);
    if (!(distance > 0) || !finite(distance)) return;
    // A frame about the ray to p: the two differential rays leave the pinhole spread_ apart at unit
    // distance, and meet the tangent plane of the hit
    const glm::vec3 w = toP / distance;
    const glm::vec3 a = glm::normalize(std::fabs(w.x) > 0.9f ? glm::cross(w, glm::vec3(0, 1, 0)) : glm::cross(w, glm::vec3(1, 0, 0)));
    const glm::vec3 b = glm::cross(w, a);
    const float planeDistance = glm::dot(n, toP);
    auto offset = [&](const glm::vec3& axis) {
        const glm::vec3 direction = w + spread_ * axis;
        const float cosine = glm::dot(n, direction);
        // At grazing angles the plane is met far away: limit the footprint to a hundred times its size
        // seen head-on
        if (std::fabs(cosine) < 1e-2f * glm::length(direction)) return axis * (100 * spread_ * distance);
        return origin_ + direction * (planeDistance / cosine) - p;
    };
    dpdx = offset(a);
    dpdy = offset(b);
}

glm::vec4 lookupTexture(const io::TextureSystem& system, io::TextureSystem::Handle handle, const scene::TextureRef& ref, glm::vec2 uv,
                        const UvDerivatives& d) {
    io::TextureLookup at;
    glm::vec2 st = uv, dx(d.dudx, d.dvdx), dy(d.dudy, d.dvdy);
    if (!ref.transform.identity()) {
        const glm::dmat3 m = ref.transform.matrix();
        const glm::dvec3 t = m * glm::dvec3(uv, 1);
        st = {float(t.x), float(t.y)};
        const glm::mat2 linear{glm::vec2(float(m[0][0]), float(m[0][1])), glm::vec2(float(m[1][0]), float(m[1][1]))};
        dx = linear * dx;
        dy = linear * dy;
    }
    at.s = st.x;
    at.t = st.y;
    at.dsdx = dx.x;
    at.dtdx = dx.y;
    at.dsdy = dy.x;
    at.dtdy = dy.y;
    at.wrapS = ioWrap(ref.wrapS);
    at.wrapT = ioWrap(ref.wrapT);
    glm::vec4 v = system.lookup(handle, system.thread(), at);
    if (ref.colorSpace == scene::TextureColorSpace::Srgb)
        for (int c = 0; c < 3; ++c) v[c] = srgbToLinear(std::max(v[c], 0.0f));
    return v;
}

SceneTextures::SceneTextures(const scene::SceneDesc& scene, bool enabled, double cacheMegabytes)
    : system_(std::make_unique<io::TextureSystem>(cacheMegabytes)),
      objects_(scene.objects.size()),
      normalMaps_(scene.objects.size()),
      hasColors_(scene.objects.size(), 0),
      alpha_(scene.objects.size()) {
    if (!enabled) return;
    std::map<std::string, io::TextureSystem::Handle> opened;
    auto open = [&](const scene::TextureRef& ref) {
        const auto found = opened.find(ref.path);
        if (found != opened.end()) return found->second;
        const io::TextureSystem::Handle handle = ref.bytes ? system_->memory(ref.path, ref.bytes, ref.where) : system_->file(ref.path, ref.where);
        opened.emplace(ref.path, handle);
        return handle;
    };
    for (std::size_t i = 0; i < scene.objects.size(); ++i) {
        const scene::ObjectDesc& object = scene.objects[i];
        if (const auto mesh = object.shape.mesh()) hasColors_[i] = !mesh->attributes.colors.empty();
        for (const scene::TexturedParam& param : object.material.textures.params) {
            const int slot = std::visit([&](const auto& kind) { return slotIndex<std::decay_t<decltype(kind)>>(param.param); }, object.material.kind);
            if (slot < 0)
                throw Error(ErrorKind::Data, param.texture.where + ": a " + std::string(scene::kindName(object.material.kind)) + " material's '" +
                                                 param.param + "' takes no texture");
            Binding binding{slot, open(param.texture), param.texture};
            // One lookup gives every channel: a binding that reads the same texels as an earlier one uses its value
            for (std::size_t j = 0; j < std::min(objects_[i].size(), kRememberedLookups); ++j) {
                const Binding& earlier = objects_[i][j];
                scene::TextureRef sameChannel = binding.ref;
                sameChannel.channel = earlier.ref.channel;
                if (earlier.handle == binding.handle && earlier.ref == sameChannel) {
                    binding.sameLookupAs = int(j);
                    break;
                }
            }
            objects_[i].push_back(binding);
        }
        if (const auto& map = object.material.textures.normalMap) normalMaps_[i] = {{-1, open(map->texture), map->texture}, map->scale};
        const scene::Alpha& alpha = object.material.textures.alpha;
        AlphaBinding& a = alpha_[i];
        a.mode = alpha.mode;
        a.cutoff = float(alpha.cutoff);
        a.factor = float(alpha.factor);
        if (alpha.mode != scene::AlphaMode::Opaque && alpha.texture) a.texture = Binding{-1, open(*alpha.texture), *alpha.texture};
    }
}

SceneTextures::~SceneTextures() = default;

bool SceneTextures::present(int object, const glm::vec2 uv[2], float u) const {
    const AlphaBinding& a = alpha_[std::size_t(object)];
    if (a.mode == scene::AlphaMode::Opaque) return true;
    float alpha = a.factor;
    if (a.texture) alpha *= lookupTexture(*system_, a.texture->handle, a.texture->ref, uv[a.texture->ref.texCoord], {})[a.texture->ref.channel];
    return a.mode == scene::AlphaMode::Mask ? alpha >= a.cutoff : u < alpha;
}

std::size_t SceneTextures::lookupsPerShading(int object) const {
    const std::vector<Binding>& bindings = objects_[std::size_t(object)];
    return std::size_t(std::count_if(bindings.begin(), bindings.end(), [](const Binding& b) { return b.sameLookupAs < 0; })) +
           (normalMaps_[std::size_t(object)] ? 1 : 0);
}

bool SceneTextures::textured(int object) const {
    return object >= 0 && (!objects_[std::size_t(object)].empty() || hasColors_[std::size_t(object)] || normalMaps_[std::size_t(object)]);
}

void SceneTextures::apply(int object, SurfaceHit& hit, const UvDerivatives& d, scene::MaterialState& material) const {
    if (const auto& normalMap = normalMaps_[std::size_t(object)]; normalMap && hit.tangent != glm::vec4(0)) {
        const Binding& b = normalMap->first;
        const glm::vec4 value = lookupTexture(*system_, b.handle, b.ref, hit.uv[b.ref.texCoord], d);
        const float scale = float(normalMap->second);
        const glm::vec3 local(scale * (2 * value.r - 1), scale * (2 * value.g - 1), 2 * value.b - 1);
        const glm::vec3 n = hit.shadingNormal, t = glm::vec3(hit.tangent), bitangent = hit.tangent.w * glm::cross(n, t);
        const glm::vec3 bent = local.x * t + local.y * bitangent + local.z * n;
        const float length = glm::length(bent);
        // A bent normal on the far side of the true surface would make its light leak: keep the old one
        if (length > 0 && finite(length) && glm::dot(bent, hit.geometricNormal) > 0) hit.shadingNormal = bent / length;
    }
    const std::vector<Binding>& bindings = objects_[std::size_t(object)];
    const bool colors = hasColors_[std::size_t(object)] != 0;
    std::visit(
        [&](auto& state) {
            using K = materials::MaterialKinds::KindOf<std::decay_t<decltype(state)>>;
            std::array<glm::vec4, kRememberedLookups> looked;
            for (std::size_t i = 0; i < bindings.size(); ++i) {
                const Binding& b = bindings[i];
                const glm::vec4 value =
                    b.sameLookupAs >= 0 ? looked[std::size_t(b.sameLookupAs)] : lookupTexture(*system_, b.handle, b.ref, hit.uv[b.ref.texCoord], d);
                if (i < kRememberedLookups) looked[i] = value;
                scaleSlot<K>(state, b.slot, value, b.ref.channel);
            }
            if (colors) scaleSlot<K>(state, 0, hit.color, 0);
        },
        material);
}

}  // namespace keyray::render
