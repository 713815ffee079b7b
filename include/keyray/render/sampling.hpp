#pragma once
/// \file
/// Random numbers for pixel samples (the warps are in core/sampling.hpp). Every random number of a pixel sample comes from a generator seeded
/// only by (scene seed, frame, pixel, sample index), so an image never depends on thread timing.

#include <keyray/core/math.hpp>
#include <keyray/core/sampling.hpp>

#include <glm/vec2.hpp>
#include <glm/vec3.hpp>

#include <cmath>
#include <cstdint>

namespace keyray::render {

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

}  // namespace keyray::render
