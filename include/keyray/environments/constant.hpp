#pragma once
/// \file
/// `environment: {type: constant}`: the same radiance from every direction.

#include <keyray/scene/params.hpp>

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

namespace keyray::environments {

struct Constant {
    static constexpr std::string_view kName = "constant";
    static constexpr std::string_view kDoc = "The same radiance color x intensity from every direction.";

    scene::ColorChannel color{glm::dvec3(0)};
    scene::ScalarChannel intensity{1.0};

    static constexpr auto parameters() {
        return std::make_tuple(scene::color("color", &Constant::color, "radiance"),
                               scene::number("intensity", &Constant::intensity, "multiplies the colour", {0, 1e12, "an intensity >= 0"}));
    }

    struct State {
        glm::dvec3 color{0};
        /// Radiance arriving from direction -d, i.e. seen looking along d.
        glm::vec3 radiance(const glm::vec3& /*d*/) const { return color; }
        bool emits() const { return glm::dot(color, glm::dvec3(1)) > 0; }
    };
    State evaluate(double t) const { return {color.value(t) * intensity.value(t)}; }
};

}  // namespace keyray::environments
