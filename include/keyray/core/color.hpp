#pragma once
/// \file
/// The sRGB transfer function, both ways, for one channel.

#include <algorithm>
#include <cmath>

namespace keyray {

/// sRGB-encoded value in [0, 1] to linear.
template <typename T>
T srgbToLinear(T c) {
    return c <= T(0.04045) ? c / T(12.92) : std::pow((c + T(0.055)) / T(1.055), T(2.4));
}

/// Linear value to sRGB-encoded, clipped to [0, 1] first.
template <typename T>
T linearToSrgb(T c) {
    c = std::clamp(c, T(0), T(1));
    return c <= T(0.0031308) ? T(12.92) * c : T(1.055) * std::pow(c, T(1) / T(2.4)) - T(0.055);
}

}  // namespace keyray
