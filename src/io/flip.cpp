// LDR-FLIP (Andersson et al., HPG 2020): a colour pipeline (spatial filtering by the contrast
// sensitivity of the eye in an opponent space, Hunt-adjusted CIELAB, HyAB distance, a remap that
// spends most of [0, 1] on small differences) and a feature pipeline (edges and points of the
// lightness), combined as colour^(1 - feature).
//
// The paper leaves details to its code, and the numbers people quote come from NVIDIA's own tool
// (NVlabs/flip, `flip_evaluator/cpp/FLIP.h`, BSD-3-Clause, Copyright (c) 2020-2024 NVIDIA
// CORPORATION & AFFILIATES). The constants, colour matrices and the order of the steps below follow
// that implementation so that keyray reproduces its means (tests/io/data/flip/ checks four pairs to
// 1e-4): the exact rational sRGB-to-XYZ matrix (white maps to the D65 white point, so a grey has no
// chroma), the filters as 1D kernels applied along x and then y with clamped edges (the blue-yellow
// channel's sum of two Gaussians as two separable kernels whose results add), the lightness of the
// feature detectors as Y / 116 + 16 / 116. The feature filters of a flat image cancel only up to float
// rounding, and qf = 0.5 turns a 1e-8 remainder into a 1e-4 feature value: summing in the reference's
// order keeps even that in step with it.

#include <keyray/io/flip.hpp>

#include <keyray/core/check.hpp>
#include <keyray/core/color.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

namespace keyray::io {
namespace {

using Vec3 = std::array<float, 3>;
using Vec4 = std::array<float, 4>;

// The paper's constants: colour exponent, remap breakpoints, feature width (degrees), feature exponent
constexpr float kQc = 0.7f, kPc = 0.4f, kPt = 0.95f, kW = 0.082f, kQf = 0.5f;
constexpr float kPi = 3.14159265358979f;
constexpr Vec3 kD65{0.950428545f, 1.0f, 1.088900371f};
constexpr Vec3 kInvD65{1.052156925f, 1.0f, 0.918357670f};

// The contrast sensitivity functions of the three opponent channels as sums of Gaussians
// a sqrt(pi / b) exp(-pi^2 x^2 / b) in visual degrees (the paper's Table 1; a2 = 0 for Y and Cx)
constexpr Vec3 kA1{1.0f, 1.0f, 34.1f}, kB1{0.0047f, 0.0053f, 0.04f}, kA2{0.0f, 0.0f, 13.5f}, kB2{1e-5f, 1e-5f, 0.025f};

Vec3 linearToXyz(const Vec3& c) {
    // sRGB primaries, D65 white, as exact ratios
    constexpr float a11 = 10135552.0f / 24577794.0f, a12 = 8788810.0f / 24577794.0f, a13 = 4435075.0f / 24577794.0f;
    constexpr float a21 = 2613072.0f / 12288897.0f, a22 = 8788810.0f / 12288897.0f, a23 = 887015.0f / 12288897.0f;
    constexpr float a31 = 1425312.0f / 73733382.0f, a32 = 8788810.0f / 73733382.0f, a33 = 70074185.0f / 73733382.0f;
    return {a11 * c[0] + a12 * c[1] + a13 * c[2], a21 * c[0] + a22 * c[1] + a23 * c[2], a31 * c[0] + a32 * c[1] + a33 * c[2]};
}

Vec3 xyzToLinear(const Vec3& c) {
    return {3.241003275f * c[0] - 1.537398934f * c[1] - 0.498615861f * c[2],
            -0.969224334f * c[0] + 1.875930071f * c[1] + 0.041554224f * c[2],
            0.055639423f * c[0] - 0.204011202f * c[1] + 1.057148933f * c[2]};
}

// The linear opponent space YCxCz (a linearised CIELAB), where the spatial filters apply
Vec3 xyzToYcxcz(const Vec3& c) {
    const float x = c[0] * kInvD65[0], y = c[1] * kInvD65[1], z = c[2] * kInvD65[2];
    return {116 * y - 16, 500 * (x - y), 200 * (y - z)};
}

Vec3 ycxczToXyz(const Vec3& c) {
    const float y = (c[0] + 16) / 116;
    return {(y + c[1] / 500) * kD65[0], y * kD65[1], (y - c[2] / 200) * kD65[2]};
}

Vec3 xyzToLab(const Vec3& c) {
    constexpr float delta = 6.0f / 29, deltaCube = delta * delta * delta, factor = 1 / (3 * delta * delta), term = 4.0f / 29;
    auto f = [&](float t) { return t > deltaCube ? std::cbrt(t) : factor * t + term; };
    const float fx = f(c[0] * kInvD65[0]), fy = f(c[1] * kInvD65[1]), fz = f(c[2] * kInvD65[2]);
    return {116 * fy - 16, 500 * (fx - fy), 200 * (fy - fz)};
}

/// The Hunt effect: chroma appears lower at low luminance
Vec3 hunt(const Vec3& lab) { return {lab[0], 0.01f * lab[0] * lab[1], 0.01f * lab[0] * lab[2]}; }

float hyab(const Vec3& a, const Vec3& b) {
    return std::fabs(a[0] - b[0]) + std::sqrt((a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

template <typename T>
struct Plane {
    int width = 0, height = 0;
    std::vector<T> pixels;
    Plane(int w, int h) : width(w), height(h), pixels(std::size_t(w) * std::size_t(h)) {}
    T& at(int x, int y) { return pixels[std::size_t(y) * std::size_t(width) + std::size_t(x)]; }
    const T& at(int x, int y) const { return pixels[std::size_t(y) * std::size_t(width) + std::size_t(x)]; }
};

/// 1D kernels of the spatial filters, taps -r..r: {Y, Cx, first Cz Gaussian, second Cz Gaussian}.
/// Y and Cx are single Gaussians, separable as they are, normalised to sum 1. Cz's sum of two
/// Gaussians is not separable: each Gaussian is split into two equal 1D factors (the square root of
/// its amplitude in each), the two 2D results add, and both are divided by the 2D sum S1^2 + S2^2.
std::vector<Vec4> spatialKernels(float ppd) {
    const float largest = std::max({kB1[0], kB1[1], kB1[2], kB2[0], kB2[1], kB2[2]});
    const int r = int(std::ceil(3 * std::sqrt(largest / (2 * kPi * kPi)) * ppd));
    auto gaussian = [](float x2, float a, float b) { return a * std::sqrt(kPi / b) * std::exp(-kPi * kPi * x2 / b); };
    auto gaussianSqrt = [](float x2, float a, float b) { return std::sqrt(a * std::sqrt(kPi / b)) * std::exp(-kPi * kPi * x2 / b); };
    std::vector<Vec4> k(std::size_t(2 * r + 1));
    Vec4 sum{0, 0, 0, 0};
    const float dx = 1 / ppd;
    for (int i = -r; i <= r; ++i) {
        const float x = float(i) * dx, x2 = x * x;
        Vec4& w = k[std::size_t(i + r)];
        w = {gaussian(x2, kA1[0], kB1[0]), gaussian(x2, kA1[1], kB1[1]), gaussianSqrt(x2, kA1[2], kB1[2]), gaussianSqrt(x2, kA2[2], kB2[2])};
        for (std::size_t c = 0; c < 4; ++c) sum[c] += w[c];
    }
    const float czNorm = 1 / std::sqrt(sum[2] * sum[2] + sum[3] * sum[3]);
    for (Vec4& w : k) w = {w[0] / sum[0], w[1] / sum[1], w[2] * czNorm, w[3] * czNorm};
    return k;
}

/// 1D kernels of the feature detectors, sigma = w ppd / 2: {Gaussian, first derivative, second
/// derivative}. The Gaussian sums to 1; the derivatives' positive weights to 1, negative ones to -1.
/// The 2D edge detector in x is derivative(x) Gaussian(y), and so on.
std::vector<Vec3> featureKernels(float ppd) {
    const float sigma = 0.5f * kW * ppd;
    const int r = int(std::ceil(3 * sigma));
    std::vector<Vec3> k(std::size_t(2 * r + 1));
    float gSum = 0, dPositive = 0, dNegative = 0, ddPositive = 0, ddNegative = 0;
    for (int i = -r; i <= r; ++i) {
        const float x = float(i), g = std::exp(-(x * x) / (2 * sigma * sigma));
        const float dg = -x * g, ddg = (x * x / (sigma * sigma) - 1) * g;
        gSum += g;
        (dg > 0 ? dPositive : dNegative) += std::fabs(dg);
        (ddg > 0 ? ddPositive : ddNegative) += std::fabs(ddg);
        k[std::size_t(i + r)] = {g, dg, ddg};
    }
    for (Vec3& w : k) w = {w[0] / gSum, w[1] / (w[1] > 0 ? dPositive : dNegative), w[2] / (w[2] > 0 ? ddPositive : ddNegative)};
    return k;
}

Plane<Vec3> toYcxcz(const OIIO::ImageBuf& image) {
    const OIIO::ImageSpec& spec = image.spec();
    // getpixel fills only as many values as the image has channels
    KEYRAY_DCHECK_MSG(spec.nchannels >= 3, "FLIP needs RGB images (io::displayVersion makes them)");
    Plane<Vec3> p(spec.width, spec.height);
    float v[3];
    for (int y = 0; y < spec.height; ++y)
        for (int x = 0; x < spec.width; ++x) {
            image.getpixel(spec.x + x, spec.y + y, v, 3);
            const Vec3 linear{srgbToLinear(std::clamp(v[0], 0.0f, 1.0f)), srgbToLinear(std::clamp(v[1], 0.0f, 1.0f)),
                              srgbToLinear(std::clamp(v[2], 0.0f, 1.0f))};
            p.at(x, y) = xyzToYcxcz(linearToXyz(linear));
        }
    return p;
}

/// Spatial filtering (x, then y, edges clamped), then back to RGB clamped to the display's gamut,
/// CIELAB and the Hunt adjustment
Plane<Vec3> filteredLab(const Plane<Vec3>& ycxcz, const std::vector<Vec4>& kernel) {
    const int w = ycxcz.width, h = ycxcz.height, r = int(kernel.size()) / 2;
    Plane<Vec4> rows(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            Vec4 sum{0, 0, 0, 0};
            for (int i = -r; i <= r; ++i) {
                const Vec4& k = kernel[std::size_t(i + r)];
                const Vec3& v = ycxcz.at(std::clamp(x + i, 0, w - 1), y);
                sum = {sum[0] + k[0] * v[0], sum[1] + k[1] * v[1], sum[2] + k[2] * v[2], sum[3] + k[3] * v[2]};
            }
            rows.at(x, y) = sum;
        }
    Plane<Vec3> lab(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            Vec4 sum{0, 0, 0, 0};
            for (int j = -r; j <= r; ++j) {
                const Vec4& k = kernel[std::size_t(j + r)];
                const Vec4& v = rows.at(x, std::clamp(y + j, 0, h - 1));
                sum = {sum[0] + k[0] * v[0], sum[1] + k[1] * v[1], sum[2] + k[2] * v[2], sum[3] + k[3] * v[3]};
            }
            Vec3 rgb = xyzToLinear(ycxczToXyz({sum[0], sum[1], sum[2] + sum[3]}));
            for (float& c : rgb) c = std::clamp(c, 0.0f, 1.0f);
            lab.at(x, y) = hunt(xyzToLab(linearToXyz(rgb)));
        }
    return lab;
}

/// Edge and point strengths of the lightness (Y of YCxCz mapped to [0, 1]): {|gradient|, |second derivatives|}
Plane<std::array<float, 2>> featureStrengths(const Plane<Vec3>& ycxcz, const std::vector<Vec3>& kernel) {
    const int w = ycxcz.width, h = ycxcz.height, r = int(kernel.size()) / 2;
    // Along x: first and second derivative, and the Gaussian for the y detectors
    Plane<Vec3> rows(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            Vec3 sum{0, 0, 0};
            for (int i = -r; i <= r; ++i) {
                const Vec3& k = kernel[std::size_t(i + r)];
                const float l = ycxcz.at(std::clamp(x + i, 0, w - 1), y)[0] * (1.0f / 116) + 16.0f / 116;
                sum = {sum[0] + k[1] * l, sum[1] + k[2] * l, sum[2] + k[0] * l};
            }
            rows.at(x, y) = sum;
        }
    // Along y: the Gaussian for the x detectors, the derivatives for the y ones
    Plane<std::array<float, 2>> out(w, h);
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x) {
            float dx = 0, ddx = 0, dy = 0, ddy = 0;
            for (int j = -r; j <= r; ++j) {
                const Vec3& k = kernel[std::size_t(j + r)];
                const Vec3& v = rows.at(x, std::clamp(y + j, 0, h - 1));
                dx += k[0] * v[0];
                ddx += k[0] * v[1];
                dy += k[1] * v[2];
                ddy += k[2] * v[2];
            }
            out.at(x, y) = {std::sqrt(dx * dx + dy * dy), std::sqrt(ddx * ddx + ddy * ddy)};
        }
    return out;
}

}  // namespace

OIIO::ImageBuf flipMap(const OIIO::ImageBuf& test, const OIIO::ImageBuf& reference, double ppd) {
    // compareImages fails a size mismatch before it gets here; the planes below are indexed alike
    KEYRAY_DCHECK(test.spec().width == reference.spec().width && test.spec().height == reference.spec().height);
    const float p = float(ppd);
    const Plane<Vec3> testYcc = toYcxcz(test), refYcc = toYcxcz(reference);
    const std::vector<Vec4> spatial = spatialKernels(p);
    const Plane<Vec3> testLab = filteredLab(testYcc, spatial), refLab = filteredLab(refYcc, spatial);
    const std::vector<Vec3> detectors = featureKernels(p);
    const auto testFeatures = featureStrengths(testYcc, detectors), refFeatures = featureStrengths(refYcc, detectors);

    // The largest colour distance, between green and blue, sets the remap
    const float cmax = std::pow(hyab(hunt(xyzToLab(linearToXyz({0, 1, 0}))), hunt(xyzToLab(linearToXyz({0, 0, 1})))), kQc);
    const float pccmax = kPc * cmax;

    OIIO::ImageBuf map(OIIO::ImageSpec(testYcc.width, testYcc.height, 1, OIIO::TypeDesc::FLOAT));
    for (int y = 0; y < testYcc.height; ++y)
        for (int x = 0; x < testYcc.width; ++x) {
            float colour = std::pow(hyab(refLab.at(x, y), testLab.at(x, y)), kQc);
            colour = colour < pccmax ? colour * (kPt / pccmax) : kPt + (colour - pccmax) / (cmax - pccmax) * (1 - kPt);
            const auto& a = refFeatures.at(x, y);
            const auto& b = testFeatures.at(x, y);
            const float difference = std::max(std::fabs(a[0] - b[0]), std::fabs(a[1] - b[1]));
            const float feature = std::pow(difference / std::sqrt(2.0f), kQf);
            const float value = std::pow(colour, 1 - feature);
            map.setpixel(x, y, &value, 1);
        }
    return map;
}

double meanFlip(const OIIO::ImageBuf& test, const OIIO::ImageBuf& reference, double ppd) {
    const OIIO::ImageBuf map = flipMap(test, reference, ppd);
    double sum = 0;
    std::size_t n = 0;
    for (OIIO::ImageBuf::ConstIterator<float> p(map); !p.done(); ++p, ++n) sum += p[0];
    return n ? sum / double(n) : 0;
}

}  // namespace keyray::io
