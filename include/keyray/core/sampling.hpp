#pragma once
/// \file
/// Sample warps from the unit square, an orthonormal frame about a normal, and the MIS power heuristic:
/// the math shared by BSDFs, lights and the integrator.

#include <keyray/core/math.hpp>

#include <glm/geometric.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <cmath>

namespace keyray {

/// Cosine-weighted direction about +Z; pdf = cos(theta) / pi.
inline glm::vec3 cosineHemisphere(glm::vec2 u) {
    const float r = std::sqrt(u.x), phi = 2 * kPi * u.y;
    return {r * std::cos(phi), r * std::sin(phi), std::sqrt(std::fmax(0.0f, 1 - u.x))};
}

/// Uniform direction on the sphere; pdf = 1 / (4 pi).
inline glm::vec3 uniformSphere(glm::vec2 u) {
    const float z = 1 - 2 * u.x, r = std::sqrt(std::fmax(0.0f, 1 - z * z)), phi = 2 * kPi * u.y;
    return {r * std::cos(phi), r * std::sin(phi), z};
}

/// Uniform direction in the cone of half-angle theta_max about +Z, given 1 - cos(theta_max) (passed as
/// such so that narrow cones keep their precision); pdf = 1 / (2 pi oneMinusCosMax).
inline glm::vec3 uniformCone(glm::vec2 u, float oneMinusCosMax) {
    const float t = u.x * oneMinusCosMax, sinTheta = std::sqrt(std::fmax(0.0f, t * (2 - t)));
    const float phi = 2 * kPi * u.y;
    return {sinTheta * std::cos(phi), sinTheta * std::sin(phi), 1 - t};
}

/// 1 - cos(theta_max) of the cone a sphere of squared radius r2 subtends at squared distance d2 > r2,
/// without the cancellation of 1 - sqrt(1 - r2 / d2) for small or distant spheres.
inline float oneMinusCosCone(float r2, float d2) {
    const float sin2Max = r2 / d2;
    return sin2Max / (1 + std::sqrt(std::fmax(0.0f, 1 - sin2Max)));
}

/// Barycentrics (b1, b2) uniform on a triangle.
inline glm::vec2 uniformTriangle(glm::vec2 u) {
    const float s = std::sqrt(u.x);
    return {1 - s, u.y * s};
}

/// An orthonormal basis with +Z along n (Duff et al. 2017).
struct Frame {
    glm::vec3 x, y, z;
    explicit Frame(const glm::vec3& n) : z(n) {
        const float sign = std::copysign(1.0f, n.z);
        const float a = -1.0f / (sign + n.z), b = n.x * n.y * a;
        x = {1 + sign * n.x * n.x * a, sign * b, -sign * n.x};
        y = {b, sign + n.y * n.y * a, -n.y};
    }
    glm::vec3 toWorld(const glm::vec3& v) const { return x * v.x + y * v.y + z * v.z; }
    glm::vec3 toLocal(const glm::vec3& v) const { return {glm::dot(v, x), glm::dot(v, y), glm::dot(v, z)}; }
};

/// Power heuristic (beta = 2) for multiple importance sampling.
inline float powerHeuristic(float pdfA, float pdfB) {
    const float a = pdfA * pdfA, b = pdfB * pdfB;
    return a + b > 0 ? a / (a + b) : 0;
}

}  // namespace keyray
