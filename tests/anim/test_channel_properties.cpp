// Property tests of the spline module on random key sets: continuity classes, end conditions,
// endpoint properties, monotonicity, and continuity of the extrapolation modes.

#include <keyray/anim/channel.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <random>

namespace keyray::anim {
namespace {

constexpr int kTrials = 200;

std::vector<Key<double>> randomKeys(std::mt19937_64& rng, int count) {
    std::uniform_real_distribution<double> gap(0.05, 3.0), value(-10, 10);
    std::vector<Key<double>> keys(static_cast<std::size_t>(count));
    double t = value(rng);
    for (auto& key : keys) {
        key.time = t;
        key.value = value(rng);
        t += gap(rng);
    }
    return keys;
}

ScalarChannel build(const std::vector<Key<double>>& keys, Interpolation kind,
                    Extrapolation before = Extrapolation::Hold, Extrapolation after = Extrapolation::Hold) {
    return ScalarChannel(keys, {kind, before, after});
}

// One-sided limits at a key, exact up to rounding: on a segment f' is a quadratic in t, so the quadratic
// through f' at three points inside the segment (offsets side * delta * {1, 2, 3}) reproduces it.
// delta is an eighth of the shortest neighbouring segment.
struct OneSided {
    double slope;      // f'(t) from that side
    double curvature;  // f''(t) from that side
};
OneSided oneSided(const ScalarChannel& c, double t, double side, double delta) {
    const double y1 = c.sample(t + side * delta).derivative;
    const double y2 = c.sample(t + side * 2 * delta).derivative;
    const double y3 = c.sample(t + side * 3 * delta).derivative;
    return {3 * y1 - 3 * y2 + y3, side * (-2.5 * y1 + 4 * y2 - 1.5 * y3) / delta};
}
double probeStep(const std::vector<Key<double>>& keys, std::size_t i) {
    double h = 1e300;
    if (i > 0) h = std::min(h, keys[i].time - keys[i - 1].time);
    if (i + 1 < keys.size()) h = std::min(h, keys[i + 1].time - keys[i].time);
    return h / 8;
}

TEST(ChannelProperties, HermiteFamilyIsC1AtEveryKey) {
    std::mt19937_64 rng(1);
    for (Interpolation kind : {Interpolation::Hermite, Interpolation::FiniteDifference, Interpolation::CatmullRom,
                               Interpolation::Monotone, Interpolation::Bezier, Interpolation::Natural}) {
        for (int trial = 0; trial < kTrials; ++trial) {
            auto keys = randomKeys(rng, 3 + trial % 8);
            if (kind == Interpolation::Hermite)
                for (auto& key : keys) key.inTangent = key.outTangent = std::uniform_real_distribution<double>(-5, 5)(rng);
            const ScalarChannel channel = build(keys, kind);
            for (std::size_t i = 1; i + 1 < keys.size(); ++i) {
                const double t = keys[i].time, delta = probeStep(keys, i);
                const double left = oneSided(channel, t, -1, delta).slope;
                const double right = oneSided(channel, t, +1, delta).slope;
                EXPECT_NEAR(channel.value(t - 1e-12), channel.value(t), 1e-9) << toString(kind) << " key " << i;
                EXPECT_NEAR(left, right, 1e-8 * (1 + std::fabs(left))) << toString(kind) << " trial " << trial << " key " << i;
                EXPECT_NEAR(channel.sample(t).derivative, right, 1e-8 * (1 + std::fabs(right)));
            }
        }
    }
}

TEST(ChannelProperties, NaturalIsC2WithZeroEndCurvature) {
    std::mt19937_64 rng(2);
    for (int trial = 0; trial < kTrials; ++trial) {
        const auto keys = randomKeys(rng, 3 + trial % 12);
        const ScalarChannel channel = build(keys, Interpolation::Natural);
        for (std::size_t i = 1; i + 1 < keys.size(); ++i) {
            const double t = keys[i].time, delta = probeStep(keys, i);
            const double left = oneSided(channel, t, -1, delta).curvature;
            const double right = oneSided(channel, t, +1, delta).curvature;
            EXPECT_NEAR(left, right, 1e-6 * (1 + std::fabs(left))) << "trial " << trial << " key " << i;
        }
        const std::size_t last = keys.size() - 1;
        EXPECT_NEAR(oneSided(channel, keys.front().time, +1, probeStep(keys, 0)).curvature, 0, 1e-6);
        EXPECT_NEAR(oneSided(channel, keys.back().time, -1, probeStep(keys, last)).curvature, 0, 1e-6);
    }
}

TEST(ChannelProperties, BSplineIsParametricC2AndStaysInTheControlHull) {
    std::mt19937_64 rng(3);
    for (int trial = 0; trial < kTrials; ++trial) {
        const auto keys = randomKeys(rng, 4 + trial % 10);
        const ScalarChannel channel = build(keys, Interpolation::BSpline);
        // Uniform B-spline: C2 in the segment parameter u, so d/du = h d/dt and d2/du2 = h^2 d2/dt2 match
        for (std::size_t i = 1; i + 1 < keys.size(); ++i) {
            const double t = keys[i].time, delta = probeStep(keys, i);
            const double hLeft = keys[i].time - keys[i - 1].time, hRight = keys[i + 1].time - keys[i].time;
            const OneSided left = oneSided(channel, t, -1, delta), right = oneSided(channel, t, +1, delta);
            EXPECT_NEAR(channel.value(t - 1e-12), channel.value(t), 1e-9);
            EXPECT_NEAR(left.slope * hLeft, right.slope * hRight, 1e-8 * (1 + std::fabs(left.slope * hLeft)));
            EXPECT_NEAR(left.curvature * hLeft * hLeft, right.curvature * hRight * hRight,
                        1e-6 * (1 + std::fabs(left.curvature * hLeft * hLeft)));
        }
        EXPECT_NEAR(channel.value(keys.front().time), keys.front().value, 1e-12);
        EXPECT_NEAR(channel.value(keys.back().time), keys.back().value, 1e-12);
        // Convex hull: each segment lies within the range of its four control points (phantoms included)
        for (std::size_t i = 0; i + 1 < keys.size(); ++i) {
            const double q0 = i == 0 ? 2 * keys[0].value - keys[1].value : keys[i - 1].value;
            const double q3 = i + 2 == keys.size() ? 2 * keys[i + 1].value - keys[i].value : keys[i + 2].value;
            const double lo = std::min({q0, keys[i].value, keys[i + 1].value, q3});
            const double hi = std::max({q0, keys[i].value, keys[i + 1].value, q3});
            for (int s = 0; s <= 16; ++s) {
                const double t = keys[i].time + (keys[i + 1].time - keys[i].time) * s / 16.0;
                EXPECT_GE(channel.value(t), lo - 1e-9);
                EXPECT_LE(channel.value(t), hi + 1e-9);
            }
        }
    }
}

TEST(ChannelProperties, BezierEndpointsAndEndpointTangents) {
    std::mt19937_64 rng(4);
    std::uniform_real_distribution<double> handle(-20, 20);
    for (int trial = 0; trial < kTrials; ++trial) {
        auto keys = randomKeys(rng, 2 + trial % 6);
        for (auto& key : keys) {
            key.handleIn = handle(rng);
            key.handleOut = handle(rng);
        }
        const ScalarChannel channel = build(keys, Interpolation::Bezier);
        for (std::size_t i = 0; i + 1 < keys.size(); ++i) {
            const double h = keys[i + 1].time - keys[i].time;
            EXPECT_NEAR(channel.value(keys[i].time), keys[i].value, 1e-12);
            EXPECT_NEAR(channel.value(keys[i + 1].time - 1e-12), keys[i + 1].value, 1e-9 * (1 + 1 / h));
            // B'(0) = 3 (p2 - p1), B'(1) = 3 (p4 - p3), divided by the segment length for d/dt
            EXPECT_NEAR(channel.sample(keys[i].time).derivative, 3 * (*keys[i].handleOut - keys[i].value) / h, 1e-9);
            const double endSlope = oneSided(channel, keys[i + 1].time, -1, h / 8).slope;
            EXPECT_NEAR(endSlope, 3 * (keys[i + 1].value - *keys[i + 1].handleIn) / h, 1e-9 * (1 + 1 / h));
        }
    }
}

TEST(ChannelProperties, MonotoneNeverLeavesTheRangeOfNeighbouringKeys) {
    std::mt19937_64 rng(5);
    for (int trial = 0; trial < kTrials; ++trial) {
        auto keys = randomKeys(rng, 3 + trial % 12);
        if (trial % 2) {  // half the trials on monotone data
            std::sort(keys.begin(), keys.end(), [](auto& a, auto& b) { return a.time < b.time; });
            double v = -10;
            for (auto& key : keys) key.value = v += std::uniform_real_distribution<double>(0, 3)(rng);
        }
        const ScalarChannel channel = build(keys, Interpolation::Monotone);
        for (std::size_t i = 0; i + 1 < keys.size(); ++i) {
            const double lo = std::min(keys[i].value, keys[i + 1].value);
            const double hi = std::max(keys[i].value, keys[i + 1].value);
            double previous = keys[i].value;
            for (int s = 0; s <= 64; ++s) {
                const double t = keys[i].time + (keys[i + 1].time - keys[i].time) * s / 64.0;
                const double v = channel.value(t);
                EXPECT_GE(v, lo - 1e-12) << "trial " << trial << " segment " << i;
                EXPECT_LE(v, hi + 1e-12) << "trial " << trial << " segment " << i;
                // monotone on each segment, in the direction of the keys
                if (keys[i + 1].value >= keys[i].value) EXPECT_GE(v, previous - 1e-12);
                else EXPECT_LE(v, previous + 1e-12);
                previous = v;
            }
        }
    }
}

TEST(ChannelProperties, DerivativeMatchesFiniteDifferenceOfValue) {
    std::mt19937_64 rng(6);
    for (Interpolation kind : allInterpolations()) {
        for (int trial = 0; trial < 50; ++trial) {
            const auto keys = randomKeys(rng, 2 + trial % 9);
            const ScalarChannel channel = build(keys, kind);
            std::uniform_real_distribution<double> time(keys.front().time, keys.back().time);
            for (int s = 0; s < 20; ++s) {
                const double t = time(rng);
                const double eps = 1e-6;
                // skip samples too close to a key (the derivative may jump there)
                bool nearKey = false;
                for (const auto& key : keys) nearKey |= std::fabs(key.time - t) < 10 * eps;
                if (nearKey) continue;
                const double numeric = (channel.value(t + eps) - channel.value(t - eps)) / (2 * eps);
                EXPECT_NEAR(channel.sample(t).derivative, numeric, 1e-4 * (1 + std::fabs(numeric))) << toString(kind);
            }
        }
    }
}

TEST(ChannelProperties, ExtrapolationContinuousWhereItShouldBe) {
    std::mt19937_64 rng(7);
    const double eps = 1e-9;
    for (int trial = 0; trial < kTrials; ++trial) {
        auto keys = randomKeys(rng, 2 + trial % 7);
        const double first = keys.front().time, last = keys.back().time;
        for (Interpolation kind : {Interpolation::Linear, Interpolation::CatmullRom, Interpolation::Natural}) {
            // hold and linear are continuous at both ends, linear C1 too
            for (Extrapolation mode : {Extrapolation::Hold, Extrapolation::Linear, Extrapolation::PingPong,
                                       Extrapolation::CycleOffset}) {
                const ScalarChannel c = build(keys, kind, mode, mode);
                EXPECT_NEAR(c.value(first - eps), c.value(first), 1e-6) << toString(mode);
                EXPECT_NEAR(c.value(last + eps), c.value(last), 1e-6) << toString(mode);
                if (mode == Extrapolation::CycleOffset) {
                    // continuous across every repeat boundary
                    const double period = last - first;
                    for (int k = -2; k <= 2; ++k) {
                        const double t = first + k * period;
                        EXPECT_NEAR(c.value(t - eps), c.value(t + eps), 1e-6);
                    }
                }
            }
            const ScalarChannel linear = build(keys, kind, Extrapolation::Linear, Extrapolation::Linear);
            EXPECT_NEAR(linear.sample(last + 1).derivative, linear.sample(last).derivative, 1e-9);
            EXPECT_NEAR(linear.sample(first - 1).derivative, linear.sample(first).derivative, 1e-9);
        }
        // cycle is continuous when the keys close the loop
        keys.back().value = keys.front().value;
        const ScalarChannel cycle = build(keys, Interpolation::Linear, Extrapolation::Cycle, Extrapolation::Cycle);
        EXPECT_NEAR(cycle.value(last + eps), cycle.value(last), 1e-6);
        EXPECT_NEAR(cycle.value(first - eps), cycle.value(first), 1e-6);
    }
}

}  // namespace
}  // namespace keyray::anim

namespace keyray::anim {
namespace {

TEST(ChannelProperties, TimeIndexFindsTheRightSegmentOnClusteredKeys) {
    // Gaps spanning nine orders of magnitude put many segments in one bucket and none in others;
    // compare linear interpolation against a reference that uses a plain upper_bound
    std::mt19937_64 rng(8);
    for (int trial = 0; trial < 50; ++trial) {
        std::vector<Key<double>> keys(std::size_t(2 + trial * 7));
        double t = -5;
        for (auto& key : keys) {
            key.time = t;
            key.value = std::uniform_real_distribution<double>(-1, 1)(rng);
            t += std::pow(10.0, std::uniform_real_distribution<double>(-6, 3)(rng));
        }
        const ScalarChannel channel = build(keys, Interpolation::Linear);
        std::uniform_real_distribution<double> time(keys.front().time, keys.back().time);
        for (int s = 0; s < 500; ++s) {
            const double x = s < 100 ? keys[std::size_t(s) % keys.size()].time : time(rng);
            auto next = std::upper_bound(keys.begin(), keys.end(), x, [](double v, const Key<double>& k) { return v < k.time; });
            double expected = keys.back().value;
            if (next != keys.end()) {
                const Key<double>& k0 = *(next - 1);
                const double u = (x - k0.time) / (next->time - k0.time);
                expected = k0.value + u * (next->value - k0.value);
            }
            ASSERT_NEAR(channel.value(x), expected, 1e-9) << "trial " << trial << " t=" << x;
        }
    }
}

}  // namespace
}  // namespace keyray::anim
