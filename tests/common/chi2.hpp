#pragma once
// Pearson's chi-squared goodness-of-fit test for the sampling tests (tests/render/test_sampling.cpp,
// tests/render/test_environment.cpp, tests/core/test_distribution.cpp): a histogram of samples against
// the counts a density predicts.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

namespace keyray::testing_support {

/// The regularised upper incomplete gamma function Q(a, x) = 1 - P(a, x) (series for x < a + 1, else
/// Lentz's continued fraction; Numerical Recipes 6.2).
inline double gammaQ(double a, double x) {
    if (x <= 0) return 1;
    const double logPrefix = -x + a * std::log(x) - std::lgamma(a);
    if (x < a + 1) {
        double term = 1 / a, sum = term;
        for (int n = 1; n < 100000 && std::fabs(term) > 1e-16 * std::fabs(sum); ++n) {
            term *= x / (a + n);
            sum += term;
        }
        return std::max(0.0, 1 - sum * std::exp(logPrefix));
    }
    constexpr double tiny = 1e-300;
    double b = x + 1 - a, c = 1 / tiny, d = 1 / b, h = d;
    for (int i = 1; i < 100000; ++i) {
        const double an = -i * (i - a);
        b += 2;
        d = an * d + b;
        if (std::fabs(d) < tiny) d = tiny;
        c = b + an / c;
        if (std::fabs(c) < tiny) c = tiny;
        d = 1 / d;
        const double delta = d * c;
        h *= delta;
        if (std::fabs(delta - 1) < 1e-15) break;
    }
    return std::exp(logPrefix) * h;
}

/// Probability that a chi-squared variable with \p dof degrees of freedom exceeds \p chi2.
inline double chi2PValue(double chi2, int dof) { return gammaQ(0.5 * dof, 0.5 * chi2); }

/// Significance level of each of \p tests tests so that all of them together have \p level (Sidak).
inline double sidak(double level, std::size_t tests) { return 1 - std::pow(1 - level, 1.0 / double(tests)); }

/// Pearson's chi-squared test as pbrt-v4's Chi2Test: cells in order of expected count, those expected
/// fewer than 5 times pooled, a cell expected never but observed more than 1e-5 of the samples fails
/// outright. \p describe names a cell in messages.
inline ::testing::AssertionResult chi2Test(const std::vector<double>& observed, const std::vector<double>& expected,
                                    double sampleCount, double significance,
                                    const std::function<std::string(std::size_t)>& describe) {
    constexpr double kMinExpected = 5;
    std::vector<std::size_t> order(observed.size());
    std::iota(order.begin(), order.end(), std::size_t(0));
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return expected[a] < expected[b]; });
    double chi2 = 0, pooledObserved = 0, pooledExpected = 0;
    int dof = 0;
    for (std::size_t i : order) {
        if (expected[i] <= 0) {
            if (observed[i] > sampleCount * 1e-5)
                return ::testing::AssertionFailure() << observed[i] << " samples in a cell of expected count 0: " << describe(i);
        } else if (expected[i] < kMinExpected || (pooledExpected > 0 && pooledExpected < kMinExpected)) {
            pooledObserved += observed[i];
            pooledExpected += expected[i];
        } else {
            const double diff = observed[i] - expected[i];
            chi2 += diff * diff / expected[i];
            ++dof;
        }
    }
    if (pooledExpected > 0) {
        const double diff = pooledObserved - pooledExpected;
        chi2 += diff * diff / pooledExpected;
        ++dof;
    }
    dof -= 1;
    if (dof < 1) return ::testing::AssertionFailure() << "too few cells for a chi-squared test (" << dof + 1 << ")";
    const double p = chi2PValue(chi2, dof);
    if (p >= significance && std::isfinite(chi2))
        return ::testing::AssertionSuccess() << "chi2 " << chi2 << ", dof " << dof << ", p " << p;
    // Name the cells that contribute most
    std::vector<std::size_t> worst = order;
    auto contribution = [&](std::size_t i) {
        return expected[i] > 0 ? (observed[i] - expected[i]) * (observed[i] - expected[i]) / expected[i] : 0.0;
    };
    std::sort(worst.begin(), worst.end(), [&](std::size_t a, std::size_t b) { return contribution(a) > contribution(b); });
    std::ostringstream message;
    message << "chi-squared test rejects the density: chi2 " << chi2 << " with " << dof << " degrees of freedom, p-value "
            << p << " < " << significance << " (0.01, Sidak-corrected); largest contributions:";
    for (std::size_t k = 0; k < std::min<std::size_t>(5, worst.size()); ++k)
        message << "\n  " << describe(worst[k]) << ": observed " << observed[worst[k]] << ", expected " << expected[worst[k]];
    return ::testing::AssertionFailure() << message.str();
}

}  // namespace keyray::testing_support
