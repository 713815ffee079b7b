#pragma once
/// \file
/// The camera: turns film positions into primary rays. A pinhole, or a thin lens (depth of field) with a
/// round or polygonal aperture; and the camera at a ray's time inside an open shutter.

#include <keyray/core/math.hpp>
#include <keyray/core/sampling.hpp>
#include <keyray/scene/snapshot.hpp>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include <algorithm>
#include <cmath>
#include <vector>

namespace keyray::render {

/// A point of the unit disc from a point of [0, 1)^2 (Shirley and Chiu's concentric map), or, with
/// \p blades >= 3, of the regular polygon with that many corners on the unit circle, the first at
/// \p rotationDegrees from +x: uniform by area either way.
inline glm::vec2 sampleAperture(glm::vec2 u, int blades, float rotationDegrees) {
    if (blades >= 3) {
        const float scaled = u.x * float(blades);
        const int k = std::min(int(scaled), blades - 1);
        const glm::vec2 b = uniformTriangle({scaled - float(k), u.y});
        const float step = 2 * kPi / float(blades), a0 = glm::radians(rotationDegrees) + step * float(k);
        const glm::vec2 v0(std::cos(a0), std::sin(a0)), v1(std::cos(a0 + step), std::sin(a0 + step));
        return b.x * v0 + b.y * v1;  // the third corner is the centre
    }
    const glm::vec2 o = 2.0f * u - glm::vec2(1);
    if (o.x == 0 && o.y == 0) return glm::vec2(0);
    float r, theta;
    if (std::fabs(o.x) > std::fabs(o.y)) {
        r = o.x;
        theta = kPi / 4 * (o.y / o.x);
    } else {
        r = o.y;
        theta = kPi / 2 - kPi / 4 * (o.x / o.y);
    }
    return r * glm::vec2(std::cos(theta), std::sin(theta));
}

class PinholeCamera {
public:
    PinholeCamera(const scene::CameraState& state, int width, int height)
        : origin_(state.position), forward_(state.forward), unitRight_(state.right), unitUp_(state.up), width_(float(width)),
          height_(float(height)), lensRadius_(float(state.lensRadius)), focusDistance_(float(state.focusDistance)), blades_(state.blades),
          bladeRotation_(float(state.bladeRotation)) {
        const float tanHalf = std::tan(glm::radians(float(state.fovDegrees)) / 2);
        right_ = glm::vec3(state.right) * (tanHalf * width_ / height_);
        up_ = glm::vec3(state.up) * tanHalf;
    }
    const glm::vec3& origin() const { return origin_; }
    const glm::vec3& forward() const { return forward_; }
    bool hasLens() const { return lensRadius_ > 0; }
    /// The unit direction through film position (x, y) in pixels, y down from the top row.
    glm::vec3 direction(float x, float y) const {
        const float sx = 2 * x / width_ - 1, sy = 1 - 2 * y / height_;
        return glm::normalize(forward_ + sx * right_ + sy * up_);
    }
    /// The primary ray through film position (x, y) from lens position \p uLens in [0, 1)^2: with no
    /// lens exactly origin() and direction(x, y); with one, from a point of the aperture towards where
    /// the pinhole ray meets the plane of focus, so that points on that plane stay sharp.
    void ray(float x, float y, glm::vec2 uLens, glm::vec3& rayOrigin, glm::vec3& rayDirection) const {
        rayOrigin = origin_;
        rayDirection = direction(x, y);
        if (!hasLens()) return;
        const glm::vec3 focus = origin_ + rayDirection * (focusDistance_ / glm::dot(rayDirection, forward_));
        const glm::vec2 lens = lensRadius_ * sampleAperture(uLens, blades_, bladeRotation_);
        rayOrigin = origin_ + lens.x * unitRight_ + lens.y * unitUp_;
        rayDirection = glm::normalize(focus - rayOrigin);
    }
    /// The film position (pixels, y down) that a world point projects to through the lens centre, or
    /// NaN behind the camera.
    glm::vec2 project(const glm::vec3& p) const {
        const glm::vec3 d = p - origin_;
        const float z = glm::dot(d, forward_);
        if (!(z > 0)) return glm::vec2(std::nanf(""));
        const float sx = glm::dot(d, right_) / (z * glm::dot(right_, right_));
        const float sy = glm::dot(d, up_) / (z * glm::dot(up_, up_));
        return {(sx + 1) * width_ / 2, (1 - sy) * height_ / 2};
    }

private:
    glm::vec3 origin_, forward_, unitRight_, unitUp_, right_, up_;
    float width_, height_;
    float lensRadius_, focusDistance_;
    int blades_;
    float bladeRotation_;
};

/// The camera across an open shutter: its states at evenly spaced times, interpolated for a ray's time
/// (position, lens and fov linearly; the view's frame by normalised interpolation, made orthonormal).
class CameraMotion {
public:
    /// \p states at times 0, 1 / (n - 1), ..., 1 of the shutter (one state: the camera does not move).
    explicit CameraMotion(std::vector<scene::CameraState> states) : states_(std::move(states)) {}
    bool moves() const { return states_.size() > 1; }
    /// The camera at shutter time \p time in [0, 1].
    scene::CameraState at(float time) const {
        if (states_.size() == 1) return states_.front();
        const float scaled = std::clamp(time, 0.0f, 1.0f) * float(states_.size() - 1);
        const std::size_t i = std::min(std::size_t(scaled), states_.size() - 2);
        const double f = double(scaled) - double(i);
        const scene::CameraState &a = states_[i], &b = states_[i + 1];
        scene::CameraState c = a;
        c.position = glm::mix(a.position, b.position, f);
        c.forward = glm::normalize(glm::mix(a.forward, b.forward, f));
        c.right = glm::normalize(glm::cross(c.forward, glm::mix(a.up, b.up, f)));
        c.up = glm::cross(c.right, c.forward);
        c.fovDegrees = a.fovDegrees + (b.fovDegrees - a.fovDegrees) * f;
        c.lensRadius = a.lensRadius + (b.lensRadius - a.lensRadius) * f;
        c.focusDistance = a.focusDistance + (b.focusDistance - a.focusDistance) * f;
        c.bladeRotation = a.bladeRotation + (b.bladeRotation - a.bladeRotation) * f;
        return c;
    }

private:
    std::vector<scene::CameraState> states_;
};

}  // namespace keyray::render
