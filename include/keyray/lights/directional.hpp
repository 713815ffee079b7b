#pragma once
/// \file
/// `type: directional`: parallel light from infinitely far, like the sun.

#include <keyray/lights/light_common.hpp>
#include <keyray/scene/params.hpp>

namespace keyray::lights {

struct Directional {
    static constexpr std::string_view kName = "directional";
    static constexpr std::string_view kDoc = "Parallel light from infinitely far; intensity is irradiance (W/m^2) on a facing surface.";
    static constexpr bool kArea = false;

    scene::Vec3Channel direction{glm::dvec3(0, -1, 0)};
    scene::ColorChannel color{glm::dvec3(1)};
    scene::ScalarChannel intensity{1.0};

    static constexpr auto parameters() {
        return std::make_tuple(scene::direction("direction", &Directional::direction, "where the light travels"),
                               scene::color("color", &Directional::color, "colour, multiplied by intensity"),
                               scene::number("intensity", &Directional::intensity, "irradiance on a facing surface, W/m^2", {0, 1e12, "an intensity >= 0"}));
    }

    struct State {
        glm::dvec3 direction{0, -1, 0}, radiance{0};
    };
    State evaluate(double t) const {
        return {safeNormalize(direction.value(t), glm::dvec3(0, -1, 0)), color.value(t) * intensity.value(t)};
    }

    struct Emitter : DeltaEmitter {
        glm::vec3 direction, radiance;
        explicit Emitter(const State& s) : direction(s.direction), radiance(s.radiance) {}
        bool sample(const glm::vec3& /*p*/, const glm::vec3& /*n*/, glm::vec2 /*u*/, float select, LightSample& out) const {
            out.wi = -direction;
            out.distance = kInfinity;
            out.radiance = radiance;
            out.pdf = select;
            out.delta = true;
            return true;
        }
    };
};

}  // namespace keyray::lights
