// keyray turntable's up axis: every axis by name, and the guess of --up auto.

#include "cli_runner.hpp"

#include <keyray/scene/loader.hpp>
#include <keyray/scene/mesh_files.hpp>
#include <keyray/scene/snapshot.hpp>
#include <keyray/scene/turntable.hpp>

#include <gtest/gtest.h>

#include <glm/vec4.hpp>

#include <algorithm>
#include <string>

namespace keyray::cli {
namespace {

using testing::runCli;
using testing::TempFolder;

/// A pyramid 4 tall along \p axis ("x", "-y", ...), its base square (1 wide) on the plane axis = 0, its
/// apex at 4 along the axis; \p lift moves it all along the axis (0: it rests on the plane at the origin)
std::string pyramid(const TempFolder& dir, const std::string& axis, double lift = 0) {
    const int along = axis.back() - 'x';
    const double sign = axis[0] == '-' ? -1 : 1;
    auto vertex = [&](double a, double u, double v) {
        double p[3];
        p[along] = sign * (a + lift);
        p[(along + 1) % 3] = u;
        p[(along + 2) % 3] = v;
        return "v " + std::to_string(p[0]) + " " + std::to_string(p[1]) + " " + std::to_string(p[2]) + "\n";
    };
    const std::string obj = vertex(0, -0.5, -0.5) + vertex(0, 0.5, -0.5) + vertex(0, 0.5, 0.5) + vertex(0, -0.5, 0.5) + vertex(4, 0, 0) +
                            "f 1 2 3 4\nf 1 2 5\nf 2 3 5\nf 3 4 5\nf 4 1 5\n";
    return dir.write("pyramid" + std::to_string(along) + (sign < 0 ? "n" : "p") + ".obj", obj);
}

/// The model's world-space lowest and highest y and its apex's y at the first frame of the turntable
struct Upright {
    double low, high, apex;
};
Upright upright(const std::string& model, const std::string& up) {
    scene::TurntableOptions t;
    t.model = model;
    t.up = up;
    t.width = t.height = 8;
    t.output = "frames/frame_####.png";
    const scene::SceneDesc desc = scene::parseScene(scene::turntableScene(t), "turntable.yaml", "");
    const auto world = scene::worldTransforms(desc, 0.0);
    std::size_t index = 0;
    while (desc.objects[index].name != "model") ++index;
    const auto mesh = scene::loadObj(model);
    Upright u{1e300, -1e300, 0};
    for (std::size_t i = 0; i < mesh->positions.size(); ++i) {
        const double y = (world[index] * glm::dvec4(glm::dvec3(mesh->positions[i]), 1)).y;
        u.low = std::min(u.low, y);
        u.high = std::max(u.high, y);
        const glm::vec3 p = mesh->positions[i];
        if ((p.x == 0) + (p.y == 0) + (p.z == 0) >= 2) u.apex = y;  // only the apex is on the axis
    }
    return u;
}

TEST(Turntable, EveryUpAxisStandsTheModelUpright) {
    TempFolder dir("turntable-axes");
    for (const char* axis : {"x", "y", "z", "-x", "-y", "-z"}) {
        const Upright u = upright(pyramid(dir, axis), axis);
        EXPECT_NEAR(u.low, 0, 1e-5) << axis;
        EXPECT_NEAR(u.high, 4, 1e-5) << axis;
        EXPECT_NEAR(u.apex, 4, 1e-5) << axis;  // the right way up, not upside down
    }
}

TEST(Turntable, AutoGuessesZUpFromTheBounds) {
    TempFolder dir("turntable-auto");
    auto guess = [&](const std::string& model) {
        scene::TurntableOptions t;
        t.model = model;
        t.up = "auto";
        const scene::TurntableModel m = scene::readTurntableModel(t);
        return m.up + ": " + m.upReason;
    };
    // Standing on z = 0; standing on y = 0; centred, but much taller along Z
    EXPECT_EQ(guess(pyramid(dir, "z")), "z: it rests on z = 0, not on y = 0");
    EXPECT_EQ(guess(pyramid(dir, "y")), "y: it rests on y = 0, not on z = 0");
    EXPECT_EQ(guess(pyramid(dir, "z", -2)), "z: it is 4 times taller along Z than along Y");
    // A cube about the origin: no evidence, the .obj convention
    const std::string cube = dir.write("cube.obj", "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 1\nf 1 2 3\nf 1 3 4\n");
    EXPECT_EQ(guess(cube), "y: no evidence against the .obj convention (Y up)");
    // The Utah teapot (.bpt, Z up) rests on z = 0
    EXPECT_EQ(guess(std::string(KEYRAY_SOURCE_DIR) + "/scenes/teapot.bpt"), "z: it rests on z = 0, not on y = 0");
    // And the model then stands upright
    const Upright u = upright(pyramid(dir, "z", -2), "auto");
    EXPECT_NEAR(u.apex, 4, 1e-5);
}

TEST(Turntable, TheCommandSaysWhichAxisItChose) {
    TempFolder dir("turntable-says");
    // A one-frame GIF: the choice is the first thing it says
    const std::string model = pyramid(dir, "z");
    const auto r = runCli({"turntable", model, "--up", "auto", "-o", dir.file("p.gif"), "--seconds", "0.25", "--fps", "4", "--resolution",
                           "8x8", "--spp", "1", "--scene-out", dir.file("p.yaml")});
    if (r.code == kExitUnavailable) GTEST_SKIP() << "ffmpeg not installed (apt-get install ffmpeg): " << r.err;
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.err.rfind("turntable: pyramid2p.obj with z up (auto: it rests on z = 0, not on y = 0), frames in " + dir.file("p_frames/pyramid2p_8x8_4fps_0.25s_1spp_upz_"), 0),
              0u)
        << r.err;
    EXPECT_NE(r.err.find("wrote " + dir.file("p.gif") + ": 1 frame from frame 1 at 4 fps (0.25 s)\n"), std::string::npos) << r.err;
}

TEST(Turntable, NegativeAxesAreTakenAsValues) {
    TempFolder dir("turntable-negative");
    const std::string model = pyramid(dir, "-y");
    for (const std::vector<std::string>& up : {std::vector<std::string>{"--up=-y"}, std::vector<std::string>{"--up", "-y"}}) {
        std::vector<std::string> args{"turntable", model, "-o", dir.file("p.avi")};
        args.insert(args.end(), up.begin(), up.end());
        const auto r = runCli(args);
        // The video format is refused first (exit 64 for .avi), but only after --up was accepted
        EXPECT_EQ(r.err, dir.file("p.avi") + ": unknown video format '.avi' (use .mp4, .mov, .mkv or .gif)\n") << up.size();
    }
    EXPECT_EQ(runCli({"turntable", model, "--up", "w"}).code, kExitUsage);
}

TEST(TurntableHdri, TheMapLightsTheModelInsteadOfTheStudio) {
    TempFolder dir("turntable-hdri");
    const std::string model = pyramid(dir, "y");
    scene::TurntableOptions t;
    t.model = model;
    t.width = t.height = 8;
    t.output = "frames/frame_####.png";
    const scene::TurntableModel read = scene::readTurntableModel(t);
    const std::string studioFolder = scene::turntableFolderName(t, read);
    const scene::SceneDesc studio = scene::parseScene(scene::turntableScene(t, read), "turntable.yaml", "");
    EXPECT_TRUE(std::holds_alternative<environments::Gradient>(studio.environment.kind));
    EXPECT_EQ(studio.lights.size(), 3u);  // without --hdri, today's studio: key, fill and rim
    t.hdri = std::string(KEYRAY_SOURCE_DIR) + "/scenes/hdri/studio.exr";
    const scene::SceneDesc lit = scene::parseScene(scene::turntableScene(t, read), "turntable.yaml", "");
    ASSERT_TRUE(std::holds_alternative<environments::Map>(lit.environment.kind));
    EXPECT_EQ(std::get<environments::Map>(lit.environment.kind).file, t.hdri);
    EXPECT_TRUE(lit.lights.empty());
    // Another map, another folder: frames of different lighting never mix
    EXPECT_NE(scene::turntableFolderName(t, read), studioFolder);
    EXPECT_EQ(scene::turntableFolderName(t, read).substr(0, studioFolder.size() - 8), studioFolder.substr(0, studioFolder.size() - 8));
}

TEST(TurntableHdri, AMissingMapIsRefusedBeforeRendering) {
    TempFolder dir("turntable-hdri-missing");
    const std::string model = pyramid(dir, "y");
    const auto r = runCli({"turntable", model, "-o", dir.file("p.gif"), "--hdri", dir.file("none.exr")});
    EXPECT_EQ(r.code, kExitNoInput);
    EXPECT_EQ(r.err, "--hdri: " + dir.file("none.exr") + ": no such file\n");
}

TEST(TurntableHdri, TheCommandRendersWithTheMap) {
    TempFolder dir("turntable-hdri-render");
    const std::string model = pyramid(dir, "y");
    const auto r = runCli({"turntable", model, "-o", dir.file("p.gif"), "--seconds", "0.25", "--fps", "4", "--resolution", "8x8", "--spp", "1",
                           "--hdri", std::string(KEYRAY_SOURCE_DIR) + "/scenes/hdri/studio.exr", "--scene-out", dir.file("p.yaml")});
    if (r.code == kExitUnavailable) GTEST_SKIP() << "ffmpeg not installed (apt-get install ffmpeg): " << r.err;
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(testing::readBytes(dir.file("p.yaml")).find("environment: {type: map, file: \"" + std::string(KEYRAY_SOURCE_DIR) + "/scenes/hdri/studio.exr\""),
              std::string::npos);
}

}  // namespace
}  // namespace keyray::cli
