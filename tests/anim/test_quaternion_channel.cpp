// Orientation channels: slerp, shortest path, normalisation, derivative, extrapolation.

#include <keyray/anim/channel.hpp>
#include <keyray/anim/quaternion_channel.hpp>

#include <gtest/gtest.h>

#include <glm/gtc/quaternion.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

namespace keyray::anim {
namespace {

glm::dquat aroundY(double degrees) { return glm::angleAxis(glm::radians(degrees), glm::dvec3(0, 1, 0)); }

double angleBetween(const glm::dquat& a, const glm::dquat& b) {
    return 2 * std::acos(std::min(1.0, std::fabs(glm::dot(a, b))));
}

TEST(QuatChannel, SlerpHasConstantAngularSpeed) {
    const QuatChannel channel({{0, aroundY(0), {}}, {2, aroundY(120), {}}}, {Interpolation::Linear, {}, {}});
    for (double t = 0; t <= 2; t += 0.25) {
        EXPECT_NEAR(angleBetween(channel.value(t), aroundY(60 * t)), 0, 1e-7) << t;
        EXPECT_NEAR(glm::length(channel.value(t)), 1, 1e-12);
    }
}

TEST(QuatChannel, ShortestPathIsFixedAtBuild) {
    // 350 degrees about Y equals -10: interpolation from 0 must go the short way, through -5
    glm::dquat far = aroundY(350);
    far = -far;  // the same rotation in the other hemisphere
    const QuatChannel channel({{0, aroundY(0), {}}, {1, far, {}}}, {Interpolation::Linear, {}, {}});
    EXPECT_NEAR(angleBetween(channel.value(0.5), aroundY(-5)), 0, 1e-7);
    const QuatChannel flipped({{0, aroundY(0), {}}, {1, -far, {}}}, {Interpolation::Linear, {}, {}});
    EXPECT_NEAR(angleBetween(flipped.value(0.5), aroundY(-5)), 0, 1e-7);
}

TEST(QuatChannel, KeysAreNormalised) {
    const QuatChannel channel({{0, glm::dquat(2, 0, 0, 0), {}}}, {Interpolation::Linear, {}, {}});
    EXPECT_NEAR(glm::length(channel.value(0)), 1, 1e-15);
}

TEST(QuatChannel, DerivativeMatchesFiniteDifference) {
    const QuatChannel channel({{0, aroundY(10), {}},
                               {1, glm::angleAxis(1.0, glm::normalize(glm::dvec3(1, 2, 3))), {}},
                               {3, aroundY(-40), Interpolation::Ease}},
                              {Interpolation::Linear, {}, {}});
    for (double t : {0.3, 0.7, 1.4, 2.5}) {
        const double eps = 1e-6;
        const glm::dquat numeric = (channel.value(t + eps) - channel.value(t - eps)) / (2 * eps);
        const glm::dquat analytic = channel.sample(t).derivative;
        for (int i = 0; i < 4; ++i) EXPECT_NEAR(analytic[i], numeric[i], 1e-6) << t;
    }
}

TEST(QuatChannel, StepHoldsAndCycleRepeats) {
    const QuatChannel step({{0, aroundY(0), {}}, {1, aroundY(90), {}}}, {Interpolation::Step, {}, {}});
    EXPECT_NEAR(angleBetween(step.value(0.9), aroundY(0)), 0, 1e-12);
    const QuatChannel cycle({{0, aroundY(0), {}}, {1, aroundY(90), {}}},
                            {Interpolation::Linear, Extrapolation::Cycle, Extrapolation::Cycle});
    EXPECT_NEAR(angleBetween(cycle.value(2.5), cycle.value(0.5)), 0, 1e-7);
}

TEST(QuatChannel, RejectsUnsupportedModesAndZeroQuaternions) {
    EXPECT_THROW(QuatChannel({{0, aroundY(0), {}}}, {Interpolation::CatmullRom, {}, {}}), ChannelError);
    EXPECT_THROW(QuatChannel({{0, aroundY(0), {}}}, {Interpolation::Linear, Extrapolation::Linear, {}}), ChannelError);
    try {
        QuatChannel({{0, glm::dquat(0, 0, 0, 0), {}}}, {});
        FAIL();
    } catch (const ChannelError& e) {
        EXPECT_STREQ(e.what(), "key 0: quaternion is zero or not finite");
    }
}

/// The angle between two rotations, accurate near zero (acos of a dot product is not)
double preciseAngle(const glm::dquat& a, const glm::dquat& b) {
    const glm::dquat d = glm::conjugate(glm::normalize(a)) * glm::normalize(b);
    return 2 * std::atan2(glm::length(glm::dvec3(d.x, d.y, d.z)), std::fabs(d.w));
}

TEST(QuatChannel, HermiteIsTheNormalisedCubicOfTheComponents) {
    // Keys not unit, alternating in sign, uneven times, and tangents per second: glTF's CUBICSPLINE
    std::uint64_t state = 12345;
    auto random = [&] {
        state = state * 6364136223846793005ull + 1442695040888963407ull;
        return double(state >> 11) / double(1ull << 53) * 2 - 1;
    };
    auto randomQuat = [&] { return glm::dquat(random(), random(), random(), random()); };
    const double times[5] = {0, 0.4, 1.5, 1.7, 3};
    std::vector<QuatKey> keys;
    for (int k = 0; k < 5; ++k) {
        QuatKey key;
        key.time = times[k];
        key.value = (k % 2 ? -1.0 : 1.0) * glm::normalize(randomQuat()) * (1 + 0.1 * random());
        key.inTangent = randomQuat();
        key.outTangent = randomQuat();
        keys.push_back(key);
    }
    const QuatChannel channel(keys, {Interpolation::Hermite, {}, {}});
    double worst = 0;
    for (double t = -0.5; t <= 3.5; t += 1.0 / 64) {
        const double clamped = std::clamp(t, 0.0, 3.0);
        int k = 0;
        while (k < 3 && clamped >= times[k + 1]) ++k;
        const double h = times[k + 1] - times[k], s = (clamped - times[k]) / h, s2 = s * s, s3 = s2 * s;
        const glm::dquat direct = (2 * s3 - 3 * s2 + 1) * keys[std::size_t(k)].value + h * (s3 - 2 * s2 + s) * *keys[std::size_t(k)].outTangent +
                                  (-2 * s3 + 3 * s2) * keys[std::size_t(k) + 1].value + h * (s3 - s2) * *keys[std::size_t(k) + 1].inTangent;
        const QuatSample sample = channel.sample(t);
        worst = std::max(worst, preciseAngle(sample.value, direct));
        EXPECT_NEAR(glm::length(sample.value), 1, 1e-12);
        // The derivative against a central difference inside a segment
        if (t > 0.01 && t < 2.99 && std::fabs(t - 0.4) > 0.01 && std::fabs(t - 1.5) > 0.01 && std::fabs(t - 1.7) > 0.01) {
            const double e = 1e-6;
            glm::dquat a = channel.value(t - e), b = channel.value(t + e);
            if (glm::dot(a, sample.value) < 0) a = -a;
            if (glm::dot(b, sample.value) < 0) b = -b;
            const glm::dquat fd = (b - a) / (2 * e), d = glm::dot(sample.value, glm::normalize(direct)) < 0 ? -sample.derivative : sample.derivative;
            const glm::dquat sd = glm::dot(sample.value, a) < 0 ? -d : d;
            EXPECT_NEAR(glm::length(fd - sd), 0, 1e-5 * (1 + glm::length(fd))) << t;
        }
    }
    EXPECT_LT(worst, 1e-9);
}

TEST(QuatChannel, HermiteNeedsItsTangents) {
    QuatKey a, b;
    a.time = 0;
    b.time = 1;
    b.inTangent = glm::dquat(0, 0, 0, 0);
    EXPECT_THROW(QuatChannel({a, b}, {Interpolation::Hermite, {}, {}}), ChannelError);
    a.outTangent = glm::dquat(0, 0, 0, 0);
    EXPECT_NO_THROW(QuatChannel({a, b}, {Interpolation::Hermite, {}, {}}));
}

}  // namespace
}  // namespace keyray::anim
