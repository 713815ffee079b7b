#pragma once
/// \file
/// Random numbers and sample warps. Every random number of a pixel sample comes from a generator seeded
/// only by (scene seed, frame, pixel, sample index), so an image never depends on thread timing.

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <cmath>
#include <cstdint>

namespace keyray::render {

constexpr float kPi = 3.14159265358979323846f;

/// SplitMix64 finaliser: a strong 64-bit mix.
constexpr std::uint64_t mix64(std::uint64_t x) {
    x += 0x9e3779b97f4a7c15ull;
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
    return x ^ (x >> 31);
}

/// PCG32 (O'Neill): small, fast, and good enough for path tracing.
class Rng {
public:
    /// A stream for one pixel sample.
    Rng(std::uint64_t seed, std::uint64_t frame, std::uint64_t pixel, std::uint64_t sample) {
        state_ = mix64(mix64(mix64(seed) ^ frame) ^ pixel);
        increment_ = (mix64(state_ ^ sample) << 1u) | 1u;
        next();
        state_ += mix64(sample);
        next();
    }
    std::uint32_t next() {
        const std::uint64_t old = state_;
        state_ = old * 6364136223846793005ull + increment_;
        const auto shifted = static_cast<std::uint32_t>(((old >> 18u) ^ old) >> 27u);
        const auto rotation = static_cast<std::uint32_t>(old >> 59u);
        return (shifted >> rotation) | (shifted << ((32u - rotation) & 31u));
    }
    /// Uniform in [0, 1).
    float uniform() { return float(next() >> 8) * 0x1p-24f; }
    glm::vec2 uniform2() {
        const float a = uniform();
        return {a, uniform()};
    }

private:
    std::uint64_t state_, increment_;
};

/// The R2 low-discrepancy sequence (Roberts 2018) with a Cranley-Patterson rotation: sample i of a
/// pixel's sample positions.
inline glm::vec2 r2(std::uint32_t i, glm::vec2 rotation) {
    constexpr double a1 = 0.7548776662466927, a2 = 0.5698402909980532;  // 1/g, 1/g^2, g^3 = g + 1
    const double x = rotation.x + a1 * double(i + 1), y = rotation.y + a2 * double(i + 1);
    return {float(x - std::floor(x)), float(y - std::floor(y))};
}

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

/// Uniform direction in the cone of half-angle acos(cosMax) about +Z; pdf = 1 / (2 pi (1 - cosMax)).
inline glm::vec3 uniformCone(glm::vec2 u, float cosMax) {
    const float cosTheta = 1 - u.x * (1 - cosMax), sinTheta = std::sqrt(std::fmax(0.0f, 1 - cosTheta * cosTheta));
    const float phi = 2 * kPi * u.y;
    return {sinTheta * std::cos(phi), sinTheta * std::sin(phi), cosTheta};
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

}  // namespace keyray::render
