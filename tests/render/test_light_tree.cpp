// The light tree (render/light_tree.hpp) on its own: its pmf against its sampling frequency
// (chi-squared, at a few shading points; significance 0.01 Sidak-corrected over those points, fixed
// seeds), pmfs summing to 1, the importance of lights behind a surface or outside their cone,
// determinism; and a render with the tree converging to the image of sampling every light.

#include <keyray/render/light_tree.hpp>
#include <keyray/render/renderer.hpp>
#include <keyray/render/sampling.hpp>
#include <keyray/scene/loader.hpp>

#include "../common/chi2.hpp"

#include <gtest/gtest.h>

#include <glm/geometric.hpp>
#include <glm/trigonometric.hpp>

#include <cmath>
#include <optional>
#include <vector>

namespace keyray::render {
namespace {

using testing_support::chi2Test;
using testing_support::sidak;

LightBounds point(const glm::vec3& p, float phi) { return {p, p, {0, 0, 1}, -1, 0, phi, false}; }
LightBounds spot(const glm::vec3& p, const glm::vec3& axis, float cosInner, float cosEdge, float phi) {
    return {p, p, glm::normalize(axis), cosInner, cosEdge, phi, false};
}
LightBounds panel(const glm::vec3& lo, const glm::vec3& hi, const glm::vec3& normal, float phi, bool twoSided = false) {
    return {lo, hi, glm::normalize(normal), 1, 0, phi, twoSided};
}

/// A mix of 60 lights of every bounded kind, deterministic, and two infinite ones.
std::vector<std::optional<LightBounds>> mixedLights() {
    Rng rng(7, 0, 0, 0);
    std::vector<std::optional<LightBounds>> lights;
    for (int i = 0; i < 60; ++i) {
        const glm::vec3 c(20 * rng.uniform() - 10, 6 * rng.uniform() - 1, 20 * rng.uniform() - 10);
        const float phi = 0.1f + 10 * rng.uniform();
        const glm::vec3 axis(rng.uniform() - 0.5f, rng.uniform() - 0.5f, rng.uniform() - 0.5f);
        switch (i % 4) {
            case 0: lights.push_back(point(c, phi)); break;
            case 1: lights.push_back(spot(c, axis, 0.9f, 0.95f, phi)); break;
            case 2: lights.push_back(panel(c - glm::vec3(0.5f, 0, 0.3f), c + glm::vec3(0.5f, 0, 0.3f), axis, phi, i % 8 == 2)); break;
            default: lights.push_back(LightBounds{c - glm::vec3(0.2f), c + glm::vec3(0.2f), {0, 0, 1}, -1, 0, phi, false}); break;
        }
        if (i == 20 || i == 41) lights.push_back(std::nullopt);
    }
    return lights;
}

struct ShadingPoint {
    glm::vec3 p, n;
};
const ShadingPoint kPoints[] = {{{0, 0, 0}, {0, 1, 0}}, {{6, 1, -3}, glm::normalize(glm::vec3(-1, 1, 0.5f))}, {{-8, 4, 8}, {0, 0, 0}}, {{2, -0.5f, 9}, {0, -1, 0}}};

TEST(LightTree, Chi2SampledLightsMatchPmf) {
    const auto lights = mixedLights();
    const LightTree tree(lights);
    constexpr int kSamples = 200000;
    const double significance = sidak(0.01, std::size(kPoints));
    for (const ShadingPoint& at : kPoints) {
        std::vector<double> observed(lights.size() + 1, 0), expected(lights.size() + 1, 0);
        double total = 0;
        for (std::size_t i = 0; i < lights.size(); ++i) {
            expected[i] = double(tree.pmf(at.p, at.n, i)) * kSamples;
            total += expected[i];
        }
        expected.back() = std::max(0.0, kSamples - total);  // no light chosen
        Rng rng(11, 0, std::uint64_t(at.p.x * 100), 0);
        for (int k = 0; k < kSamples; ++k) {
            const std::optional<SelectedLight> chosen = tree.sample(at.p, at.n, rng.uniform());
            observed[chosen ? chosen->index : lights.size()] += 1;
            if (chosen) {
                EXPECT_NEAR(chosen->pmf, tree.pmf(at.p, at.n, chosen->index), 1e-5f * chosen->pmf);
            }
        }
        EXPECT_TRUE(chi2Test(observed, expected, kSamples, significance, [](std::size_t i) { return "light " + std::to_string(i); }))
            << "at (" << at.p.x << ", " << at.p.y << ", " << at.p.z << ")";
    }
}

TEST(LightTree, PmfsSumToOne) {
    // Lights that reach every point (points, no surface term): the pmfs sum to 1 everywhere
    Rng rng(3, 0, 0, 0);
    std::vector<std::optional<LightBounds>> points;
    for (int i = 0; i < 100; ++i) points.push_back(point({20 * rng.uniform() - 10, 5 * rng.uniform(), 20 * rng.uniform() - 10}, 0.1f + rng.uniform()));
    points.push_back(std::nullopt);
    const LightTree everywhere(points);
    for (int k = 0; k < 200; ++k) {
        const glm::vec3 p(30 * rng.uniform() - 15, 10 * rng.uniform() - 3, 30 * rng.uniform() - 15);
        double total = 0;
        for (std::size_t i = 0; i < points.size(); ++i) total += everywhere.pmf(p, glm::vec3(0), i);
        EXPECT_NEAR(total, 1, 2e-5) << "at point " << k;
    }
    // With surfaces and cones a node's bounds may admit a point that none of its lights reach: the
    // walk then chooses no light (as pbrt-v4's does; those lights send nothing there), so the pmfs
    // sum to 1 less that chance (Chi2SampledLightsMatchPmf counts it), and never to more than 1
    const auto lights = mixedLights();
    const LightTree tree(lights);
    for (int k = 0; k < 200; ++k) {
        const glm::vec3 p(30 * rng.uniform() - 15, 10 * rng.uniform() - 3, 30 * rng.uniform() - 15);
        const glm::vec3 n = k % 3 == 0 ? glm::vec3(0) : uniformSphere(rng.uniform2());
        double total = 0;
        for (std::size_t i = 0; i < lights.size(); ++i) total += tree.pmf(p, n, i);
        EXPECT_LE(total, 1 + 2e-5) << "at point " << k;
        EXPECT_GE(total, 2 * tree.infinitePmf() - 1e-6) << "at point " << k;
    }
    EXPECT_FLOAT_EQ(tree.infinitePmf(), 1.0f / 3);
}

TEST(LightTree, LightsBehindTheSurfaceOrOutsideTheirConeGetNoImportance) {
    const glm::vec3 p(0), up(0, 1, 0);
    // A point light behind the surface: none with a normal, some without (transmission)
    EXPECT_EQ(point({0.5f, -2, 0}, 1).importance(p, up), 0.0f);
    EXPECT_GT(point({0.5f, -2, 0}, 1).importance(p, glm::vec3(0)), 0.0f);
    EXPECT_GT(point({0.5f, 2, 0}, 1).importance(p, up), 0.0f);
    // Grazing lights count by the cosine at best: a box reaching above the horizon still counts
    EXPECT_GT(panel({-1, -0.5f, 3}, {1, 0.5f, 3}, {0, 0, -1}, 1).importance(p, up), 0.0f);
    // A spot aimed away, and one aimed at p
    EXPECT_EQ(spot({0, 3, 0}, {0, 1, 0}, 0.95f, 0.9f, 1).importance(p, up), 0.0f);
    EXPECT_GT(spot({0, 3, 0}, {0, -1, 0}, 0.95f, 0.9f, 1).importance(p, up), 0.0f);
    // A spot aimed down with a 10-degree core and a 10-degree edge: p 15 degrees off its axis can be
    // lit, p 30 degrees off cannot
    const float cos10 = std::cos(glm::radians(10.0f));
    const auto offAxis = [](float degrees) { return glm::vec3(3 * std::sin(glm::radians(degrees)), 3 - 3 * std::cos(glm::radians(degrees)), 0); };
    EXPECT_GT(spot({0, 3, 0}, {0, -1, 0}, cos10, cos10, 1).importance(offAxis(15), glm::vec3(0)), 0.0f);
    EXPECT_EQ(spot({0, 3, 0}, {0, -1, 0}, cos10, cos10, 1).importance(offAxis(30), glm::vec3(0)), 0.0f);
    // A one-sided panel facing away, and the same panel two-sided
    EXPECT_EQ(panel({-1, 2, -1}, {1, 2, 1}, {0, 1, 0}, 1).importance(p, up), 0.0f);
    EXPECT_GT(panel({-1, 2, -1}, {1, 2, 1}, {0, 1, 0}, 1, true).importance(p, up), 0.0f);
    // Importance falls with distance and grows with power
    EXPECT_GT(point({0, 1, 0}, 1).importance(p, up), point({0, 10, 0}, 1).importance(p, up));
    EXPECT_GT(point({0, 10, 0}, 200).importance(p, up), point({0, 1, 0}, 1).importance(p, up));
}

TEST(LightTree, ChoosesTheLightsThatMatter) {
    // 500 lamps in a row along z: from a point by lamp 0, the near lamps take most of the probability;
    // lamps behind the surface none
    std::vector<std::optional<LightBounds>> lamps;
    for (int i = 0; i < 500; ++i) lamps.push_back(point({0, 3, 1.5f * float(i)}, 1));
    const LightTree tree(lamps);
    EXPECT_EQ(tree.nodeCount(), 2 * lamps.size() - 1);
    EXPECT_LT(tree.depth(), 24u);
    const glm::vec3 p(1, 0, 0), n(0, 1, 0);
    double nearTen = 0;
    for (std::size_t i = 0; i < 10; ++i) nearTen += tree.pmf(p, n, i);
    EXPECT_GT(nearTen, 0.5) << "the ten nearest of 500 lamps (uniform: 0.02)";
    EXPECT_GT(tree.pmf(p, n, 0), 50 * tree.pmf(p, n, 499));
    EXPECT_EQ(tree.pmf(p, {0, -1, 0}, 3), 0.0f);
    EXPECT_FALSE(tree.sample(p, {0, -1, 0}, 0.5f));
}

TEST(LightTree, IsDeterministic) {
    const auto lights = mixedLights();
    const LightTree a(lights), b(lights);
    ASSERT_EQ(a.nodeCount(), b.nodeCount());
    for (int k = 0; k < 1000; ++k) {
        const float u = (float(k) + 0.5f) / 1000;
        const ShadingPoint& at = kPoints[k % std::size(kPoints)];
        const auto sa = a.sample(at.p, at.n, u), sb = b.sample(at.p, at.n, u);
        ASSERT_EQ(bool(sa), bool(sb));
        if (!sa) continue;
        EXPECT_EQ(sa->index, sb->index);
        EXPECT_EQ(sa->pmf, sb->pmf);
    }
}

TEST(LightTree, NoBoundedLightsLeavesTheInfiniteOnes) {
    const LightTree tree(std::vector<std::optional<LightBounds>>{std::nullopt, LightBounds{}, std::nullopt});
    EXPECT_EQ(tree.nodeCount(), 0u);
    EXPECT_FLOAT_EQ(tree.infinitePmf(), 0.5f);
    EXPECT_EQ(tree.pmf({0, 0, 0}, {0, 1, 0}, 1), 0.0f);  // no power: never chosen
    EXPECT_EQ(tree.sample({0, 0, 0}, {0, 1, 0}, 0.7f)->index, 2u);
}

// Twelve lights of every kind over a floor with a box: the tree's image converges to the image of
// sampling every light (block means within 5 standard errors of the difference, and the whole image's
// mean within 2 %)
constexpr const char* kManyLights = R"(keyray: 1
render: {resolution: [32, 24], spp: 128, max_bounces: 2, seed: 5}
camera: {position: [0, 2.5, -5], look_at: [0, 0.3, 0], fov: 50}
environment: {type: gradient, top: [0.05, 0.06, 0.1], bottom: [0.01, 0.01, 0.01]}
lights:
  - {name: p1, type: point, position: [-2, 2, -1], intensity: 4}
  - {name: p2, type: point, position: [2, 1, 1], color: [1, 0.5, 0.2], intensity: 3}
  - {name: p3, type: point, position: [0, 1.5, 3], intensity: 6}
  - {name: p4, type: point, position: [0, -2, 0], intensity: 50}
  - {name: s1, type: spot, position: [1, 3, -1], target: [0, 0, 0], angle: 25, intensity: 20}
  - {name: s2, type: spot, position: [-1, 3, 1], direction: [0, 1, 0], angle: 25, intensity: 20}
  - {name: q1, type: quad, position: [0, 3, 0], size: [1, 0.5], target: [0, 0, 0], intensity: 4}
  - {name: q2, type: quad, position: [-3, 1, 0], size: [0.5, 0.5], direction: [-1, 0, 0], intensity: 4}
  - {name: b1, type: sphere, position: [1.5, 0.6, -1], radius: 0.15, color: [0.3, 0.6, 1], intensity: 20}
  - {name: sun, type: directional, direction: [0.3, -1, 0.4], intensity: 0.5}
objects:
  - {name: floor, shape: {type: plane, size: 20}, material: {color: [0.7, 0.7, 0.7]}}
  - {name: box, shape: {type: box, size: 0.8}, position: [0, 0.4, 0], material: {color: [0.8, 0.4, 0.3]}}
  - {name: glow, shape: {type: box, size: [0.3, 0.1, 0.3]}, position: [-1.2, 0.05, -1.2], material: {type: emissive, color: [1, 0.9, 0.5], intensity: 8}}
)";

TEST(LightTreeRender, ConvergesToTheImageOfSamplingEveryLight) {
    const scene::SceneDesc scene = scene::parseScene(kManyLights, "many.yaml", ".");
    RenderSettingsOverride all, tree;
    all.lightSampler = scene::LightSamplerKind::All;
    tree.lightSampler = scene::LightSamplerKind::Tree;
    tree.seed = 17;
    FrameStats stats;
    const Film a = Renderer(scene, all).render(1, stats), b = Renderer(scene, tree).render(1, stats);
    constexpr int kBlock = 8;
    double sumA = 0, sumB = 0;
    for (int by = 0; by < a.height(); by += kBlock)
        for (int bx = 0; bx < a.width(); bx += kBlock) {
            double meanA = 0, meanB = 0, varA = 0, varB = 0, samples = 0;
            for (int y = by; y < by + kBlock; ++y)
                for (int x = bx; x < bx + kBlock; ++x) {
                    const Pixel &pa = a.at(x, y), &pb = b.at(x, y);
                    const auto luminance = [](const glm::vec3& c) { return double(c.x + c.y + c.z) / 3; };
                    meanA += luminance(pa.meanRadiance());
                    meanB += luminance(pb.meanRadiance());
                    varA += luminance(pa.meanSquaredRadiance()) - std::pow(luminance(pa.meanRadiance()), 2);
                    varB += luminance(pb.meanSquaredRadiance()) - std::pow(luminance(pb.meanRadiance()), 2);
                    samples += pa.samples;
                }
            sumA += meanA;
            sumB += meanB;
            // The block's mean difference against its standard error (per-pixel variances over the
            // block's samples; channels averaged, so the variance is over-estimated, never under)
            const double standardError = std::sqrt((varA + varB) / (samples * kBlock * kBlock));
            EXPECT_LT(std::fabs(meanA - meanB) / double(kBlock * kBlock), 5 * standardError + 1e-4)
                << "block at " << bx << ", " << by << ": all " << meanA / (kBlock * kBlock) << ", tree " << meanB / (kBlock * kBlock);
        }
    EXPECT_NEAR(sumB / sumA, 1, 0.02);
}

}  // namespace
}  // namespace keyray::render
