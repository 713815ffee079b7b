// Unit tests of the spline module: every interpolation at its keys, at midpoints against closed forms,
// extrapolation, jumps, and the errors of bad key sets.

#include <keyray/anim/basis.hpp>
#include <keyray/anim/channel.hpp>

#include <gtest/gtest.h>

#include <cmath>

namespace keyray::anim {
namespace {

constexpr double kTight = 1e-12;

ScalarChannel make(std::vector<std::pair<double, double>> points, Interpolation kind,
                   Extrapolation before = Extrapolation::Hold, Extrapolation after = Extrapolation::Hold) {
    std::vector<Key<double>> keys;
    for (auto [t, v] : points) {
        Key<double> key;
        key.time = t;
        key.value = v;
        keys.push_back(key);
    }
    return ScalarChannel(keys, {kind, before, after});
}

// Keys at non-uniform times used by several tests
const std::vector<std::pair<double, double>> kKeys{{0, 0}, {1, 2}, {3, 1}, {3.5, 4}, {6, 3}};

TEST(Channel, InterpolatingKindsPassThroughEveryKey) {
    for (Interpolation kind : allInterpolations()) {
        if (kind == Interpolation::BSpline) continue;  // approximating
        const ScalarChannel channel = make(kKeys, kind);
        for (auto [t, v] : kKeys) EXPECT_NEAR(channel.value(t), v, kTight) << toString(kind) << " at t=" << t;
    }
}

TEST(Channel, NamesRoundTrip) {
    for (Interpolation kind : allInterpolations()) EXPECT_EQ(parseInterpolation(toString(kind)), kind);
    for (Extrapolation mode : allExtrapolations()) EXPECT_EQ(parseExtrapolation(toString(mode)), mode);
    EXPECT_EQ(toString(Interpolation::CatmullRom), "catmull-rom");
    EXPECT_EQ(toString(Interpolation::FiniteDifference), "finite-difference");
    EXPECT_EQ(toString(Extrapolation::CycleOffset), "cycle-offset");
    EXPECT_FALSE(parseInterpolation("cubic"));
}

TEST(Channel, StepHoldsUntilNextKey) {
    const ScalarChannel channel = make(kKeys, Interpolation::Step);
    EXPECT_EQ(channel.value(0.999), 0);
    EXPECT_EQ(channel.value(1.0), 2);
    EXPECT_EQ(channel.value(2.9), 2);
    EXPECT_EQ(channel.sample(2.0).derivative, 0);
}

TEST(Channel, LinearIsAffinePerSegment) {
    const ScalarChannel channel = make(kKeys, Interpolation::Linear);
    EXPECT_NEAR(channel.value(2.0), 1.5, kTight);
    EXPECT_NEAR(channel.sample(2.0).derivative, -0.5, kTight);
    EXPECT_NEAR(channel.value(0.25), 0.5, kTight);
    EXPECT_NEAR(channel.sample(0.25).derivative, 2.0, kTight);
}

TEST(Channel, EaseWorkedExample) {
    // f(0) = 0, f(1) = 1 with ease is -2t^3 + 3t^2, derivative -6t^2 + 6t
    const ScalarChannel channel = make({{0, 0}, {1, 1}}, Interpolation::Ease);
    for (double t = 0; t <= 1.0; t += 0.0625) {
        EXPECT_NEAR(channel.value(t), -2 * t * t * t + 3 * t * t, kTight);
        EXPECT_NEAR(channel.sample(t).derivative, -6 * t * t + 6 * t, kTight);
    }
}

TEST(Channel, EaseHasZeroSlopeAtEveryKey) {
    const ScalarChannel channel = make(kKeys, Interpolation::Ease);
    for (auto [t, v] : kKeys) EXPECT_NEAR(channel.sample(t).derivative, 0, kTight) << t;
    // Non-unit segment [3.5, 6]: value at the midpoint is the average
    EXPECT_NEAR(channel.value(4.75), 3.5, kTight);
}

TEST(Channel, CatmullRomTangentsMatchTheFormula) {
    const ScalarChannel channel = make(kKeys, Interpolation::CatmullRom);
    // interior: (p[i+1] - p[i-1]) / (t[i+1] - t[i-1])
    EXPECT_NEAR(channel.sample(1).derivative, (1 - 0) / (3.0 - 0), kTight);
    EXPECT_NEAR(channel.sample(3).derivative, (4 - 2) / (3.5 - 1), kTight);
    // ends: one-sided
    EXPECT_NEAR(channel.sample(0).derivative, 2.0, kTight);
    EXPECT_NEAR(channel.sample(6).derivative, (3 - 4) / 2.5, kTight);
}

TEST(Channel, FiniteDifferenceTangentsAverageTheSecants) {
    const ScalarChannel channel = make(kKeys, Interpolation::FiniteDifference);
    EXPECT_NEAR(channel.sample(1).derivative, 0.5 * (2.0 / 1 + (1 - 2) / 2.0), kTight);
    EXPECT_NEAR(channel.sample(3.5).derivative, 0.5 * ((4 - 1) / 0.5 + (3 - 4) / 2.5), kTight);
    EXPECT_NEAR(channel.sample(0).derivative, 2.0, kTight);
}

TEST(Channel, HermiteMidpointMatchesClosedForm) {
    // Segment [1, 3] with p0 = 2, p1 = 5, m0 = 1, m1 = -2 (per unit time), h = 2:
    // f(1/2) = (p0 + p1) / 2 + h (m0 - m1) / 8
    std::vector<Key<double>> keys(2);
    keys[0].time = 1;
    keys[0].value = 2;
    keys[0].outTangent = 1.0;
    keys[1].time = 3;
    keys[1].value = 5;
    keys[1].inTangent = -2.0;
    const ScalarChannel channel(keys, {Interpolation::Hermite, Extrapolation::Hold, Extrapolation::Hold});
    EXPECT_NEAR(channel.value(2), 3.5 + 2 * 3.0 / 8, kTight);
    EXPECT_NEAR(channel.sample(1).derivative, 1.0, kTight);
    EXPECT_NEAR(channel.sample(3).derivative, -2.0, kTight);
    // f'(1/2) in time: 1.5 (p1 - p0) / h - (m0 + m1) / 4
    EXPECT_NEAR(channel.sample(2).derivative, 1.5 * 3 / 2 - (1 - 2) / 4.0, kTight);
}

TEST(Channel, HermiteInAndOutTangentsDiffer) {
    std::vector<Key<double>> keys(3);
    for (int i = 0; i < 3; ++i) keys[std::size_t(i)].time = i;
    keys[1].value = 1;
    keys[1].inTangent = 3.0;
    keys[1].outTangent = -1.0;
    const ScalarChannel channel(keys, {Interpolation::Hermite, Extrapolation::Hold, Extrapolation::Hold});
    EXPECT_NEAR(channel.sample(1 - 1e-9).derivative, 3.0, 1e-6);
    EXPECT_NEAR(channel.sample(1).derivative, -1.0, kTight);
}

TEST(Channel, BezierMatchesBernsteinFormAndDerivative) {
    std::vector<Key<double>> keys(2);
    keys[0].time = 2;
    keys[0].value = 1;
    keys[0].handleOut = 4.0;
    keys[1].time = 6;
    keys[1].value = 2;
    keys[1].handleIn = -1.0;
    const ScalarChannel channel(keys, {Interpolation::Bezier, Extrapolation::Hold, Extrapolation::Hold});
    const double p1 = 1, p2 = 4, p3 = -1, p4 = 2;
    for (double u = 0; u <= 1; u += 0.125) {
        const double w = 1 - u;
        const double b = w * w * w * p1 + 3 * w * w * u * p2 + 3 * w * u * u * p3 + u * u * u * p4;
        const double db = 3 * w * w * (p2 - p1) + 6 * w * u * (p3 - p2) + 3 * u * u * (p4 - p3);
        EXPECT_NEAR(channel.value(2 + 4 * u), b, kTight);
        EXPECT_NEAR(channel.sample(2 + 4 * u).derivative, db / 4, kTight);
    }
}

TEST(Channel, BezierDefaultHandlesGiveCatmullRom) {
    const ScalarChannel bezier = make(kKeys, Interpolation::Bezier);
    const ScalarChannel catmull = make(kKeys, Interpolation::CatmullRom);
    for (double t = 0; t <= 6; t += 0.1) {
        EXPECT_NEAR(bezier.value(t), catmull.value(t), 1e-12) << t;
        EXPECT_NEAR(bezier.sample(t).derivative, catmull.sample(t).derivative, 1e-11) << t;
    }
}

TEST(Channel, NaturalTwoKeysIsLinearAndThreeKeysMatchClosedForm) {
    const ScalarChannel two = make({{0, 1}, {4, 3}}, Interpolation::Natural);
    EXPECT_NEAR(two.value(1), 1.5, kTight);
    // Three uniform keys (0,0), (1,1), (2,0): M1 = -3, so on [0,1] f = 1.5 t - 0.5 t^3
    const ScalarChannel three = make({{0, 0}, {1, 1}, {2, 0}}, Interpolation::Natural);
    for (double t = 0; t <= 1; t += 0.125) EXPECT_NEAR(three.value(t), 1.5 * t - 0.5 * t * t * t, kTight);
    EXPECT_NEAR(three.value(1.5), three.value(0.5), kTight);  // symmetric data, symmetric curve
}

TEST(Channel, NaturalNonUniformMatchesHandSolvedSystem) {
    // Keys (0,0), (1,1), (3,0): h = 1, 2; 2 (1 + 2) M1 = 6 ((0 - 1)/2 - 1) => M1 = -1.5
    const ScalarChannel channel = make({{0, 0}, {1, 1}, {3, 0}}, Interpolation::Natural);
    const double m1 = -1.5;
    // On [0,1]: f(t) = t (1 - m1/6) ... from f = y0 (1-t) + y1 t + m1 (t^3 - t) / 6
    for (double t = 0; t <= 1; t += 0.125) EXPECT_NEAR(channel.value(t), t + m1 * (t * t * t - t) / 6, kTight);
}

TEST(Channel, BSplineStartsAndEndsAtTheEndKeys) {
    const ScalarChannel channel = make(kKeys, Interpolation::BSpline);
    EXPECT_NEAR(channel.value(0), 0, kTight);
    EXPECT_NEAR(channel.value(6), 3, kTight);
    // Interior key 1: (p0 + 4 p1 + p2) / 6
    EXPECT_NEAR(channel.value(1), (0 + 8 + 1) / 6.0, kTight);
}

TEST(Channel, BSplineBasisSumsToOneAndHasThePlusOneSixthConstant) {
    for (double u = 0; u <= 1.0; u += 1.0 / 64) {
        const auto b = evaluateBasis(kBSplineBasis, u);
        EXPECT_NEAR(b[0] + b[1] + b[2] + b[3], 1.0, 1e-15);
        EXPECT_NEAR(b[2], (-3 * u * u * u + 3 * u * u + 3 * u + 1) / 6, 1e-15);
    }
    EXPECT_DOUBLE_EQ(kBSplineBasis[2][0], 1.0 / 6);
    const auto b0 = evaluateBasis(kBSplineBasis, 0);
    EXPECT_NEAR(b0[0], 1.0 / 6, 1e-15);
    EXPECT_NEAR(b0[1], 4.0 / 6, 1e-15);
    EXPECT_NEAR(b0[2], 1.0 / 6, 1e-15);
    EXPECT_NEAR(b0[3], 0, 1e-15);
}

TEST(Channel, HermiteAndBezierBasesArePartitionsOfUnity) {
    for (double u = 0; u <= 1.0; u += 1.0 / 64) {
        const auto bez = evaluateBasis(kBezierBasis, u);
        EXPECT_NEAR(bez[0] + bez[1] + bez[2] + bez[3], 1.0, 1e-15);
        const auto her = evaluateBasis(kHermiteBasis, u);
        EXPECT_NEAR(her[0] + her[1], 1.0, 1e-15);  // the value functions; slope functions add no value
    }
}

TEST(Channel, MonotoneDoesNotOvershootWhereCatmullRomDoes) {
    const std::vector<std::pair<double, double>> steps{{0, 0}, {1, 0}, {2, 1}, {3, 1}};
    const ScalarChannel monotone = make(steps, Interpolation::Monotone);
    const ScalarChannel catmull = make(steps, Interpolation::CatmullRom);
    double catmullMin = 0, monotoneMin = 0, monotoneMax = 1;
    for (double t = 0; t <= 3; t += 0.01) {
        catmullMin = std::min(catmullMin, catmull.value(t));
        monotoneMin = std::min(monotoneMin, monotone.value(t));
        monotoneMax = std::max(monotoneMax, monotone.value(t));
    }
    EXPECT_LT(catmullMin, -0.01);
    EXPECT_EQ(monotoneMin, 0);
    EXPECT_EQ(monotoneMax, 1);
}

TEST(Channel, PerKeyInterpolationOverridesTheSegmentStartingThere) {
    std::vector<Key<double>> keys(3);
    keys[0] = {0, 0, Interpolation::Step, {}, {}, {}, {}};
    keys[1] = {1, 1, std::nullopt, {}, {}, {}, {}};
    keys[2] = {2, 3, std::nullopt, {}, {}, {}, {}};
    const ScalarChannel channel(keys, {Interpolation::Linear, Extrapolation::Hold, Extrapolation::Hold});
    EXPECT_EQ(channel.value(0.5), 0);
    EXPECT_NEAR(channel.value(1.5), 2, kTight);
}

TEST(Channel, SingleKeyIsConstantEverywhere) {
    for (Extrapolation mode : allExtrapolations()) {
        const ScalarChannel channel = make({{5, 7}}, Interpolation::CatmullRom, mode, mode);
        for (double t : {-100.0, 5.0, 100.0}) {
            EXPECT_EQ(channel.value(t), 7);
            EXPECT_EQ(channel.sample(t).derivative, 0);
        }
        EXPECT_FALSE(channel.isAnimated());
    }
}

TEST(Channel, TwoKeysAtOneTimeAreAJump) {
    const ScalarChannel channel = make({{0, 0}, {1, 1}, {1, 5}, {2, 6}}, Interpolation::Linear);
    EXPECT_NEAR(channel.value(1 - 1e-12), 1, 1e-9);  // left limit: the first value
    EXPECT_EQ(channel.value(1), 5);                  // at the time: the second
    EXPECT_NEAR(channel.value(1.5), 5.5, kTight);
    // A jump as the whole channel
    const ScalarChannel only = make({{2, 1}, {2, 3}}, Interpolation::Linear);
    EXPECT_EQ(only.value(1.9), 1);
    EXPECT_EQ(only.value(2), 3);
    EXPECT_EQ(only.value(9), 3);
}

TEST(Channel, JumpSplitsGlobalSplinesIntoRuns) {
    // A natural spline on each side of the jump, each with zero end curvature at the jump
    const ScalarChannel channel = make({{0, 0}, {1, 1}, {2, 0}, {2, 10}, {3, 11}, {4, 10}}, Interpolation::Natural);
    const ScalarChannel left = make({{0, 0}, {1, 1}, {2, 0}}, Interpolation::Natural);
    const ScalarChannel right = make({{2, 10}, {3, 11}, {4, 10}}, Interpolation::Natural);
    for (double t = 0; t < 2; t += 0.1) EXPECT_NEAR(channel.value(t), left.value(t), kTight);
    for (double t = 2; t <= 4; t += 0.1) EXPECT_NEAR(channel.value(t), right.value(t), kTight);
}

TEST(Channel, ExtrapolationModes) {
    const std::vector<std::pair<double, double>> keys{{0, 1}, {2, 3}, {4, 2}};
    const ScalarChannel hold = make(keys, Interpolation::Linear, Extrapolation::Hold, Extrapolation::Hold);
    EXPECT_EQ(hold.value(-5), 1);
    EXPECT_EQ(hold.value(50), 2);
    EXPECT_EQ(hold.sample(50).derivative, 0);

    const ScalarChannel linear = make(keys, Interpolation::Linear, Extrapolation::Linear, Extrapolation::Linear);
    EXPECT_NEAR(linear.value(-1), 0, kTight);
    EXPECT_NEAR(linear.value(6), 1, kTight);
    EXPECT_NEAR(linear.sample(6).derivative, -0.5, kTight);

    const ScalarChannel cycle = make(keys, Interpolation::Linear, Extrapolation::Cycle, Extrapolation::Cycle);
    EXPECT_NEAR(cycle.value(5), cycle.value(1), kTight);
    EXPECT_NEAR(cycle.value(-3), cycle.value(1), kTight);
    EXPECT_NEAR(cycle.value(8), cycle.value(0), kTight);

    const ScalarChannel offset = make(keys, Interpolation::Linear, Extrapolation::CycleOffset, Extrapolation::CycleOffset);
    EXPECT_NEAR(offset.value(5), offset.value(1) + 1, kTight);   // one repeat, shifted by last - first = 1
    EXPECT_NEAR(offset.value(-3), offset.value(1) - 1, kTight);
    EXPECT_NEAR(offset.value(8), 3, kTight);                      // continuous: value(4) + 1

    const ScalarChannel pingpong = make(keys, Interpolation::Linear, Extrapolation::PingPong, Extrapolation::PingPong);
    EXPECT_NEAR(pingpong.value(5), pingpong.value(3), kTight);
    EXPECT_NEAR(pingpong.sample(5).derivative, -pingpong.sample(3).derivative, kTight);
    EXPECT_NEAR(pingpong.value(-1), pingpong.value(1), kTight);
    EXPECT_NEAR(pingpong.value(9), pingpong.value(1), kTight);
}

TEST(Channel, EulerRotationsAreUnbounded) {
    std::vector<Key<glm::dvec3>> keys(2);
    keys[0] = {0, {0, 0, 0}, {}, {}, {}, {}, {}};
    keys[1] = {1, {0, 720, 0}, {}, {}, {}, {}, {}};
    const Vec3Channel channel(keys, {Interpolation::Linear, Extrapolation::Hold, Extrapolation::Hold});
    EXPECT_NEAR(channel.value(0.5).y, 360, kTight);
    EXPECT_NEAR(channel.value(0.75).y, 540, kTight);
}

TEST(Channel, VectorChannelsInterpolatePerComponent) {
    std::vector<Key<glm::dvec3>> keys3;
    std::vector<ScalarChannel> components;
    for (int c = 0; c < 3; ++c) {
        std::vector<std::pair<double, double>> points;
        for (auto [t, v] : kKeys) points.emplace_back(t, v * (c + 1) - c);
        components.push_back(make(points, Interpolation::Monotone));
    }
    for (auto [t, v] : kKeys) keys3.push_back({t, {v, 2 * v - 1, 3 * v - 2}, {}, {}, {}, {}, {}});
    const Vec3Channel channel(keys3, {Interpolation::Monotone, Extrapolation::Hold, Extrapolation::Hold});
    for (double t = -1; t <= 7; t += 0.37)
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(channel.value(t)[c], components[std::size_t(c)].value(t), kTight);
}

TEST(Channel, RejectsBadKeySets) {
    auto expectError = [](std::vector<std::pair<double, double>> points, const std::string& message, long index) {
        try {
            make(points, Interpolation::Linear);
            FAIL() << "no error for " << message;
        } catch (const ChannelError& e) {
            EXPECT_EQ(std::string(e.what()), message);
            EXPECT_EQ(e.keyIndex(), index);
        }
    };
    expectError({}, "a channel needs at least one key", -1);
    expectError({{0, 0}, {2, 1}, {1, 0}}, "key 2: time 1 is before the previous key's time 2", 2);
    expectError({{0, 0}, {1, 1}, {1, 2}, {1, 3}}, "key 3: three keys at time 1 (two make a jump, three are ambiguous)", 3);
    expectError({{0, 0}, {1, std::nan("")}}, "key 1: value is not finite", 1);
    expectError({{0, 0}, {INFINITY, 1}}, "key 1: time is not finite", 1);
}

}  // namespace
}  // namespace keyray::anim
