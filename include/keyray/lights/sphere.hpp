#pragma once
/// \file
/// `type: sphere`: a spherical area light, sampled by the cone it subtends.

#include <keyray/lights/light_common.hpp>
#include <keyray/scene/params.hpp>

namespace keyray::lights {

struct Sphere {
    static constexpr std::string_view kName = "sphere";
    static constexpr std::string_view kDoc = "A sphere that emits radiance color x intensity from its surface.";
    static constexpr bool kArea = true;

    scene::Vec3Channel position{glm::dvec3(0, 5, 0)};
    scene::ColorChannel color{glm::dvec3(1)};
    scene::ScalarChannel intensity{1.0};
    scene::ScalarChannel radius{0.5};

    static constexpr auto parameters() {
        return std::make_tuple(scene::vector("position", &Sphere::position, "the centre"),
                               scene::color("color", &Sphere::color, "colour, multiplied by intensity"),
                               scene::number("intensity", &Sphere::intensity, "emitted radiance, W/(m^2 sr)", {0, 1e12, "an intensity >= 0"}),
                               scene::number("radius", &Sphere::radius, "radius", {1e-9, 1e9, "a positive radius"}));
    }

    struct State {
        glm::dvec3 position{0}, radiance{0};
        double radius = 0.5;
    };
    State evaluate(double t) const { return {position.value(t), color.value(t) * intensity.value(t), radius.value(t)}; }

    /// The rendered shape: a unit sphere, moved and scaled to the light.
    static constexpr std::string_view kUnitShape = "sphere";
    static glm::dmat4 worldFromUnit(const State& s) {
        return sphereWorldFromUnit(s.position, s.radius);
    }

    struct Emitter : SphereEmitter {
        Emitter(const State& s, const glm::mat4& /*worldFromObject*/) : SphereEmitter{s.position, s.radiance, float(s.radius)} {}
    };
};

}  // namespace keyray::lights
