// keyray video and keyray turntable, checked with ffprobe (skipped with a message where ffmpeg is absent).

#include "cli_runner.hpp"

#include <keyray/io/image_file.hpp>
#include <keyray/io/video.hpp>

#include <gtest/gtest.h>

#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>

namespace keyray::cli {
namespace {

using testing::runCli;
using testing::TempFolder;

struct Probe {
    int frames = 0, width = 0, height = 0;
    double duration = 0;
    std::string pixelFormat;
};

Probe probe(const std::string& video) {
    // ffprobe prints to standard output: through a file (a test helper, with a fixed command)
    const std::string file = video + ".probe";
    std::system(("ffprobe -v error -count_frames -select_streams v:0 -show_entries stream=nb_read_frames,width,height,pix_fmt:format=duration -of default=nw=1 '" +
                 video + "' > '" + file + "'").c_str());
    std::ifstream in(file);
    Probe p;
    for (std::string line; std::getline(in, line);) {
        const auto eq = line.find('=');
        const std::string key = line.substr(0, eq), value = line.substr(eq + 1);
        if (key == "nb_read_frames") p.frames = std::stoi(value);
        if (key == "width") p.width = std::stoi(value);
        if (key == "height") p.height = std::stoi(value);
        if (key == "pix_fmt") p.pixelFormat = value;
        if (key == "duration") p.duration = std::stod(value);
    }
    return p;
}

bool haveFfmpeg() { return !io::findProgram("ffmpeg").empty() && !io::findProgram("ffprobe").empty(); }

void writeFrames(const TempFolder& dir, int first, int last, int w, int h, const std::vector<int>& skip = {}) {
    for (int f = first; f <= last; ++f) {
        if (std::find(skip.begin(), skip.end(), f) != skip.end()) continue;
        OIIO::ImageBuf image(OIIO::ImageSpec(w, h, 3, OIIO::TypeDesc::FLOAT));
        const float c[3] = {float(f % 7) / 7, 0.5f, 0.2f};
        OIIO::ImageBufAlgo::fill(image, c);
        char name[64];
        std::snprintf(name, sizeof name, "seq/f_%04d.png", f);
        io::writeImageAtomically(image, dir.file(name), OIIO::TypeDesc::UINT8);
    }
}

TEST(Video, TurntableOfTheTeapotHasTheExpectedFramesAndDuration) {
    if (!haveFfmpeg()) GTEST_SKIP() << "ffmpeg/ffprobe not installed (apt-get install ffmpeg): video not checked";
    TempFolder dir("turntable");
    const auto r = runCli({"turntable", std::string(KEYRAY_SOURCE_DIR) + "/scenes/teapot.bpt", "-o", dir.file("teapot.mp4"), "--seconds", "1",
                           "--fps", "8", "--resolution", "64x36", "--spp", "1", "--quiet", "--scene-out", dir.file("turntable.yaml")});
    ASSERT_EQ(r.code, 0) << r.err;
    const Probe p = probe(dir.file("teapot.mp4"));
    EXPECT_EQ(p.frames, 8);
    EXPECT_NEAR(p.duration, 1.0, 1e-3);
    EXPECT_EQ(p.width, 64);
    EXPECT_EQ(p.pixelFormat, "yuv420p");
    // The scene written for editing renders on its own
    EXPECT_EQ(runCli({"validate", dir.file("turntable.yaml")}).code, 0);
}

TEST(Video, OddSizesArePaddedAndAnyStartFrameWorks) {
    if (!haveFfmpeg()) GTEST_SKIP() << "ffmpeg/ffprobe not installed (apt-get install ffmpeg): video not checked";
    TempFolder dir("video-odd");
    writeFrames(dir, 17, 28, 33, 17);
    const auto r = runCli({"video", dir.file("seq/f_####.png"), "-o", dir.file("out.mp4"), "--fps", "12", "--quiet"});
    ASSERT_EQ(r.code, 0) << r.err;
    const Probe p = probe(dir.file("out.mp4"));
    EXPECT_EQ(p.frames, 12);
    EXPECT_EQ(p.width, 34);
    EXPECT_EQ(p.height, 18);
    EXPECT_NEAR(p.duration, 1.0, 1e-3);
    ASSERT_EQ(runCli({"video", dir.file("seq"), "-o", dir.file("out.gif"), "--fps", "12", "--quiet"}).code, 0);
    EXPECT_EQ(probe(dir.file("out.gif")).frames, 12);
}

TEST(Video, AGapInTheSequenceIsAnError) {
    TempFolder dir("video-gap");
    writeFrames(dir, 1, 10, 16, 16, {4, 7});
    const auto r = runCli({"video", dir.file("seq/f_####.png"), "-o", dir.file("out.mp4")});
    EXPECT_EQ(r.code, kExitDataError);
    EXPECT_EQ(r.err, dir.file("seq/f_####.png") + ": frames 4, 7 are missing between 1 and 10\n");
    EXPECT_FALSE(std::filesystem::exists(dir.file("out.mp4")));
}

TEST(Video, MissingFfmpegIsAClearError) {
    TempFolder dir("video-noffmpeg");
    writeFrames(dir, 1, 2, 16, 16);
    const std::string path = std::getenv("PATH") ? std::getenv("PATH") : "";
    setenv("PATH", dir.file("nothing-here").c_str(), 1);
    const auto r = runCli({"video", dir.file("seq/f_####.png"), "-o", dir.file("out.mp4")});
    setenv("PATH", path.c_str(), 1);
    EXPECT_EQ(r.code, kExitUnavailable);
    EXPECT_EQ(r.err, "ffmpeg is not installed (Debian: apt-get install ffmpeg)\n");
}

TEST(Video, ArgumentsAreAVectorWithThePlayerFriendlyEncoding) {
    const auto args = io::ffmpegArguments("/a b/f_%04d.png", 5, "/out dir/v.mp4", {});
    const std::vector<std::string> expected{"-hide_banner", "-loglevel", "error", "-y", "-framerate", "24", "-start_number", "5", "-i",
                                            "/a b/f_%04d.png", "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-c:v", "libx264", "-pix_fmt", "yuv420p",
                                            "-crf", "18", "-movflags", "+faststart", "/out dir/v.mp4"};
    EXPECT_EQ(args, expected);
}

}  // namespace
}  // namespace keyray::cli
