#pragma once
/// \file
/// `type: glass`: a smooth dielectric boundary with exact Fresnel reflection and refraction.

#include <keyray/materials/bsdf_common.hpp>
#include <keyray/scene/params.hpp>

namespace keyray::materials {

struct Glass {
    static constexpr std::string_view kName = "glass";
    static constexpr std::string_view kDoc = "Smooth dielectric: exact Fresnel reflection and refraction.";

    scene::ColorChannel color{glm::dvec3(1)};
    scene::ScalarChannel ior{1.5};

    static constexpr auto parameters() {
        return std::make_tuple(scene::color("color", &Glass::color, "tint of transmitted light"),
                               scene::number("ior", &Glass::ior, "index of refraction",
                                             {1, 10, "an index of refraction in [1, 10]"}));
    }

    struct State {
        glm::dvec3 color{1};
        double ior = 1.5;
        glm::dvec3 emission() const { return glm::dvec3(0); }
    };
    State evaluate(double t) const { return {color.value(t), ior.value(t)}; }
    static constexpr auto textureSlots() { return std::make_tuple(scene::textureSlot("color", &State::color)); }

    class Bsdf {
    public:
        explicit Bsdf(const State& s) : color_(reflectance(s.color)), ior_(std::max(1.0001f, float(s.ior))) {}
        BsdfFlags flags() const { return BsdfFlags::Reflection | BsdfFlags::Transmission | BsdfFlags::Specular; }
        glm::vec3 albedo() const { return color_; }
        glm::vec3 eval(const glm::vec3&, const glm::vec3&) const { return glm::vec3(0); }
        float pdf(const glm::vec3&, const glm::vec3&) const { return 0; }
        bool sample(const glm::vec3& wo, glm::vec2 /*u*/, float uLobe, BsdfSample& out) const {
            const bool entering = wo.z > 0;
            const float eta = entering ? ior_ : 1 / ior_;  // n_transmitted / n_incident
            const float cosI = std::fabs(wo.z);
            const float f = fresnelDielectric(cosI, eta);
            out.specular = true;
            out.pdf = 0;
            if (uLobe < f) {
                out.wi = glm::vec3(-wo.x, -wo.y, wo.z);
                out.weight = glm::vec3(1);
                return true;
            }
            const float sin2T = (1 - cosI * cosI) / (eta * eta);
            const float cosT = std::sqrt(std::max(0.0f, 1 - sin2T));
            out.wi = glm::vec3(-wo.x / eta, -wo.y / eta, entering ? -cosT : cosT);
            // Radiance is compressed entering a denser medium (1 / eta^2); tint on transmission
            out.weight = color_ / (eta * eta);
            return true;
        }

    private:
        glm::vec3 color_;
        float ior_;
    };
};

}  // namespace keyray::materials
