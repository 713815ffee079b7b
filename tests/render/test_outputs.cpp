// Outputs that can be trusted: checked writes on a full disk, signals, stale temporaries, what
// counts as a finished frame, provenance, and the messages about skipped frames.

#include "../cli/cli_runner.hpp"

#include <keyray/io/atomic_file.hpp>
#include <keyray/io/sequence.hpp>

#include <gtest/gtest.h>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>

#include <chrono>
#include <csignal>
#include <fcntl.h>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <sys/resource.h>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

namespace keyray::cli {
namespace {

using testing::runCli;
using testing::TempFolder;
using testing::names;
using testing::readBytes;
namespace fs = std::filesystem;

const char* kScene = R"(keyray: 1
render: {resolution: [32, 24], frames: [1, 3], fps: 24, spp: 2, max_bounces: 2, seed: 5}
camera: {position: [0, 1, -4], look_at: [0, 0.3, 0], fov: 45}
environment: {type: gradient, top: [0.3, 0.4, 0.6], bottom: [0.05, 0.05, 0.05]}
lights: [{type: point, position: [2, 4, -2], intensity: 20}]
objects:
  - name: ball
    shape: {type: sphere, radius: 0.5}
    position: {keys: [[1, [-0.5, 0.5, 0]], [3, [0.5, 0.8, 0]]]}
  - {name: floor, shape: {type: plane, size: 20}}
)";

int width(const std::string& path) {
    auto in = OIIO::ImageInput::open(path);
    return in ? in->spec().width : -1;
}

bool decodes(const std::string& path) {
    OIIO::ImageBuf image(path);
    return image.read(0, 0, true);
}

/// The keyray binary run to its end in a child process (testing::runProgram).
testing::Finished runBinary(const std::vector<std::string>& args, rlim_t fileSizeLimit = 0, int signal = 0,
                            const std::string& signalAfterText = "") {
    return testing::runProgram(KEYRAY_BINARY, args, fileSizeLimit, signal, signalAfterText);
}

TEST(Outputs, AFullDiskIsExit74AndEveryFinalFrameStaysWhole) {
    for (const std::string ext : {"png", "exr"}) {
        TempFolder dir("full-" + ext);
        const std::string scene = dir.write("s.yaml", kScene);
        const std::string pattern = dir.file("seq/f_####." + ext);
        ASSERT_EQ(runCli({"render", scene, "-o", pattern, "--frames", "1", "--quiet"}).code, 0);
        const std::string good = readBytes(io::framePath(pattern, 1));

        // --overwrite on a full disk: the good frame 1 is not replaced by a short one
        const testing::Finished overwrite = runBinary({"render", scene, "-o", pattern, "--overwrite", "--quiet"}, 200);
        EXPECT_EQ(overwrite.exitCode(), 74) << ext << ": " << overwrite.err;
        const std::string prefix = io::framePath(pattern, 1) + ": write failed after 200 of ";
        EXPECT_EQ(overwrite.err.rfind(prefix, 0), 0u) << overwrite.err;
        EXPECT_NE(overwrite.err.find(" bytes: File too large (the earlier file, if any, is unchanged)\n"), std::string::npos) << overwrite.err;
        EXPECT_EQ(readBytes(io::framePath(pattern, 1)), good) << ext;

        // Resuming on a full disk: frame 1 is up to date, frame 2 fails, no final frame is short
        const testing::Finished resume = runBinary({"render", scene, "-o", pattern}, 200);
        EXPECT_EQ(resume.exitCode(), 74) << ext << ": " << resume.err;
        EXPECT_EQ(resume.err.rfind("skipped 1 frame that is up to date\n" + io::framePath(pattern, 2) + ": write failed after 200 of ", 0), 0u)
            << resume.err;
        EXPECT_EQ(names(dir.file("seq")), std::vector<std::string>{"f_0001." + ext}) << ext;  // no temporary, no short frame
        EXPECT_EQ(readBytes(io::framePath(pattern, 1)), good) << ext;
    }
}

TEST(Outputs, SigtermWhileRenderingStopsWithoutATemporaryAndExits143) {
    TempFolder dir("sigterm");
    const std::string scene = dir.write("s.yaml", kScene);
    const std::string pattern = dir.file("seq/f_####.png");
    // A slow frame (many tiles, each quick), so the signal arrives between tiles
    const std::vector<std::string> args{"render", scene, "-o", pattern, "--resolution", "320x240", "--spp", "400", "--frames", "1", "--progress", "openjd"};
    const std::string started = "openjd_status: rendering frame 1 (1 of 1)\n";
    const testing::Finished stopped = runBinary(args, 0, SIGTERM, started);
    ASSERT_EQ(stopped.exitCode(), 143) << stopped.err;
    EXPECT_EQ(stopped.err, started + "keyray: stopped by SIGTERM while rendering frame 1; 0 frames written, none partly (run again to resume)\n");
    EXPECT_TRUE(!fs::exists(dir.file("seq")) || names(dir.file("seq")).empty());

    const testing::Finished interrupted = runBinary(args, 0, SIGINT, started);
    EXPECT_EQ(interrupted.exitCode(), 130) << interrupted.err;
    EXPECT_EQ(interrupted.err, started + "keyray: stopped by SIGINT while rendering frame 1; 0 frames written, none partly (run again to resume)\n");
}

TEST(Outputs, SigtermWhileAFrameIsWrittenFinishesThatFrameAndLeavesNoTemporary) {
    TempFolder dir("sigterm-write");
    const std::string scene = dir.write("s.yaml", kScene);
    const std::string pattern = dir.file("seq/f_####.png");
    std::string temporary;
    io::setBeforeRenameHookForTesting([&](const std::string& path) {
        temporary = path;
        std::raise(SIGTERM);  // the handler only records it: the write goes on
    });
    const auto result = runCli({"render", scene, "-o", pattern, "--quiet"});
    io::setBeforeRenameHookForTesting({});
    EXPECT_EQ(result.code, 143);
    EXPECT_EQ(result.err, "keyray: stopped by SIGTERM after frame 1; 1 frame written, none partly (run again to resume)\n");
    EXPECT_FALSE(temporary.empty());
    EXPECT_FALSE(fs::exists(temporary));
    EXPECT_EQ(names(dir.file("seq")), std::vector<std::string>{"f_0001.png"});
    EXPECT_TRUE(decodes(io::framePath(pattern, 1)));
}

TEST(Outputs, AStaleTemporaryOfAKilledRunIsRemovedAtTheNextStart) {
    TempFolder dir("stale-start");
    const std::string scene = dir.write("s.yaml", kScene);
    const pid_t dead = fork();
    if (dead == 0) _exit(0);
    waitpid(dead, nullptr, 0);
    fs::create_directories(dir.file("seq"));
    const std::string stale = ".f_0002.tmp" + std::to_string(dead) + "-00112233445566ff.png";
    const std::string concurrent = ".f_0003.tmp" + std::to_string(getpid()) + "-00112233445566ff.png";
    dir.write("seq/" + stale, "partial");
    dir.write("seq/" + concurrent, "partial");
    const auto result = runCli({"render", scene, "-o", dir.file("seq/f_####.png"), "--frames", "1"});
    ASSERT_EQ(result.code, 0) << result.err;
    EXPECT_EQ(result.err.rfind("keyray: removed 1 temporary file left by an interrupted run (" + stale + ")\n", 0), 0u) << result.err;
    EXPECT_EQ(names(dir.file("seq")), (std::vector<std::string>{concurrent, "f_0001.png"}));
}

TEST(Outputs, AFolderNamedLikeAFrameIsAnErrorBeforeAnythingIsRendered) {
    TempFolder dir("folder-frame");
    const std::string scene = dir.write("s.yaml", kScene);
    fs::create_directories(dir.file("seq/f_0003.png"));
    const std::string message = dir.file("seq/f_0003.png") +
                                ": a folder is in the way of frame 3 (only a regular file is a finished frame); move it away or choose another -o\n";
    for (const std::string mode : {"", "--skip-existing", "--overwrite"}) {
        std::vector<std::string> args{"render", scene, "-o", dir.file("seq/f_####.png")};
        if (!mode.empty()) args.push_back(mode);
        const auto result = runCli(args);
        EXPECT_EQ(result.code, kExitCannotCreate) << mode;
        EXPECT_EQ(result.err, message) << mode;
        EXPECT_EQ(names(dir.file("seq")), std::vector<std::string>{"f_0003.png"}) << mode;
    }
}

TEST(Outputs, AStalePreviewIsRenderedAgainWithTheReason) {
    TempFolder dir("preview");
    const std::string scene = dir.write("s.yaml", kScene);
    const std::string pattern = dir.file("seq/f_####.png");
    ASSERT_EQ(runCli({"render", scene, "-o", pattern, "--frames", "2", "--resolution", "160x90", "--spp", "1", "--quiet"}).code, 0);
    const auto result = runCli({"render", scene, "-o", pattern});
    ASSERT_EQ(result.code, 0) << result.err;
    EXPECT_EQ(result.err.rfind("frame 2: rendered at 160x90, 1 spp; rendering again\n", 0), 0u) << result.err;
    EXPECT_EQ(width(io::framePath(pattern, 2)), 32);

    // Other differences are named too; the same reason for several frames is one line
    const auto seeded = runCli({"render", scene, "-o", pattern, "--seed", "9", "--frames", "1-2"});
    EXPECT_EQ(seeded.err.rfind("frames 1-2: seed 5; rendering again\n", 0), 0u) << seeded.err;
    const std::string edited = std::string(kScene) + "# an edit\n";
    dir.write("s.yaml", edited);
    const auto changed = runCli({"render", scene, "-o", pattern, "--seed", "9", "--frames", "2"});
    EXPECT_EQ(changed.err.rfind("frame 2: from another version of the scene or its model files; rendering again\n", 0), 0u) << changed.err;
}

TEST(Outputs, FilesWithoutProvenanceOrUnreadableAreRenderedAgain) {
    TempFolder dir("foreign");
    const std::string scene = dir.write("s.yaml", kScene);
    const std::string pattern = dir.file("seq/f_####.png");
    OIIO::ImageBuf other(OIIO::ImageSpec(32, 24, 3, OIIO::TypeDesc::UINT8));
    fs::create_directories(dir.file("seq"));
    ASSERT_TRUE(other.write(io::framePath(pattern, 1)));
    dir.write("seq/f_0002.png", "");
    const auto result = runCli({"render", scene, "-o", pattern});
    ASSERT_EQ(result.code, 0) << result.err;
    EXPECT_EQ(result.err.rfind("frame 1: no keyray provenance in the file (made by an older keyray or another tool); rendering again\n"
                               "frame 2: the file cannot be read (it is empty (0 bytes)); rendering again\n",
                               0),
              0u)
        << result.err;
    EXPECT_NE(result.err.find("rendered 3 frames in "), std::string::npos) << result.err;
}

TEST(Outputs, UpToDateFramesAreSkippedWithOneLine) {
    TempFolder dir("uptodate");
    const std::string scene = dir.write("s.yaml", kScene);
    const std::string pattern = dir.file("seq/f_####.png");
    ASSERT_EQ(runCli({"render", scene, "-o", pattern, "--quiet"}).code, 0);
    const auto again = runCli({"render", scene, "-o", pattern});
    EXPECT_EQ(again.code, 0);
    EXPECT_EQ(again.err, "skipped 3 frames that are up to date\n");
    const auto one = runCli({"render", scene, "-o", pattern, "--frames", "2"});
    EXPECT_EQ(one.err, "skipped 1 frame that is up to date\n");
    const auto overwrite = runCli({"render", scene, "-o", pattern, "--overwrite", "--frames", "3"});
    EXPECT_EQ(overwrite.err.rfind("frame 3: " + io::framePath(pattern, 3) + " (", 0), 0u) << overwrite.err;
    EXPECT_NE(overwrite.err.find("\nrendered 1 frame in "), std::string::npos) << overwrite.err;
}

TEST(Outputs, SkipExistingKeepsTheExistsIsEnoughBehaviour) {
    TempFolder dir("skip-existing");
    const std::string scene = dir.write("s.yaml", kScene);
    const std::string pattern = dir.file("seq/f_####.png");
    ASSERT_EQ(runCli({"render", scene, "-o", pattern, "--frames", "2", "--resolution", "160x90", "--quiet"}).code, 0);
    dir.write("seq/f_0003.png", "");
    const auto result = runCli({"render", scene, "-o", pattern, "--skip-existing"});
    ASSERT_EQ(result.code, 0) << result.err;
    EXPECT_EQ(result.err.rfind("skipped 2 frames that exist (--skip-existing)\nframe 1: ", 0), 0u) << result.err;
    EXPECT_EQ(width(io::framePath(pattern, 2)), 160);
    EXPECT_EQ(fs::file_size(io::framePath(pattern, 3)), 0u);
    const auto both = runCli({"render", scene, "-o", pattern, "--skip-existing", "--overwrite"});
    EXPECT_EQ(both.code, kExitUsage);
}

}  // namespace
}  // namespace keyray::cli
