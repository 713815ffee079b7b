// keyray video and keyray turntable, checked with ffprobe (skipped with a message where ffmpeg is absent).

#include "cli_runner.hpp"

#include <keyray/core/color.hpp>
#include <keyray/io/image_file.hpp>
#include <keyray/io/video.hpp>

#include <gtest/gtest.h>

#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <sys/wait.h>
#include <thread>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>

namespace keyray::cli {
namespace {

namespace fs = std::filesystem;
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

void writeFrames(const TempFolder& dir, int first, int last, int w, int h, const std::vector<int>& skip = {}, int channels = 3,
                 const std::string& pattern = "seq/f_%04d.png") {
    for (int f = first; f <= last; ++f) {
        if (std::find(skip.begin(), skip.end(), f) != skip.end()) continue;
        OIIO::ImageBuf image(OIIO::ImageSpec(w, h, channels, OIIO::TypeDesc::FLOAT));
        const float c[4] = {float(f % 7) / 7, 0.5f, 0.2f, 1.0f};
        OIIO::ImageBufAlgo::fill(image, c);
        char name[256];
        std::snprintf(name, sizeof name, pattern.c_str(), f);
        io::writeImageAtomically(image, dir.file(name), OIIO::TypeDesc::UINT8);
    }
}

/// A stand-in ffmpeg in DIR/bin: it lists the libx264 encoder and the mp4 muxer, and otherwise runs \p body
/// (a shell script's lines)
void fakeFfmpeg(const TempFolder& dir, const std::string& body) {
    fs::create_directories(dir.file("bin"));
    const std::string fake = dir.write("bin/ffmpeg",
                                       "#!/bin/sh\n"
                                       "case \"$2\" in -encoders) echo ' V..... libx264 H.264'; exit 0;; -muxers) echo '  E mp4 MP4'; exit 0;; esac\n" +
                                           body);
    fs::permissions(fake, fs::perms::owner_all);
}

/// Every file under \p folder with its modification time
std::map<std::string, fs::file_time_type> filesWithTimes(const fs::path& folder) {
    std::map<std::string, fs::file_time_type> files;
    if (!fs::exists(folder)) return files;
    for (const auto& entry : fs::recursive_directory_iterator(folder))
        if (entry.is_regular_file()) files[entry.path().string()] = entry.last_write_time();
    return files;
}

/// The sub-folders of \p folder
std::vector<fs::path> subfolders(const fs::path& folder) {
    std::vector<fs::path> found;
    for (const auto& entry : fs::directory_iterator(folder))
        if (entry.is_directory()) found.push_back(entry.path());
    std::sort(found.begin(), found.end());
    return found;
}

/// A tiny scene whose frames [first, last] go to seq/f_####.png beside it
std::string writeScene(const TempFolder& dir, int first, int last, int size) {
    return dir.write("scene.yaml", "keyray: 1\nrender: {resolution: [" + std::to_string(size) + ", " + std::to_string(size) + "], frames: [" +
                                       std::to_string(first) + ", " + std::to_string(last) +
                                       "], fps: 12, spp: 1, output: seq/f_####.png}\n"
                                       "camera: {position: [0, 1, -4], look_at: [0, 0, 0]}\n"
                                       "lights: [{type: point, position: [3, 5, -3], intensity: 60}]\n"
                                       "objects: [{name: ball, shape: {type: sphere, radius: 0.5}}]\n");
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

TEST(Video, SigtermStopsFfmpegAndLeavesNoTemporaryVideoOrFolder) {
    // A stand-in ffmpeg that lists the encoder and muxer, starts its output and then encodes "forever"
    // (30 s): the signal must stop it, not wait for it
    TempFolder dir("video-sigterm");
    writeFrames(dir, 1, 3, 16, 16);
    fakeFfmpeg(dir, "for last; do :; done\n"
                    "echo partial > \"$last\"\n"
                    "exec sleep 30\n");
    fs::create_directories(dir.file("tmp"));
    const std::string path = std::getenv("PATH") ? std::getenv("PATH") : "";
    const char* tmp = std::getenv("TMPDIR");
    const std::string savedTmp = tmp ? tmp : "";
    setenv("PATH", (dir.file("bin") + ":" + path).c_str(), 1);
    setenv("TMPDIR", dir.file("tmp").c_str(), 1);

    testing::Result result;
    std::thread video([&] { result = runCli({"video", dir.file("seq/f_####.png"), "-o", dir.file("out.mp4")}); });
    // Once ffmpeg has started its output, keyray's handler is installed: signal this process
    const auto started = std::chrono::steady_clock::now();
    auto temporaryVideo = [&] {
        for (const auto& entry : fs::directory_iterator(dir.path()))
            if (entry.path().filename().string().rfind(".out.tmp", 0) == 0) return true;
        return false;
    };
    while (!temporaryVideo() && std::chrono::steady_clock::now() - started < std::chrono::seconds(20))
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    const auto signalled = std::chrono::steady_clock::now();
    kill(getpid(), SIGTERM);
    video.join();
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - signalled).count();
    setenv("PATH", path.c_str(), 1);
    if (tmp) setenv("TMPDIR", savedTmp.c_str(), 1);
    else unsetenv("TMPDIR");

    EXPECT_EQ(result.code, 143) << result.err;
    EXPECT_EQ(result.err, "keyray: stopped by SIGTERM while encoding " + dir.file("out.mp4") + "; ffmpeg stopped, no video written\n");
    EXPECT_LT(seconds, 5.0);  // ffmpeg stopped, not waited for
    EXPECT_FALSE(fs::exists(dir.file("out.mp4")));
    EXPECT_FALSE(temporaryVideo());
    EXPECT_TRUE(fs::is_empty(dir.file("tmp")));  // the keyray-video-* folder is gone
    EXPECT_EQ(waitpid(-1, nullptr, WNOHANG), -1);  // ffmpeg reaped: no child left
}

TEST(Video, AProgramsFailureIsSeenWhenSigchldIsIgnored) {
    // Started by a shell or service that ignores SIGCHLD, keyray must still see ffmpeg's exit status:
    // the kernel would otherwise reap the child itself and waitpid fail (a failed encode passing as 0)
    struct sigaction ignore {}, previous {};
    ignore.sa_handler = SIG_IGN;
    sigemptyset(&ignore.sa_mask);
    ASSERT_EQ(sigaction(SIGCHLD, &ignore, &previous), 0);
    std::string errors;
    const int failed = io::runProgram("/bin/sh", {"-c", "exit 3"}, errors);
    const int succeeded = io::runProgram("/bin/sh", {"-c", "exit 0"}, errors);
    struct sigaction after {};
    sigaction(SIGCHLD, &previous, &after);
    EXPECT_EQ(failed, 3);
    EXPECT_EQ(succeeded, 0);
    EXPECT_EQ(after.sa_handler, SIG_IGN);  // put back as it was
}

TEST(Video, ArgumentsAreAVectorWithThePlayerFriendlyEncoding) {
    const auto args = io::ffmpegArguments("/a b/f_%04d.png", 5, 12, "/out dir/v.mp4", {});
    const std::vector<std::string> expected{"-hide_banner", "-loglevel", "error", "-y", "-framerate", "24", "-start_number", "5", "-i",
                                            "/a b/f_%04d.png", "-frames:v", "12", "-vf", "pad=ceil(iw/2)*2:ceil(ih/2)*2", "-c:v", "libx264",
                                            "-pix_fmt", "yuv420p", "-crf", "18", "-movflags", "+faststart", "/out dir/v.mp4"};
    EXPECT_EQ(args, expected);
}

TEST(Video, AShorterTurntableEncodesExactlyItsFramesBesideALongerOne) {
    if (!haveFfmpeg()) GTEST_SKIP() << "ffmpeg/ffprobe not installed (apt-get install ffmpeg): video not checked";
    TempFolder dir("turntable-lengths");
    const std::string teapot = std::string(KEYRAY_SOURCE_DIR) + "/scenes/teapot.bpt";
    auto turntable = [&](const std::string& seconds) {
        return runCli({"turntable", teapot, "-o", dir.file("t.mp4"), "--seconds", seconds, "--fps", "12", "--resolution", "16x16", "--spp", "1"});
    };
    ASSERT_EQ(turntable("1").code, 0);
    EXPECT_EQ(probe(dir.file("t.mp4")).frames, 12);
    const auto longer = filesWithTimes(dir.file("t_frames"));
    ASSERT_EQ(longer.size(), 12u);

    auto r = turntable("0.25");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.err.find("wrote " + dir.file("t.mp4") + ": 3 frames from frame 1 at 12 fps (0.25 s)\n"), std::string::npos) << r.err;
    EXPECT_EQ(probe(dir.file("t.mp4")).frames, 3);
    // Each turntable has its own folder, named for its settings; the longer one's frames are untouched
    const auto folders = subfolders(dir.file("t_frames"));
    ASSERT_EQ(folders.size(), 2u);
    for (const auto& [file, time] : longer) EXPECT_EQ(fs::last_write_time(file), time) << file;
    const fs::path shorter = folders[0].filename().string().find("_0.25s_") != std::string::npos ? folders[0] : folders[1];
    EXPECT_EQ(shorter.filename().string().rfind("teapot_16x16_12fps_0.25s_1spp_upz_", 0), 0u) << shorter;
    EXPECT_EQ(filesWithTimes(shorter).size(), 3u);

    // Even with a longer turntable's frames in its own folder, it encodes exactly its 3
    const fs::path longFolder = folders[0] == shorter ? folders[1] : folders[0];
    for (int f = 4; f <= 12; ++f) {
        char name[32];
        std::snprintf(name, sizeof name, "frame_%04d.png", f);
        fs::copy_file(longFolder / name, shorter / name);
    }
    r = turntable("0.25");
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(probe(dir.file("t.mp4")).frames, 3);
}

TEST(Video, ASceneVideoEncodesOnlyTheScenesFrames) {
    if (!haveFfmpeg()) GTEST_SKIP() << "ffmpeg/ffprobe not installed (apt-get install ffmpeg): video not checked";
    TempFolder dir("video-scene-range");
    writeFrames(dir, 1, 12, 16, 16);  // a longer render's frames, at the scene's pattern
    const auto r = runCli({"video", writeScene(dir, 1, 3, 16), "-o", dir.file("out.mp4")});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.err.find("wrote " + dir.file("out.mp4") + ": 3 frames from frame 1 at 12 fps (0.25 s)\n"), std::string::npos) << r.err;
    EXPECT_EQ(probe(dir.file("out.mp4")).frames, 3);
}

TEST(Video, OneFrameIsOneFrame) {
    if (!haveFfmpeg()) GTEST_SKIP() << "ffmpeg/ffprobe not installed (apt-get install ffmpeg): video not checked";
    TempFolder dir("video-one");
    writeFrames(dir, 7, 7, 16, 16);
    const auto r = runCli({"video", dir.file("seq"), "-o", dir.file("out.mp4"), "--fps", "4"});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.err, "wrote " + dir.file("out.mp4") + ": 1 frame from frame 7 at 4 fps (0.25 s)\n");
    EXPECT_EQ(probe(dir.file("out.mp4")).frames, 1);
}

TEST(Video, FramesOfMixedSizesOrChannelsAreRefusedWithTheList) {
    TempFolder dir("video-sizes");
    writeFrames(dir, 1, 3, 16, 16);
    writeFrames(dir, 4, 5, 32, 16);
    writeFrames(dir, 6, 6, 16, 16, {}, 4);
    const auto r = runCli({"video", dir.file("seq/f_####.png"), "-o", dir.file("out.mp4")});
    EXPECT_EQ(r.code, kExitDataError);
    EXPECT_EQ(r.err, dir.file("seq/f_####.png") +
                         ": the frames differ in size or channels (ffmpeg would scale them to the first): frames 1-3: 16x16, 3 channels; "
                         "frames 4-5: 32x16, 3 channels; frame 6: 16x16, 4 channels\n");
    EXPECT_FALSE(fs::exists(dir.file("out.mp4")));
}

TEST(Video, FramesNamedUnalikeAreRefused) {
    TempFolder dir("video-names");
    writeFrames(dir, 1, 2, 16, 16);
    writeFrames(dir, 3, 3, 16, 16, {}, 3, "seq/g_%04d.png");
    const auto r = runCli({"video", dir.file("seq"), "-o", dir.file("out.mp4")});
    EXPECT_EQ(r.code, kExitDataError);
    EXPECT_EQ(r.err, dir.file("seq") + ": the frames are not named alike: " + dir.file("seq/f_0001.png") + " and " + dir.file("seq/g_0003.png") +
                         " (rename them to one pattern)\n");
}

TEST(Video, ABadExtensionIsRefusedBeforeAnyFrameIsRendered) {
    TempFolder dir("video-extension");
    const std::string message = ": unknown video format '.avi' (use .mp4, .mov, .mkv or .gif)\n";
    // A scene: nothing rendered
    auto r = runCli({"video", writeScene(dir, 1, 3, 8), "-o", dir.file("out.avi")});
    EXPECT_EQ(r.code, kExitUsage);
    EXPECT_EQ(r.err, dir.file("out.avi") + message);
    EXPECT_FALSE(fs::exists(dir.file("seq")));

    // A turntable: the frames of an earlier one with the same settings stay as they were
    if (!haveFfmpeg()) GTEST_SKIP() << "ffmpeg/ffprobe not installed (apt-get install ffmpeg): turntable not checked";
    const std::vector<std::string> settings{std::string(KEYRAY_SOURCE_DIR) + "/scenes/teapot.bpt", "--seconds", "0.25", "--fps", "8",
                                            "--resolution", "8x8", "--spp", "1", "--quiet"};
    auto turntable = [&](const std::string& output) {
        std::vector<std::string> args{"turntable", "-o", dir.file(output)};
        args.insert(args.end(), settings.begin(), settings.end());
        return runCli(args);
    };
    ASSERT_EQ(turntable("t.mp4").code, 0);
    const auto before = filesWithTimes(dir.file("t_frames"));
    ASSERT_EQ(before.size(), 2u);
    r = turntable("t.avi");
    EXPECT_EQ(r.code, kExitUsage);
    EXPECT_EQ(r.err, dir.file("t.avi") + message);
    EXPECT_EQ(filesWithTimes(dir.file("t_frames")), before);
    EXPECT_FALSE(fs::exists(dir.file("t.avi")));
}

TEST(Video, AVideoWithAnotherFrameCountThanAskedForIsNotWritten) {
    TempFolder dir("video-count");
    writeFrames(dir, 1, 3, 16, 16);
    // An ffmpeg that has the encoder and muxer but reports 2 frames encoded
    fakeFfmpeg(dir, "previous=''\n"
                    "for a in \"$@\"; do [ \"$previous\" = -progress ] && echo frame=2 > \"$a\"; previous=\"$a\"; done\n"
                    ": > \"$previous\"\n");
    const std::string path = std::getenv("PATH") ? std::getenv("PATH") : "";
    setenv("PATH", (dir.file("bin") + ":" + path).c_str(), 1);
    const auto r = runCli({"video", dir.file("seq/f_####.png"), "-o", dir.file("out.mp4")});
    setenv("PATH", path.c_str(), 1);
    EXPECT_EQ(r.code, kExitIoError);
    EXPECT_EQ(r.err, dir.file("out.mp4") + ": ffmpeg encoded 2 frames of the 3 asked for; nothing written\n");
    EXPECT_EQ(filesWithTimes(dir.path()).size(), 4u) << "only the frames and the fake ffmpeg are left";
    EXPECT_FALSE(fs::exists(dir.file("out.mp4")));
}

TEST(Video, AMissingEncoderIsRefusedBeforeAnyFrameIsRendered) {
    TempFolder dir("video-encoder");
    // An ffmpeg that knows no encoder and no muxer
    fs::create_directories(dir.file("bin"));
    const std::string fake = dir.write("bin/ffmpeg", "#!/bin/sh\necho 'Encoders:'\necho ' V..... mpeg4   MPEG-4 part 2'\n");
    fs::permissions(fake, fs::perms::owner_all);
    const std::string path = std::getenv("PATH") ? std::getenv("PATH") : "";
    setenv("PATH", (dir.file("bin") + ":" + path).c_str(), 1);
    const auto mp4 = runCli({"video", writeScene(dir, 1, 3, 8), "-o", dir.file("out.mp4")});
    const auto gif = runCli({"video", writeScene(dir, 1, 3, 8), "-o", dir.file("out.gif")});
    setenv("PATH", path.c_str(), 1);
    EXPECT_EQ(mp4.code, kExitUnavailable);
    EXPECT_EQ(mp4.err, fake + " has no libx264 encoder, needed for .mp4 (Debian's ffmpeg package has it)\n");
    EXPECT_EQ(gif.code, kExitUnavailable);
    EXPECT_EQ(gif.err, fake + " has no gif encoder, needed for .gif (Debian's ffmpeg package has it)\n");
    EXPECT_FALSE(fs::exists(dir.file("seq")));
}

}  // namespace
}  // namespace keyray::cli

namespace keyray::cli {
namespace {

TEST(Video, ExrFramesGoThroughTheViewTransform) {
    if (!haveFfmpeg()) GTEST_SKIP() << "ffmpeg/ffprobe not installed (apt-get install ffmpeg): video not checked";
    // Flat linear frames of 0.18: the video's pixels are the view's display value of 0.18, not 0.18 itself
    TempFolder dir("video-exr");
    for (int f = 1; f <= 2; ++f) {
        OIIO::ImageBuf image(OIIO::ImageSpec(32, 16, 3, OIIO::TypeDesc::FLOAT));
        const float grey[3] = {0.18f, 0.18f, 0.18f};
        OIIO::ImageBufAlgo::fill(image, grey);
        io::writeImageAtomically(image, dir.file("seq/f_000" + std::to_string(f) + ".exr"), OIIO::TypeDesc::HALF);
    }
    // (standard would be 0.4613: the two differ by 10 steps)
    for (const auto& [view, expected] : std::vector<std::pair<std::string, float>>{{"filmic", 0.5002f}}) {
        const auto r = runCli({"video", dir.file("seq/f_####.exr"), "-o", dir.file(view + ".mp4"), "--view", view, "--quiet"});
        ASSERT_EQ(r.code, 0) << r.err;
        EXPECT_EQ(probe(dir.file(view + ".mp4")).frames, 2);
        std::system(("ffmpeg -loglevel error -y -i '" + dir.file(view + ".mp4") + "' -frames:v 1 '" + dir.file(view + "_1.png") + "'").c_str());
        const io::FloatImage first = io::readFloatRgb(dir.file(view + "_1.png"));
        // read back as linear: compare in display values; H.264's yuv420p rounding is a step or two
        EXPECT_NEAR(linearToSrgb(first.rgb[3 * (8 * 32 + 16) + 1]), expected, 3.0f / 255) << view;
    }
}

}  // namespace
}  // namespace keyray::cli
