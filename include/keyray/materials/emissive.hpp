#pragma once
/// \file
/// `type: emissive`: a surface that emits color x intensity as radiance from its front side (both sides
/// for open surfaces) and scatters nothing. Every emissive object is also sampled as a light.

#include <keyray/materials/bsdf_common.hpp>
#include <keyray/scene/params.hpp>

namespace keyray::materials {

struct Emissive {
    static constexpr std::string_view kName = "emissive";
    static constexpr std::string_view kDoc = "Emits radiance color x intensity; scatters nothing.";

    scene::ColorChannel color{glm::dvec3(0.8)};
    scene::ScalarChannel intensity{1.0};

    static constexpr auto parameters() {
        return std::make_tuple(scene::color("color", &Emissive::color, "emission colour"),
                               scene::number("intensity", &Emissive::intensity, "radiance = color x intensity (W/(m^2 sr))",
                                             {0, 1e9, "an intensity >= 0"}));
    }

    struct State {
        glm::dvec3 color{0.8};
        double intensity = 1;
        glm::dvec3 emission() const { return intensity > 0 ? color * intensity : glm::dvec3(0); }
    };
    State evaluate(double t) const { return {color.value(t), intensity.value(t)}; }
    static constexpr auto textureSlots() {
        return std::make_tuple(scene::textureSlot("color", &State::color), scene::textureSlot("intensity", &State::intensity));
    }

    class Bsdf {
    public:
        explicit Bsdf(const State& s) : color_(reflectance(s.color)) {}
        BsdfFlags flags() const { return BsdfFlags::None; }
        glm::vec3 albedo() const { return color_; }
        glm::vec3 eval(const glm::vec3&, const glm::vec3&) const { return glm::vec3(0); }
        float pdf(const glm::vec3&, const glm::vec3&) const { return 0; }
        bool sample(const glm::vec3&, glm::vec2, float, BsdfSample&) const { return false; }

    private:
        glm::vec3 color_;
    };
};

}  // namespace keyray::materials
