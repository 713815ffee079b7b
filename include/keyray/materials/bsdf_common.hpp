#pragma once
/// \file
/// What every BSDF shares: the sample record, the flags the integrator asks about, and the microfacet
/// and Fresnel terms. BSDFs work in the local shading frame: +Z is the shading normal, on the side the
/// ray arrived from for opaque materials (transmissive ones keep their orientation).

#include <keyray/core/sampling.hpp>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace keyray::materials {

/// Properties of a BSDF that the integrator needs, as pbrt-v4's BxDFFlags.
enum class BsdfFlags : std::uint8_t {
    None = 0,
    Reflection = 1 << 0,    ///< scatters to the side it was lit from
    Transmission = 1 << 1,  ///< scatters through the surface: keep the surface's own orientation
    Specular = 1 << 2,      ///< only delta lobes: no light sampling, pdf() is 0
};
constexpr BsdfFlags operator|(BsdfFlags a, BsdfFlags b) { return BsdfFlags(std::uint8_t(a) | std::uint8_t(b)); }
constexpr bool any(BsdfFlags flags, BsdfFlags test) { return (std::uint8_t(flags) & std::uint8_t(test)) != 0; }

struct BsdfSample {
    glm::vec3 wi{0};      ///< local
    glm::vec3 weight{0};  ///< f |cos| / pdf
    float pdf = 0;        ///< solid angle; meaningless when specular
    bool specular = false;
};

constexpr float kMirrorAlpha = 1e-3f;  ///< below this GGX alpha a microfacet lobe is a perfect mirror

/// Schlick's Fresnel approximation.
inline glm::vec3 schlick(const glm::vec3& f0, float cosTheta) {
    const float m = std::clamp(1 - cosTheta, 0.0f, 1.0f), m2 = m * m;
    return f0 + (glm::vec3(1) - f0) * (m2 * m2 * m);
}

/// GGX (Trowbridge-Reitz) normal distribution for the half vector h.
inline float ggxD(const glm::vec3& h, float alpha) {
    const float a2 = alpha * alpha;
    // sin^2 from x and y, not 1 - cos^2: near the normal (low roughness) the latter loses the lobe
    const float d = (h.x * h.x + h.y * h.y) + a2 * h.z * h.z;
    return a2 / (kPi * d * d);
}

inline float smithLambda(const glm::vec3& w, float alpha) {
    const float cos2 = w.z * w.z, tan2 = (w.x * w.x + w.y * w.y) / std::max(cos2, 1e-12f);
    return 0.5f * (std::sqrt(1 + alpha * alpha * tan2) - 1);
}

/// Smith's masking for one direction.
inline float smithG1(const glm::vec3& w, float alpha) { return 1 / (1 + smithLambda(w, alpha)); }

/// Height-correlated Smith masking-shadowing G2(wo, wi) = 1 / (1 + Lambda(wo) + Lambda(wi)) (Heitz 2014,
/// the form glTF 2.0 Appendix B uses).
inline float smithG2(const glm::vec3& wo, const glm::vec3& wi, float alpha) {
    return 1 / (1 + smithLambda(wo, alpha) + smithLambda(wi, alpha));
}

/// Solid-angle density of reflecting wo about a visible normal h sampled by sampleVisibleNormal:
/// G1(wo) D(h) / (4 wo.z) (the Jacobian of the reflection, 1 / (4 wo.h), times D_wo(h)).
inline float visibleNormalReflectionPdf(const glm::vec3& wo, const glm::vec3& h, float alpha) {
    return smithG1(wo, alpha) * ggxD(h, alpha) / (4 * wo.z);
}

/// Heitz 2018: samples a visible normal of the GGX distribution for the view direction wo (wo.z > 0).
inline glm::vec3 sampleVisibleNormal(const glm::vec3& wo, float alpha, glm::vec2 u) {
    const glm::vec3 vh = glm::normalize(glm::vec3(alpha * wo.x, alpha * wo.y, wo.z));
    const float lensq = vh.x * vh.x + vh.y * vh.y;
    const glm::vec3 t1 = lensq > 0 ? glm::vec3(-vh.y, vh.x, 0) / std::sqrt(lensq) : glm::vec3(1, 0, 0);
    const glm::vec3 t2 = glm::cross(vh, t1);
    const float r = std::sqrt(u.x), phi = 2 * kPi * u.y;
    const float p1 = r * std::cos(phi);
    const float s = 0.5f * (1 + vh.z);
    const float p2 = (1 - s) * std::sqrt(std::max(0.0f, 1 - p1 * p1)) + s * r * std::sin(phi);
    const glm::vec3 nh = p1 * t1 + p2 * t2 + std::sqrt(std::max(0.0f, 1 - p1 * p1 - p2 * p2)) * vh;
    return glm::normalize(glm::vec3(alpha * nh.x, alpha * nh.y, std::max(1e-6f, nh.z)));
}

/// Unpolarised Fresnel reflectance of a dielectric boundary, cosThetaI > 0 on the incident side, eta =
/// n_transmitted / n_incident.
inline float fresnelDielectric(float cosThetaI, float eta) {
    const float sin2T = std::max(0.0f, 1 - cosThetaI * cosThetaI) / (eta * eta);
    if (sin2T >= 1) return 1;  // total internal reflection
    const float cosT = std::sqrt(1 - sin2T);
    const float rs = (cosThetaI - eta * cosT) / (cosThetaI + eta * cosT);
    const float rp = (eta * cosThetaI - cosT) / (eta * cosThetaI + cosT);
    return 0.5f * (rs * rs + rp * rp);
}

/// A colour clamped to [0, 1] in single precision: what BSDFs reflect at most.
inline glm::vec3 reflectance(const glm::dvec3& color) { return glm::clamp(glm::vec3(color), 0.0f, 1.0f); }

}  // namespace keyray::materials
