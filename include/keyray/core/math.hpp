#pragma once
/// \file
/// Constants and small integer mixing shared by every layer.

#include <glm/geometric.hpp>
#include <glm/vec3.hpp>

#include <cmath>
#include <cstdint>

namespace keyray {

/// pi in the precision asked for.
template <typename T>
constexpr T pi = T(3.141592653589793238462643383279502884L);
constexpr float kPi = pi<float>;

/// The SplitMix64 output function (Steele et al. 2014): a strong bijective 64-bit mix.
constexpr std::uint64_t splitMix64Finalize(std::uint64_t x) {
    x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
    x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
    return x ^ (x >> 31);
}

/// One SplitMix64 step from state \p x: the golden-gamma increment, then the output function.
constexpr std::uint64_t mix64(std::uint64_t x) { return splitMix64Finalize(x + 0x9e3779b97f4a7c15ull); }

/// The top 53 bits of \p x as a double in [0, 1).
constexpr double unitInterval(std::uint64_t x) { return double(x >> 11) * 0x1p-53; }

/// A unit vector along v, or \p fallback when v has no usable length.
inline glm::dvec3 safeNormalize(const glm::dvec3& v, const glm::dvec3& fallback) {
    const double length = glm::length(v);
    return length > 1e-12 && std::isfinite(length) ? v / length : fallback;
}

}  // namespace keyray
