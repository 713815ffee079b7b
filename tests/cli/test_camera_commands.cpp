// What eval and validate say about the camera: the values an orbit or path rig renders with
// (position, look-at point, up, roll), and validate's warnings when the camera enters an object.

#include "cli_runner.hpp"

#include <keyray/core/text.hpp>
#include <keyray/scene/camera_rigs.hpp>
#include <keyray/scene/loader.hpp>
#include <keyray/scene/snapshot.hpp>

#include <gtest/gtest.h>

#include <glm/trigonometric.hpp>

#include <sstream>

namespace keyray::cli {
namespace {

using testing::runCli;
using testing::TempFolder;

/// The CSV that eval should print for frames first..last, from \p value per frame.
template <typename F>
std::string expectedCsv(const std::string& header, int first, int last, F value) {
    std::ostringstream out;
    out << header << "\n";
    for (int f = first; f <= last; ++f) {
        out << f;
        for (double v : value(double(f))) out << ',' << formatNumber(v);
        out << "\n";
    }
    return out.str();
}

std::vector<double> xyz(const glm::dvec3& v) { return {v.x, v.y, v.z}; }

TEST(CameraCommands, EvalShowsWhatAnOrbitRigRenders) {
    TempFolder dir("orbit-channels");
    const std::string file = dir.write("orbit.yaml", "keyray: 1\nrender: {frames: [1, 6]}\ncamera: {orbit: {center: [1, 2, 3], radius: 5, height: 2}}\n");
    const scene::SceneDesc s = scene::loadScene(file);
    auto eval = [&](const std::string& channel) { return runCli({"eval", file, channel}); };
    EXPECT_EQ(eval("camera.look_at").out, "frame,x,y,z\n1,1,2,3\n2,1,2,3\n3,1,2,3\n4,1,2,3\n5,1,2,3\n6,1,2,3\n");
    EXPECT_EQ(eval("camera.up").out, expectedCsv("frame,x,y,z", 1, 6, [&](double f) { return xyz(scene::evaluate(s, f).camera.up); }));
    EXPECT_EQ(eval("camera.position").out,
              expectedCsv("frame,x,y,z", 1, 6, [&](double f) { return xyz(scene::evaluate(s, f).camera.position); }));
    EXPECT_EQ(eval("camera.roll").out, "frame,value\n1,0\n2,0\n3,0\n4,0\n5,0\n6,0\n");
    // and validate --channels lists them
    const auto listed = runCli({"validate", file, "--channels"}).out;
    for (const char* name : {"camera.position", "camera.look_at", "camera.up", "camera.roll", "camera.fov"})
        EXPECT_NE(listed.find(std::string("\n  ") + name + "\n"), std::string::npos) << name << "\n" << listed;
}

TEST(CameraCommands, EvalShowsWhatAPathRigRenders) {
    TempFolder dir("path-channels");
    const std::string file = dir.write("path.yaml", R"(keyray: 1
render: {frames: [1, 40], fps: 24}
camera:
  path:
    points: {interpolation: catmull-rom, keys: [[1, [0, 1, 0]], [10, [10, 1, 2]], [25, [14, 3, 20]], [40, [0, 1, 30]]]}
    look_ahead: 3
    bank: 20
)");
    const scene::SceneDesc s = scene::loadScene(file);
    auto pose = [&](double f) { return scene::evaluateRig(s, scene::worldTransforms(s, s.render.timeOfFrame(f)), f); };
    auto eval = [&](const std::string& channel) { return runCli({"eval", file, channel}).out; };
    EXPECT_EQ(eval("camera.look_at"), expectedCsv("frame,x,y,z", 1, 40, [&](double f) { return xyz(pose(f).target); }));
    EXPECT_EQ(eval("camera.up"), expectedCsv("frame,x,y,z", 1, 40, [&](double f) { return xyz(scene::evaluate(s, f).camera.up); }));
    EXPECT_EQ(eval("camera.roll"), expectedCsv("frame,value", 1, 40, [&](double f) { return std::vector<double>{glm::degrees(pose(f).roll)}; }));
    // The look-at point is ahead on the path (not the free camera's default origin), and it banks
    const scene::CameraState c = scene::evaluate(s, 15).camera;
    EXPECT_NEAR(glm::length(pose(15).target - c.position), 3, 0.05);
    EXPECT_GT(std::fabs(glm::degrees(pose(15).roll)), 1);
}

TEST(CameraCommands, ValidateWarnsWhenTheCameraEntersAnObject) {
    TempFolder dir("clearance");
    // The camera flies along z at one unit per frame, z = f - 6, through a box 2 deep (|z| < 1: frame 6
    // inside, frames 5 and 7 on its faces) and past a cylinder's corner (inside its bounds, outside it); a hidden sphere is not in the way
    const std::string file = dir.write("through.yaml", R"(keyray: 1
render: {frames: [1, 10]}
camera: {position: {keys: [[1, [0, 1, -5]], [11, [0, 1, 5]]]}, look_at: [0, 1, 100]}
objects:
  - {name: ground, shape: {type: plane, size: 40}}
  - {name: wall, shape: {type: box, size: [4, 4, 2]}}
  - {name: post, shape: {type: cylinder, radius: 1, height: 4}, position: [0.9, 0, 4.9]}
  - {name: ghost, shape: {type: sphere, radius: 1}, position: [0, 1, -3], visible: false}
  - {name: far, shape: {type: sphere, radius: 1}, position: [0, 1, 40]}
)");
    const auto result = runCli({"validate", file});
    EXPECT_EQ(result.code, 0);
    EXPECT_EQ(result.err,
              "keyray: warning: frame 6: the camera is inside object 'wall'; within 0.05 of it at frames 5, 7\n"
              "keyray: warning: frame 10: the camera is within 0.05 of object 'post'\n");
    // Inside the cylinder itself, not only its bounds
    const std::string inside = dir.write("post.yaml", R"(keyray: 1
render: {frames: [1, 3]}
camera: {position: {keys: [[1, [0, 0, -1.5]], [3, [0, 0, 0.5]]]}, look_at: [0, 0, 100]}
objects:
  - {name: post, shape: {type: cylinder, radius: 0.5, height: 4}, position: [0, 0, 0.2], scale: 2}
)");
    EXPECT_EQ(runCli({"validate", inside}).err, "keyray: warning: frames 2-3: the camera is inside object 'post'\n");
}

TEST(CameraCommands, TheExampleScenesKeepTheCameraClear) {
    for (const char* name : {"flythrough.yaml", "turntable.yaml", "showcase.yaml", "bouncing-ball.yaml", "seed-curves.yaml"}) {
        const auto result = runCli({"validate", std::string(KEYRAY_SOURCE_DIR "/scenes/") + name});
        EXPECT_EQ(result.code, 0) << name;
        EXPECT_EQ(result.err, "") << name;
    }
}

}  // namespace
}  // namespace keyray::cli
