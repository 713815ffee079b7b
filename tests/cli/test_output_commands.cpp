// The commands that write what others render: `keyray video SCENE` re-renders a stale preview
// before it encodes, and `keyray compare --diff` names difference images like the sequence.

#include "cli_runner.hpp"

#include <keyray/io/image_file.hpp>
#include <keyray/io/video.hpp>

#include <gtest/gtest.h>

#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

#include <filesystem>

namespace keyray::cli {
namespace {

using testing::runCli;
using testing::TempFolder;
namespace fs = std::filesystem;

int width(const std::string& path) {
    auto in = OIIO::ImageInput::open(path);
    return in ? in->spec().width : -1;
}

TEST(OutputCommands, VideoOfASceneRendersAStalePreviewAgain) {
    if (io::findProgram("ffmpeg").empty()) GTEST_SKIP() << "ffmpeg not installed (apt-get install ffmpeg): video not checked";
    TempFolder dir("video-preview");
    const std::string scene = dir.write("s.yaml", R"(keyray: 1
render: {resolution: [32, 24], frames: [1, 3], fps: 12, spp: 2, output: seq/f_####.png}
camera: {position: [0, 1, -4], look_at: [0, 0.3, 0]}
lights: [{type: point, position: [2, 4, -2], intensity: 20}]
objects: [{shape: {type: sphere, radius: 0.5}, position: {keys: [[1, [-0.5, 0.5, 0]], [3, [0.5, 0.8, 0]]]}}]
)");
    ASSERT_EQ(runCli({"render", scene, "--frames", "2", "--resolution", "160x90", "--spp", "1", "--quiet"}).code, 0);
    ASSERT_EQ(width(dir.file("seq/f_0002.png")), 160);
    const auto video = runCli({"video", scene, "-o", dir.file("out.mp4")});
    ASSERT_EQ(video.code, 0) << video.err;
    EXPECT_EQ(video.err.rfind("frame 2: rendered at 160x90, 1 spp; rendering again\n", 0), 0u) << video.err;
    EXPECT_NE(video.err.find("\nwrote " + dir.file("out.mp4") + ": 3 frames from frame 1 at 12 fps"), std::string::npos) << video.err;
    for (int f = 1; f <= 3; ++f) EXPECT_EQ(width(dir.file("seq/f_000" + std::to_string(f) + ".png")), 32) << f;

    // A second run renders nothing and says so in one line
    const auto again = runCli({"video", scene, "-o", dir.file("again.mp4")});
    ASSERT_EQ(again.code, 0) << again.err;
    EXPECT_EQ(again.err.rfind("skipped 3 frames that are up to date\nwrote ", 0), 0u) << again.err;
    // One frame is "1 frame"
    fs::create_directories(dir.file("one"));
    fs::copy_file(dir.file("seq/f_0001.png"), dir.file("one/f_0001.png"));
    const auto single = runCli({"video", dir.file("one/f_####.png"), "-o", dir.file("one.mp4")});
    ASSERT_EQ(single.code, 0) << single.err;
    EXPECT_NE(single.err.find(": 1 frame from frame 1 at 24 fps"), std::string::npos) << single.err;
}

TEST(OutputCommands, CompareDiffImagesAreNumberedWithTheSequencesPadding) {
    TempFolder dir("diff-padding");
    for (const std::string side : {"test", "ref"})
        for (int f = 1; f <= 2; ++f) {
            OIIO::ImageBuf image(OIIO::ImageSpec(8, 8, 3, OIIO::TypeDesc::FLOAT));
            const float value = side == "test" && f == 2 ? 1.0f : 0.2f;
            const float c[3] = {value, value, value};
            OIIO::ImageBufAlgo::fill(image, c);
            io::writeImageAtomically(image, dir.file(side + "/f_000" + std::to_string(f) + ".png"), OIIO::TypeDesc::UINT8);
        }
    const auto r = runCli({"compare", dir.file("test/f_####.png"), dir.file("ref"), "--diff", dir.file("diffs")});
    EXPECT_EQ(r.code, kExitFailure);
    EXPECT_TRUE(fs::exists(dir.file("diffs/diff_0002.png"))) << r.out;
    EXPECT_FALSE(fs::exists(dir.file("diffs/diff_2.png")));
    EXPECT_EQ(runCli({"compare", dir.file("test"), dir.file("ref"), "--diff", dir.file("diffs2")}).code, kExitFailure);
    EXPECT_TRUE(fs::exists(dir.file("diffs2/diff_0002.png")));
    // One frame of a sequence is "1 frame"
    const auto one = runCli({"compare", dir.file("test/f_####.png"), dir.file("ref/f_####.png"), "--diff", dir.file("d3")});
    EXPECT_NE(one.out.find("compare: 2 frames: 1 pass"), std::string::npos) << one.out;
    fs::remove(dir.file("test/f_0002.png"));
    fs::remove(dir.file("ref/f_0002.png"));
    const auto single = runCli({"compare", dir.file("test/f_####.png"), dir.file("ref/f_####.png")});
    EXPECT_NE(single.out.find("compare: 1 frame: 1 pass"), std::string::npos) << single.out;
}

}  // namespace
}  // namespace keyray::cli
