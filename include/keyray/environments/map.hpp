#pragma once
/// \file
/// `environment: {type: map, file: studio.exr}`: an equirectangular (latitude-longitude) HDR image
/// around the scene, turned about the up axis (+Y) by `rotation`.
///
/// Convention (Blender's, with its +Z up read as keyray's +Y up, its -Y front as keyray's +Z): the
/// image's top row is straight up (+Y), its bottom row straight down; its centre column (u = 0.5) is
/// seen looking along +X, u = 0.75 along +Z, u = 0.25 along -Z, and u = 0 and 1 along -X. A positive
/// rotation turns the map counterclockwise seen from above (right-handed about +Y): at 90 degrees the
/// centre column is seen looking along -Z.
///
/// The scene layer only checks that the file is there; the render layer reads its texels (io) and builds
/// the distribution that importance-samples them, once per scene.

#include <keyray/core/math.hpp>
#include <keyray/scene/params.hpp>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

namespace keyray::environments {

/// Float RGB texels of an equirectangular map, row by row from the top; looked up bilinearly, wrapping
/// around in u and clamped at the poles in v.
struct LatLongImage {
    int width = 0, height = 0;
    std::vector<float> rgb;  ///< width x height x 3

    glm::vec3 texel(int x, int y) const {
        const std::size_t i = (std::size_t(y) * std::size_t(width) + std::size_t(x)) * 3;
        return {rgb[i], rgb[i + 1], rgb[i + 2]};
    }
    /// The bilinear value at (u, v) in [0, 1]^2, v = 0 at the top; texel centres at (i + 0.5) / width.
    glm::vec3 lookup(glm::vec2 uv) const {
        const float x = uv.x * float(width) - 0.5f, y = std::clamp(uv.y * float(height) - 0.5f, 0.0f, float(height - 1));
        const float fx = std::floor(x), fy = std::floor(y);
        const float tx = x - fx, ty = y - fy;
        const int x0 = ((int(fx) % width) + width) % width, x1 = (x0 + 1) % width;
        const int y0 = int(fy), y1 = std::min(y0 + 1, height - 1);
        return (1 - ty) * ((1 - tx) * texel(x0, y0) + tx * texel(x1, y0)) + ty * ((1 - tx) * texel(x0, y1) + tx * texel(x1, y1));
    }
};

/// (u, v) of a unit direction in an unrotated map: v = theta / pi from straight up, u = 0.5 + phi / (2 pi)
/// with phi = atan2(z, x).
inline glm::vec2 latLongOf(const glm::vec3& d) {
    const float u = 0.5f + std::atan2(d.z, d.x) * (0.5f / kPi);
    const float v = std::acos(std::clamp(d.y, -1.0f, 1.0f)) / kPi;
    return {u - std::floor(u), std::min(v, 0.99999994f)};
}
/// The unit direction of (u, v) in an unrotated map, and sin(theta) (the solid angle's Jacobian:
/// dw = 2 pi^2 sin(theta) du dv).
inline glm::vec3 directionOfLatLong(glm::vec2 uv, float& sinTheta) {
    const float theta = uv.y * kPi, phi = (uv.x - 0.5f) * 2 * kPi;
    sinTheta = std::sin(theta);
    return {sinTheta * std::cos(phi), std::cos(theta), sinTheta * std::sin(phi)};
}

/// How the map's light is sampled: by the image's luminance (the default), or uniformly over the sphere
/// (kept for measuring what importance sampling gains; docs/PERFORMANCE.md).
enum class MapSampling { Importance, Uniform };

struct Map {
    static constexpr std::string_view kName = "map";
    static constexpr std::string_view kDoc =
        "An equirectangular HDR image (`file`) around the scene, turned about +Y by `rotation`; importance-sampled.";

    scene::ScalarChannel rotation{0.0};
    scene::ScalarChannel intensity{1.0};
    // Fixed settings, read by the loader's environment section (they are not animated)
    std::string file;                       ///< resolved path of the image
    bool backgroundIsMap = true;            ///< camera rays see the map; else backgroundColor
    scene::ColorChannel backgroundColor{glm::dvec3(0)};
    MapSampling sampling = MapSampling::Importance;

    static constexpr auto parameters() {
        return std::make_tuple(
            scene::number("rotation", &Map::rotation, "degrees about +Y, counterclockwise seen from above", {-1e6, 1e6, "degrees"}),
            scene::number("intensity", &Map::intensity, "multiplies the image's values", {0, 1e12, "an intensity >= 0"}));
    }

    struct State {
        float rotation = 0;  ///< radians
        float intensity = 1;
        bool backgroundIsMap = true;
        glm::vec3 backgroundColor{0};
        MapSampling sampling = MapSampling::Importance;

        /// (u, v) of the map seen looking along unit direction d.
        glm::vec2 uvOf(const glm::vec3& d) const {
            glm::vec2 uv = latLongOf(d);
            uv.x += rotation * (0.5f / kPi);
            uv.x -= std::floor(uv.x);
            return uv;
        }
        /// The direction looking at (u, v) of the map, and sin(theta).
        glm::vec3 directionOf(glm::vec2 uv, float& sinTheta) const {
            return directionOfLatLong({uv.x - rotation * (0.5f / kPi), uv.y}, sinTheta);
        }
        /// Radiance seen looking along d.
        glm::vec3 radiance(const glm::vec3& d, const LatLongImage& image) const { return intensity * image.lookup(uvOf(d)); }
        bool emits() const { return intensity > 0; }
    };
    State evaluate(double t) const {
        return {float(rotation.value(t) * pi<double> / 180), float(intensity.value(t)), backgroundIsMap,
                glm::vec3(backgroundColor.value(t)), sampling};
    }
};

}  // namespace keyray::environments
