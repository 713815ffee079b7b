#pragma once
/// \file
/// Scattering at a surface hit: the BSDF of the hit's material kind (each kind's BSDF is defined with
/// the kind, in include/keyray/materials/), dispatched by std::visit so a kind without a BSDF is a
/// compile error. Directions are in the local shading frame (+Z is the shading normal, on the side the
/// ray arrived from unless the BSDF transmits).

#include <keyray/materials/bsdf_common.hpp>
#include <keyray/scene/snapshot.hpp>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <variant>

namespace keyray::render {

using materials::BsdfFlags;
using materials::BsdfSample;
using materials::fresnelDielectric;

namespace detail {
template <typename>
struct BsdfVariant;
template <typename... K>
struct BsdfVariant<scene::Kinds<K...>> {
    using type = std::variant<typename K::Bsdf...>;
};
}  // namespace detail

class Bsdf {
public:
    explicit Bsdf(const scene::MaterialState& material);

    /// f(wo, wi) |cos(wi)|.
    glm::vec3 eval(const glm::vec3& wo, const glm::vec3& wi) const {
        return std::visit([&](const auto& b) { return b.eval(wo, wi); }, bsdf_);
    }
    /// Solid-angle density of sample() choosing wi.
    float pdf(const glm::vec3& wo, const glm::vec3& wi) const {
        return std::visit([&](const auto& b) { return b.pdf(wo, wi); }, bsdf_);
    }
    /// Samples wi; false when nothing is scattered.
    bool sample(const glm::vec3& wo, glm::vec2 u, float uLobe, BsdfSample& out) const {
        return std::visit([&](const auto& b) { return b.sample(wo, u, uLobe, out); }, bsdf_);
    }
    BsdfFlags flags() const {
        return std::visit([](const auto& b) { return b.flags(); }, bsdf_);
    }
    /// Only delta lobes: no light sampling here.
    bool isSpecular() const { return materials::any(flags(), BsdfFlags::Specular); }
    /// Scatters through the surface: the integrator keeps the surface's own orientation.
    bool isTransmissive() const { return materials::any(flags(), BsdfFlags::Transmission); }
    /// The colour that an albedo AOV reports.
    glm::vec3 albedo() const {
        return std::visit([](const auto& b) { return b.albedo(); }, bsdf_);
    }

private:
    detail::BsdfVariant<materials::MaterialKinds>::type bsdf_;
};

}  // namespace keyray::render
