// keyray validate, eval and plot end to end: exit codes, messages, and eval against the spline module.

#include "cli_runner.hpp"

#include <keyray/anim/channel.hpp>

#include <gtest/gtest.h>

#include <OpenImageIO/imagebuf.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <vector>

namespace keyray::cli {
namespace {

using testing::runCli;
using testing::TempFolder;

std::vector<std::vector<double>> parseCsv(const std::string& text, std::string& header) {
    std::istringstream in(text);
    std::getline(in, header);
    std::vector<std::vector<double>> rows;
    std::string line;
    while (std::getline(in, line)) {
        std::vector<double> row;
        std::istringstream cells(line);
        std::string cell;
        while (std::getline(cells, cell, ',')) row.push_back(std::stod(cell));
        rows.push_back(row);
    }
    return rows;
}

TEST(SceneCommands, EvalAgreesWithTheSplineModuleForEveryInterpolation) {
    // Keys at frames 1, 5, 6, 6 (a jump), 12, 20 at 12 fps; per-key override on the second key;
    // extrapolation linear before and cycle-offset after. Evaluated from frame -5 to 40 in quarter frames.
    const double fps = 12, first = 1;
    const std::vector<std::pair<double, double>> points{{1, 0}, {5, 2.5}, {6, -1}, {6, 4}, {12, 3}, {20, 7}};
    TempFolder dir("eval");
    for (anim::Interpolation kind : anim::allInterpolations()) {
        std::ostringstream yaml;
        yaml << "keyray: 1\nrender: {frames: [1, 20], fps: 12}\ncamera:\n  fov:\n    interpolation: " << anim::toString(kind)
             << "\n    extrapolate: [linear, cycle-offset]\n    keys:\n";
        for (std::size_t i = 0; i < points.size(); ++i) {
            yaml << "      - {frame: " << points[i].first << ", value: " << points[i].second + 40;
            if (i == 1) yaml << ", interpolation: ease";
            if (kind == anim::Interpolation::Hermite) yaml << ", tangent: " << 0.25 * double(i);
            if (kind == anim::Interpolation::Bezier && i == 4) yaml << ", handle_in: 41, handle_out: 44";
            yaml << "}\n";
        }
        const std::string scene = dir.write(std::string(anim::toString(kind)) + ".yaml", yaml.str());
        const auto result = runCli({"eval", scene, "camera.fov", "--frames", "-5-40", "--step", "0.25"});
        ASSERT_EQ(result.code, 0) << result.err;

        std::vector<anim::Key<double>> keys;
        for (std::size_t i = 0; i < points.size(); ++i) {
            anim::Key<double> key;
            key.time = (points[i].first - first) / fps;
            key.value = points[i].second + 40;
            if (i == 1) key.interpolation = anim::Interpolation::Ease;
            if (kind == anim::Interpolation::Hermite) key.inTangent = key.outTangent = 0.25 * double(i) * fps;
            if (kind == anim::Interpolation::Bezier && i == 4) {
                key.handleIn = 41.0;
                key.handleOut = 44.0;
            }
            keys.push_back(key);
        }
        const anim::ScalarChannel expected(keys, {kind, anim::Extrapolation::Linear, anim::Extrapolation::CycleOffset});
        std::string header;
        const auto rows = parseCsv(result.out, header);
        EXPECT_EQ(header, "frame,value");
        ASSERT_EQ(rows.size(), 181u);
        for (const auto& row : rows)
            EXPECT_NEAR(row[1], expected.value((row[0] - first) / fps), 1e-9) << anim::toString(kind) << " frame " << row[0];
    }
}

TEST(SceneCommands, EvalWorldPositionAndFractionalFrames) {
    TempFolder dir("world");
    const std::string scene = dir.write("s.yaml", R"(keyray: 1
render: {frames: [1, 3], fps: 1}
objects:
  - {name: arm, shape: {type: box}, position: [1, 0, 0], rotation: {keys: [[1, [0, 0, 0]], [3, [0, 0, 180]]]}}
  - {name: hand, shape: {type: sphere}, parent: arm, position: [2, 0, 0]}
)");
    const auto r = runCli({"eval", scene, "objects.hand.world_position", "--step", "0.5"});
    ASSERT_EQ(r.code, 0) << r.err;
    std::string header;
    const auto rows = parseCsv(r.out, header);
    EXPECT_EQ(header, "frame,x,y,z");
    ASSERT_EQ(rows.size(), 5u);
    EXPECT_EQ(rows[1][0], 1.5);
    EXPECT_NEAR(rows[2][1], 1, 1e-12);   // frame 2: arm turned 90 degrees, hand above it
    EXPECT_NEAR(rows[2][2], 2, 1e-12);
    EXPECT_NEAR(rows[4][1], -1, 1e-12);  // frame 3: 180 degrees
}

TEST(SceneCommands, ValidatePrintsASummary) {
    const auto r = runCli({"validate", std::string(KEYRAY_SOURCE_DIR) + "/scenes/bouncing-ball.yaml"});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("frames      1-96 (96 frames at 24 fps, 4.000 s)"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("animated    4 channels: camera.position, objects.ball.position, objects.ball.rotation, objects.ball.color"),
              std::string::npos)
        << r.out;
}

TEST(SceneCommands, ValidateListsAModelsClipsWithTheirLengths) {
    // Clips of 49 frames at 24 fps (2.041666... s, as a float) and of 1 s; the list plays both
    TempFolder dir("validate-clips");
    const float data[] = {0, 49.0f / 24, /**/ 0, 0, 0, 1, 0, 0, /**/ 0, 1};
    std::ofstream(dir.file("two.bin"), std::ios::binary).write(reinterpret_cast<const char*>(data), sizeof data);
    dir.write("two.gltf", R"({"asset": {"version": "2.0"}, "buffers": [{"uri": "two.bin", "byteLength": 40}],
  "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 8}, {"buffer": 0, "byteOffset": 8, "byteLength": 24},
                  {"buffer": 0, "byteOffset": 32, "byteLength": 8}],
  "accessors": [{"bufferView": 0, "componentType": 5126, "count": 2, "type": "SCALAR", "min": [0], "max": [2.0416667]},
                {"bufferView": 1, "componentType": 5126, "count": 2, "type": "VEC3"},
                {"bufferView": 2, "componentType": 5126, "count": 2, "type": "SCALAR", "min": [0], "max": [1]}],
  "nodes": [{"name": "n"}], "scenes": [{"nodes": [0]}],
  "animations": [{"name": "Long", "channels": [{"sampler": 0, "target": {"node": 0, "path": "translation"}}], "samplers": [{"input": 0, "output": 1}]},
                 {"name": "Short", "channels": [{"sampler": 0, "target": {"node": 0, "path": "translation"}}], "samplers": [{"input": 2, "output": 1}]},
                 {"name": "Idle", "channels": [{"sampler": 0, "target": {"node": 0, "path": "translation"}}], "samplers": [{"input": 2, "output": 1}]}]})");
    const std::string scene = dir.write("s.yaml", "keyray: 1\nrender: {fps: 24}\nobjects:\n  - {name: m, gltf: {file: two.gltf, animation: [Long, {clip: Short, blend: 0.5}]}}\n");
    const auto r = runCli({"validate", scene});
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.out.find("clips of m:\n  Long  2.0417 s, 49 frames  (playing)\n  Short  1 s, 24 frames  (playing)\n  Idle  1 s, 24 frames\n"), std::string::npos)
        << r.out;
}

TEST(SceneCommands, ExitCodesForBadInput) {
    TempFolder dir("codes");
    const std::string bad = dir.write("bad.yaml", "keyray: 1\nobjects:\n  - name: ball\n    shape: {type: sphere}\n    rotation: [0, 90]\n");
    const auto invalid = runCli({"validate", bad});
    EXPECT_EQ(invalid.code, kExitDataError);
    EXPECT_EQ(invalid.err, bad + ":5:15: objects[0].rotation: expected a list of 3 numbers, got 2\n");

    const auto missing = runCli({"validate", dir.file("nope.yaml")});
    EXPECT_EQ(missing.code, kExitNoInput);
    EXPECT_EQ(missing.err, dir.file("nope.yaml") + ": no such file\n");

    const std::string good = dir.write("good.yaml", "keyray: 1\n");
    const auto channel = runCli({"eval", good, "camera.fob"});
    EXPECT_EQ(channel.code, kExitUsage);
    EXPECT_EQ(channel.err, "unknown channel 'camera.fob' (did you mean 'camera.fov'?); 'keyray validate SCENE --channels' lists them\n");
    EXPECT_EQ(runCli({"eval", good, "camera.fov", "--frames", "9-3"}).code, kExitUsage);
}

TEST(SceneCommands, PlotWritesAPng) {
    TempFolder dir("plot");
    const std::string png = dir.file("curves/position.png");
    const auto r = runCli({"plot", std::string(KEYRAY_SOURCE_DIR) + "/scenes/bouncing-ball.yaml", "objects.ball.position", "-o", png});
    ASSERT_EQ(r.code, 0) << r.err;
    OIIO::ImageBuf image(png);
    ASSERT_TRUE(image.read()) << image.geterror();
    EXPECT_EQ(image.spec().width, 960);
    EXPECT_EQ(image.spec().height, 540);
    // The y curve (green) is drawn: some pixel is clearly green. The PNG is 8-bit: get_pixels converts
    // it to float (an Iterator<float> would read the uint8 buffer as if it held floats)
    const int channels = image.spec().nchannels;
    ASSERT_GE(channels, 3);
    std::vector<float> pixels(image.spec().image_pixels() * channels);
    ASSERT_TRUE(image.get_pixels(image.roi(), OIIO::TypeDesc::FLOAT, pixels.data())) << image.geterror();
    bool green = false;
    for (std::size_t i = 0; i < pixels.size() && !green; i += channels)
        green = pixels[i + 1] > 0.5f && pixels[i] < 0.3f && pixels[i + 2] < 0.3f;
    EXPECT_TRUE(green);
    // No temporary file is left beside it
    int files = 0;
    for (const auto& entry : std::filesystem::directory_iterator(dir.path() / "curves")) files += entry.is_regular_file();
    EXPECT_EQ(files, 1);
}

}  // namespace
}  // namespace keyray::cli
