// Farm tasks: chunk arithmetic and frame ranges, --check, the progress styles and the task log, and
// what signals, kills and concurrent tasks leave on disk (keyray run as a separate process).

#include "../../src/cli/chunks.hpp"
#include "../cli/cli_runner.hpp"

#include <keyray/core/error.hpp>
#include <keyray/io/atomic_file.hpp>
#include <keyray/io/sequence.hpp>

#include <gtest/gtest.h>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <map>
#include <random>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

namespace keyray::cli {
namespace {

using testing::readBytes;
using testing::runCli;
using testing::TempFolder;

// Six frames of a box turning on a floor, lit by a sky and a sun: every frame differs
const char* kScene = R"(keyray: 1
render: {resolution: [64, 36], frames: [1, 6], fps: 24, spp: 8, max_bounces: 2, seed: 9}
camera: {position: [1, 1.5, -3.5], look_at: [0, 0.4, 0], fov: 50}
environment: {type: gradient, top: [0.5, 0.6, 0.8], bottom: [0.1, 0.1, 0.1]}
lights: [{name: sun, type: directional, direction: [-1, -2, 1], intensity: 2}]
objects:
  - name: crate
    shape: {type: box, size: 0.8}
    material: {type: metal, roughness: 0.4, color: [0.8, 0.5, 0.2]}
    position: [0, 0.4, 0]
    rotation: {keys: [[1, [0, 0, 0]], [6, [0, 90, 0]]]}
  - {name: ground, shape: {type: plane, size: 10}, material: {color: [0.5, 0.5, 0.5]}}
)";

std::string usageError(const std::function<void()>& f) {
    try {
        f();
    } catch (const Error& e) {
        EXPECT_EQ(e.kind(), ErrorKind::Usage);
        return e.what();
    }
    return "no error";
}

std::vector<int> range(int first, int last) {
    std::vector<int> v;
    for (int f = first; f <= last; ++f) v.push_back(f);
    return v;
}

TEST(Chunks, BlocksOfTheSelectionClampedAtTheEnd) {
    const std::vector<int> ten = range(1, 10);
    EXPECT_EQ(chunkFrames(ten, 0, 4), range(1, 4));
    EXPECT_EQ(chunkFrames(ten, 1, 4), range(5, 8));
    EXPECT_EQ(chunkFrames(ten, 2, 4), range(9, 10));  // the last chunk is short
    EXPECT_TRUE(chunkFrames(ten, 3, 4).empty());      // past the end: nothing
    EXPECT_EQ(chunkFrames(ten, 0, 100), ten);
    EXPECT_TRUE(chunkFrames({}, 0, 5).empty());
    // Absurd indices and sizes neither overflow nor wrap into the selection
    EXPECT_TRUE(chunkFrames(ten, std::int64_t(1) << 62, std::int64_t(1) << 62).empty());
    EXPECT_EQ(chunkFrames(ten, 0, INT64_MAX), ten);
    EXPECT_TRUE(chunkFrames(ten, INT64_MAX, 1).empty());
    // Every frame is in exactly one chunk, for any size
    for (std::int64_t size = 1; size <= 11; ++size) {
        std::vector<int> all;
        for (std::int64_t k = 0; k < 12; ++k)
            for (int f : chunkFrames(ten, k, size)) all.push_back(f);
        EXPECT_EQ(all, ten) << size;
    }
    EXPECT_EQ(usageError([&] { chunkFrames(ten, -1, 4); }), "--chunk: expected a chunk index of 0 or more, got -1");
    EXPECT_EQ(usageError([&] { chunkFrames(ten, 0, 0); }), "--chunk-size: expected 1 or more frames, got 0");
}

TEST(Chunks, ChunkedSelectionsAreBlocksOfTheSelectedFrames) {
    // 1-20:3 is 1, 4, 7, 10, 13, 16, 19: chunks of 3 selected frames, not of frame numbers
    const std::vector<int> selection = io::parseFrameSelection("1-20:3");
    EXPECT_EQ(chunkFrames(selection, 0, 3), (std::vector<int>{1, 4, 7}));
    EXPECT_EQ(chunkFrames(selection, 1, 3), (std::vector<int>{10, 13, 16}));
    EXPECT_EQ(chunkFrames(selection, 2, 3), (std::vector<int>{19}));
    EXPECT_EQ(chunkFrames(io::parseFrameSelection("5,1..3,40"), 1, 2), (std::vector<int>{3, 5}));
}

TEST(Chunks, IndexFromSlurmOrKubernetes) {
    const auto env = [](std::map<std::string, std::string> vars) {
        return [vars](const char* name) -> const char* {
            const auto it = vars.find(name);
            return it == vars.end() ? nullptr : it->second.c_str();
        };
    };
    EXPECT_EQ(chunkFromEnvironment(env({{"SLURM_ARRAY_TASK_ID", "7"}})), 7);
    EXPECT_EQ(chunkFromEnvironment(env({{"JOB_COMPLETION_INDEX", "0"}})), 0);
    EXPECT_EQ(chunkFromEnvironment(env({{"SLURM_ARRAY_TASK_ID", "3"}, {"JOB_COMPLETION_INDEX", "3"}})), 3);
    EXPECT_EQ(usageError([&] { chunkFromEnvironment(env({})); }),
              "--chunk-from-env: neither SLURM_ARRAY_TASK_ID (a Slurm job array) nor JOB_COMPLETION_INDEX (a Kubernetes Indexed Job) is set");
    EXPECT_EQ(usageError([&] { chunkFromEnvironment(env({{"SLURM_ARRAY_TASK_ID", "-1"}})); }),
              "--chunk-from-env: SLURM_ARRAY_TASK_ID is '-1', not a task index (0, 1, 2, ...)");
    EXPECT_EQ(usageError([&] { chunkFromEnvironment(env({{"JOB_COMPLETION_INDEX", "99999999999999999999"}})); }),
              "--chunk-from-env: JOB_COMPLETION_INDEX is '99999999999999999999', not a task index (0, 1, 2, ...)");
    EXPECT_EQ(usageError([&] { chunkFromEnvironment(env({{"SLURM_ARRAY_TASK_ID", "1"}, {"JOB_COMPLETION_INDEX", "2"}})); }),
              "--chunk-from-env: SLURM_ARRAY_TASK_ID (1) and JOB_COMPLETION_INDEX (2) are both set and disagree");
}

TEST(FrameRanges, BlenderDotsAndNumbersOutsideInt) {
    EXPECT_EQ(io::parseFrameSelection("1..4"), range(1, 4));
    EXPECT_EQ(io::parseFrameSelection("1..10:3,20"), (std::vector<int>{1, 4, 7, 10, 20}));
    EXPECT_EQ(io::parseFrameSelection("-2..1"), range(-2, 1));
    EXPECT_EQ(io::parseFrameSelection("2147483646..2147483647"), (std::vector<int>{2147483646, 2147483647}));
    EXPECT_EQ(usageError([] { io::parseFrameSelection("1..2147483648"); }),
              "--frames: 2147483648 in '1..2147483648' is outside the frame numbers keyray renders (-2147483648 to 2147483647)");
    EXPECT_EQ(usageError([] { io::parseFrameSelection("-2147483649"); }),
              "--frames: -2147483649 in '-2147483649' is outside the frame numbers keyray renders (-2147483648 to 2147483647)");
    // Far past 64 bits: refused, not wrapped into a small number
    EXPECT_EQ(usageError([] { io::parseFrameSelection("1-18446744073709551617"); }),
              "--frames: 18446744073709551617 in '1-18446744073709551617' is outside the frame numbers keyray renders (-2147483648 to "
              "2147483647)");
    EXPECT_EQ(usageError([] { io::parseFrameSelection("1...3"); }), "--frames: expected N, A-B, A..B or A-B:STEP separated by commas, got '1...3'");
    EXPECT_EQ(usageError([] { io::parseFrameSelection("3..1"); }), "--frames: the range '3..1' ends before it starts");
}

TEST(FrameRanges, OneLimitOnTheFramesSelected) {
    // A long range with a step is as many frames as it selects (a per-range limit of 10,000,000 refused it)
    EXPECT_EQ(io::parseFrameSelection("1-50000001:100000").size(), 501u);
    EXPECT_EQ(io::parseFrameSelection("1-1000000").size(), 1000000u);
    EXPECT_EQ(usageError([] { io::parseFrameSelection("1-1000001"); }), "--frames: more than 1000000 frames selected");
    EXPECT_EQ(usageError([] { io::parseFrameSelection("1-20000000"); }), "--frames: more than 1000000 frames selected");
    EXPECT_EQ(usageError([] { io::parseFrameSelection("1-600000,600001-1200000"); }), "--frames: more than 1000000 frames selected");
}

TEST(FarmRender, ChunkOfASelectionAndAChunkPastTheEnd) {
    TempFolder dir("farm-chunk");
    const std::string scene = dir.write("s.yaml", kScene), pattern = dir.file("out/f_##.png");
    // Frames 1, 3, 5 selected; chunk 1 of size 2 is frame 5 alone
    const auto one = runCli({"render", scene, "-o", pattern, "--frames", "1..6:2", "--chunk", "1", "--chunk-size", "2"});
    ASSERT_EQ(one.code, 0) << one.err;
    EXPECT_EQ(testing::names(dir.file("out")), std::vector<std::string>{"f_05.png"});
    const auto past = runCli({"render", scene, "-o", pattern, "--frames", "1..6:2", "--chunk", "2", "--chunk-size", "2"});
    EXPECT_EQ(past.code, 0);
    EXPECT_EQ(past.err, "chunk 2 is past the end of the 3 selected frames (2 chunks of 2): nothing to render\n");
    EXPECT_EQ(runCli({"render", scene, "--chunk-size", "2"}).err, "--chunk-size: needs --chunk K or --chunk-from-env\n");
    EXPECT_EQ(runCli({"render", scene, "--chunk-size", "2"}).code, 64);
    const auto both = runCli({"render", scene, "--chunk", "1", "--chunk-from-env", "--chunk-size", "2"});
    EXPECT_EQ(both.code, 64);
    EXPECT_NE(both.err.find("excludes"), std::string::npos) << both.err;
}

TEST(FarmRender, CheckTellsMissingStaleAndUpToDateAndRendersNothing) {
    TempFolder dir("farm-check");
    const std::string scene = dir.write("s.yaml", kScene), pattern = dir.file("f_#.png");
    ASSERT_EQ(runCli({"render", scene, "-o", pattern, "--frames", "1-2", "--quiet"}).code, 0);
    ASSERT_EQ(runCli({"render", scene, "-o", pattern, "--frames", "3", "--spp", "2", "--quiet"}).code, 0);
    const auto check = runCli({"render", scene, "-o", pattern, "--chunk", "0", "--chunk-size", "4", "--check"});
    EXPECT_EQ(check.code, 0) << check.err;
    const std::string expected = "task: chunk 0 (4 frames a chunk) of 6 selected frames: frames 1-4\n"
                                 "frame 1: " + dir.file("f_1.png") + ": up to date\n"
                                 "frame 2: " + dir.file("f_2.png") + ": up to date\n"
                                 "frame 3: " + dir.file("f_3.png") + ": stale (2 spp)\n"
                                 "frame 4: " + dir.file("f_4.png") + ": missing\n"
                                 "to render: frames 3-4; up to date: 2 of 4\n";
    EXPECT_EQ(check.out.substr(0, expected.size()), expected);
    EXPECT_TRUE(std::regex_search(check.out, std::regex("\nmemory: geometry 0\\.9 KiB \\(14 triangles in 2 shapes; building it with Embree "
                                                        "\\(device and BVHs\\) added [0-9.]+ [KM]iB to the process\\), film 470\\.2 KiB \\(64x36\\), total about [0-9.]+ [KM]iB\n$")))
        << check.out;
    EXPECT_EQ(testing::names(dir.path()), (std::vector<std::string>{"f_1.png", "f_2.png", "f_3.png", "s.yaml"}));
    const auto done = runCli({"render", scene, "-o", pattern, "--frames", "1..2", "--check"});
    EXPECT_EQ(done.code, 3);
    EXPECT_EQ(done.out, "task: frames 1-2\nframe 1: " + dir.file("f_1.png") + ": up to date\nframe 2: " + dir.file("f_2.png") +
                            ": up to date\nto render: no frames; up to date: 2 of 2\nnothing to do (exit 3)\n");
}

TEST(FarmRender, AFrameMadeAwayFromTheDefaultsIsStaleAtTheDefaults) {
    // A clamped, denoised or transformed preview must not pass for the master rendered at the defaults,
    // nor the master for the preview
    TempFolder dir("farm-defaults");
    const std::string scene = dir.write("s.yaml", kScene), pattern = dir.file("f_#.png");
    ASSERT_EQ(runCli({"render", scene, "-o", pattern, "--frames", "1", "--clamp-indirect", "10", "--quiet"}).code, 0);
    ASSERT_EQ(runCli({"render", scene, "-o", pattern, "--frames", "2", "--view", "filmic", "--denoise", "--quiet"}).code, 0);
    ASSERT_EQ(runCli({"render", scene, "-o", pattern, "--frames", "3", "--quiet"}).code, 0);
    const auto check = runCli({"render", scene, "-o", pattern, "--frames", "1-3", "--check"});
    EXPECT_EQ(check.code, 0) << check.err;
    const std::string expected = "task: frames 1-3\n"
                                 "frame 1: " + dir.file("f_1.png") + ": stale (with sampling clamp_indirect=10)\n"
                                 "frame 2: " + dir.file("f_2.png") + ": stale (with view filmic, look none, exposure 0, denoised (nlm))\n"
                                 "frame 3: " + dir.file("f_3.png") + ": up to date\n";
    EXPECT_EQ(check.out.substr(0, expected.size()), expected) << check.out;
    const auto clamped = runCli({"render", scene, "-o", pattern, "--frames", "3", "--clamp-indirect", "10", "--check"});
    EXPECT_NE(clamped.out.find("frame 3: " + dir.file("f_3.png") + ": stale (with the scene's sampling settings)\n"), std::string::npos) << clamped.out;
}

TEST(FarmRender, SummaryLogAndProgressStyles) {
    TempFolder dir("farm-log");
    const std::string scene = dir.write("s.yaml", kScene), pattern = dir.file("f_#.png"), log = dir.file("log.json");
    ASSERT_EQ(runCli({"render", scene, "-o", pattern, "--frames", "1", "--quiet"}).code, 0);
    const auto json = runCli({"render", scene, "-o", pattern, "--frames", "1..2", "--progress", "json", "--log-json", log});
    ASSERT_EQ(json.code, 0) << json.err;
    const std::string number = "[0-9]+\\.[0-9]{4}";
    const std::regex lines("\\{\"event\": \"frame\", \"frame\": 1, \"path\": \"[^\"]+f_1\\.png\", \"status\": \"skipped\", \"detail\": \"up to date\"\\}\n"
                           "\\{\"event\": \"frame\", \"frame\": 2, \"path\": \"[^\"]+f_2\\.png\", \"status\": \"rendered\", \"render_seconds\": " + number +
                           ", \"write_seconds\": " + number + ", \"done\": 1, \"total\": 1, \"elapsed_seconds\": " + number + "\\}\n"
                           "\\{\"event\": \"summary\", \"rendered\": 1, \"skipped\": 1, \"failed\": 0, \"seconds\": " + number +
                           ", \"render_seconds\": " + number + ", \"write_seconds\": " + number + ", \"exit_code\": 0\\}\n");
    EXPECT_TRUE(std::regex_match(json.err, lines)) << json.err;
    const std::string text = readBytes(log);
    EXPECT_TRUE(std::regex_search(text, std::regex("\"frames\": \\[\n    \\{\"frame\": 1, \"path\": \"[^\"]+\", \"status\": \"skipped\", \"detail\": \"up to date\"\\},\n"
                                                   "    \\{\"frame\": 2, \"path\": \"[^\"]+\", \"status\": \"rendered\", \"render_seconds\": ")))
        << text;
    EXPECT_NE(text.find("\"summary\": {\"rendered\": 1, \"skipped\": 1, \"failed\": 0, "), std::string::npos) << text;

    const auto plain = runCli({"render", scene, "-o", pattern, "--frames", "3", "--progress", "plain"});
    EXPECT_TRUE(std::regex_match(plain.err, std::regex("frame 3: [^ ]+f_3\\.png \\([0-9.]+ s\\)\nrendered 1 frame in [0-9.]+ s \\(render [0-9.]+ s, write "
                                                       "[0-9.]+ s, [0-9.]+ s a frame\\); 0 skipped, 0 failed\n")))
        << plain.err;
    const auto openjd = runCli({"render", scene, "-o", pattern, "--frames", "4..5", "--progress", "openjd"});
    EXPECT_TRUE(std::regex_match(openjd.err, std::regex("openjd_status: rendering frame 4 \\(1 of 2\\)\nframe 4: [^\n]+\nopenjd_progress: 50\\.0\n"
                                                        "openjd_status: rendering frame 5 \\(2 of 2\\)\nframe 5: [^\n]+\nopenjd_progress: 100\\.0\n"
                                                        "openjd_status: rendered 2 frames in [^\n]+; 0 skipped, 0 failed\n")))
        << openjd.err;
    EXPECT_EQ(runCli({"render", scene, "--progress", "fancy"}).code, 64);
    // A stale frame's JSON line says why it is rendered again
    ASSERT_EQ(runCli({"render", scene, "-o", pattern, "--frames", "6", "--spp", "2", "--quiet"}).code, 0);
    const auto stale = runCli({"render", scene, "-o", pattern, "--frames", "6", "--progress", "json"});
    EXPECT_NE(stale.err.find("\"frame\": 6, \"path\": \"" + dir.file("f_6.png") + "\", \"status\": \"rendered\", \"detail\": \"2 spp\", "), std::string::npos)
        << stale.err;

    // A frame whose write fails is in the log with its error, the frames after it as not reached
    io::setBeforeRenameHookForTesting([](const std::string& temporary) {
        if (temporary.substr(temporary.size() - 4) == ".png") throw Error(ErrorKind::Io, "disk on fire");
    });
    const auto failed = runCli({"render", scene, "-o", pattern, "--log-json", log, "--frames", "5-6", "--overwrite"});
    io::setBeforeRenameHookForTesting({});
    EXPECT_EQ(failed.code, 74);
    EXPECT_EQ(failed.err.substr(failed.err.size() - 13), "disk on fire\n") << failed.err;
    const std::string failedLog = readBytes(log);
    EXPECT_TRUE(std::regex_search(failedLog, std::regex("\\{\"frame\": 5, \"path\": \"[^\"]+\", \"status\": \"failed\", \"detail\": \"disk on fire\", "
                                                        "\"render_seconds\": [^}]+\\},\n    \\{\"frame\": 6, \"path\": \"[^\"]+\", \"status\": \"not reached\"\\}")))
        << failedLog;
    EXPECT_NE(failedLog.find("\"failed\": 1, "), std::string::npos);
    EXPECT_NE(failedLog.find("\"exit_code\": 74}"), std::string::npos);
}

TEST(FarmCheck, MemoryCountsTexturesUpToTheirCacheAndTheEnvironmentMap) {
    TempFolder dir("farm-check-textures");
    // The helmet: four 2048 x 2048 JPEG textures in its GLB (48 MiB of pixels, 64 MiB with MIP levels)
    // and a 1024 x 512 HDR map (6 MiB of texels, 4 MiB of distribution)
    const std::string helmet = std::string(KEYRAY_SOURCE_DIR) + "/scenes/helmet.yaml";
    const std::vector<std::string> args{"render", helmet, "-o", dir.file("f_####.png"), "--frames", "13", "--resolution", "64x36", "--check"};
    const auto check = runCli(args);
    EXPECT_EQ(check.code, 0) << check.err;
    EXPECT_TRUE(std::regex_search(check.out, std::regex(", film 470\\.2 KiB \\(64x36\\), textures up to 64\\.0 MiB \\(64\\.0 MiB with their MIP "
                                                        "levels, a cache of 256\\.0 MiB: render\\.texture_cache_mb\\), environment map 10\\.0 MiB "
                                                        "\\(1024x512\\), total about [0-9.]+ MiB\n$")))
        << check.out;
    std::vector<std::string> untextured = args;
    untextured.push_back("--no-textures");
    const auto plain = runCli(untextured);
    EXPECT_EQ(plain.out.find("textures up to"), std::string::npos) << plain.out;
    EXPECT_NE(plain.out.find(", environment map 10.0 MiB (1024x512), total about "), std::string::npos) << plain.out;
}

// --- keyray as a separate process: signals, kills, two tasks at once ---

using testing::Process;
using testing::waitForText;
using testing::waitStatus;

Process spawn(const std::vector<std::string>& args, bool captureStderr = false) {
    return testing::spawnProgram(KEYRAY_BINARY, args, captureStderr);
}

bool samePixels(const std::string& a, const std::string& b) {
    OIIO::ImageBuf x(a), y(b);
    return x.read() && y.read() && OIIO::ImageBufAlgo::compare(x, y, 0.0f, 0.0f).maxerror == 0;
}

/// Sends \p signal, reads the rest of the child's standard error into \p seen, and returns its wait status.
int signalAndWait(const Process& child, int signal, std::string& seen) {
    kill(child.pid, signal);
    return testing::finish(child, seen);
}

/// The files of \p folder that are keyray's temporaries (their names start with '.').
std::vector<std::string> temporaries(const std::filesystem::path& folder) {
    std::vector<std::string> found;
    for (const std::string& name : testing::names(folder))
        if (name[0] == '.') found.push_back(name);
    return found;
}

TEST(FarmSignals, SigtermMidFrameExits143WithinFiveSecondsLeavingNoFile) {
    TempFolder dir("farm-term");
    const std::string scene = dir.write("s.yaml", kScene), pattern = dir.file("out/f_#.png");
    // One thread at 256 spp: a 640x360 frame takes far longer than the test waits
    Process child = spawn({"render", scene, "-o", pattern, "--frames", "2", "--resolution", "640x360", "--spp", "256", "--threads", "1",
                         "--progress", "openjd"},
                        true);
    ASSERT_GT(child.pid, 0);
    std::string seen;
    ASSERT_TRUE(waitForText(child, "openjd_status: rendering frame 2", seen)) << seen;
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    const auto sent = std::chrono::steady_clock::now();
    const int status = signalAndWait(child, SIGTERM, seen);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - sent).count();
    ASSERT_TRUE(WIFEXITED(status)) << seen;
    EXPECT_EQ(WEXITSTATUS(status), 143) << seen;
    EXPECT_LT(seconds, 5.0);
    EXPECT_NE(seen.find("keyray: stopped by SIGTERM while rendering frame 2; 0 frames written, none partly (run again to resume)\n"),
              std::string::npos)
        << seen;
    EXPECT_TRUE(testing::names(dir.file("out")).empty()) << "no final and no temporary file";
}

/// Runs keyray with its scene read from the FIFO \p fifo and sends \p signal while it reads it: once the
/// FIFO opens for writing, keyray is past its start-up and blocked reading the scene (a deterministic
/// moment, not a delay), then it gets \p text.
testing::Finished signalWhileTheSceneLoads(const std::vector<std::string>& args, const std::string& fifo, const std::string& text,
                                           int signal) {
    testing::Finished result;
    if (mkfifo(fifo.c_str(), 0600) != 0) return {-1, "mkfifo failed"};
    const Process child = spawn(args, true);
    int fd = -1;
    // Without a reader, a non-blocking open fails (ENXIO): at most 60 s for keyray to open its scene
    for (int tries = 0; fd < 0 && tries < 60000; ++tries) {
        fd = open(fifo.c_str(), O_WRONLY | O_NONBLOCK);
        if (fd < 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    kill(child.pid, signal);
    if (fd >= 0) {
        fcntl(fd, F_SETFL, 0);
        EXPECT_EQ(write(fd, text.data(), text.size()), ssize_t(text.size()));
        close(fd);
    }
    result.status = testing::finish(child, result.err);
    return result;
}

TEST(FarmSignals, SigtermOrSigusr1WhileTheSceneLoadsStopsBeforeTheFirstFrame) {
    TempFolder dir("farm-load");
    const std::string fifo = dir.file("s.yaml"), pattern = dir.file("out/f_#.png");
    const std::vector<std::string> render{"render", fifo, "-o", pattern, "--frames", "1-2", "--resolution", "32x18", "--spp", "1"};
    const auto term = signalWhileTheSceneLoads(render, fifo, kScene, SIGTERM);
    EXPECT_EQ(term.exitCode(), 143) << term.err;  // was -15: killed by the signal, the handlers not yet installed
    EXPECT_EQ(term.err, "keyray: stopped by SIGTERM before frame 1; 0 frames written, none partly (run again to resume)\n");
    std::filesystem::remove(fifo);
    const auto usr1 = signalWhileTheSceneLoads(render, fifo, kScene, SIGUSR1);
    EXPECT_EQ(usr1.exitCode(), 75) << usr1.err;
    EXPECT_EQ(usr1.err, "keyray: stopped by SIGUSR1 before frame 1; 0 frames written, none partly (run again to resume)\n");
    EXPECT_FALSE(std::filesystem::exists(dir.file("out")));
    // A command that does not render ends as the signal would have ended it, once it is done
    std::filesystem::remove(fifo);
    const auto validate = signalWhileTheSceneLoads({"validate", fifo}, fifo, kScene, SIGTERM);
    EXPECT_EQ(validate.exitCode(), 143) << validate.err;
    EXPECT_EQ(validate.err, "keyray: stopped by SIGTERM\n");
}

TEST(FarmSignals, Sigusr1FinishesTheFrameThenExits75AndARerunResumes) {
    TempFolder dir("farm-usr1");
    const std::string scene = dir.write("s.yaml", kScene), pattern = dir.file("out/f_#.png");
    Process child = spawn({"render", scene, "-o", pattern, "--frames", "1-3", "--resolution", "96x54", "--spp", "64", "--threads", "1",
                         "--progress", "openjd"},
                        true);
    std::string seen;
    ASSERT_TRUE(waitForText(child, "openjd_status: rendering frame 1", seen)) << seen;
    const int status = signalAndWait(child, SIGUSR1, seen);
    ASSERT_TRUE(WIFEXITED(status)) << seen;
    EXPECT_EQ(WEXITSTATUS(status), 75) << seen;
    EXPECT_NE(seen.find("keyray: stopped by SIGUSR1 after frame 1; 1 frame written, none partly (run again to resume)\n"), std::string::npos)
        << seen;
    EXPECT_EQ(testing::names(dir.file("out")), std::vector<std::string>{"f_1.png"});
    const auto resumed = runCli({"render", scene, "-o", pattern, "--frames", "1-3", "--resolution", "96x54", "--spp", "64"});
    EXPECT_EQ(resumed.code, 0);
    EXPECT_EQ(resumed.err.rfind("skipped 1 frame that is up to date\n", 0), 0u) << resumed.err;
}

TEST(FarmSignals, SigkillAtRandomMomentsThenAResumedRunEqualsAnUninterruptedRender) {
    TempFolder dir("farm-kill");
    const std::string scene = dir.write("s.yaml", kScene);
    const std::vector<std::string> common{"--resolution", "48x27", "--spp", "4", "--frames", "1-4"};
    auto args = [&](const std::string& pattern, std::vector<std::string> extra) {
        std::vector<std::string> a{"render", scene, "-o", pattern, "--quiet"};
        a.insert(a.end(), common.begin(), common.end());
        a.insert(a.end(), extra.begin(), extra.end());
        return a;
    };
    const auto start = std::chrono::steady_clock::now();
    ASSERT_EQ(waitStatus(spawn(args(dir.file("ref/f_#.png"), {})).pid), 0);
    const double full = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

    // Ten kills at moments spread over a whole run (a fixed seed: the same moments every time), each
    // run rendering every frame again over what earlier ones left
    std::mt19937 random(15);
    // (up to 0.8 of the uninterrupted time: on a loaded machine a run can also be faster than the reference)
    std::uniform_real_distribution<double> moment(0.0, 0.8 * full);
    const std::string pattern = dir.file("out/f_#.png");
    int killed = 0;
    for (int trial = 0; trial < 10; ++trial) {
        const Process child = spawn(args(pattern, {"--overwrite"}));
        std::this_thread::sleep_for(std::chrono::duration<double>(moment(random)));
        kill(child.pid, SIGKILL);
        const int status = waitStatus(child.pid);
        if (WIFSIGNALED(status)) ++killed;
        // Whatever is in place is a whole frame: it reads, at full size
        if (!std::filesystem::exists(dir.file("out"))) continue;
        for (int f = 1; f <= 4; ++f) {
            const std::string path = io::framePath(pattern, f);
            if (!std::filesystem::exists(path)) continue;
            OIIO::ImageBuf image(path);
            ASSERT_TRUE(image.read()) << "trial " << trial << ": " << path;
            EXPECT_EQ(image.spec().width, 48);
        }
    }
    EXPECT_GE(killed, 5) << "most runs must be killed before they finish";
    const auto resumed = runCli(args(pattern, {}));
    ASSERT_EQ(resumed.code, 0) << resumed.err;
    for (int f = 1; f <= 4; ++f) EXPECT_TRUE(samePixels(io::framePath(pattern, f), io::framePath(dir.file("ref/f_#.png"), f))) << f;
    EXPECT_TRUE(temporaries(dir.file("out")).empty());
}

TEST(FarmConcurrency, TwoTasksRenderingTheSameFramesAtOnceLeaveValidFrames) {
    TempFolder dir("farm-twice");
    const std::string scene = dir.write("s.yaml", kScene), pattern = dir.file("out/f_#.png");
    ASSERT_EQ(runCli({"render", scene, "-o", dir.file("ref/f_#.png"), "--quiet", "--spp", "4"}).code, 0);
    // Both render every frame (--overwrite), so every rename races with the other task's
    for (int round = 0; round < 2; ++round) {
        std::vector<std::string> a{"render", scene, "-o", pattern, "--quiet", "--threads", "1", "--spp", "4"};
        if (round == 0) a.push_back("--overwrite");
        const Process first = spawn(a), second = spawn(a);
        const int s1 = waitStatus(first.pid), s2 = waitStatus(second.pid);
        EXPECT_TRUE(WIFEXITED(s1) && WEXITSTATUS(s1) == 0) << round;
        EXPECT_TRUE(WIFEXITED(s2) && WEXITSTATUS(s2) == 0) << round;
        for (int f = 1; f <= 6; ++f) EXPECT_TRUE(samePixels(io::framePath(pattern, f), io::framePath(dir.file("ref/f_#.png"), f))) << f;
        EXPECT_TRUE(temporaries(dir.file("out")).empty());
        std::filesystem::remove(io::framePath(pattern, 3 + round));
    }
}

}  // namespace
}  // namespace keyray::cli
