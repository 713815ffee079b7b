#pragma once
/// \file
/// `type: quad`: a rectangular area light, emitting from its front side.

#include <keyray/lights/light_common.hpp>
#include <keyray/scene/params.hpp>

#include <glm/gtc/matrix_transform.hpp>

#include <optional>

namespace keyray::lights {

struct Quad {
    static constexpr std::string_view kName = "quad";
    static constexpr std::string_view kDoc = "A rectangle that emits radiance color x intensity from its front side.";
    static constexpr bool kArea = true;

    scene::Vec3Channel position{glm::dvec3(0, 5, 0)};
    scene::Vec3Channel direction{glm::dvec3(0, -1, 0)};
    std::optional<scene::Vec3Channel> target;
    scene::ColorChannel color{glm::dvec3(1)};
    scene::ScalarChannel intensity{1.0};
    scene::Vec2Channel size{glm::dvec2(1, 1)};

    static constexpr auto parameters() {
        return std::make_tuple(scene::vector("position", &Quad::position, "the centre"),
                               scene::direction("direction", &Quad::direction, "where the front side faces"),
                               scene::target("target", &Quad::target, "a point to face, instead of direction"),
                               scene::color("color", &Quad::color, "colour, multiplied by intensity"),
                               scene::number("intensity", &Quad::intensity, "emitted radiance, W/(m^2 sr)", {0, 1e12, "an intensity >= 0"}),
                               scene::size2("size", &Quad::size, "width and height", {1e-9, 1e9, "sizes > 0"}));
    }

    struct State {
        glm::dvec3 position{0}, direction{0, -1, 0}, radiance{0};
        glm::dvec2 size{1, 1};
    };
    State evaluate(double t) const {
        State s;
        s.position = position.value(t);
        s.direction = aim(s.position, direction, target, t);
        s.radiance = color.value(t) * intensity.value(t);
        s.size = size.value(t);
        return s;
    }

    /// The rendered shape: a unit quad in XZ with normal +Y ...
    static constexpr std::string_view kUnitShape = "quad";
    /// ... rotated so that +Y is the light's direction, and scaled to its size.
    static glm::dmat4 worldFromUnit(const State& s) {
        const glm::dmat4 translate = glm::translate(glm::dmat4(1.0), s.position);
        const glm::dvec3 n = s.direction;
        const glm::dvec3 helper = std::fabs(n.y) < 0.999 ? glm::dvec3(0, 1, 0) : glm::dvec3(1, 0, 0);
        const glm::dvec3 x = glm::normalize(glm::cross(helper, n));
        const glm::dvec3 z = glm::cross(x, n);
        glm::dmat4 rotate(1.0);
        rotate[0] = glm::dvec4(x, 0);
        rotate[1] = glm::dvec4(n, 0);
        rotate[2] = glm::dvec4(z, 0);
        return translate * rotate * glm::scale(glm::dmat4(1.0), glm::dvec3(s.size.x, 1, s.size.y));
    }

    struct Emitter {
        glm::vec3 position, direction, radiance;
        glm::vec3 axisU, axisV;  ///< full edge vectors
        float area;
        Emitter(const State& s, const glm::mat4& worldFromObject)
            : position(s.position), direction(s.direction), radiance(s.radiance),
              axisU(worldFromObject[0]),  // unit quad: columns are the edges
              axisV(worldFromObject[2]), area(glm::length(glm::cross(axisU, axisV))) {}

        bool sample(const glm::vec3& p, const glm::vec3& /*n*/, glm::vec2 u, float select, LightSample& out) const {
            const glm::vec3 q = position + (u.x - 0.5f) * axisU + (u.y - 0.5f) * axisV;
            pointTowards(p, q, out);
            const float cosLight = glm::dot(-out.wi, direction);  // one-sided: emits towards direction
            if (cosLight <= 0 || out.distance <= 0) return false;
            out.radiance = radiance;
            out.pdf = select * out.distance * out.distance / (cosLight * area);
            out.delta = false;
            return true;
        }
        glm::vec3 emitted(const glm::vec3& dir, const EmitterHit&) const {
            return glm::dot(-dir, direction) > 0 ? radiance : glm::vec3(0);
        }
        float pdfHit(const glm::vec3& p, const EmitterHit& hit, float select) const {
            const glm::vec3 d = hit.position - p;
            const float d2 = glm::dot(d, d);
            const float cosLight = std::fabs(glm::dot(d, hit.geometricNormal)) / std::sqrt(d2);
            if (cosLight <= 0) return 0;
            return select * (1 / area) * d2 / cosLight;
        }
    };
};

}  // namespace keyray::lights
