#pragma once
/// \file
/// The cubic basis functions behind the spline module, as power-basis coefficient matrices:
/// basis function j is b_j(u) = M[j][0] + M[j][1] u + M[j][2] u^2 + M[j][3] u^3 on u in [0, 1].
/// A segment's polynomial is then c_k = sum_j M[j][k] P_j for its four control values P_j.

#include <array>

namespace keyray::anim {

using CubicBasis = std::array<std::array<double, 4>, 4>;

/// Cubic Hermite, controls (p0, p1, h m0, h m1): values at the ends and slopes scaled by the segment
/// length h.  h00 = 2u^3 - 3u^2 + 1, h01 = -2u^3 + 3u^2, h10 = u^3 - 2u^2 + u, h11 = u^3 - u^2.
inline constexpr CubicBasis kHermiteBasis{{
    {1, 0, -3, 2},
    {0, 0, 3, -2},
    {0, 1, -2, 1},
    {0, 0, -1, 1},
}};

/// Cubic Bernstein (Bezier), controls (p1, p2, p3, p4):
/// (1-u)^3, 3u(1-u)^2, 3u^2(1-u), u^3.
inline constexpr CubicBasis kBezierBasis{{
    {1, -3, 3, -1},
    {0, 3, -6, 3},
    {0, 0, 3, -3},
    {0, 0, 0, 1},
}};

/// Uniform cubic B-spline, controls (p[i-1], p[i], p[i+1], p[i+2]). Derived from the convolution of
/// box functions; on one segment:
///   b0 = (1-u)^3 / 6
///   b1 = (3u^3 - 6u^2 + 4) / 6
///   b2 = (-3u^3 + 3u^2 + 3u + 1) / 6      (the constant term is +1/6; a widely copied version has -1)
///   b3 = u^3 / 6
/// They sum to 1 for every u: the constant terms sum to 6/6 and every other power cancels.
inline constexpr CubicBasis kBSplineBasis{{
    {1.0 / 6, -3.0 / 6, 3.0 / 6, -1.0 / 6},
    {4.0 / 6, 0.0, -6.0 / 6, 3.0 / 6},
    {1.0 / 6, 3.0 / 6, 3.0 / 6, -3.0 / 6},
    {0.0, 0.0, 0.0, 1.0 / 6},
}};

/// The four basis functions of \p basis at \p u.
constexpr std::array<double, 4> evaluateBasis(const CubicBasis& basis, double u) {
    std::array<double, 4> values{};
    for (int j = 0; j < 4; ++j) {
        const auto& m = basis[std::size_t(j)];
        values[std::size_t(j)] = m[0] + u * (m[1] + u * (m[2] + u * m[3]));
    }
    return values;
}

/// Power-basis coefficients c0..c3 of the segment sum_j b_j(u) P_j.
template <typename T>
constexpr std::array<T, 4> combineBasis(const CubicBasis& basis, const T& p0, const T& p1, const T& p2, const T& p3) {
    std::array<T, 4> c{};
    for (std::size_t k = 0; k < 4; ++k)
        c[k] = basis[0][k] * p0 + basis[1][k] * p1 + basis[2][k] * p2 + basis[3][k] * p3;
    return c;
}

}  // namespace keyray::anim
