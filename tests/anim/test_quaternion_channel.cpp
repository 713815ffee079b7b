// Orientation channels: slerp, shortest path, normalisation, derivative, extrapolation.

#include <keyray/anim/channel.hpp>
#include <keyray/anim/quaternion_channel.hpp>

#include <gtest/gtest.h>

#include <glm/gtc/quaternion.hpp>

#include <cmath>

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

}  // namespace
}  // namespace keyray::anim
