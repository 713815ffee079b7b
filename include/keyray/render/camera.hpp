#pragma once
/// \file
/// A pinhole camera: turns film positions into primary rays.

#include <keyray/scene/snapshot.hpp>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include <cmath>

namespace keyray::render {

class PinholeCamera {
public:
    PinholeCamera(const scene::CameraState& state, int width, int height)
        : origin_(state.position), forward_(state.forward), width_(float(width)), height_(float(height)) {
        const float tanHalf = std::tan(glm::radians(float(state.fovDegrees)) / 2);
        right_ = glm::vec3(state.right) * (tanHalf * width_ / height_);
        up_ = glm::vec3(state.up) * tanHalf;
    }
    const glm::vec3& origin() const { return origin_; }
    const glm::vec3& forward() const { return forward_; }
    /// The unit direction through film position (x, y) in pixels, y down from the top row.
    glm::vec3 direction(float x, float y) const {
        const float sx = 2 * x / width_ - 1, sy = 1 - 2 * y / height_;
        return glm::normalize(forward_ + sx * right_ + sy * up_);
    }

private:
    glm::vec3 origin_, forward_, right_, up_;
    float width_, height_;
};

}  // namespace keyray::render
