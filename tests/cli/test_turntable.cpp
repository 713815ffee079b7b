// keyray turntable's up axis: every axis by name, and the guess of --up auto; every model format, and
// an animated model's clip and bounds over the whole turn.

#include "cli_runner.hpp"
#include "../scene/assimp_scene.hpp"

#include <keyray/scene/loader.hpp>
#include <keyray/scene/mesh_files.hpp>
#include <keyray/scene/snapshot.hpp>
#include <keyray/scene/turntable.hpp>

#include <gtest/gtest.h>

#include <glm/vec4.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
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

TEST(Turntable, ATurnOfAFractionOfAFrameIsRoundedWithAWarning) {
    scene::TurntableOptions t;
    t.fps = 7;
    scene::TurntableModel m;
    m.seconds = m.clipSeconds = 4.2;  // 29.4 frames
    EXPECT_EQ(scene::turntableFrames(t, m), 29);
    EXPECT_EQ(scene::turntableRoundingWarning(t, m),
              "a turn of 4.2 s (the clip's length) at 7 fps is 29.4 frames: it takes 29 (4.1429 s); give --seconds or --fps for a whole number of frames");
    m.clipSeconds = 0;
    m.seconds = 4;
    t.fps = 30;
    EXPECT_EQ(scene::turntableFrames(t, m), 120);
    EXPECT_EQ(scene::turntableRoundingWarning(t, m), "");
    m.seconds = 0.01;  // less than a frame: one
    EXPECT_EQ(scene::turntableFrames(t, m), 1);
    EXPECT_EQ(scene::turntableRoundingWarning(t, m), "a turn of 0.01 s at 30 fps is 0.3 frames: it takes 1 (0.0333 s); give --seconds or --fps for a whole number of frames");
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

/// The highest world-space y of the model's vertices over the turn's frames
double highestY(const scene::SceneDesc& desc) {
    double high = -1e300;
    for (int frame = desc.render.firstFrame; frame <= desc.render.lastFrame; ++frame) {
        const auto world = scene::worldTransforms(desc, desc.render.timeOfFrame(frame));
        for (std::size_t i = 0; i < desc.objects.size(); ++i)
            if (const auto mesh = desc.objects[i].shape.mesh(); mesh && desc.objects[i].name.rfind("model/", 0) == 0)
                for (const glm::vec3& p : mesh->positions) high = std::max(high, (world[i] * glm::dvec4(glm::dvec3(p), 1)).y);
    }
    return high;
}

TEST(TurntableFormats, AnAnimatedFbxPlaysItsClipAndIsFramedOverTheWholeTurn) {
    TempFolder dir("turntable-fbx");
    const std::string model = dir.file("wave.fbx");
    test::writeAnimatedScene(model, "fbxa");
    scene::TurntableOptions t;
    t.model = model;
    t.seconds = 0;  // the clip's length
    t.fps = 4;
    t.width = t.height = 8;
    t.output = "frames/frame_####.png";
    const scene::TurntableModel read = scene::readTurntableModel(t);
    EXPECT_TRUE(read.imported);
    EXPECT_NEAR(read.clipSeconds, 2, 1e-9);
    EXPECT_NEAR(read.seconds, 2, 1e-9);
    // The mover rises to y = 0.12 (base 5 + 4 + scale 3 x the triangle's 1, in centimetres) only at the end:
    // the bounds hold it, though the first frame's top is at 0.06
    double top = -1e300;
    for (const glm::vec3& p : read.mesh->positions) top = std::max(top, double(p.y));
    EXPECT_NEAR(top, 0.12, 1e-6);
    const std::string yaml = scene::turntableScene(t, read);
    EXPECT_NE(yaml.find("    model: \"" + model + "\"\n"), std::string::npos) << yaml;
    const scene::SceneDesc desc = scene::parseScene(yaml, "turntable.yaml", "");
    EXPECT_EQ(desc.render.lastFrame, 8);  // 2 s at 4 fps
    EXPECT_GE(desc.findObject("model/mover#mesh"), 0);
    // The camera's sphere holds the model in every frame: its top never leaves the framed height
    const glm::dvec3 camera = desc.camera.position.value(0), centre = desc.camera.lookAt.value(0);
    const double distance = glm::length(camera - centre), radius = distance * std::sin(glm::radians(15.0)) / 1.06;
    EXPECT_LE(highestY(desc), centre.y + radius + 1e-9);
    EXPECT_GT(highestY(desc), centre.y + 0.5 * radius);  // and it is framed tightly, not from a guess

    // --animation none: a still model, the default 4 s turn
    t.animation = "none";
    const scene::TurntableModel still = scene::readTurntableModel(t);
    EXPECT_EQ(still.clipSeconds, 0);
    EXPECT_EQ(still.seconds, 4);
    EXPECT_NE(scene::turntableScene(t, still).find("model: {file: \"" + model + "\", animation: \"none\"}"), std::string::npos);
    t.animation = "Run";
    try {
        scene::readTurntableModel(t);
        FAIL();
    } catch (const Error& e) {
        EXPECT_STREQ(e.what(), (model + ": has no animation 'Run' (it has 'Wave')").c_str());
    }
}

TEST(TurntableFormats, AMorphThatMovesFarFromItsRestPoseStaysInTheFrame) {
    // A triangle at the origin whose morph target carries it 6 to the side in its clip's 1 s: framing the
    // rest pose would lose it; every vertex of every frame, deformed, projects inside the image
    TempFolder dir("turntable-morph");
    const float data[] = {0, 0, 0, 1, 0, 0, 0, 1, 0, /**/ 6, 0, 0, 6, 0, 0, 6, 0, 0, /**/ 0, 1, /**/ 0, 1};
    std::ofstream(dir.file("slide.bin"), std::ios::binary).write(reinterpret_cast<const char*>(data), sizeof data);
    dir.write("slide.gltf", R"({"asset": {"version": "2.0"}, "buffers": [{"uri": "slide.bin", "byteLength": 88}],
  "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 36},
                  {"buffer": 0, "byteOffset": 72, "byteLength": 8}, {"buffer": 0, "byteOffset": 80, "byteLength": 8}],
  "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
                {"bufferView": 1, "componentType": 5126, "count": 3, "type": "VEC3", "min": [6, 0, 0], "max": [6, 0, 0]},
                {"bufferView": 2, "componentType": 5126, "count": 2, "type": "SCALAR", "min": [0], "max": [1]},
                {"bufferView": 3, "componentType": 5126, "count": 2, "type": "SCALAR"}],
  "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "targets": [{"POSITION": 1}]}]}],
  "nodes": [{"name": "slider", "mesh": 0}], "scenes": [{"nodes": [0]}],
  "animations": [{"name": "Slide", "channels": [{"sampler": 0, "target": {"node": 0, "path": "weights"}}],
                  "samplers": [{"input": 2, "output": 3}]}]})");
    scene::TurntableOptions t;
    t.model = dir.file("slide.gltf");
    t.seconds = 0;  // the clip's length: morph weights count
    t.fps = 4;
    t.width = 16;
    t.height = 9;
    t.output = "frames/frame_####.png";
    const scene::TurntableModel read = scene::readTurntableModel(t);
    EXPECT_NEAR(read.clipSeconds, 1, 1e-9);
    const scene::SceneDesc desc = scene::parseScene(scene::turntableScene(t, read), "turntable.yaml", "");
    double widest = 0;
    for (int frame = desc.render.firstFrame; frame <= desc.render.lastFrame; ++frame) {
        const scene::FrameSnapshot snapshot = scene::evaluate(desc, frame);
        const scene::CameraState& c = snapshot.camera;
        const double tanV = std::tan(glm::radians(c.fovDegrees) / 2), tanH = tanV * t.width / t.height;
        for (std::size_t i = 0; i < desc.objects.size(); ++i) {
            const auto mesh = desc.objects[i].shape.mesh();
            if (!mesh || desc.objects[i].name.rfind("model/", 0) != 0) continue;
            const auto& deformed = snapshot.objects[i].deformed;
            ASSERT_TRUE(deformed);
            for (const glm::vec3& p : deformed->positions) {
                const glm::dvec3 d = glm::dvec3(snapshot.objects[i].worldFromObject * glm::dvec4(glm::dvec3(p), 1)) - c.position;
                const double depth = glm::dot(d, c.forward);
                ASSERT_GT(depth, 0);
                const double x = glm::dot(d, c.right) / depth / tanH, y = glm::dot(d, c.up) / depth / tanV;
                EXPECT_LE(std::fabs(x), 1) << "frame " << frame;
                EXPECT_LE(std::fabs(y), 1) << "frame " << frame;
                widest = std::max(widest, std::max(std::fabs(x), std::fabs(y)));
            }
        }
    }
    EXPECT_GT(widest, 0.3);  // framed to fit, not from afar
}

TEST(TurntableFormats, EveryFormatGivesAScene) {
    TempFolder dir("turntable-formats");
    test::writeAnimatedScene(dir.file("wave.glb"), "glb2");
    test::writeAnimatedScene(dir.file("wave.dae"), "collada");
    dir.write("tri.stl", "solid t\nfacet normal 0 -1 0\n outer loop\n  vertex 0 0 0\n  vertex 1 0 0\n  vertex 0 0 2\n endloop\nendfacet\nendsolid t\n");
    dir.write("tri.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\n"
                         "property list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 2 0\n3 0 1 2\n");
    for (const char* name : {"wave.glb", "wave.dae", "tri.stl", "tri.ply"}) {
        scene::TurntableOptions t;
        t.model = dir.file(name);
        t.width = t.height = 8;
        t.fps = 2;
        t.output = "frames/frame_####.png";
        const scene::TurntableModel read = scene::readTurntableModel(t);
        EXPECT_EQ(read.up, std::string(name) == "tri.stl" ? "z" : "y") << name;  // STL's convention is Z up
        const scene::SceneDesc desc = scene::parseScene(scene::turntableScene(t, read), "turntable.yaml", "");
        EXPECT_GT(highestY(desc), 0) << name;
    }
    const auto r = runCli({"turntable", dir.file("model.xyz"), "-o", dir.file("p.gif")});
    EXPECT_NE(r.code, 0);
}

TEST(TurntableFormats, TheCommandRendersAnFbx) {
    TempFolder dir("turntable-fbx-render");
    const std::string model = dir.file("wave.fbx");
    test::writeAnimatedScene(model, "fbxa");
    const auto r = runCli({"turntable", model, "-o", dir.file("w.gif"), "--fps", "2", "--resolution", "8x8", "--spp", "1"});
    if (r.code == kExitUnavailable) GTEST_SKIP() << "ffmpeg not installed (apt-get install ffmpeg): " << r.err;
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.err.find("wrote " + dir.file("w.gif") + ": 4 frames"), std::string::npos) << r.err;  // the clip's 2 s at 2 fps
}

}  // namespace
}  // namespace keyray::cli
