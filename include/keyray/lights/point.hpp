#pragma once
/// \file
/// `type: point`: light from one point, radiant intensity color x intensity in W/sr; with a radius, a
/// sphere of the same radiant intensity (Cycles' point light "radius").

#include <keyray/lights/light_common.hpp>
#include <keyray/scene/params.hpp>

namespace keyray::lights {

struct Point {
    static constexpr std::string_view kName = "point";
    static constexpr std::string_view kDoc =
        "Light from one point, or with a radius from a small sphere; intensity is radiant intensity (W/sr).";
    static constexpr bool kArea = false;

    scene::Vec3Channel position{glm::dvec3(0, 5, 0)};
    scene::ColorChannel color{glm::dvec3(1)};
    scene::ScalarChannel intensity{1.0};
    scene::ScalarChannel radius{0.0};

    static constexpr auto parameters() {
        return std::make_tuple(scene::vector("position", &Point::position, "where the light is"),
                               scene::color("color", &Point::color, "colour, multiplied by intensity"),
                               scene::number("intensity", &Point::intensity, "radiant intensity, W/sr", {0, 1e12, "an intensity >= 0"}),
                               scene::number("radius", &Point::radius, "radius of the sphere that emits (0: a point); same radiant intensity",
                                             {0, 1e9, "a radius >= 0"}));
    }

    /// A radius above 0 at some time: the light is then also a sphere in the scene.
    bool sized() const { return radius.isAnimated() || radius.value(radius.firstTime()) > 0; }

    struct State {
        glm::dvec3 position{0}, radiance{0};
        double radius = 0;  ///< 0: a delta light
    };
    State evaluate(double t) const { return {position.value(t), color.value(t) * intensity.value(t), pointLikeRadius(radius.value(t))}; }

    /// The rendered shape when sized: a unit sphere, moved and scaled to the light.
    static constexpr std::string_view kUnitShape = "sphere";
    static glm::dmat4 worldFromUnit(const State& s) { return sphereWorldFromUnit(s.position, s.radius); }

    /// A delta light (built from the state alone), or with a radius the sphere (built for its instance).
    struct Emitter {
        glm::vec3 position, radiance;
        SphereEmitter sphere;  ///< radius 0: the delta light
        explicit Emitter(const State& s) : position(s.position), radiance(s.radiance) {}
        Emitter(const State& s, const glm::mat4& /*worldFromObject*/)
            : position(s.position), radiance(s.radiance), sphere(sizedSphere(s.position, s.radiance, s.radius)) {}
        glm::vec3 emitted(const glm::vec3& direction, const EmitterHit& hit) const {
            return sphere.radius > 0 ? sphere.emitted(direction, hit) : glm::vec3(0);
        }
        float pdfHit(const glm::vec3& p, const EmitterHit& hit, float select) const { return sphere.radius > 0 ? sphere.pdfHit(p, hit, select) : 0; }
        bool sample(const glm::vec3& p, const glm::vec3& n, glm::vec2 u, float select, LightSample& out) const {
            if (sphere.radius > 0) return sphere.sample(p, n, u, select, out);
            pointTowards(p, position, out);
            out.radiance = radiance * (1.0f / (out.distance * out.distance));
            out.pdf = select;
            out.delta = true;
            return out.distance > 0;
        }
    };
};

}  // namespace keyray::lights
