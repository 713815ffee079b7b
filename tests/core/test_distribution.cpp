// The piecewise-constant distributions (core/distribution.hpp): every sample's reported density is the
// density of its point, the densities integrate to 1, and a chi-squared test compares sample counts per
// cell with what the density predicts.

#include <keyray/core/distribution.hpp>

#include "../common/chi2.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

namespace keyray {
namespace {

using testing_support::chi2Test;

/// A reproducible uniform number in [0, 1).
class Uniform {
public:
    explicit Uniform(unsigned seed) : engine_(seed) {}
    float operator()() { return std::min(std::uniform_real_distribution<float>(0, 1)(engine_), 0.99999994f); }

private:
    std::mt19937 engine_;
};

/// A function with a wide range, zero cells and a spike, as an HDR image row has.
std::vector<float> spiky(std::size_t n, unsigned seed) {
    Uniform u(seed);
    std::vector<float> f(n);
    for (std::size_t i = 0; i < n; ++i) f[i] = i % 7 == 3 ? 0.0f : std::pow(u(), 3.0f) * 10;
    f[n / 3] = 500;
    return f;
}

TEST(Distribution1D, SampleReportsThePdfOfItsPoint) {
    const std::vector<float> f = spiky(37, 1);
    const Distribution1D d(f.data(), f.size());
    Uniform u(2);
    for (int i = 0; i < 10000; ++i) {
        float pdf;
        std::size_t cell;
        const float x = d.sample(u(), pdf, cell);
        ASSERT_GE(x, 0.0f);
        ASSERT_LT(x, 1.0f);
        ASSERT_GT(pdf, 0.0f) << "a sample in a cell of value 0";
        EXPECT_EQ(cell, d.cellOf(x));
        EXPECT_FLOAT_EQ(pdf, d.pdf(x));
    }
}

TEST(Distribution1D, DensityIsTheFunctionOverItsIntegral) {
    const std::vector<float> f = {1, 3, 0, 4};
    const Distribution1D d(f.data(), f.size());
    EXPECT_FLOAT_EQ(d.integral(), 2.0f);
    for (std::size_t i = 0; i < f.size(); ++i) EXPECT_FLOAT_EQ(d.cellPdf(i), f[i] / 2.0f);
    EXPECT_FLOAT_EQ(d.pdf(0.3f), 1.5f);
}

TEST(Distribution1D, NonFiniteAndNegativeValuesCountAsZero) {
    const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
    const std::vector<float> f = {nan, 2, -5, inf, 2};
    const Distribution1D d(f.data(), f.size());
    EXPECT_FLOAT_EQ(d.integral(), 0.8f);
    for (std::size_t i : {0u, 2u, 3u}) EXPECT_EQ(d.cellPdf(i), 0.0f);
    EXPECT_FLOAT_EQ(d.cellPdf(1), 2.5f);
    float pdf;
    std::size_t cell;
    for (float u : {0.0f, 0.25f, 0.4999f, 0.5f, 0.75f, 0.99999994f}) {
        d.sample(u, pdf, cell);
        EXPECT_TRUE(cell == 1 || cell == 4) << "u " << u << " gave cell " << cell;
        EXPECT_FLOAT_EQ(pdf, 2.5f);
    }
}

TEST(Distribution1D, AllZeroIsUniform) {
    const std::vector<float> f(8, 0.0f);
    const Distribution1D d(f.data(), f.size());
    EXPECT_TRUE(d.uniform());
    EXPECT_EQ(d.integral(), 0.0f);
    float pdf;
    std::size_t cell;
    EXPECT_FLOAT_EQ(d.sample(0.6f, pdf, cell), 0.6f);
    EXPECT_FLOAT_EQ(pdf, 1.0f);
    EXPECT_EQ(cell, 4u);
}

TEST(Distribution1D, Chi2SampledCellsMatchPdf) {
    const std::vector<float> f = spiky(50, 3);
    const Distribution1D d(f.data(), f.size());
    constexpr int kSamples = 200000;
    std::vector<double> observed(f.size(), 0), expected(f.size());
    Uniform u(4);
    for (int i = 0; i < kSamples; ++i) {
        float pdf;
        std::size_t cell;
        d.sample(u(), pdf, cell);
        observed[cell] += 1;
    }
    for (std::size_t i = 0; i < f.size(); ++i) expected[i] = double(d.cellPdf(i)) / double(f.size()) * kSamples;
    EXPECT_TRUE(chi2Test(observed, expected, kSamples, 0.01, [](std::size_t i) { return "cell " + std::to_string(i); }));
}

TEST(Distribution2D, PdfIntegratesToOneAndIsProportionalToTheFunction) {
    const std::size_t w = 24, h = 10;
    const std::vector<float> f = spiky(w * h, 5);
    const Distribution2D d(f.data(), w, h);
    double total = 0;
    for (std::size_t y = 0; y < h; ++y)
        for (std::size_t x = 0; x < w; ++x) {
            const glm::vec2 centre((float(x) + 0.5f) / float(w), (float(y) + 0.5f) / float(h));
            const float pdf = d.pdf(centre);
            total += double(pdf) / double(w * h);
            EXPECT_NEAR(pdf, f[y * w + x] / d.integral(), 1e-4 * (1 + pdf)) << "cell " << x << ", " << y;
        }
    EXPECT_NEAR(total, 1.0, 1e-5);
}

TEST(Distribution2D, SampleReportsThePdfOfItsPoint) {
    const std::size_t w = 16, h = 9;
    const std::vector<float> f = spiky(w * h, 6);
    const Distribution2D d(f.data(), w, h);
    Uniform u(7);
    for (int i = 0; i < 10000; ++i) {
        float pdf;
        const glm::vec2 p = d.sample({u(), u()}, pdf);
        ASSERT_GT(pdf, 0.0f);
        ASSERT_TRUE(p.x >= 0 && p.x < 1 && p.y >= 0 && p.y < 1);
        EXPECT_FLOAT_EQ(pdf, d.pdf(p));
    }
}

TEST(Distribution2D, Chi2SampledCellsMatchPdf) {
    const std::size_t w = 20, h = 12;
    std::vector<float> f = spiky(w * h, 8);
    for (std::size_t x = 0; x < w; ++x) f[5 * w + x] = 0;  // an empty row: never chosen by the marginal
    const Distribution2D d(f.data(), w, h);
    constexpr int kSamples = 400000;
    std::vector<double> observed(w * h, 0), expected(w * h);
    Uniform u(9);
    for (int i = 0; i < kSamples; ++i) {
        float pdf;
        const glm::vec2 p = d.sample({u(), u()}, pdf);
        observed[std::min(h - 1, std::size_t(p.y * float(h))) * w + std::min(w - 1, std::size_t(p.x * float(w)))] += 1;
    }
    for (std::size_t y = 0; y < h; ++y)
        for (std::size_t x = 0; x < w; ++x)
            expected[y * w + x] = double(d.pdf({(float(x) + 0.5f) / float(w), (float(y) + 0.5f) / float(h)})) / double(w * h) * kSamples;
    EXPECT_TRUE(chi2Test(observed, expected, kSamples, 0.01, [&](std::size_t i) {
        return "cell " + std::to_string(i % w) + ", " + std::to_string(i / w);
    }));
}

}  // namespace
}  // namespace keyray
