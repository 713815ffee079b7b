#pragma once
/// \file
/// `type: metal`: a GGX microfacet conductor (Smith shadowing, Schlick Fresnel with the colour as F0,
/// visible-normal sampling); a perfect mirror below GGX alpha 1e-3.

#include <keyray/materials/bsdf_common.hpp>
#include <keyray/scene/params.hpp>

namespace keyray::materials {

struct Metal {
    static constexpr std::string_view kName = "metal";
    static constexpr std::string_view kDoc = "GGX microfacet conductor; roughness 0 is a mirror.";

    scene::ColorChannel color{glm::dvec3(0.8)};
    scene::ScalarChannel roughness{0.2};

    static constexpr auto parameters() {
        return std::make_tuple(scene::color("color", &Metal::color, "reflectance at normal incidence (Schlick's F0)"),
                               scene::number("roughness", &Metal::roughness, "GGX alpha = roughness^2",
                                             {0, 1, "a roughness in [0, 1]"}));
    }

    struct State {
        glm::dvec3 color{0.8};
        double roughness = 0.2;
        glm::dvec3 emission() const { return glm::dvec3(0); }
    };
    State evaluate(double t) const { return {color.value(t), roughness.value(t)}; }
    static constexpr auto textureSlots() {
        return std::make_tuple(scene::textureSlot("color", &State::color), scene::textureSlot("roughness", &State::roughness));
    }

    class Bsdf {
    public:
        explicit Bsdf(const State& s) : color_(reflectance(s.color)) {
            const float r = std::clamp(float(s.roughness), 0.0f, 1.0f);
            alpha_ = r * r;
            specular_ = alpha_ < kMirrorAlpha;
        }
        BsdfFlags flags() const { return specular_ ? BsdfFlags::Reflection | BsdfFlags::Specular : BsdfFlags::Reflection; }
        glm::vec3 albedo() const { return color_; }
        glm::vec3 eval(const glm::vec3& wo, const glm::vec3& wi) const {
            if (specular_ || wo.z <= 0 || wi.z <= 0) return glm::vec3(0);
            const glm::vec3 h = glm::normalize(wo + wi);
            const float g = smithG1(wo, alpha_) * smithG1(wi, alpha_);
            return schlick(color_, glm::dot(wo, h)) * (ggxD(h, alpha_) * g / (4 * wo.z));
        }
        float pdf(const glm::vec3& wo, const glm::vec3& wi) const {
            if (specular_ || wo.z <= 0 || wi.z <= 0) return 0;
            return visibleNormalReflectionPdf(wo, glm::normalize(wo + wi), alpha_);
        }
        bool sample(const glm::vec3& wo, glm::vec2 u, float /*uLobe*/, BsdfSample& out) const {
            if (wo.z <= 0) return false;
            if (specular_) {
                out.wi = glm::vec3(-wo.x, -wo.y, wo.z);
                out.weight = schlick(color_, wo.z);
                out.pdf = 0;
                out.specular = true;
                return true;
            }
            const glm::vec3 h = sampleVisibleNormal(wo, alpha_, u);
            out.wi = glm::reflect(-wo, h);
            if (out.wi.z <= 0) return false;
            out.pdf = visibleNormalReflectionPdf(wo, h, alpha_);
            // f cos / pdf = F G2 / G1(wo)
            out.weight = schlick(color_, glm::dot(wo, h)) * smithG1(out.wi, alpha_);
            out.specular = false;
            return true;
        }

    private:
        glm::vec3 color_;
        float alpha_ = 0;
        bool specular_ = false;
    };
};

}  // namespace keyray::materials
