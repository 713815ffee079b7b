// LDR-FLIP, after the paper's description: a colour pipeline (spatial filtering by the contrast
// sensitivity of the eye in an opponent space, Hunt-adjusted CIELAB, HyAB distance, a remap that
// spends most of [0, 1] on small differences) and a feature pipeline (edges and points of the
// luminance), combined as colour^(1 - feature).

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

constexpr float kQc = 0.7f, kPc = 0.4f, kPt = 0.95f, kW = 0.082f, kQf = 0.5f;
constexpr Vec3 kD65{0.950428545377181f, 1.0f, 1.088900370798128f};
constexpr double kPi = 3.14159265358979323846;

Vec3 linearToXyz(const Vec3& c) {
    return {0.4123908f * c[0] + 0.3575843f * c[1] + 0.1804808f * c[2], 0.2126390f * c[0] + 0.7151687f * c[1] + 0.0721923f * c[2],
            0.0193308f * c[0] + 0.1191948f * c[1] + 0.9505322f * c[2]};
}

Vec3 xyzToLinear(const Vec3& c) {
    return {3.2409699f * c[0] - 1.5373832f * c[1] - 0.4986108f * c[2], -0.9692436f * c[0] + 1.8759675f * c[1] + 0.0415551f * c[2],
            0.0556301f * c[0] - 0.2039770f * c[1] + 1.0569715f * c[2]};
}

// The linear opponent space YCxCz (a linearised CIELAB), where the spatial filters apply
Vec3 xyzToYcxcz(const Vec3& c) {
    const float x = c[0] / kD65[0], y = c[1] / kD65[1], z = c[2] / kD65[2];
    return {116 * y - 16, 500 * (x - y), 200 * (y - z)};
}

Vec3 ycxczToXyz(const Vec3& c) {
    const float y = (c[0] + 16) / 116;
    return {(y + c[1] / 500) * kD65[0], y * kD65[1], (y - c[2] / 200) * kD65[2]};
}

Vec3 xyzToLab(const Vec3& c) {
    auto f = [](float t) { return t > 0.008856f ? std::cbrt(t) : 7.787f * t + 16.0f / 116; };
    const float fx = f(std::fabs(c[0]) / kD65[0]), fy = f(std::fabs(c[1]) / kD65[1]), fz = f(std::fabs(c[2]) / kD65[2]);
    return {116 * fy - 16, 500 * (fx - fy), 200 * (fy - fz)};
}

/// The Hunt effect: chroma appears lower at low luminance
Vec3 hunt(const Vec3& lab) { return {lab[0], 0.01f * lab[0] * lab[1], 0.01f * lab[0] * lab[2]}; }

float hyab(const Vec3& a, const Vec3& b) {
    return std::fabs(a[0] - b[0]) + std::sqrt((a[1] - b[1]) * (a[1] - b[1]) + (a[2] - b[2]) * (a[2] - b[2]));
}

struct Plane {
    int width = 0, height = 0;
    std::vector<Vec3> pixels;
    Vec3& at(int x, int y) { return pixels[std::size_t(y) * std::size_t(width) + std::size_t(x)]; }
    const Vec3& at(int x, int y) const { return pixels[std::size_t(y) * std::size_t(width) + std::size_t(x)]; }
};

/// Convolution with a (2r+1)^2 kernel per channel, edges clamped
Plane convolve(const Plane& image, const Plane& kernel) {
    const int r = kernel.width / 2;
    Plane out{image.width, image.height, std::vector<Vec3>(image.pixels.size())};
    for (int y = 0; y < image.height; ++y)
        for (int x = 0; x < image.width; ++x) {
            Vec3 sum{0, 0, 0};
            for (int j = -r; j <= r; ++j) {
                const int yy = std::clamp(y + j, 0, image.height - 1);
                for (int i = -r; i <= r; ++i) {
                    const Vec3& w = kernel.at(i + r, j + r);
                    const Vec3& v = image.at(std::clamp(x + i, 0, image.width - 1), yy);
                    for (int c = 0; c < 3; ++c) sum[std::size_t(c)] += w[std::size_t(c)] * v[std::size_t(c)];
                }
            }
            out.at(x, y) = sum;
        }
    return out;
}

/// The contrast sensitivity filters of the three opponent channels: sums of two Gaussians in
/// visual degrees (the paper's a1, b1, a2, b2 per channel), normalised to sum 1.
Plane spatialFilter(double ppd) {
    const Vec3 a1{1, 1, 34.1f}, b1{0.0047f, 0.0053f, 0.04f}, a2{0, 0, 13.5f}, b2{1e-5f, 1e-5f, 0.025f};
    const float largest = std::max({b1[0], b1[1], b1[2], b2[0], b2[1], b2[2]});
    const int r = int(std::ceil(3 * std::sqrt(largest / (2 * kPi * kPi)) * ppd));
    Plane k{2 * r + 1, 2 * r + 1, std::vector<Vec3>(std::size_t((2 * r + 1) * (2 * r + 1)))};
    Vec3 sum{0, 0, 0};
    for (int y = -r; y <= r; ++y)
        for (int x = -r; x <= r; ++x) {
            const double d2 = (x * x + y * y) / (ppd * ppd);
            Vec3& w = k.at(x + r, y + r);
            for (std::size_t c = 0; c < 3; ++c) {
                w[c] = float(a1[c] * std::sqrt(kPi / b1[c]) * std::exp(-kPi * kPi * d2 / b1[c]) +
                             a2[c] * std::sqrt(kPi / b2[c]) * std::exp(-kPi * kPi * d2 / b2[c]));
                sum[c] += w[c];
            }
        }
    for (Vec3& w : k.pixels)
        for (std::size_t c = 0; c < 3; ++c) w[c] /= sum[c];
    return k;
}

/// Edge (first derivative of a Gaussian) or point (second derivative) detectors in x (channel 0) and y
/// (channel 1), sigma = w ppd / 2; positive weights normalised to sum 1, negative ones to -1.
Plane detectionFilter(double ppd, bool points) {
    const float sigma = float(0.5 * kW * ppd);
    const int r = int(std::ceil(3 * sigma));
    Plane k{2 * r + 1, 2 * r + 1, std::vector<Vec3>(std::size_t((2 * r + 1) * (2 * r + 1)))};
    float positive[2] = {0, 0}, negative[2] = {0, 0};
    for (int y = -r; y <= r; ++y)
        for (int x = -r; x <= r; ++x) {
            const float g = std::exp(-float(x * x + y * y) / (2 * sigma * sigma));
            const float wx = points ? (float(x * x) / (sigma * sigma) - 1) * g : -float(x) * g;
            const float wy = points ? (float(y * y) / (sigma * sigma) - 1) * g : -float(y) * g;
            k.at(x + r, y + r) = {wx, wy, 0};
            (wx > 0 ? positive[0] : negative[0]) += std::fabs(wx);
            (wy > 0 ? positive[1] : negative[1]) += std::fabs(wy);
        }
    for (Vec3& w : k.pixels)
        for (int c = 0; c < 2; ++c) w[std::size_t(c)] /= w[std::size_t(c)] > 0 ? positive[c] : negative[c];
    return k;
}

Plane toYcxcz(const OIIO::ImageBuf& image) {
    const OIIO::ImageSpec& spec = image.spec();
    // getpixel fills only as many values as the image has channels
    KEYRAY_DCHECK_MSG(spec.nchannels >= 3, "FLIP needs RGB images (io::displayVersion makes them)");
    Plane p{spec.width, spec.height, std::vector<Vec3>(std::size_t(spec.width) * std::size_t(spec.height))};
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

/// Spatial filtering, then back to RGB (clamped to the display's gamut), CIELAB and the Hunt adjustment
Plane preprocess(const Plane& ycxcz, const Plane& filter) {
    Plane filtered = convolve(ycxcz, filter);
    for (Vec3& p : filtered.pixels) {
        Vec3 rgb = xyzToLinear(ycxczToXyz(p));
        for (float& c : rgb) c = std::clamp(c, 0.0f, 1.0f);
        p = hunt(xyzToLab(linearToXyz(rgb)));
    }
    return filtered;
}

/// The luminance features, [0, 1], in both x and y slots (the detectors filter each direction)
Plane features(const Plane& ycxcz) {
    Plane gray = ycxcz;
    for (Vec3& p : gray.pixels) {
        const float l = (p[0] + 16) / 116;
        p = {l, l, 0};
    }
    return gray;
}

}  // namespace

OIIO::ImageBuf flipMap(const OIIO::ImageBuf& test, const OIIO::ImageBuf& reference, double ppd) {
    // compareImages fails a size mismatch before it gets here; the planes below are indexed alike
    KEYRAY_DCHECK(test.spec().width == reference.spec().width && test.spec().height == reference.spec().height);
    const Plane testYcc = toYcxcz(test), refYcc = toYcxcz(reference);
    const Plane filter = spatialFilter(ppd);
    const Plane testLab = preprocess(testYcc, filter), refLab = preprocess(refYcc, filter);

    // The largest colour distance, between green and blue, sets the remap
    const float cmax = std::pow(hyab(hunt(xyzToLab(linearToXyz({0, 1, 0}))), hunt(xyzToLab(linearToXyz({0, 0, 1})))), kQc);
    const float pccmax = kPc * cmax;

    const Plane edges = detectionFilter(ppd, false), points = detectionFilter(ppd, true);
    const Plane testGray = features(testYcc), refGray = features(refYcc);
    const Plane testEdges = convolve(testGray, edges), refEdges = convolve(refGray, edges);
    const Plane testPoints = convolve(testGray, points), refPoints = convolve(refGray, points);

    OIIO::ImageBuf map(OIIO::ImageSpec(testYcc.width, testYcc.height, 1, OIIO::TypeDesc::FLOAT));
    for (int y = 0; y < testYcc.height; ++y)
        for (int x = 0; x < testYcc.width; ++x) {
            float colour = std::pow(hyab(refLab.at(x, y), testLab.at(x, y)), kQc);
            colour = colour < pccmax ? colour * kPt / pccmax : kPt + (colour - pccmax) / (cmax - pccmax) * (1 - kPt);
            auto magnitude = [](const Vec3& v) { return std::sqrt(v[0] * v[0] + v[1] * v[1]); };
            const float edgeDifference = std::fabs(magnitude(refEdges.at(x, y)) - magnitude(testEdges.at(x, y)));
            const float pointDifference = std::fabs(magnitude(refPoints.at(x, y)) - magnitude(testPoints.at(x, y)));
            const float feature = std::pow(std::max(edgeDifference, pointDifference) / std::sqrt(2.0f), kQf);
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
