#pragma once
/// \file
/// Scattering at a surface, in the local shading frame (+Z is the shading normal, on the side the ray
/// arrived from for opaque materials). Lambert diffuse; GGX microfacet metal (Smith shadowing, Schlick
/// Fresnel, visible-normal sampling); smooth dielectric glass (exact Fresnel). Emissive surfaces do not
/// scatter.

#include <keyray/scene/snapshot.hpp>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

namespace keyray::render {

struct BsdfSample {
    glm::vec3 wi{0};      ///< local
    glm::vec3 weight{0};  ///< f |cos| / pdf
    float pdf = 0;        ///< solid angle; meaningless when specular
    bool specular = false;
};

class Bsdf {
public:
    explicit Bsdf(const scene::MaterialState& material);

    /// f(wo, wi) |cos(wi)|.
    glm::vec3 eval(const glm::vec3& wo, const glm::vec3& wi) const;
    /// Solid-angle density of sample() choosing wi.
    float pdf(const glm::vec3& wo, const glm::vec3& wi) const;
    /// Samples wi; false when nothing is scattered.
    bool sample(const glm::vec3& wo, glm::vec2 u, float uLobe, BsdfSample& out) const;
    /// Only delta lobes: no light sampling here.
    bool isSpecular() const { return specular_; }
    /// The colour that an albedo AOV reports.
    glm::vec3 albedo() const { return color_; }

private:
    scene::MaterialType type_;
    glm::vec3 color_;
    float alpha_ = 0;  // GGX
    float ior_ = 1.5f;
    bool specular_ = false;
};

/// Unpolarised Fresnel reflectance of a dielectric boundary, cosThetaI > 0 on the incident side, eta =
/// n_transmitted / n_incident.
float fresnelDielectric(float cosThetaI, float eta);

}  // namespace keyray::render
