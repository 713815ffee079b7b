// The view transforms of 8-bit output at known points, their shape (monotone, black to black), and the
// 8-bit dither (unbiased, bounded, deterministic).

#include <keyray/core/color.hpp>
#include <keyray/core/view_transform.hpp>

#include <gtest/gtest.h>

#include <cmath>

namespace keyray {
namespace {

float grey(ViewTransform view, float linear, Look look = Look::None) {
    return toDisplay(glm::vec3(linear), ViewSettings{view, look, 0}).x;
}

TEST(ViewTransform, KhronosNeutralAtTheSpecificationsPoints) {
    // Below the compression start the colour only loses its offset: min < 0.08 takes x - 6.25 x^2
    EXPECT_NEAR(khronosNeutral(glm::vec3(0.04f)).x, 0.04f - (0.04f - 6.25f * 0.04f * 0.04f), 1e-7);
    EXPECT_NEAR(khronosNeutral(glm::vec3(0.5f)).x, 0.46f, 1e-6);
    // Grey 1: peak 0.96, new peak 1 - 0.24^2 / (0.96 + 0.24 - 0.76) = 0.869091, a grey stays grey
    const glm::vec3 white = khronosNeutral(glm::vec3(1));
    EXPECT_NEAR(white.x, 1 - 0.0576f / 0.44f, 1e-6);
    EXPECT_NEAR(white.y, white.x, 1e-7);
    // A saturated red moves toward the new peak: g = 1 - 1 / (0.15 (p - pn) + 1)
    const glm::vec3 red = khronosNeutral(glm::vec3(4, 0.5f, 0.5f));
    const float peak = 3.96f, newPeak = 1 - 0.0576f / (peak + 0.24f - 0.76f), g = 1 - 1 / (0.15f * (peak - newPeak) + 1);
    EXPECT_NEAR(red.x, newPeak, 1e-5);
    EXPECT_NEAR(red.y, 0.46f * newPeak / peak * (1 - g) + newPeak * g, 1e-5);
    EXPECT_NEAR(grey(ViewTransform::KhronosNeutral, 0.5f), linearToSrgb(0.46f), 1e-6);
}

TEST(ViewTransform, FilmicMatchesBlendersCurveOnGrey) {
    // Blender 3.4's filmic_to_0-70_1-03.spi1d, interpolated at the Filmic Log value of each input
    EXPECT_NEAR(grey(ViewTransform::Filmic, 0.18f), 0.50021f, 0.5f / 255);
    EXPECT_NEAR(grey(ViewTransform::Filmic, 1.0f), 0.80724f, 0.5f / 255);
    EXPECT_NEAR(grey(ViewTransform::Filmic, 0.01f), 0.10110f, 0.5f / 255);
    EXPECT_NEAR(grey(ViewTransform::Filmic, 16.0f), 0.99974f, 0.5f / 255);
    EXPECT_GT(grey(ViewTransform::Filmic, 0.18f, Look::LowContrast), grey(ViewTransform::Filmic, 0.18f, Look::HighContrast) - 0.1f);
}

TEST(ViewTransform, StandardIsExposureThenSrgb) {
    EXPECT_FLOAT_EQ(grey(ViewTransform::Standard, 0.2f), linearToSrgb(0.2f));
    EXPECT_FLOAT_EQ(toDisplay(glm::vec3(0.1f), ViewSettings{ViewTransform::Standard, Look::None, 1}).x, linearToSrgb(0.2f));
    EXPECT_NEAR(grey(ViewTransform::Standard, 7.0f), 1.0f, 1e-6);
}

TEST(ViewTransform, EveryViewAndLookIsMonotoneFromBlackToWithinRange) {
    for (const auto& [viewName, view] : viewTransformNames())
        for (const auto& [lookName, look] : lookNames()) {
            if (!lookFitsView(look, view)) continue;
            SCOPED_TRACE(std::string(viewName) + " " + std::string(lookName));
            EXPECT_EQ(grey(view, 0, look), 0.0f);  // black stays black
            float previous = 0;
            // 2^-14 to 2^10 in steps of 1/16 stop
            for (int i = 0; i <= 24 * 16; ++i) {
                const float v = grey(view, std::exp2(-14.0f + float(i) / 16), look);
                EXPECT_GE(v, previous - 1e-6f) << "at 2^" << -14.0f + float(i) / 16;
                EXPECT_LE(v, 1.0f);
                previous = v;
            }
            EXPECT_GT(previous, 0.95f);  // bright values reach white
            // AgX's grey: the polynomial fit stays grey to within its matrices' rounding
            const glm::vec3 g = toDisplay(glm::vec3(0.18f), ViewSettings{view, look, 0});
            EXPECT_NEAR(g.x, g.z, 2e-3);
        }
}

TEST(ViewTransform, LooksNeedTheirView) {
    EXPECT_TRUE(lookFitsView(Look::HighContrast, ViewTransform::Filmic));
    EXPECT_FALSE(lookFitsView(Look::HighContrast, ViewTransform::Agx));
    EXPECT_TRUE(lookFitsView(Look::Punchy, ViewTransform::KhronosNeutral));
    EXPECT_EQ(viewTransformName(ViewTransform::KhronosNeutral), "khronos-neutral");
    EXPECT_EQ(lookName(Look::LowContrast), "low-contrast");
}

TEST(Dither, TriangularBoundedAndUnbiased) {
    double sum = 0, sumSquares = 0;
    const int n = 256;
    for (std::uint32_t y = 0; y < n; ++y)
        for (std::uint32_t x = 0; x < n; ++x)
            for (std::uint32_t c = 0; c < 3; ++c) {
                const float t = ditherOffset(x, y, c);
                ASSERT_GT(t, -1.0f);
                ASSERT_LT(t, 1.0f);
                sum += t;
                sumSquares += double(t) * t;
            }
    const double count = 3.0 * n * n;
    EXPECT_NEAR(sum / count, 0, 0.005);
    EXPECT_NEAR(sumSquares / count, 1.0 / 6, 0.005);  // the variance of a triangular distribution on (-1, 1)
    EXPECT_EQ(ditherOffset(3, 4, 1), ditherOffset(3, 4, 1));
    EXPECT_NE(ditherOffset(3, 4, 1), ditherOffset(4, 3, 1));
}

TEST(Dither, QuantisedMeanIsTheValueAndEachPixelWithinOneStep) {
    // A gradient's values between 8-bit steps: the dithered mean over a flat patch is the value itself
    for (const float v : {0.1f, 0.3f + 0.25f / 255, 0.5f + 0.5f / 255, 0.77f + 0.9f / 255}) {
        double sum = 0;
        const int n = 128;
        for (std::uint32_t y = 0; y < n; ++y)
            for (std::uint32_t x = 0; x < n; ++x) {
                const int q = quantiseDithered(v, x, y, 0);
                ASSERT_LE(std::abs(q - int(std::lround(v * 255))), 1);
                sum += q;
            }
        EXPECT_NEAR(sum / (n * n) / 255, v, 0.02 / 255) << v;
    }
    // Black stays black and white white
    for (std::uint32_t x = 0; x < 64; ++x) {
        EXPECT_EQ(quantiseDithered(0, x, 7, 2), 0);
        EXPECT_EQ(quantiseDithered(1, x, 7, 2), 255);
        EXPECT_EQ(quantiseDithered(-0.5f, x, 7, 2), 0);
    }
}

}  // namespace
}  // namespace keyray
