// Numeric trouble in rendering: degenerate cameras, fields of view, scales, sizes and light levels
// render with no NaN or infinite pixel; a camera too far out is an error, not an Embree abort; half-float
// EXRs hold bright pixels; millions of samples per pixel still average right.

#include "../cli/cli_runner.hpp"

#include <keyray/render/film.hpp>

#include <gtest/gtest.h>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <cmath>
#include <string>

namespace keyray::cli {
namespace {

using testing::runCli;
using testing::TempFolder;

/// The largest channel value of every frame of a 3-frame EXR render and whether any value is NaN or
/// infinite
struct Scan {
    bool allFinite = true;
    float largest = 0;
};
Scan scanFrames(const TempFolder& dir, int frames) {
    Scan scan;
    for (int f = 1; f <= frames; ++f) {
        char name[32];
        std::snprintf(name, sizeof name, "f_%04d.exr", f);
        OIIO::ImageBuf image(dir.file(name));
        EXPECT_TRUE(image.read(0, 0, true, OIIO::TypeDesc::FLOAT)) << name;
        for (OIIO::ImageBuf::ConstIterator<float> p(image); !p.done(); ++p)
            for (int c = 0; c < image.nchannels(); ++c) {
                if (!std::isfinite(p[c])) scan.allFinite = false;
                scan.largest = std::max(scan.largest, p[c]);
            }
    }
    return scan;
}

const std::string kHead = "keyray: 1\nrender: {resolution: [16, 12], frames: [1, 3], spp: 2}\n";
const std::string kBall = "objects:\n  - {name: ball, shape: {type: sphere}}\n  - {name: floor, shape: {type: plane, size: 20}, position: [0, -1, 0]}\n"
                          "lights: [{type: point, position: [2, 4, -2], intensity: 20}]\n";

TEST(Numeric, DegenerateScenesRenderWithoutNanOrInfinitePixels) {
    const std::vector<std::pair<std::string, std::string>> scenes{
        {"camera at its look-at point", "camera: {position: [0, 0, -3], look_at: [0, 0, -3]}\n" + kBall},
        {"up along the view", "camera: {position: [0, 5, 0], look_at: [0, 0, 0], up: [0, 1, 0]}\n" + kBall},
        {"fov through 0 and past 180", "camera: {position: [0, 0, -4], look_at: [0, 0, 0], fov: {keys: [[1, 170], [2, 179], [3, 0.01]], interpolation: natural}}\n" + kBall},
        {"scale through 0", "camera: {position: [0, 0, -4], look_at: [0, 0, 0]}\nobjects:\n  - {name: s, shape: {type: sphere}, scale: {keys: [[1, 1], [3, -1]]}}\n"},
        {"huge and tiny spheres", "camera: {position: [0, 0, -4], look_at: [0, 0, 0]}\nobjects:\n  - {name: big, shape: {type: sphere, radius: 1e19}}\n  - {name: small, shape: {type: sphere, radius: 1e-12}}\n"},
        {"lights of 1e12", "camera: {position: [0, 0, -4], look_at: [0, 0, 0]}\nobjects:\n  - {name: ball, shape: {type: sphere}}\n"
                           "lights: [{type: point, position: [0, 0, -2], intensity: 1e12}, {type: sphere, position: [1, 1, -1], radius: 1e-6, intensity: 1e12}]\n"},
    };
    for (const auto& [what, body] : scenes) {
        TempFolder dir("numeric");
        const std::string scene = dir.write("s.yaml", kHead + body);
        const auto r = runCli({"render", scene, "-o", dir.file("f_####.exr"), "--quiet"});
        ASSERT_EQ(r.code, 0) << what << ": " << r.err;
        const Scan scan = scanFrames(dir, 3);
        EXPECT_TRUE(scan.allFinite) << what;
        EXPECT_LE(scan.largest, 65504.0f) << what;
    }
}

TEST(Numeric, BrightEmittersAreStoredAsTheLargestHalfNotInfinity) {
    // An emitter of 1e5 made 291 infinite values in the EXR, so `compare f.exr f.exr` failed
    TempFolder dir("bright");
    const std::string scene = dir.write("s.yaml", kHead + "camera: {position: [0, 0, -3], look_at: [0, 0, 0]}\n"
                                                          "materials: {lamp: {type: emissive, intensity: 1e5}}\n"
                                                          "objects: [{name: bulb, shape: {type: sphere}, material: lamp}]\n");
    const auto r = runCli({"render", scene, "-o", dir.file("f_####.exr")});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.err.find("keyray: warning: object 'bulb': emits 80000, more than a half-float EXR holds: such pixels are stored as 65504\n"),
              std::string::npos)
        << r.err;
    const Scan scan = scanFrames(dir, 3);
    EXPECT_TRUE(scan.allFinite);
    EXPECT_EQ(scan.largest, 65504.0f);
    EXPECT_EQ(runCli({"compare", dir.file("f_0001.exr"), dir.file("f_0001.exr")}).code, 0);
}

TEST(Numeric, ACameraTooFarOutIsAnErrorOfTheFrameNotAnAbort) {
    // 1.9e18 made Embree assert (SIGABRT, exit 134); here a linear extrapolation gets there at frame 3
    TempFolder dir("far");
    const std::string scene = dir.write("s.yaml", kHead + "camera:\n  position: {keys: [[1, [0, 0, -5]], [2, [0, 0, -1e17]]], extrapolate: linear}\n"
                                                          "  look_at: [0, 0, 0]\n" + kBall);
    const auto r = runCli({"render", scene, "-o", dir.file("f_####.png"), "--quiet"});
    EXPECT_EQ(r.code, kExitDataError);
    EXPECT_EQ(r.err, "frame 2: the camera is at (0, 0, -1e+17), farther from the origin than a ray can start (1e+15)\n");
}

TEST(Numeric, MillionsOfSamplesStillAverageRight) {
    // A float sum and a float counter stopped at 2^24: 20 M samples of 0.3 came out 0.37
    render::Pixel pixel;
    for (int i = 0; i < 20'000'000; ++i) pixel.addRadiance(glm::vec3(0.3f, 1.0f, 0.0f));
    EXPECT_EQ(pixel.samples, 20'000'000u);
    EXPECT_NEAR(pixel.meanRadiance().x, 0.3f, 1e-5);
    EXPECT_NEAR(pixel.meanRadiance().y, 1.0f, 1e-5);
    // The AOVs too (they stopped adding at 2^24 as float sums; their flushed sums are floats, good to
    // about 3e-5 here), and the adaptive half buffer
    render::Pixel aov;
    for (int i = 0; i < 20'000'000; ++i) aov.addSample(glm::vec3(i & 1 ? 0.2f : 0.4f), true, 3.7f, glm::vec3(0, 0.6f, 0.8f), glm::vec3(0.3f));
    EXPECT_NEAR(aov.meanDepth(), 3.7f, 1e-4);
    EXPECT_NEAR(aov.meanNormal().y, 0.6f, 1e-4);
    EXPECT_NEAR(aov.meanAlbedo().x, 0.3f, 1e-4);
    EXPECT_NEAR(aov.radianceOddSum().x / 1e7, 0.2, 1e-5);
    EXPECT_EQ(aov.coverage, 20'000'000u);
    // Below the flush the mean is the plain float one, bit for bit (the golden frames stay identical)
    render::Pixel few;
    glm::vec3 sum(0);
    for (int i = 0; i < 1000; ++i) {
        const glm::vec3 l(0.1f * float(i % 7), 0.3f, 2.0f);
        few.addRadiance(l);
        sum += l;
    }
    EXPECT_EQ(few.meanRadiance(), sum / 1000.0f);
}

}  // namespace
}  // namespace keyray::cli
