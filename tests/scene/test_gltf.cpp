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

}  // namespace
}  // namespace keyray::scene
