#pragma once
/// \file
/// `environment: {type: gradient}`: a sky that blends from the bottom colour straight down to the top
/// colour straight up, linearly in the height of the direction.

#include <keyray/scene/params.hpp>

#include <glm/common.hpp>
#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include <algorithm>

namespace keyray::environments {

struct Gradient {
    static constexpr std::string_view kName = "gradient";
    static constexpr std::string_view kDoc = "Blends from `bottom` straight down to `top` straight up, linearly in the direction's height.";

    scene::ColorChannel top{glm::dvec3(0)};
    scene::ColorChannel bottom{glm::dvec3(0)};
    scene::ScalarChannel intensity{1.0};

    static constexpr auto parameters() {
        return std::make_tuple(scene::required(scene::color("top", &Gradient::top, "radiance from straight up")),
                               scene::required(scene::color("bottom", &Gradient::bottom, "radiance from straight down")),
                               scene::number("intensity", &Gradient::intensity, "multiplies both colours", {0, 1e12, "an intensity >= 0"}));
    }

    struct State {
        glm::dvec3 top{0}, bottom{0};
        glm::vec3 radiance(const glm::vec3& d) const {
            const float t = 0.5f * (std::clamp(d.y, -1.0f, 1.0f) + 1);
            return glm::mix(glm::vec3(bottom), glm::vec3(top), t);
        }
        bool emits() const { return glm::dot(top + bottom, glm::dvec3(1)) > 0; }
    };
    State evaluate(double t) const {
        const double i = intensity.value(t);
        return {top.value(t) * i, bottom.value(t) * i};
    }
};

}  // namespace keyray::environments
