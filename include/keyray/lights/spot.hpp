#pragma once
/// \file
/// `type: spot`: a point light limited to a cone, with a smooth edge; with a radius, a sphere whose
/// radiance falls off with the emitted direction's angle to the axis as the point spot's does.

#include <keyray/lights/light_common.hpp>
#include <keyray/scene/params.hpp>

#include <glm/trigonometric.hpp>

#include <optional>

namespace keyray::lights {

struct Spot {
    static constexpr std::string_view kName = "spot";
    static constexpr std::string_view kDoc =
        "A point light (or with a radius a small sphere) limited to a cone with a smooth edge; intensity in W/sr on its axis.";
    static constexpr bool kArea = false;

    scene::Vec3Channel position{glm::dvec3(0, 5, 0)};
    scene::Vec3Channel direction{glm::dvec3(0, -1, 0)};
    std::optional<scene::Vec3Channel> target;
    scene::ColorChannel color{glm::dvec3(1)};
    scene::ScalarChannel intensity{1.0};
    scene::ScalarChannel angle{30.0};
    scene::ScalarChannel blend{0.15};
    scene::ScalarChannel radius{0.0};

    static constexpr auto parameters() {
        return std::make_tuple(scene::vector("position", &Spot::position, "where the light is"),
                               scene::direction("direction", &Spot::direction, "where the cone points"),
                               scene::target("target", &Spot::target, "a point to aim at, instead of direction"),
                               scene::color("color", &Spot::color, "colour, multiplied by intensity"),
                               scene::number("intensity", &Spot::intensity, "radiant intensity on the axis, W/sr", {0, 1e12, "an intensity >= 0"}),
                               scene::number("angle", &Spot::angle, "half-angle of the cone, degrees", {0.01, 90, "a half-angle in degrees in (0, 90]"}),
                               scene::number("blend", &Spot::blend, "fraction of the cone over which the edge falls off", {0, 1, "a blend in [0, 1]"}),
                               scene::number("radius", &Spot::radius, "radius of the sphere that emits (0: a point); same intensity on the axis",
                                             {0, 1e9, "a radius >= 0"}));
    }

    /// A radius above 0 at some time: the light is then also a sphere in the scene.
    bool sized() const { return radius.isAnimated() || radius.value(radius.firstTime()) > 0; }

    struct State {
        glm::dvec3 position{0}, direction{0, -1, 0}, radiance{0};
        double cosOuter = 0, cosInner = 0;  ///< cosines of the cone's edge and of its full-intensity core
        double radius = 0;                  ///< 0: a delta light
    };
    State evaluate(double t) const {
        State s;
        s.position = position.value(t);
        s.direction = aim(s.position, direction, target, t);
        s.radiance = color.value(t) * intensity.value(t);
        const double a = glm::radians(glm::clamp(angle.value(t), 0.0, 90.0));
        const double b = glm::clamp(blend.value(t), 0.0, 1.0);
        s.cosOuter = std::cos(a);
        s.cosInner = std::cos(a * (1 - b));
        s.radius = pointLikeRadius(radius.value(t));
        return s;
    }

    /// The rendered shape when sized: a unit sphere, moved and scaled to the light.
    static constexpr std::string_view kUnitShape = "sphere";
    static glm::dmat4 worldFromUnit(const State& s) { return sphereWorldFromUnit(s.position, s.radius); }

    /// A delta light (built from the state alone), or with a radius the sphere (built for its instance),
    /// whose radiance towards a direction is scaled by the cone's falloff at that direction.
    struct Emitter {
        glm::vec3 position, direction, radiance;
        float cosOuter, cosInner;
        SphereEmitter sphere;  ///< radius 0: the delta light
        explicit Emitter(const State& s)
            : position(s.position), direction(s.direction), radiance(s.radiance), cosOuter(float(s.cosOuter)), cosInner(float(s.cosInner)) {}
        Emitter(const State& s, const glm::mat4& /*worldFromObject*/) : Emitter(s) { sphere = sizedSphere(s.position, s.radiance, s.radius); }
        glm::vec3 emitted(const glm::vec3& rayDirection, const EmitterHit& hit) const {
            if (!(sphere.radius > 0)) return glm::vec3(0);
            return sphere.emitted(rayDirection, hit) * smoothstep(cosOuter, cosInner, glm::dot(-rayDirection, direction));
        }
        float pdfHit(const glm::vec3& p, const EmitterHit& hit, float select) const { return sphere.radius > 0 ? sphere.pdfHit(p, hit, select) : 0; }
        bool sample(const glm::vec3& p, const glm::vec3& n, glm::vec2 u, float select, LightSample& out) const {
            if (sphere.radius > 0) {
                if (!sphere.sample(p, n, u, select, out)) return false;
                const float falloff = smoothstep(cosOuter, cosInner, glm::dot(-out.wi, direction));
                out.radiance *= falloff;
                return falloff > 0;
            }
            pointTowards(p, position, out);
            const float falloff = smoothstep(cosOuter, cosInner, glm::dot(-out.wi, direction));
            out.radiance = radiance * (falloff / (out.distance * out.distance));
            out.pdf = select;
            out.delta = true;
            return falloff > 0 && out.distance > 0;
        }
        static float smoothstep(float edge0, float edge1, float x) {
            if (edge1 <= edge0) return x >= edge1 ? 1.0f : 0.0f;
            const float t = std::clamp((x - edge0) / (edge1 - edge0), 0.0f, 1.0f);
            return t * t * (3 - 2 * t);
        }
    };
};

}  // namespace keyray::lights
