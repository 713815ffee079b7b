// keyray render end to end: frame selection and names, determinism across thread counts, resuming
// after a kill, output errors.

#include "../cli/cli_runner.hpp"

#include <keyray/core/error.hpp>
#include <keyray/io/sequence.hpp>

#include <gtest/gtest.h>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

#include <chrono>
#include <csignal>
#include <fstream>
#include <iterator>
#include <sys/wait.h>
#include <thread>

namespace keyray::cli {
namespace {

using testing::runCli;
using testing::TempFolder;
using testing::readBytes;

const char* kSmallScene = R"(keyray: 1
render: {resolution: [48, 32], frames: [1, 3], fps: 24, spp: 8, max_bounces: 3, seed: 5}
camera: {position: [0, 1, -4], look_at: [0, 0.3, 0], fov: 45}
environment: {type: gradient, top: [0.3, 0.4, 0.6], bottom: [0.05, 0.05, 0.05]}
lights:
  - {name: key, type: point, position: [2, 4, -2], intensity: 20}
  - {name: panel, type: quad, position: [-2, 3, 0], size: [1, 1], target: [0, 0, 0], intensity: 3}
objects:
  - name: ball
    shape: {type: sphere, radius: 0.5}
    material: {type: metal, roughness: 0.3, color: [0.9, 0.6, 0.3]}
    position: {interpolation: catmull-rom, keys: [[1, [-0.5, 0.5, 0]], [3, [0.5, 0.8, 0]]]}
  - name: glass
    shape: {type: box, size: 0.6}
    material: {type: glass, ior: 1.5}
    position: [0.9, 0.3, 0.5]
    rotation: {keys: [[1, [0, 0, 0]], [3, [0, 60, 0]]]}
  - {name: floor, shape: {type: plane, size: 20}, material: {color: "#808080"}}
)";

TEST(FrameSelection, RangesStepsAndLists) {
    EXPECT_EQ(io::parseFrameSelection("1-9:2,100"), (std::vector<int>{1, 3, 5, 7, 9, 100}));
    EXPECT_EQ(io::parseFrameSelection("5,3,3,4-5"), (std::vector<int>{3, 4, 5}));
    EXPECT_EQ(io::parseFrameSelection("-2--1"), (std::vector<int>{-2, -1}));
    try {
        io::parseFrameSelection("1-x");
        FAIL();
    } catch (const Error& e) {
        EXPECT_STREQ(e.what(), "--frames: expected N, A-B, A..B or A-B:STEP separated by commas, got '1-x'");
    }
    EXPECT_THROW(io::parseFrameSelection("9-1"), Error);
    EXPECT_THROW(io::parseFrameSelection("1-9:0"), Error);
}

TEST(FrameSelection, FilePatterns) {
    EXPECT_EQ(io::framePath("out/frame_####.png", 7), "out/frame_0007.png");
    EXPECT_EQ(io::framePath("out/f##.exr", 123), "out/f123.exr");
    EXPECT_EQ(io::framePath("out/take#_v##.png", 4), "out/take#_v04.png");  // the last run is the frame
    EXPECT_EQ(io::framePath("out/beauty.png", 12), "out/beauty_0012.png");
    EXPECT_EQ(io::framePath("out/f###.png", -5), "out/f-05.png");
}

TEST(RenderCommand, OneAndTwoThreadsGiveIdenticalBytes) {
    TempFolder dir("threads");
    const std::string scene = dir.write("s.yaml", kSmallScene);
    ASSERT_EQ(runCli({"render", scene, "-o", dir.file("one/f_#.png"), "--threads", "1", "--quiet"}).code, 0);
    ASSERT_EQ(runCli({"render", scene, "-o", dir.file("two/f_#.png"), "--threads", "2", "--quiet"}).code, 0);
    for (int f = 1; f <= 3; ++f) {
        const std::string a = readBytes(dir.file("one/f_" + std::to_string(f) + ".png"));
        ASSERT_FALSE(a.empty());
        EXPECT_EQ(a, readBytes(dir.file("two/f_" + std::to_string(f) + ".png"))) << "frame " << f;
    }
    // The noise changes from frame to frame, unless asked not to: two renders of frame 2 with a
    // static scene differ only through the seed per frame
    const std::string still = dir.write("still.yaml", "keyray: 1\nrender: {resolution: [16, 16], frames: [1, 2], spp: 2}\n"
                                                      "environment: {color: [1, 1, 1]}\nobjects: [{shape: {type: sphere, radius: 2}}]\n"
                                                      "camera: {position: [0, 0, -5]}\nlights: [{type: point, position: [0, 3, -3], intensity: 5}]\n");
    ASSERT_EQ(runCli({"render", still, "-o", dir.file("still/f_#.exr"), "--quiet"}).code, 0);
    ASSERT_EQ(runCli({"render", still, "-o", dir.file("fixed/f_#.exr"), "--fixed-noise", "--quiet"}).code, 0);
    // (pixels, not bytes: each file records its own frame number in its metadata)
    const auto samePixels = [](const std::string& a, const std::string& b) {
        OIIO::ImageBuf x(a), y(b);
        return x.read() && y.read() && OIIO::ImageBufAlgo::compare(x, y, 0.0f, 0.0f).maxerror == 0;
    };
    EXPECT_FALSE(samePixels(dir.file("still/f_1.exr"), dir.file("still/f_2.exr")));
    EXPECT_TRUE(samePixels(dir.file("fixed/f_1.exr"), dir.file("fixed/f_2.exr")));
}

TEST(RenderCommand, LightSamplerFlagIsDeterministicForAnyThreadCount) {
    // The 500-light example street, tiny: the tree's frame is the same bytes with 1 and 2 threads, and
    // --light-sampler uniform renders a different (noisier) one
    TempFolder dir("light-sampler");
    const std::string scene = std::string(KEYRAY_SOURCE_DIR) + "/scenes/many-lights.yaml";
    const auto render = [&](const std::string& out, const char* sampler, const char* threads) {
        return runCli({"render", scene, "-o", dir.file(out), "--resolution", "32x18", "--spp", "4", "--light-sampler", sampler, "--threads", threads, "--quiet"}).code;
    };
    ASSERT_EQ(render("one/f_#.png", "tree", "1"), 0);
    ASSERT_EQ(render("two/f_#.png", "tree", "2"), 0);
    ASSERT_EQ(render("uniform/f_#.png", "uniform", "2"), 0);
    const std::string one = readBytes(dir.file("one/f_1.png"));
    ASSERT_FALSE(one.empty());
    EXPECT_EQ(one, readBytes(dir.file("two/f_1.png")));
    EXPECT_NE(one, readBytes(dir.file("uniform/f_1.png")));
}

TEST(RenderCommand, KilledFrameLeavesNoFileAndASecondRunCompletesIt) {
    TempFolder dir("kill");
    const std::string scene = dir.write("s.yaml", kSmallScene);
    const std::string pattern = dir.file("seq/f_####.png");
    ASSERT_EQ(runCli({"render", scene, "-o", pattern, "--frames", "1", "--quiet"}).code, 0);
    const std::string first = readBytes(io::framePath(pattern, 1));

    // A slow render of frames 2-3, killed while it renders frame 2
    const pid_t child = fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
        execl(KEYRAY_BINARY, KEYRAY_BINARY, "render", scene.c_str(), "-o", pattern.c_str(), "--spp", "200000", "--quiet",
              static_cast<char*>(nullptr));
        _exit(127);
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(700));
    kill(child, SIGKILL);
    int status = 0;
    waitpid(child, &status, 0);
    ASSERT_TRUE(WIFSIGNALED(status)) << "the render finished before it was killed";
    EXPECT_FALSE(std::filesystem::exists(io::framePath(pattern, 2)));
    for (const auto& entry : std::filesystem::directory_iterator(dir.file("seq")))
        EXPECT_TRUE(entry.path().filename().string() == "f_0001.png") << "unexpected file " << entry.path();

    // The second run skips frame 1 and completes 2 and 3
    const auto resumed = runCli({"render", scene, "-o", pattern});
    ASSERT_EQ(resumed.code, 0) << resumed.err;
    EXPECT_EQ(resumed.err.rfind("skipped 1 frame that is up to date\n", 0), 0u) << resumed.err;
    EXPECT_EQ(readBytes(io::framePath(pattern, 1)), first);
    for (int f = 2; f <= 3; ++f) {
        OIIO::ImageBuf image(io::framePath(pattern, f));
        EXPECT_TRUE(image.read()) << f;
        EXPECT_EQ(image.spec().width, 48);
    }
}

TEST(RenderCommand, ExrWithAovs) {
    TempFolder dir("aovs");
    const std::string scene = dir.write("s.yaml", kSmallScene);
    ASSERT_EQ(runCli({"render", scene, "-o", dir.file("f_#.exr"), "--frames", "2", "--aovs", "--quiet"}).code, 0);
    OIIO::ImageBuf image(dir.file("f_2.exr"));
    ASSERT_TRUE(image.read());
    const auto& spec = image.spec();
    const auto file = OIIO::ImageInput::open(dir.file("f_2.exr"));
    ASSERT_TRUE(file);
    EXPECT_EQ(file->spec().channelformat(0), OIIO::TypeDesc::HALF);
    EXPECT_EQ(file->spec().channelformat(4), OIIO::TypeDesc::FLOAT);  // depth
    EXPECT_EQ(spec.channelnames,
              (std::vector<std::string>{"R", "G", "B", "A", "Z", "N.X", "N.Y", "N.Z", "albedo.R", "albedo.G", "albedo.B", "motion.X",
                                        "motion.Y", "variance.R", "variance.G", "variance.B"}));
    // The centre pixel hits the scene: alpha 1, finite depth, unit normal
    float p[14];
    image.getpixel(24, 16, p, 14);
    EXPECT_NEAR(p[3], 1, 1e-3);
    EXPECT_GT(p[4], 1);
    EXPECT_LT(p[4], 10);
    EXPECT_NEAR(std::sqrt(p[5] * p[5] + p[6] * p[6] + p[7] * p[7]), 1, 0.05);
    image.getpixel(24, 0, p, 14);  // the top row sees the sky: no depth
    EXPECT_EQ(p[3], 0);
    EXPECT_EQ(p[4], 1e10f);
}

TEST(RenderCommand, OutputErrors) {
    TempFolder dir("errors");
    const std::string scene = dir.write("s.yaml", kSmallScene);
    const std::string blocker = dir.write("file", "not a folder");
    const auto cannot = runCli({"render", scene, "-o", blocker + "/f_#.png", "--quiet"});
    EXPECT_EQ(cannot.code, kExitCannotCreate);
    EXPECT_EQ(cannot.err.rfind(blocker + "/f_1.png: cannot create folder " + blocker, 0), 0u) << cannot.err;
    const auto format = runCli({"render", scene, "-o", dir.file("f_#.jpg")});
    EXPECT_EQ(format.code, kExitUsage);
    EXPECT_EQ(format.err, dir.file("f_#.jpg") + ": unknown image format '.jpg' (use .png or .exr)\n");
    EXPECT_EQ(runCli({"render", scene, "-o", dir.file("f_#.png"), "--aovs"}).code, kExitUsage);
    const auto outside = runCli({"render", scene, "-o", dir.file("f_#.png"), "--frames", "0-1", "--spp", "1"});
    EXPECT_EQ(outside.code, 0);
    EXPECT_NE(outside.err.find("warning: 1 selected frame is outside the scene's frames 1-3 and skipped"), std::string::npos);
}

}  // namespace
}  // namespace keyray::cli
