// The sampler (render/sampler.hpp): stratification of the Owen-scrambled Sobol points, the independent
// sampler's streams, and adaptive sampling (render/adaptive.hpp) on scenes with a known answer.

#include <keyray/render/adaptive.hpp>
#include <keyray/render/renderer.hpp>
#include <keyray/render/sampler.hpp>

#include <gtest/gtest.h>

#include <tbb/global_control.h>

#include <cmath>
#include <random>
#include <set>
#include <tuple>
#include <vector>

namespace keyray::render {
namespace {

using scene::SamplerKind;

/// The numbers of dimension \p dimension (1-D, or 2-D when \p twoD) of samples 0 .. n-1 of pixel (x, y).
std::vector<glm::vec2> points(Sampler sampler, int x, int y, int n, int dimension, bool twoD) {
    std::vector<glm::vec2> out;
    for (int s = 0; s < n; ++s) {
        sampler.startPixelSample(x, y, s);
        sampler.seek(dimension);
        out.push_back(twoD ? sampler.get2D() : glm::vec2(sampler.get1D(), 0));
    }
    return out;
}

/// True when each of the 2^a x 2^b cells of [0, 1)^2 (a + b = log2 of the count) holds exactly one point.
bool stratified(const std::vector<glm::vec2>& p, int a, int b) {
    std::set<std::pair<int, int>> cells;
    for (const glm::vec2& q : p) {
        if (!(q.x >= 0 && q.x < 1 && q.y >= 0 && q.y < 1)) return false;
        cells.insert({int(q.x * float(1 << a)), int(q.y * float(1 << b))});
    }
    return cells.size() == p.size();
}

TEST(Sampler, ZSobolProjectionsOfTheFirstPowerOfTwoSamplesAreStratified) {
    // Every 1-D projection into 2^k intervals and every 2-D projection into each shape of elementary
    // interval (2^a x 2^(k-a) cells) holds one of a pixel's first 2^k samples: for spp 2^k, odd and even
    // powers (the Morton index's last digit is then a bit), at several pixels and dimensions
    const int oneD[] = {dims::kTime, dims::bounce(0, dims::kLobe), dims::bounce(3, dims::kRoulette), dims::bounce(7, dims::kLightPick)};
    const int twoD[] = {dims::kPixel, dims::kLens, dims::bounce(0, dims::kBsdf), dims::bounce(2, dims::kLight + 6)};
    for (int k : {1, 2, 3, 4, 5, 6, 8}) {
        const Sampler sampler(SamplerKind::ZSobol, 1 << k, 320, 180, 7, 3);
        for (const auto& [x, y] : {std::pair{0, 0}, std::pair{1, 0}, std::pair{137, 91}, std::pair{319, 179}}) {
            for (int d : oneD) EXPECT_TRUE(stratified(points(sampler, x, y, 1 << k, d, false), k, 0)) << "k " << k << " dim " << d;
            for (int d : twoD)
                for (int a = 0; a <= k; ++a)
                    EXPECT_TRUE(stratified(points(sampler, x, y, 1 << k, d, true), a, k - a)) << "k " << k << " dim " << d << " cells 2^" << a;
        }
    }
}

TEST(Sampler, ZSobolPrefixesOfPowersOfFourSamplesAreStratified) {
    // Adaptive sampling stops pixels before the ceiling: with a 64-spp ceiling the first 4^j samples are
    // still stratified (the Morton index's sample digits are base 4, each permuted as a whole; a prefix
    // of 2 or 8 samples holds half of a digit's values, which the permutation need not keep together)
    const Sampler sampler(SamplerKind::ZSobol, 64, 64, 64, 1, 0);
    for (int j = 2; j <= 6; j += 2) {
        EXPECT_TRUE(stratified(points(sampler, 5, 9, 1 << j, dims::bounce(1, dims::kBsdf), true), j / 2, j - j / 2)) << j;
        EXPECT_TRUE(stratified(points(sampler, 5, 9, 1 << j, dims::bounce(1, dims::kLobe), false), j, 0)) << j;
    }
}

TEST(Sampler, ZSobolDecorrelatesPixelsDimensionsSeedsAndFrames) {
    const Sampler base(SamplerKind::ZSobol, 16, 64, 64, 1, 0);
    const auto first = [](Sampler s, int x, int y, int d) {
        s.startPixelSample(x, y, 0);
        s.seek(d);
        return s.get1D();
    };
    std::set<float> values;
    for (int x = 0; x < 4; ++x)
        for (int d = 0; d < 4; ++d) values.insert(first(base, x, 0, dims::bounce(d, dims::kLobe)));
    EXPECT_EQ(values.size(), 16u);  // no two pixels or dimensions start alike
    EXPECT_NE(first(base, 3, 3, dims::kTime), first(Sampler(SamplerKind::ZSobol, 16, 64, 64, 2, 0), 3, 3, dims::kTime));
    EXPECT_NE(first(base, 3, 3, dims::kTime), first(Sampler(SamplerKind::ZSobol, 16, 64, 64, 1, 1024), 3, 3, dims::kTime));
}

TEST(Sampler, ASamplesNumbersDependOnlyOnPixelSampleAndDimension) {
    // Whatever was drawn before (another pixel, other dimensions), the same (pixel, sample, dimension)
    // gives the same number: the determinism contract
    for (SamplerKind kind : {SamplerKind::ZSobol, SamplerKind::Independent}) {
        Sampler used(kind, 32, 100, 50, 5, 2);
        used.startPixelSample(9, 9, 4);
        for (int i = 0; i < 10; ++i) used.get2D();
        used.startPixelSample(42, 17, 11);
        const CameraSample a = used.getCameraSample();
        used.seek(dims::bounce(2, dims::kBsdf));
        const glm::vec2 b = used.get2D();
        Sampler fresh(kind, 32, 100, 50, 5, 2);
        fresh.startPixelSample(42, 17, 11);
        const CameraSample c = fresh.getCameraSample();
        fresh.seek(dims::bounce(2, dims::kBsdf));
        EXPECT_EQ(a.film, c.film);
        EXPECT_EQ(a.time, c.time);
        EXPECT_EQ(a.lens, c.lens);
        EXPECT_EQ(b, fresh.get2D());
    }
}

/// pbrt-v4's ZSobolSampler written out plainly, nothing kept between calls: the Morton index of the
/// pixel and sample, its base-4 digits each permuted by a hash of the digits above it and the dimension,
/// then Sobol dimension 0 or 1 Owen-scrambled by a hash of (seed, dimension)
float referenceZSobol(int spp, int width, int height, std::uint64_t seed, std::uint64_t frameKey, int x, int y, int sample, int dimension,
                      int component) {
    static constexpr std::uint8_t kPermutations[24][4] = {
        {0, 1, 2, 3}, {0, 1, 3, 2}, {0, 2, 1, 3}, {0, 2, 3, 1}, {0, 3, 2, 1}, {0, 3, 1, 2}, {1, 0, 2, 3}, {1, 0, 3, 2},
        {1, 2, 0, 3}, {1, 2, 3, 0}, {1, 3, 2, 0}, {1, 3, 0, 2}, {2, 1, 0, 3}, {2, 1, 3, 0}, {2, 0, 1, 3}, {2, 0, 3, 1},
        {2, 3, 0, 1}, {2, 3, 1, 0}, {3, 1, 2, 0}, {3, 1, 0, 2}, {3, 2, 1, 0}, {3, 2, 0, 1}, {3, 0, 2, 1}, {3, 0, 1, 2}};
    int log2Spp = 0, log2Resolution = 0;
    while ((1 << log2Spp) < spp) ++log2Spp;
    while ((1 << log2Resolution) < std::max(width, height)) ++log2Resolution;
    const int digits = log2Resolution + (log2Spp + 1) / 2;
    const std::uint64_t morton = (sobol::encodeMorton2(std::uint32_t(x), std::uint32_t(y)) << log2Spp) | std::uint64_t(sample);
    const bool odd = log2Spp & 1;
    const std::uint64_t salt = 0x55555555ull * std::uint64_t(std::uint32_t(dimension));
    std::uint64_t index = 0;
    for (int i = digits - 1; i >= (odd ? 1 : 0); --i) {
        const int shift = 2 * i - (odd ? 1 : 0);
        const std::uint64_t p = (splitMix64Finalize((morton >> (shift + 2)) ^ salt) >> 24) % 24;
        index |= std::uint64_t(kPermutations[p][(morton >> shift) & 3u]) << shift;
    }
    if (odd) index |= (morton & 1u) ^ (splitMix64Finalize((morton >> 1) ^ salt) & 1u);
    const std::uint64_t hash = mix64(mix64(seed ^ mix64(frameKey ^ 0x5a0b01u)) ^ std::uint64_t(dimension));
    const std::uint32_t seed32 = component == 0 ? std::uint32_t(hash) : std::uint32_t(hash >> 32);
    // Sobol dimension 1 from its matrix column by column, every index bit (the Pascal matrix mod 2)
    std::uint32_t v = 0;
    if (component == 0) {
        v = sobol::reverseBits32(std::uint32_t(index));
    } else {
        std::uint32_t column = 0x80000000u;
        for (int bit = 0; bit < 64; ++bit, column ^= column >> 1)
            if ((index >> bit) & 1u) v ^= column;
    }
    return sobol::toUnit(sobol::owenScramble(v, seed32));
}

TEST(Sampler, ZSobolIsPbrtsSamplerWhateverTheOrderOfPixelsSamplesAndDimensions) {
    // The sampler keeps each pixel's permuted digits per dimension: visited in any order, revisited after
    // another pixel, past the dimensions it keeps (light dimensions far beyond), with odd and even
    // powers of two, it draws the numbers of the plain algorithm
    std::mt19937 random(11);
    // 4096 x 4096 at 2^20 spp: a 44-bit index, whose high bits still move dimension 1
    for (const auto& [spp, width, height] : {std::tuple{1, 320, 180}, std::tuple{2, 320, 180}, std::tuple{8, 320, 180}, std::tuple{16, 320, 180},
                                              std::tuple{100, 320, 180}, std::tuple{1024, 320, 180}, std::tuple{1 << 20, 4096, 4096}}) {
        Sampler sampler(SamplerKind::ZSobol, spp, width, height, 7, 2048);
        for (int trial = 0; trial < 400; ++trial) {
            const int x = int(random() % std::uint32_t(width)), y = int(random() % std::uint32_t(height)), sample = int(random() % std::uint32_t(spp));
            sampler.startPixelSample(x, y, sample);
            for (int draw = 0; draw < 6; ++draw) {
                const int choice = int(random() % 4);
                const int d = choice == 0 ? int(random() % 64) : choice == 1 ? 126 + int(random() % 6) : choice == 2 ? (1 << 24) + 2 * int(random() % 100) : dims::kPixel;
                sampler.seek(d);
                if (random() % 2) {
                    ASSERT_EQ(sampler.get1D(), referenceZSobol(spp, width, height, 7, 2048, x, y, sample, d, 0)) << spp << " " << x << " " << y << " " << d;
                } else {
                    const glm::vec2 v = sampler.get2D();
                    ASSERT_EQ(v.x, referenceZSobol(spp, width, height, 7, 2048, x, y, sample, d, 0)) << spp << " " << x << " " << y << " " << d;
                    ASSERT_EQ(v.y, referenceZSobol(spp, width, height, 7, 2048, x, y, sample, d, 1)) << spp << " " << x << " " << y << " " << d;
                }
            }
        }
    }
}

TEST(Sampler, IndependentIsTheEarlierPcgStreamAndR2Offsets) {
    // The old sampler, number for number: R2 with the pixel's rotation for the film, and the path's
    // numbers from the (seed, frame, pixel, sample) PCG stream, whose order seek() does not change;
    // its time and lens come from a stream of their own
    Sampler sampler(SamplerKind::Independent, 16, 40, 30, 3, 1024);
    const std::uint64_t pixel = 7 * 40 + 5;
    for (int s = 0; s < 4; ++s) {
        sampler.startPixelSample(5, 7, s);
        EXPECT_EQ(sampler.getCameraSample().film, r2(std::uint32_t(s), Rng(3, 1024, pixel, 0xffffffffull).uniform2()));
        Rng rng(3, 1024, pixel, std::uint64_t(s));
        sampler.seek(dims::bounce(4, dims::kLight));
        EXPECT_EQ(sampler.get2D(), rng.uniform2());
        sampler.seek(dims::bounce(0, dims::kBsdf));
        EXPECT_EQ(sampler.get1D(), rng.uniform());
    }
}

// --- Adaptive sampling ---

scene::SceneDesc furnaceScene(double threshold) {
    scene::SceneDesc s;
    s.render.width = 48;
    s.render.height = 32;
    s.render.spp = 256;
    s.render.maxBounces = 8;
    s.render.noiseThreshold = threshold;
    s.render.minSpp = 8;
    s.render.filter = scene::PixelFilter::Box;
    s.camera.position = scene::Vec3Channel(glm::dvec3(0, 0, -4));
    s.camera.fov = scene::ScalarChannel(30.0);
    // A diffuse sphere of albedo 0.5 in a uniform environment of 1: every pixel on it is exactly 0.5
    environments::Constant env;
    env.color = scene::ColorChannel(glm::dvec3(1));
    s.environment.kind = env;
    scene::ObjectDesc ball;
    shapes::Sphere sphere;
    sphere.radius = 1;
    ball.shape.kind = sphere;
    *ball.material.color() = scene::ColorChannel(glm::dvec3(0.5));
    s.objects.push_back(ball);
    return s;
}

TEST(Adaptive, CheckpointsStartAtTheMinimumAndEndAtSpp) {
    EXPECT_EQ(adaptiveCheckpoints(64, 0, 16), std::vector<int>{64});
    EXPECT_EQ(adaptiveCheckpoints(64, 0.01, 16), (std::vector<int>{16, 20, 24, 28, 32, 36, 40, 44, 48, 52, 56, 60, 64}));
    EXPECT_EQ(adaptiveCheckpoints(7, 0.01, 3), (std::vector<int>{4, 7}));
    EXPECT_EQ(adaptiveCheckpoints(1024, 0.01, 0).front(), 64);  // automatic: spp / 16
    EXPECT_EQ(adaptiveCheckpoints(1024, 0.01, 0).back(), 1024);
    EXPECT_EQ(automaticMinSpp(8), 8);
}

TEST(Adaptive, UnbiasedInAFurnaceAndStopsEarlyWhereTheImageIsFlat) {
    // A diffuse sphere (albedo 0.5) lit by a quad light and a uniform environment of 1: the background
    // has no noise and stops at the minimum, the sphere's lit and shadowed sides take more; the sphere
    // under a uniform environment alone reflects exactly albedo x environment, adaptive or not
    scene::SceneDesc s = furnaceScene(0.02);
    FrameStats stats;
    const Film film = Renderer(s, {}).render(1, stats);
    glm::dvec3 centre(0);
    for (int y = 13; y <= 18; ++y)
        for (int x = 21; x <= 26; ++x) centre += glm::dvec3(film.at(x, y).meanRadiance()) / 36.0;
    EXPECT_NEAR(centre.x, 0.5, 2e-3);
    EXPECT_NEAR(centre.z, 0.5, 2e-3);
    EXPECT_EQ(film.at(0, 0).samples, 8u);  // the environment: flat, stopped at min_spp
    EXPECT_EQ(film.at(0, 0).meanRadiance(), glm::vec3(1));
    EXPECT_LT(stats.samples, std::uint64_t(48 * 32 * 256));
    EXPECT_GT(stats.samples, std::uint64_t(48 * 32 * 8));

    // Lit from one side by a small quad: noisy penumbra and lit side take more samples than the background
    lights::Quad quad;
    quad.position = scene::Vec3Channel(glm::dvec3(-3, 3, -2));
    quad.target = scene::Vec3Channel(glm::dvec3(0));
    quad.size = scene::Vec2Channel(glm::dvec2(0.5));
    quad.intensity = scene::ScalarChannel(20.0);
    s.lights.push_back({"key", quad});
    const Film lit = Renderer(s, {}).render(1, stats);
    std::uint32_t most = 0;
    for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 48; ++x) most = std::max(most, lit.at(x, y).samples);
    EXPECT_EQ(lit.at(0, 0).samples, 8u);
    EXPECT_GT(most, 8u * 4);
}

TEST(Adaptive, SameFrameForOneAndTwoThreads) {
    scene::SceneDesc s = furnaceScene(0.05);
    s.render.spp = 64;
    s.environment.kind = environments::Gradient{};
    const auto renderWith = [&](std::size_t threads) {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
        FrameStats stats;
        return Renderer(s, {}).render(1, stats);
    };
    const Film one = renderWith(1), two = renderWith(2);
    bool someStopped = false;
    for (int y = 0; y < 32; ++y)
        for (int x = 0; x < 48; ++x) {
            ASSERT_EQ(one.at(x, y).samples, two.at(x, y).samples);
            ASSERT_EQ(one.at(x, y).meanRadiance(), two.at(x, y).meanRadiance());
            someStopped = someStopped || one.at(x, y).samples < 64;
        }
    EXPECT_TRUE(someStopped);
}

// --- Firefly controls ---

/// A spot light pointing up at a mirror ceiling, above a diffuse floor, in the dark: all the floor's
/// light is the caustic spot -> mirror -> floor, which a path tracer cannot find (a delta light seen
/// through a delta lobe) unless render.filter_glossy roughens the mirror after the floor's bounce.
scene::SceneDesc causticScene(double filterGlossy, double clampIndirect) {
    scene::SceneDesc s;
    s.render.width = 24;
    s.render.height = 16;
    s.render.spp = 16;
    s.render.filterGlossy = filterGlossy;
    s.render.clampIndirect = clampIndirect;
    s.camera.position = scene::Vec3Channel(glm::dvec3(0, 1.5, -4));
    s.camera.lookAt = scene::Vec3Channel(glm::dvec3(0, 0, 0));
    environments::Constant dark;
    dark.color = scene::ColorChannel(glm::dvec3(0));
    s.environment.kind = dark;
    lights::Spot spot;
    spot.position = scene::Vec3Channel(glm::dvec3(0, 0.5, 0));
    spot.direction = scene::Vec3Channel(glm::dvec3(0, 1, 0));
    spot.intensity = scene::ScalarChannel(50.0);
    s.lights.push_back({"up", spot});
    scene::ObjectDesc floor, ceiling;
    floor.shape.kind = shapes::Plane{};
    materials::Metal mirror;
    mirror.roughness = scene::ScalarChannel(0.0);
    ceiling.shape.kind = shapes::Plane{};
    ceiling.material.kind = mirror;
    ceiling.position = scene::Vec3Channel(glm::dvec3(0, 3, 0));
    s.objects = {floor, ceiling};
    return s;
}

double imageMean(const Film& film) {
    double sum = 0;
    for (int y = 0; y < film.height(); ++y)
        for (int x = 0; x < film.width(); ++x) sum += double(film.at(x, y).meanRadiance().x);
    return sum / double(film.width() * film.height());
}

TEST(Fireflies, FilterGlossyFindsTheCausticThatADeltaMirrorHides) {
    FrameStats stats;
    EXPECT_EQ(imageMean(Renderer(causticScene(0, 0), {}).render(1, stats)), 0.0);
    EXPECT_GT(imageMean(Renderer(causticScene(0.3, 0), {}).render(1, stats)), 0.01);
}

TEST(Fireflies, ClampIndirectLimitsLightAfterTheFirstBounceOnly) {
    // The caustic is indirect light (the floor's, gathered at the mirror): a tiny clamp removes it; a huge
    // one changes nothing; direct light (a diffuse sphere under a uniform environment) is never clamped
    FrameStats stats;
    const double caustic = imageMean(Renderer(causticScene(0.3, 0), {}).render(1, stats));
    EXPECT_LT(imageMean(Renderer(causticScene(0.3, 1e-6), {}).render(1, stats)), 1e-5);
    EXPECT_EQ(imageMean(Renderer(causticScene(0.3, 1e9), {}).render(1, stats)), caustic);
    scene::SceneDesc direct = furnaceScene(0);
    direct.render.spp = 16;
    direct.render.clampIndirect = 1e-6;
    EXPECT_NEAR(Renderer(direct, {}).render(1, stats).at(24, 16).meanRadiance().x, 0.5, 1e-3);
}

}  // namespace
}  // namespace keyray::render
