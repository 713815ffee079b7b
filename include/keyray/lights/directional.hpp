#pragma once
/// \file
/// `type: directional`: parallel light from infinitely far, like the sun; with an angle, a disc of that
/// angular diameter (Blender's sun "Angle") giving the same irradiance on a surface facing it.

#include <keyray/lights/light_common.hpp>
#include <keyray/scene/params.hpp>

#include <glm/trigonometric.hpp>

namespace keyray::lights {

struct Directional {
    static constexpr std::string_view kName = "directional";
    static constexpr std::string_view kDoc =
        "Parallel light from infinitely far, or with an angle from a distant disc; intensity is irradiance (W/m^2) on a facing surface.";
    static constexpr bool kArea = false;

    scene::Vec3Channel direction{glm::dvec3(0, -1, 0)};
    scene::ColorChannel color{glm::dvec3(1)};
    scene::ScalarChannel intensity{1.0};
    scene::ScalarChannel angle{0.0};

    static constexpr auto parameters() {
        return std::make_tuple(scene::direction("direction", &Directional::direction, "where the light travels"),
                               scene::color("color", &Directional::color, "colour, multiplied by intensity"),
                               scene::number("intensity", &Directional::intensity, "irradiance on a facing surface, W/m^2", {0, 1e12, "an intensity >= 0"}),
                               scene::number("angle", &Directional::angle, "angular diameter of the disc that emits, degrees (0: parallel); same irradiance",
                                             {0, 180, "an angle in degrees in [0, 180]"}));
    }

    struct State {
        glm::dvec3 direction{0, -1, 0}, radiance{0};  ///< radiance: the irradiance on a facing surface
        double halfAngle = 0;                         ///< the disc's angular radius, radians; 0: a delta light
    };
    State evaluate(double t) const {
        const double halfAngle = glm::radians(glm::clamp(angle.value(t), 0.0, 180.0)) / 2;
        return {safeNormalize(direction.value(t), glm::dvec3(0, -1, 0)), color.value(t) * intensity.value(t), halfAngle >= kMinDiscRadius ? halfAngle : 0.0};
    }

    /// The delta light, or with an angle its disc, sampled uniformly in the cone it subtends.
    struct Emitter : DeltaEmitter {
        glm::vec3 direction, radiance;
        DistantDisc disc;  ///< cone 0: the delta light
        explicit Emitter(const State& s) : direction(s.direction), radiance(s.radiance), disc(distantDisc(-s.direction, s.radiance, s.halfAngle)) {}
        bool sample(const glm::vec3& /*p*/, const glm::vec3& /*n*/, glm::vec2 u, float select, LightSample& out) const {
            if (disc.cone > 0) return disc.sample(u, select, out);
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
