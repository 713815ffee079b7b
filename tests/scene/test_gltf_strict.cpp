// glTF strictness and coverage: the scene index, every primitive mode, the spec's version and extension
// rules, and located errors for the bad files of issue 12's table.

#include <keyray/core/error.hpp>
#include <keyray/scene/loader.hpp>

#include <gtest/gtest.h>

#include <glm/gtc/quaternion.hpp>
#include <glm/vec3.hpp>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <unistd.h>

namespace keyray::scene {
namespace {

class GltfFile : public ::testing::Test {
protected:
    void SetUp() override {
        dir_ = std::filesystem::temp_directory_path() / ("keyray-gltf-strict-" + std::to_string(getpid()));
        std::filesystem::create_directories(dir_ / "models");
    }
    void TearDown() override { std::filesystem::remove_all(dir_); }

    /// Writes models/m.gltf (and models/m.bin from \p bin) and loads a scene importing it
    SceneDesc load(const std::string& json, const std::string& bin = "") {
        std::ofstream(dir_ / "models" / "m.gltf") << json;
        if (!bin.empty()) std::ofstream(dir_ / "models" / "m.bin", std::ios::binary) << bin;
        return parseScene("keyray: 1\nobjects:\n  - {name: m, gltf: models/m.gltf}\n", "scene.yaml", dir_.string());
    }
    /// The error a bad file gives, with the scene's prefix taken off
    std::string error(const std::string& json, ErrorKind kind = ErrorKind::Data, const std::string& bin = "") {
        try {
            load(json, bin);
        } catch (const Error& e) {
            EXPECT_EQ(e.kind(), kind) << e.what();
            const std::string prefix = "scene.yaml:3:5: objects[0].gltf: " + (dir_ / "models" / "m.gltf").string() + ": ";
            const std::string what = e.what();
            return what.rfind(prefix, 0) == 0 ? what.substr(prefix.size()) : what;
        }
        return "(no error)";
    }
    std::filesystem::path dir_;
};

// Six vertices of floats: a strip of 4 (two triangles) and a fan of 5 (three triangles) share them
std::string vertices() {
    const float v[18] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0, 2, 0, 0, 2, 1, 0};
    return std::string(reinterpret_cast<const char*>(v), sizeof v);
}

const char* kModes = R"({"asset": {"version": "2.0"}, "buffers": [{"uri": "m.bin", "byteLength": 72}],
  "bufferViews": [{"buffer": 0, "byteLength": 72}],
  "accessors": [{"bufferView": 0, "componentType": 5126, "count": 4, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
                {"bufferView": 0, "componentType": 5126, "count": 5, "type": "VEC3", "min": [0, 0, 0], "max": [2, 1, 0]}],
  "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "mode": 5}, {"attributes": {"POSITION": 1}, "mode": 6},
                             {"attributes": {"POSITION": 0}, "mode": 0}, {"attributes": {"POSITION": 0}, "mode": 1},
                             {"attributes": {"POSITION": 1}, "mode": 0}]}],
  "nodes": [{"name": "n", "mesh": 0}], "scenes": [{"nodes": [0]}]})";

TEST_F(GltfFile, StripsAndFansBecomeTrianglesPointsAndLinesOneWarning) {
    const SceneDesc s = load(kModes, vertices());
    const auto strip = s.objects[std::size_t(s.findObject("m/n#0"))].shape.mesh();
    const auto fan = s.objects[std::size_t(s.findObject("m/n#1"))].shape.mesh();
    ASSERT_TRUE(strip && fan);
    EXPECT_EQ(strip->indices, (std::vector<unsigned>{0, 1, 2, 2, 1, 3}));  // the second turned: one winding
    EXPECT_EQ(fan->indices, (std::vector<unsigned>{0, 1, 2, 0, 2, 3, 0, 3, 4}));
    EXPECT_EQ(s.findObject("m/n#2"), -1);
    ASSERT_EQ(s.warnings.size(), 1u);
    EXPECT_EQ(s.warnings[0], (dir_ / "models" / "m.gltf").string() + ": primitives of mode POINTS, LINES are not surfaces and were not imported");
}

TEST_F(GltfFile, OnlyTheChosenSceneIsImported) {
    const std::string two = R"({"asset": {"version": "2.0"}, "nodes": [{"name": "a"}, {"name": "b", "children": [2]}, {"name": "c"}],
      "scenes": [{"nodes": [0]}, {"nodes": [1]}], "scene": 1})";
    SceneDesc s = load(two);
    EXPECT_EQ(s.findObject("m/a"), -1);
    EXPECT_GE(s.findObject("m/b"), 0);
    EXPECT_EQ(s.objects[std::size_t(s.findObject("m/c"))].parent, s.findObject("m/b"));
    // No `scene`: the first; no scenes: every root
    s = load(R"({"asset": {"version": "2.0"}, "nodes": [{"name": "a"}, {"name": "b"}], "scenes": [{"nodes": [1]}]})");
    EXPECT_EQ(s.findObject("m/a"), -1);
    s = load(R"({"asset": {"version": "2.0"}, "nodes": [{"name": "a"}, {"name": "b"}]})");
    EXPECT_GE(s.findObject("m/a"), 0);
    EXPECT_GE(s.findObject("m/b"), 0);
}

TEST_F(GltfFile, VersionAndExtensionsAsTheSpecSays) {
    EXPECT_EQ(error(R"({"asset": {"version": "1.0"}})"), "asset.version: '1.0' (keyray reads glTF 2.x)");
    EXPECT_EQ(error(R"({"asset": {"version": "2.0"}, "extensionsUsed": ["EXT_unknown_thing"], "extensionsRequired": ["EXT_unknown_thing"]})"),
              "extensionsRequired[0]: 'EXT_unknown_thing' is not supported");
    const SceneDesc s = load(R"({"asset": {"version": "2.1"}, "extensionsUsed": ["EXT_a", "KHR_texture_transform", "EXT_b"]})");
    ASSERT_EQ(s.warnings.size(), 2u);
    EXPECT_EQ(s.warnings[1], (dir_ / "models" / "m.gltf").string() + ": extension 'EXT_b' is not supported and is ignored");
}

TEST_F(GltfFile, BadNodesAreLocatedInTheFile) {
    EXPECT_EQ(error(R"({"asset": {"version": "2.0"}, "nodes": [{"children": [1]}, {"children": [0]}]})"), "nodes[0]: its parents form a cycle");
    EXPECT_EQ(error(R"({"asset": {"version": "2.0"}, "nodes": [{"children": [2]}, {"children": [2]}, {}]})"),
              "nodes[1].children[0]: node 2 already has a parent (node 0)");
    EXPECT_EQ(error(R"({"asset": {"version": "2.0"}, "nodes": [{"name": "a", "extras": {"x": [1, {"y": "z"}]}}, {"translation": ["NaN", 0, 0]}]})"),
              "nodes[1].translation[0]: expected a number, got \"NaN\"");
    EXPECT_EQ(error(R"({"asset": {"version": "2.0"}, "nodes": [{}, {"rotation": [0, 0, 0, 0]}]})"),
              "nodes[1].rotation: key 0: quaternion is zero or not finite");
}

TEST_F(GltfFile, BuffersMissingEscapingOrBroken) {
    const std::string missing = error(R"({"asset": {"version": "2.0"}, "buffers": [{"uri": "gone.bin", "byteLength": 4}]})", ErrorKind::MissingInput);
    EXPECT_NE(missing.find("gone.bin"), std::string::npos) << missing;
    EXPECT_EQ(error(R"({"asset": {"version": "2.0"}, "buffers": [{"uri": "../../../etc/passwd", "byteLength": 4}]})"),
              "file '../../../etc/passwd' is outside the model's folder (references stay inside it)");
    const std::string broken = error(R"({"asset": {"version": "2.0"}, "buffers": [{"uri": "data:application/octet-stream;base64,)" +
                                     std::string(11000, 'A') + R"(!!", "byteLength": 8000}]})");
    EXPECT_LT(broken.size(), 300u) << broken;
}

TEST_F(GltfFile, QuantizedAndNormalisedIntegers) {
    // KHR_mesh_quantization: positions as plain shorts; an animated rotation as normalised shorts (core spec)
    const std::int16_t positions[12] = {0, 0, 0, 0, 100, 0, 0, 0, 0, 200, 0, 0};  // each padded to 8 bytes
    const std::int16_t rotation[4] = {0, 0, 23170, 23170};                 // (0, 0, 0.7071, 0.7071) x 32767
    const float time = 0;
    std::string bin(reinterpret_cast<const char*>(positions), sizeof positions);
    bin += std::string(reinterpret_cast<const char*>(rotation), sizeof rotation);
    bin += std::string(reinterpret_cast<const char*>(&time), sizeof time);
    const std::string json = R"({"asset": {"version": "2.0"}, "extensionsUsed": ["KHR_mesh_quantization"], "extensionsRequired": ["KHR_mesh_quantization"],
      "buffers": [{"uri": "m.bin", "byteLength": 36}],
      "bufferViews": [{"buffer": 0, "byteLength": 24, "byteStride": 8}, {"buffer": 0, "byteOffset": 24, "byteLength": 8},
                      {"buffer": 0, "byteOffset": 32, "byteLength": 4}],
      "accessors": [{"bufferView": 0, "componentType": 5122, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [100, 200, 0]},
                    {"bufferView": 1, "componentType": 5122, "normalized": true, "count": 1, "type": "VEC4"},
                    {"bufferView": 2, "componentType": 5126, "count": 1, "type": "SCALAR", "min": [0], "max": [0]}],
      "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
      "nodes": [{"name": "n", "mesh": 0, "scale": [0.01, 0.01, 0.01]}], "scenes": [{"nodes": [0]}],
      "animations": [{"channels": [{"sampler": 0, "target": {"node": 0, "path": "rotation"}}], "samplers": [{"input": 2, "output": 1}]}]})";
    const SceneDesc s = load(json, bin);
    const auto mesh = s.objects[std::size_t(s.findObject("m/n#mesh"))].shape.mesh();
    ASSERT_TRUE(mesh);
    EXPECT_EQ(mesh->positions[1], glm::vec3(100, 0, 0));
    EXPECT_EQ(mesh->positions[2], glm::vec3(0, 200, 0));
    EXPECT_TRUE(s.warnings.empty());
    const auto& node = s.objects[std::size_t(s.findObject("m/n"))];
    ASSERT_TRUE(node.orientation);
    const glm::dquat q = node.orientation->value(0);
    EXPECT_NEAR(q.z, std::sqrt(0.5), 1e-9);
    EXPECT_NEAR(q.w, std::sqrt(0.5), 1e-9);
}

}  // namespace
}  // namespace keyray::scene
