// glTF import: nodes, meshes, base colours, and a cubic-spline animation evaluated as the spec says.

#include <keyray/core/error.hpp>
#include <keyray/scene/channels.hpp>
#include <keyray/scene/loader.hpp>
#include <keyray/scene/snapshot.hpp>

#include <gtest/gtest.h>

#include <glm/gtc/quaternion.hpp>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <unistd.h>

namespace keyray::scene {
namespace {

// Keys at 0, 1 and 3 s: (in-tangent, value, out-tangent) per key, tangents per second
const float kTimes[3] = {0, 1, 3};
const float kSpline[9][3] = {{0, 0, 0}, {0, 0, 0}, {2, 0, 0},     // key 0: value (0,0,0), out (2,0,0)
                             {0, 3, 0}, {1, 1, 0}, {0, -1, 1},    // key 1: in (0,3,0), value (1,1,0), out (0,-1,1)
                             {1, 0, 0}, {3, 0, 2}, {0, 0, 0}};    // key 2: in (1,0,0), value (3,0,2)
const float kTriangle[3][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};

std::string writeGltf(const std::filesystem::path& dir) {
    std::ofstream bin(dir / "anim.bin", std::ios::binary);
    bin.write(reinterpret_cast<const char*>(kTriangle), sizeof kTriangle);
    bin.write(reinterpret_cast<const char*>(kTimes), sizeof kTimes);
    bin.write(reinterpret_cast<const char*>(kSpline), sizeof kSpline);
    bin.close();
    std::ofstream(dir / "anim.gltf") << R"({
  "asset": {"version": "2.0"},
  "buffers": [{"uri": "anim.bin", "byteLength": 156}],
  "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 12},
                  {"buffer": 0, "byteOffset": 48, "byteLength": 108}],
  "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
                {"bufferView": 1, "componentType": 5126, "count": 3, "type": "SCALAR", "min": [0], "max": [3]},
                {"bufferView": 2, "componentType": 5126, "count": 9, "type": "VEC3"}],
  "materials": [{"pbrMetallicRoughness": {"baseColorFactor": [0.2, 0.4, 0.6, 1], "metallicFactor": 0}}],
  "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "material": 0}]}],
  "nodes": [{"name": "base", "children": [1], "translation": [0, 5, 0]}, {"name": "mover", "mesh": 0}],
  "scenes": [{"nodes": [0]}],
  "animations": [{"channels": [{"sampler": 0, "target": {"node": 1, "path": "translation"}}],
                  "samplers": [{"input": 1, "output": 2, "interpolation": "CUBICSPLINE"}]}]
})";
    return (dir / "anim.gltf").string();
}

/// The glTF 2.0 specification's cubic spline, Appendix C
glm::dvec3 specCubic(double t) {
    int k = t < kTimes[1] ? 0 : 1;
    const double td = kTimes[k + 1] - kTimes[k], s = (t - kTimes[k]) / td, s2 = s * s, s3 = s2 * s;
    auto v = [](int i) { return glm::dvec3(kSpline[i][0], kSpline[i][1], kSpline[i][2]); };
    const glm::dvec3 vk = v(3 * k + 1), bk = v(3 * k + 2), ak1 = v(3 * (k + 1)), vk1 = v(3 * (k + 1) + 1);
    return (2 * s3 - 3 * s2 + 1) * vk + td * (s3 - 2 * s2 + s) * bk + (-2 * s3 + 3 * s2) * vk1 + td * (s3 - s2) * ak1;
}

TEST(Gltf, CubicSplineAnimationEvaluatesAsTheSpecSays) {
    const auto dir = std::filesystem::temp_directory_path() / ("keyray-gltf-" + std::to_string(getpid()));
    std::filesystem::create_directories(dir);
    writeGltf(dir);
    const SceneDesc s = parseScene("keyray: 1\nrender: {frames: [1, 73], fps: 24}\nobjects:\n  - {name: thing, gltf: anim.gltf, position: [10, 0, 0]}\n",
                                   "scene.yaml", dir.string());
    // thing, thing/base, thing/mover, thing/mover#mesh
    ASSERT_EQ(s.objects.size(), 4u);
    EXPECT_EQ(s.objects[1].name, "thing/base");
    EXPECT_EQ(s.objects[2].name, "thing/mover");
    EXPECT_EQ(s.objects[2].parent, 1);
    EXPECT_TRUE(s.objects[3].shape.as<shapes::Mesh>());
    EXPECT_EQ(s.objects[3].shape.mesh()->triangleCount(), 1u);
    EXPECT_EQ(s.objects[3].material.color()->value(0), glm::dvec3(0.2, 0.4, 0.6));  // pbr base_color
    const auto channels = listChannels(s);
    const auto world = std::find_if(channels.begin(), channels.end(), [](auto& c) { return c.name == "objects.thing/mover.world_position"; });
    ASSERT_NE(world, channels.end());
    for (double t = 0; t <= 3.0; t += 0.125) {
        const glm::dvec3 expected = specCubic(t) + glm::dvec3(10, 5, 0);  // under base (0, 5, 0) and thing (10, 0, 0)
        const auto p = world->evaluate(t);
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(p[std::size_t(c)], expected[c], 1e-6) << "t=" << t;
    }
    std::filesystem::remove_all(dir);
}

TEST(Gltf, MissingFileIsMissingInput) {
    try {
        parseScene("keyray: 1\nobjects:\n  - {name: thing, gltf: nope.gltf}\n", "scene.yaml", "/nonexistent");
        FAIL();
    } catch (const Error& e) {
        EXPECT_STREQ(e.what(), "scene.yaml:3:5: objects[0].gltf: /nonexistent/nope.gltf: no such file");
        EXPECT_EQ(e.kind(), ErrorKind::MissingInput);
    }
}

// CUBICSPLINE rotation keys at 0, 1 and 2.5 s alternating in sign (q and -q are one rotation, but the
// spec's cubic of the components is not sign-blind): (in, value, out) x (x, y, z, w)
const float kRotationTimes[3] = {0, 1, 2.5};
const float kRotationSpline[9][4] = {{0, 0, 0, 0},     {0, 0, 0, 1},        {0.5f, 0.2f, 0, 0},
                                     {0, 0.3f, 0.1f, 0}, {0, -0.7071f, 0, -0.7071f}, {0.1f, 0, -0.4f, 0.2f},
                                     {0.2f, 0, 0, 0.1f}, {0.6f, 0, 0.8f, 0},  {0, 0, 0, 0}};

TEST(Gltf, CubicSplineRotationIsExact) {
    const auto dir = std::filesystem::temp_directory_path() / ("keyray-gltf-rot-" + std::to_string(getpid()));
    std::filesystem::create_directories(dir);
    {
        std::ofstream bin(dir / "rot.bin", std::ios::binary);
        bin.write(reinterpret_cast<const char*>(kRotationTimes), sizeof kRotationTimes);
        bin.write(reinterpret_cast<const char*>(kRotationSpline), sizeof kRotationSpline);
    }
    std::ofstream(dir / "rot.gltf") << R"({"asset": {"version": "2.0"}, "buffers": [{"uri": "rot.bin", "byteLength": 156}],
  "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 12}, {"buffer": 0, "byteOffset": 12, "byteLength": 144}],
  "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "SCALAR", "min": [0], "max": [2.5]},
                {"bufferView": 1, "componentType": 5126, "count": 9, "type": "VEC4"}],
  "nodes": [{"name": "turner"}], "scenes": [{"nodes": [0]}],
  "animations": [{"channels": [{"sampler": 0, "target": {"node": 0, "path": "rotation"}}],
                  "samplers": [{"input": 0, "output": 1, "interpolation": "CUBICSPLINE"}]}]})";
    const SceneDesc s = parseScene("keyray: 1\nobjects:\n  - {name: m, gltf: rot.gltf}\n", "scene.yaml", dir.string());
    const ObjectDesc& turner = s.objects[std::size_t(s.findObject("m/turner"))];
    ASSERT_TRUE(turner.orientation);
    auto q = [](int i) { return glm::dquat(kRotationSpline[i][3], kRotationSpline[i][0], kRotationSpline[i][1], kRotationSpline[i][2]); };
    double worst = 0;
    for (double t = 0; t <= 2.5; t += 1.0 / 96) {
        const int k = t < 1 ? 0 : 1;
        const double h = kRotationTimes[k + 1] - kRotationTimes[k], u = (t - kRotationTimes[k]) / h, u2 = u * u, u3 = u2 * u;
        const glm::dquat direct = glm::normalize((2 * u3 - 3 * u2 + 1) * q(3 * k + 1) + h * (u3 - 2 * u2 + u) * q(3 * k + 2) +
                                                 (-2 * u3 + 3 * u2) * q(3 * k + 4) + h * (u3 - u2) * q(3 * k + 3));
        const glm::dquat d = glm::conjugate(direct) * turner.orientation->value(t);
        worst = std::max(worst, 2 * std::atan2(glm::length(glm::dvec3(d.x, d.y, d.z)), std::fabs(d.w)));
    }
    EXPECT_LT(worst, 1e-9);
    std::filesystem::remove_all(dir);
}

// Two clips: "A" moves mover to (1, 0, 0) in 1 s and other to (0, 0, 1) in 0.5 s; "B" moves mover to
// (0, 4, 0) in 2 s
std::filesystem::path writeClips() {
    const auto dir = std::filesystem::temp_directory_path() / ("keyray-gltf-clips-" + std::to_string(getpid()));
    std::filesystem::create_directories(dir);
    const float data[] = {0, 1, /**/ 0, 0, 0, 1, 0, 0, /**/ 0, 0.5f, /**/ 0, 0, 0, 0, 0, 1, /**/ 0, 2, /**/ 0, 0, 0, 0, 4, 0};
    std::ofstream(dir / "clips.bin", std::ios::binary).write(reinterpret_cast<const char*>(data), sizeof data);
    std::ofstream(dir / "clips.gltf") << R"({"asset": {"version": "2.0"}, "buffers": [{"uri": "clips.bin", "byteLength": 96}],
  "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 8}, {"buffer": 0, "byteOffset": 8, "byteLength": 24},
                  {"buffer": 0, "byteOffset": 32, "byteLength": 8}, {"buffer": 0, "byteOffset": 40, "byteLength": 24},
                  {"buffer": 0, "byteOffset": 64, "byteLength": 8}, {"buffer": 0, "byteOffset": 72, "byteLength": 24}],
  "accessors": [{"bufferView": 0, "componentType": 5126, "count": 2, "type": "SCALAR", "min": [0], "max": [1]},
                {"bufferView": 1, "componentType": 5126, "count": 2, "type": "VEC3"},
                {"bufferView": 2, "componentType": 5126, "count": 2, "type": "SCALAR", "min": [0], "max": [0.5]},
                {"bufferView": 3, "componentType": 5126, "count": 2, "type": "VEC3"},
                {"bufferView": 4, "componentType": 5126, "count": 2, "type": "SCALAR", "min": [0], "max": [2]},
                {"bufferView": 5, "componentType": 5126, "count": 2, "type": "VEC3"}],
  "nodes": [{"name": "mover"}, {"name": "other"}], "scenes": [{"nodes": [0, 1]}],
  "animations": [{"name": "A", "channels": [{"sampler": 0, "target": {"node": 0, "path": "translation"}},
                                            {"sampler": 1, "target": {"node": 1, "path": "translation"}}],
                  "samplers": [{"input": 0, "output": 1}, {"input": 2, "output": 3}]},
                 {"name": "B", "channels": [{"sampler": 0, "target": {"node": 0, "path": "translation"}}],
                  "samplers": [{"input": 4, "output": 5}]}]})";
    return dir;
}

glm::dvec3 clipPosition(const std::string& dir, const std::string& gltf, const char* node, double t) {
    const SceneDesc s = parseScene("keyray: 1\nobjects:\n  - {name: m, gltf: " + gltf + "}\n", "scene.yaml", dir);
    return s.objects[std::size_t(s.findObject(std::string("m/") + node))].position.value(t);
}

TEST(GltfClips, SelectionByNameIndexDefaultAndNone) {
    const std::string dir = writeClips().string();
    EXPECT_EQ(clipPosition(dir, "clips.gltf", "mover", 0.5), glm::dvec3(0.5, 0, 0));  // the first, as viewers do
    EXPECT_EQ(clipPosition(dir, "{file: clips.gltf, animation: B}", "mover", 1), glm::dvec3(0, 2, 0));
    EXPECT_EQ(clipPosition(dir, "{file: clips.gltf, animation: 1}", "mover", 1), glm::dvec3(0, 2, 0));
    EXPECT_EQ(clipPosition(dir, "{file: clips.gltf, animation: B}", "other", 1), glm::dvec3(0, 0, 0));  // A's channels do not play
    EXPECT_EQ(clipPosition(dir, "{file: clips.gltf, animation: none}", "mover", 0.5), glm::dvec3(0, 0, 0));
    const SceneDesc s = parseScene("keyray: 1\nobjects:\n  - {name: m, gltf: clips.gltf}\n", "scene.yaml", dir);
    ASSERT_EQ(s.objects[0].clips.size(), 2u);
    EXPECT_EQ(s.objects[0].clips[0].name, "A");
    EXPECT_EQ(s.objects[0].clips[0].length, 1.0);
    EXPECT_TRUE(s.objects[0].clips[0].playing);
    EXPECT_EQ(s.objects[0].clips[1].length, 2.0);
    try {
        clipPosition(dir, "{file: clips.gltf, animation: Walk}", "mover", 0);
        FAIL();
    } catch (const Error& e) {
        // At the animation value, not at the object
        EXPECT_STREQ(e.what(), ("scene.yaml:3:51: objects[0].gltf.animation: " + dir + "/clips.gltf: no animation 'Walk' (it has 'A', 'B')").c_str());
        EXPECT_EQ(e.kind(), ErrorKind::Data);
    }
    std::filesystem::remove_all(dir);
}

TEST(GltfClips, SpeedOffsetAndLoopPlaceTheClip) {
    const std::string dir = writeClips().string();
    const std::string placed = "{file: clips.gltf, speed: 2, offset: 1}";
    EXPECT_EQ(clipPosition(dir, placed, "mover", 0.5), glm::dvec3(0, 0, 0));        // before the offset: held
    EXPECT_EQ(clipPosition(dir, placed, "mover", 1.25), glm::dvec3(0.5, 0, 0));     // clip time 0.5
    EXPECT_EQ(clipPosition(dir, placed, "mover", 3), glm::dvec3(1, 0, 0));          // ended: held
    const std::string looped = "{file: clips.gltf, loop: true}";
    EXPECT_NEAR(clipPosition(dir, looped, "mover", 2.25).x, 0.25, 1e-12);           // third time round
    EXPECT_NEAR(clipPosition(dir, looped, "other", 1.25).z, 0.5, 1e-12);
    // other's keys end at 0.5 s but it repeats with the clip's period (1 s), held in between
    EXPECT_NEAR(clipPosition(dir, looped, "other", 1.75).z, 1, 1e-12);
    std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace keyray::scene
