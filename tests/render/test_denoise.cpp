// The denoiser: a noise-free image stays as it is, a noisy render comes closer to its reference, edges
// the features know survive, the result does not depend on the threads; and end to end, `render
// --denoise` and `keyray denoise` over an EXR sequence, and an EXR that no view transform changes.

#include "../cli/cli_runner.hpp"

#include <keyray/render/denoise.hpp>
#include <keyray/render/renderer.hpp>
#include <keyray/scene/loader.hpp>

#include <gtest/gtest.h>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <tbb/global_control.h>

#include <cmath>
#include <random>

namespace keyray::render {
namespace {

using cli::testing::runCli;
using cli::testing::TempFolder;

/// A frame of \p width x \p height whose pixels and features come from \p fill(x, y, frame).
template <typename Fill>
DenoiseFrame makeFrame(int width, int height, Fill fill) {
    DenoiseFrame f;
    f.width = width;
    f.height = height;
    const std::size_t n = std::size_t(width) * std::size_t(height);
    f.color.resize(n);
    f.variance.resize(n);
    f.albedo.resize(n);
    f.normal.assign(n, glm::vec3(0, 1, 0));
    f.depth.assign(n, 3.0f);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) fill(x, y, std::size_t(y) * std::size_t(width) + std::size_t(x), f);
    return f;
}

double relMse(const std::vector<glm::vec3>& test, const std::vector<glm::vec3>& reference) {
    double sum = 0;
    for (std::size_t i = 0; i < test.size(); ++i)
        for (int c = 0; c < 3; ++c) {
            const double d = test[i][c] - reference[i][c], r = reference[i][c];
            sum += d * d / (r * r + 0.01);
        }
    return sum / (3.0 * double(test.size()));
}

TEST(Denoise, NoiseFreeImageIsUnchanged) {
    // A gradient with a hard edge and a flat region, every variance 0
    const DenoiseFrame f = makeFrame(40, 24, [](int x, int y, std::size_t i, DenoiseFrame& d) {
        const float v = x < 20 ? 0.02f * float(x) + 0.01f * float(y) : 0.7f;
        d.color[i] = glm::vec3(v, 0.5f * v, 0.25f);
        d.albedo[i] = glm::vec3(x < 20 ? 0.3f : 0.8f);
        d.variance[i] = glm::vec3(0);
    });
    const std::vector<glm::vec3> out = makeDenoiser("nlm")->denoise({&f}, 0);
    for (std::size_t i = 0; i < out.size(); ++i)
        for (int c = 0; c < 3; ++c) ASSERT_NEAR(out[i][c], f.color[i][c], 4e-6f * std::max(1.0f, f.color[i][c])) << i;
}

/// A 0.4 | 0.5 image (the edge at x = 20) that claims a noise of sigma 0.2, so that its colours alone
/// would not keep the edge; with \p noise (frame seed \p seed) it has that noise. \p features sets a
/// pixel's albedo, normal and depth from its level.
template <typename Features>
DenoiseFrame levels(bool noise, unsigned seed, Features features) {
    std::mt19937 rng(seed);
    std::normal_distribution<float> gaussian(0, 0.2f);
    return makeFrame(40, 40, [&](int x, int y, std::size_t i, DenoiseFrame& d) {
        const float v = x < 20 ? 0.4f : 0.5f;
        d.color[i] = noise ? glm::vec3(v + gaussian(rng), v + gaussian(rng), v + gaussian(rng)) : glm::vec3(v);
        d.variance[i] = glm::vec3(0.04f);
        features(x, y, i, d);
    });
}

const auto kAlbedoEdge = [](int x, int, std::size_t i, DenoiseFrame& d) { d.albedo[i] = glm::vec3(x < 20 ? 0.4f : 0.5f); };
const auto kNoEdge = [](int, int, std::size_t i, DenoiseFrame& d) { d.albedo[i] = glm::vec3(0.45f); };

DenoiseFrame noisyEdge(bool albedoEdge, unsigned seed) {
    return albedoEdge ? levels(true, seed, kAlbedoEdge) : levels(true, seed, kNoEdge);
}

/// The mean of column \p x over all rows and channels.
double columnMean(const std::vector<glm::vec3>& image, int width, int height, int x) {
    double sum = 0;
    for (int y = 0; y < height; ++y) sum += double(image[std::size_t(y * width + x)].x + image[std::size_t(y * width + x)].y + image[std::size_t(y * width + x)].z);
    return sum / (3.0 * height);
}

TEST(Denoise, EdgesInTheAlbedoArePreserved) {
    // The colours differ by less than their claimed noise: only the albedo knows the edge. With the
    // albedo edge the columns beside it keep their levels (to 8 % of the step: a pixel on an edge takes
    // a little of the other side, Rousselle et al.'s gradient tolerance); without it (the control) they
    // blur by more than 30 %.
    const auto denoiser = makeDenoiser("nlm");
    const DenoiseFrame withEdge = levels(false, 0, kAlbedoEdge), without = levels(false, 0, kNoEdge);
    const std::vector<glm::vec3> kept = denoiser->denoise({&withEdge}, 0), blurred = denoiser->denoise({&without}, 0);
    EXPECT_NEAR(columnMean(kept, 40, 40, 19), 0.4, 0.008);
    EXPECT_NEAR(columnMean(kept, 40, 40, 20), 0.5, 0.008);
    EXPECT_NEAR(columnMean(kept, 40, 40, 17), 0.4, 0.001);  // two pixels in, no leak at all
    EXPECT_GT(columnMean(blurred, 40, 40, 19), 0.43);
    EXPECT_LT(columnMean(blurred, 40, 40, 20), 0.47);
    // With the noise itself: lower away from the edge
    const DenoiseFrame noisy = noisyEdge(true, 1);
    std::vector<glm::vec3> truth(noisy.color.size());
    for (std::size_t i = 0; i < truth.size(); ++i) truth[i] = glm::vec3(i % 40 < 20 ? 0.4f : 0.5f);
    EXPECT_LT(relMse(denoiser->denoise({&noisy}, 0), truth), 0.2 * relMse(noisy.color, truth));
}

TEST(Denoise, NormalAndDepthEdgesArePreserved) {
    const DenoiseFrame normals = levels(false, 0, [](int x, int, std::size_t i, DenoiseFrame& d) {
        d.albedo[i] = glm::vec3(0.45f);
        d.normal[i] = x < 20 ? glm::vec3(0, 1, 0) : glm::vec3(1, 0, 0);
    });
    const DenoiseFrame depths = levels(false, 0, [](int x, int, std::size_t i, DenoiseFrame& d) {
        d.albedo[i] = glm::vec3(0.45f);
        d.depth[i] = x < 20 ? 3.0f : 6.0f;
    });
    for (const DenoiseFrame* f : {&normals, &depths}) {
        const std::vector<glm::vec3> out = makeDenoiser("nlm")->denoise({f}, 0);
        EXPECT_NEAR(columnMean(out, 40, 40, 19), 0.4, 0.008);
        EXPECT_NEAR(columnMean(out, 40, 40, 20), 0.5, 0.008);
        EXPECT_NEAR(columnMean(out, 40, 40, 17), 0.4, 0.001);
    }
}

TEST(Denoise, NeighbouringFramesLowerTheErrorFurther) {
    const DenoiseFrame a = noisyEdge(true, 11), b = noisyEdge(true, 12), c = noisyEdge(true, 13);
    std::vector<glm::vec3> truth(b.color.size());
    for (std::size_t i = 0; i < truth.size(); ++i) truth[i] = glm::vec3(i % 40 < 20 ? 0.4f : 0.5f);
    const auto denoiser = makeDenoiser("nlm");
    const double spatial = relMse(denoiser->denoise({&b}, 0), truth), temporal = relMse(denoiser->denoise({&a, &b, &c}, 1), truth);
    EXPECT_LT(temporal, 0.6 * spatial);
}

TEST(Denoise, SameResultForAnyThreadCount) {
    const DenoiseFrame f = noisyEdge(true, 5);
    std::vector<glm::vec3> one, two;
    {
        const tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 1);
        one = makeDenoiser("nlm")->denoise({&f}, 0);
    }
    {
        const tbb::global_control threads(tbb::global_control::max_allowed_parallelism, 2);
        two = makeDenoiser("nlm")->denoise({&f}, 0);
    }
    ASSERT_EQ(one.size(), two.size());
    for (std::size_t i = 0; i < one.size(); ++i) ASSERT_EQ(one[i], two[i]) << i;
}

TEST(Denoise, UnknownBackendIsAUsageError) {
    try {
        makeDenoiser("oidn");
        FAIL();
    } catch (const Error& e) {
        EXPECT_EQ(e.kind(), ErrorKind::Usage);
        EXPECT_STREQ(e.what(), "unknown denoiser 'oidn' (keyray has: nlm)");
    }
    EXPECT_EQ(denoiserBackends(), std::vector<std::string>{"nlm"});
}

const char* kScene = R"(keyray: 1
render: {resolution: [48, 32], frames: [1, 3], spp: 8, max_bounces: 3, seed: 5}
camera: {position: [0, 1, -4], look_at: [0, 0.3, 0], fov: 45}
environment: {type: gradient, top: [0.3, 0.4, 0.6], bottom: [0.05, 0.05, 0.05]}
lights:
  - {name: panel, type: quad, position: [-2, 3, 0], size: [1, 1], target: [0, 0, 0], intensity: 3}
objects:
  - name: ball
    shape: {type: sphere, radius: 0.5}
    material: {type: diffuse, color: [0.9, 0.6, 0.3]}
    position: {keys: [[1, [-0.5, 0.5, 0]], [3, [-0.3, 0.5, 0]]]}
  - {name: box, shape: {type: box, size: 0.6}, position: [0.9, 0.3, 0.5], material: {color: [0.2, 0.3, 0.8]}}
  - {name: floor, shape: {type: plane, size: 20}, material: {color: "#808080"}}
)";

std::vector<glm::vec3> meanImage(const Film& film) { return denoiseFrame(film).color; }

TEST(Denoise, LowersTheErrorOfALowSampleRender) {
    const scene::SceneDesc scene = scene::parseScene(kScene, "denoise.yaml", ".");
    RenderSettingsOverride low, high;
    low.width = high.width = 96;
    low.height = high.height = 64;
    low.spp = 8;
    high.spp = 128;
    high.seed = 99;
    FrameStats stats;
    const Film noisy = Renderer(scene, low).render(1, stats), reference = Renderer(scene, high).render(1, stats);
    const DenoiseFrame input = denoiseFrame(noisy);
    const double before = relMse(input.color, meanImage(reference));
    const double after = relMse(makeDenoiser("nlm")->denoise({&input}, 0), meanImage(reference));
    EXPECT_LT(after, 0.5 * before) << before << " -> " << after;
}

/// The channels of an image file, and its pixels as floats.
OIIO::ImageBuf readImage(const std::string& path) {
    OIIO::ImageBuf image(path);
    EXPECT_TRUE(image.read(0, 0, true, OIIO::TypeDesc::FLOAT)) << path;
    return image;
}

TEST(DenoiseCommand, RenderDenoiseKeepsTheNoisyBeautyAsALayer) {
    TempFolder dir("render-denoise");
    const std::string scene = dir.write("s.yaml", kScene);
    ASSERT_EQ(runCli({"render", scene, "--frames", "1", "-o", dir.file("n_#.exr"), "--quiet"}).code, 0);
    ASSERT_EQ(runCli({"render", scene, "--frames", "1", "-o", dir.file("d_#.exr"), "--denoise", "--quiet"}).code, 0);
    const OIIO::ImageBuf noisy = readImage(dir.file("n_1.exr")), denoised = readImage(dir.file("d_1.exr"));
    EXPECT_EQ(denoised.spec().channelnames, (std::vector<std::string>{"R", "G", "B", "A", "noisy.R", "noisy.G", "noisy.B"}));
    // The noisy layer is the undenoised render, bit for bit; the beauty differs from it
    const auto noisyLayer = OIIO::ImageBufAlgo::channels(denoised, 3, {4, 5, 6});
    const auto plain = OIIO::ImageBufAlgo::channels(noisy, 3, {0, 1, 2});
    const auto beauty = OIIO::ImageBufAlgo::channels(denoised, 3, {0, 1, 2});
    EXPECT_EQ(OIIO::ImageBufAlgo::compare(noisyLayer, plain, 0, 0).nfail, 0u);
    EXPECT_GT(OIIO::ImageBufAlgo::compare(beauty, plain, 1e-3f, 1e-3f).nfail, 100u);
}

TEST(DenoiseCommand, ExrStaysSceneLinearWhateverTheView) {
    TempFolder dir("exr-view");
    const std::string scene = dir.write("s.yaml", kScene);
    ASSERT_EQ(runCli({"render", scene, "--frames", "1", "-o", dir.file("a_#.exr"), "--quiet"}).code, 0);
    ASSERT_EQ(runCli({"render", scene, "--frames", "1", "-o", dir.file("b_#.exr"), "--view", "agx", "--look", "punchy", "--exposure", "2", "--quiet"}).code, 0);
    EXPECT_EQ(OIIO::ImageBufAlgo::compare(readImage(dir.file("a_1.exr")), readImage(dir.file("b_1.exr")), 0, 0).nfail, 0u);
    // PNG does change with the view, and a frame made with another view is not up to date
    ASSERT_EQ(runCli({"render", scene, "--frames", "1", "-o", dir.file("p_#.png"), "--quiet"}).code, 0);
    const OIIO::ImageBuf standard = readImage(dir.file("p_1.png"));
    const cli::testing::Result again = runCli({"render", scene, "--frames", "1", "-o", dir.file("p_#.png"), "--view", "filmic"});
    ASSERT_EQ(again.code, 0);
    EXPECT_NE(again.err.find("frame 1: with the standard view; rendering again"), std::string::npos) << again.err;
    EXPECT_GT(OIIO::ImageBufAlgo::compare(readImage(dir.file("p_1.png")), standard, 0.01f, 0.01f).nfail, 100u);
}

TEST(DenoiseCommand, DenoisesAnExrSequenceWithItsNeighbours) {
    TempFolder dir("sequence");
    const std::string scene = dir.write("s.yaml", kScene);
    ASSERT_EQ(runCli({"render", scene, "-o", dir.file("f_#.exr"), "--aovs", "--quiet"}).code, 0);
    const cli::testing::Result run = runCli({"denoise", dir.file("f_#.exr"), "-o", dir.file("d_#.exr"), "--stats"});
    ASSERT_EQ(run.code, 0) << run.err;
    EXPECT_NE(run.out.find("frame,frames_used,denoise_ms\n1,2,"), std::string::npos) << run.out;
    EXPECT_NE(run.out.find("\n2,3,"), std::string::npos) << run.out;
    EXPECT_NE(run.err.find("denoised frame 3 (2 frames): "), std::string::npos) << run.err;
    const OIIO::ImageBuf out = readImage(dir.file("d_2.exr"));
    EXPECT_EQ(out.spec().nchannels, 19);  // the 16 of --aovs and noisy.R/G/B
    for (const char* name : {"R", "noisy.R", "noisy.B", "variance.G", "albedo.R", "Z"}) EXPECT_GE(out.spec().channelindex(name), 0) << name;
    ASSERT_EQ(runCli({"denoise", dir.file("f_#.exr"), "-o", dir.file("p_#.png"), "--window", "0", "--view", "khronos-neutral", "--quiet"}).code, 0);
    EXPECT_EQ(readImage(dir.file("p_3.png")).spec().nchannels, 3);
    // An EXR without the AOVs is refused, by name
    ASSERT_EQ(runCli({"render", scene, "--frames", "1", "-o", dir.file("plain_#.exr"), "--quiet"}).code, 0);
    const cli::testing::Result bad = runCli({"denoise", dir.file("plain_1.exr"), "-o", dir.file("x_#.exr")});
    EXPECT_EQ(bad.code, 65);
    EXPECT_EQ(bad.err, dir.file("plain_1.exr") +
                           ": no Z channel (denoise reads EXR frames rendered with --aovs, which add depth, normal, albedo and variance)\n");
}

TEST(DenoiseCommand, OneFileIsTheFrameItsProvenanceNames) {
    TempFolder dir("single");
    const std::string scene = dir.write("s.yaml", kScene);
    ASSERT_EQ(runCli({"render", scene, "--frames", "2", "-o", dir.file("f_####.exr"), "--aovs", "--quiet"}).code, 0);
    const cli::testing::Result run = runCli({"denoise", dir.file("f_0002.exr"), "-o", dir.file("d_####.exr")});
    ASSERT_EQ(run.code, 0) << run.err;
    EXPECT_EQ(run.err, "denoised frame 2 (1 frame): " + dir.file("d_0002.exr") + "\n");
    EXPECT_TRUE(std::filesystem::is_regular_file(dir.file("d_0002.exr")));
    // To a plain name: that name
    ASSERT_EQ(runCli({"denoise", dir.file("f_0002.exr"), "-o", dir.file("one.exr"), "--quiet"}).code, 0);
    EXPECT_TRUE(std::filesystem::is_regular_file(dir.file("one.exr")));
}

TEST(DenoiseCommand, AGapInTheSequenceIsNamed) {
    TempFolder dir("gap");
    const std::string scene = dir.write("s.yaml", kScene);
    ASSERT_EQ(runCli({"render", scene, "--frames", "1,3", "-o", dir.file("f_#.exr"), "--aovs", "--quiet"}).code, 0);
    const cli::testing::Result run = runCli({"denoise", dir.file("f_#.exr"), "-o", dir.file("d_#.exr"), "--quiet"});
    ASSERT_EQ(run.code, 0) << run.err;
    EXPECT_EQ(run.err, "keyray: warning: frame 2 is missing from the sequence: the frames beside it are denoised without it\n");
    // Each frame alone needs no neighbours: no word
    EXPECT_EQ(runCli({"denoise", dir.file("f_#.exr"), "-o", dir.file("e_#.exr"), "--window", "0", "--quiet"}).err, "");
}

TEST(DenoiseCommand, ASequenceOfMixedSizesIsRefusedBeforeAnythingIsWritten) {
    TempFolder dir("mixed");
    const std::string scene = dir.write("s.yaml", kScene);
    ASSERT_EQ(runCli({"render", scene, "--frames", "1", "-o", dir.file("in/f_#.exr"), "--aovs", "--quiet"}).code, 0);
    ASSERT_EQ(runCli({"render", scene, "--frames", "2", "--resolution", "24x16", "-o", dir.file("in/f_#.exr"), "--aovs", "--quiet"}).code, 0);
    const cli::testing::Result run = runCli({"denoise", dir.file("in/f_#.exr"), "-o", dir.file("out/d_#.exr")});
    EXPECT_EQ(run.code, 65);
    EXPECT_EQ(run.err, dir.file("in/f_2.exr") + ": 24x16, but " + dir.file("in/f_1.exr") +
                           " is 48x32 (the frames of a sequence are denoised together: one size)\n");
    EXPECT_FALSE(std::filesystem::exists(dir.file("out/d_1.exr")));
}

}  // namespace
}  // namespace keyray::render
