#pragma once
/// \file
/// `type: diffuse`: Lambertian reflection.

#include <keyray/materials/bsdf_common.hpp>
#include <keyray/scene/params.hpp>

namespace keyray::materials {

struct Diffuse {
    static constexpr std::string_view kName = "diffuse";
    static constexpr std::string_view kDoc = "Lambertian diffuse reflection.";

    scene::ColorChannel color{glm::dvec3(0.8)};

    static constexpr auto parameters() { return std::make_tuple(scene::color("color", &Diffuse::color, "albedo")); }

    struct State {
        glm::dvec3 color{0.8};
        glm::dvec3 emission() const { return glm::dvec3(0); }
    };
    State evaluate(double t) const { return {color.value(t)}; }
    static constexpr auto textureSlots() { return std::make_tuple(scene::textureSlot("color", &State::color)); }

    class Bsdf {
    public:
        explicit Bsdf(const State& s) : color_(reflectance(s.color)) {}
        BsdfFlags flags() const { return BsdfFlags::Reflection; }
        glm::vec3 albedo() const { return color_; }
        glm::vec3 eval(const glm::vec3& wo, const glm::vec3& wi) const {
            if (wo.z <= 0 || wi.z <= 0) return glm::vec3(0);
            return color_ * (wi.z / kPi);
        }
        float pdf(const glm::vec3& wo, const glm::vec3& wi) const {
            if (wo.z <= 0 || wi.z <= 0) return 0;
            return wi.z / kPi;
        }
        bool sample(const glm::vec3& wo, glm::vec2 u, float /*uLobe*/, BsdfSample& out) const {
            if (wo.z <= 0) return false;
            out.wi = cosineHemisphere(u);
            out.pdf = out.wi.z / kPi;
            out.weight = color_;
            out.specular = false;
            return out.wi.z > 0;
        }

    private:
        glm::vec3 color_;
    };
};

}  // namespace keyray::materials
