#pragma once
/// \file
/// `type: point`: light from one point, radiant intensity color x intensity in W/sr.

#include <keyray/lights/light_common.hpp>
#include <keyray/scene/params.hpp>

namespace keyray::lights {

struct Point {
    static constexpr std::string_view kName = "point";
    static constexpr std::string_view kDoc = "Light from one point; intensity is radiant intensity (W/sr).";
    static constexpr bool kArea = false;

    scene::Vec3Channel position{glm::dvec3(0, 5, 0)};
    scene::ColorChannel color{glm::dvec3(1)};
    scene::ScalarChannel intensity{1.0};

    static constexpr auto parameters() {
        return std::make_tuple(scene::vector("position", &Point::position, "where the light is"),
                               scene::color("color", &Point::color, "colour, multiplied by intensity"),
                               scene::number("intensity", &Point::intensity, "radiant intensity, W/sr", {0, 1e12, "an intensity >= 0"}));
    }

    struct State {
        glm::dvec3 position{0}, radiance{0};
    };
    State evaluate(double t) const { return {position.value(t), color.value(t) * intensity.value(t)}; }

    struct Emitter : DeltaEmitter {
        glm::vec3 position, radiance;
        explicit Emitter(const State& s) : position(s.position), radiance(s.radiance) {}
        bool sample(const glm::vec3& p, const glm::vec3& /*n*/, glm::vec2 /*u*/, float select, LightSample& out) const {
            pointTowards(p, position, out);
            out.radiance = radiance * (1.0f / (out.distance * out.distance));
            out.pdf = select;
            out.delta = true;
            return out.distance > 0;
        }
    };
};

}  // namespace keyray::lights
