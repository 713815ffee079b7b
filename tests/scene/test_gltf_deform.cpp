// glTF deformation: skins (SimpleSkin) and morph targets (AnimatedMorphCube, and a sparse target the test
// writes), evaluated at several times against values computed here from the files' numbers.

#include <keyray/core/error.hpp>
#include <keyray/scene/deform.hpp>
#include <keyray/scene/loader.hpp>
#include <keyray/scene/snapshot.hpp>

#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <unistd.h>

namespace keyray::scene {
namespace {

const std::string kData = std::string(KEYRAY_SOURCE_DIR) + "/tests/scene/data/gltf";

SceneDesc loadModel(const std::string& folder, const std::string& file, const std::string& extra = "") {
    return parseScene("keyray: 1\nrender: {frames: [1, 200], fps: 24}\nobjects:\n  - {name: model, gltf: " + file + extra + "}\n", "scene.yaml",
                      kData + "/" + folder);
}

int deformedObject(const SceneDesc& s) {
    for (std::size_t i = 0; i < s.objects.size(); ++i)
        if (s.objects[i].deformer) return int(i);
    return -1;
}

// SimpleSkin, from its buffers: ten vertices in two columns, joint 0 at the origin, joint 1 at (0, 1, 0)
// turning about Z (keys every 0.5 s), inverse bind matrices identity and translate(0, -1, 0)
const double kSkinWeight1[10] = {0, 0, 0.25, 0.25, 0.5, 0.5, 0.75, 0.75, 1, 1};  // joint 1; joint 0 has the rest
// Joint 1's rotation keys (z, w), as in the file: not quite unit
const double kRotation[12][2] = {{0, 1},         {0.383, 0.924},  {0.707, 0.707},   {0.707, 0.707},   {0.383, 0.924},   {0, 1},
                                 {0, 1},         {-0.383, 0.924}, {-0.707, 0.707},  {-0.707, 0.707},  {-0.383, 0.924},  {0, 1}};

/// Joint 1's angle about Z at time t: slerp between keys about one axis is linear in the angle
double jointAngle(double t) {
    const int k = std::min(int(t / 0.5), 10);
    const double u = (t - 0.5 * k) / 0.5;
    auto keyAngle = [](int i) { return 2 * std::atan2(kRotation[i][0], kRotation[i][1]); };
    return (1 - u) * keyAngle(k) + u * keyAngle(k + 1);
}

TEST(GltfSkin, SimpleSkinVerticesFollowTheirJoints) {
    const SceneDesc s = loadModel("SimpleSkin", "SimpleSkin.gltf", ", position: [10, 0, 0]");
    const int mesh = deformedObject(s);
    ASSERT_GE(mesh, 0);
    const Deformer& d = *s.objects[std::size_t(mesh)].deformer;
    ASSERT_TRUE(d.skin);
    EXPECT_EQ(d.skin->joints.size(), 2u);
    EXPECT_EQ(d.skinWeights->influences, 4);
    EXPECT_EQ(d.space, 0);  // the import root
    for (double t : {0.0, 0.25, 1.0, 1.3, 2.75, 4.2}) {
        const FrameSnapshot frame = evaluate(s, s.render.frameOfTime(t));
        const ObjectState& state = frame.objects[std::size_t(mesh)];
        ASSERT_TRUE(state.deformed);
        ASSERT_EQ(state.deformed->positions.size(), 10u);
        const double a = jointAngle(t);
        const glm::dmat4 joint1 = glm::translate(glm::dmat4(1.0), {0, 1, 0}) * glm::rotate(glm::dmat4(1.0), a, {0, 0, 1}) *
                                  glm::translate(glm::dmat4(1.0), {0, -1, 0});
        for (int v = 0; v < 10; ++v) {
            const glm::dvec4 rest((v % 2) ? 0.5 : -0.5, 0.5 * (v / 2), 0, 1);
            const glm::dvec3 expected = glm::dvec3((1 - kSkinWeight1[v]) * rest + kSkinWeight1[v] * (joint1 * rest)) + glm::dvec3(10, 0, 0);
            const glm::dvec3 world(state.worldFromObject * glm::dvec4(glm::dvec3(state.deformed->positions[std::size_t(v)]), 1));
            for (int c = 0; c < 3; ++c) EXPECT_NEAR(world[c], expected[c], 2e-6) << "t=" << t << " vertex " << v;
        }
    }
}

TEST(GltfMorph, AnimatedMorphCubeWeightsAndVertices) {
    const SceneDesc s = loadModel("AnimatedMorphCube", "AnimatedMorphCube.glb");
    const int mesh = deformedObject(s);
    ASSERT_GE(mesh, 0);
    const Deformer& d = *s.objects[std::size_t(mesh)].deformer;
    ASSERT_TRUE(d.morph);
    ASSERT_EQ(d.morph->targets.size(), 2u);
    EXPECT_EQ(d.morph->defaultWeights, (std::vector<double>{0, 0}));
    // Weights at 2.0 and 3.1 s interpolated by hand from the file's keys (LINEAR, every 1/30 s), and
    // vertex 5's y: base -0.01000000536, displacements 0.0189325288 and 0.0198908355
    struct Case {
        double t, w0, w1;
    };
    for (const Case& c : {Case{0, 0, 0}, Case{2.0, 0.8055556362982228, 0.19444439350356665}, Case{3.1, 0.07300010576932674, 0.9269998644292036}}) {
        const std::vector<double> w = morphWeights(d, c.t);
        ASSERT_EQ(w.size(), 2u);
        EXPECT_NEAR(w[0], c.w0, 1e-6) << c.t;
        EXPECT_NEAR(w[1], c.w1, 1e-6) << c.t;
        const FrameSnapshot frame = evaluate(s, s.render.frameOfTime(c.t));
        const auto& deformed = frame.objects[std::size_t(mesh)].deformed;
        ASSERT_TRUE(deformed);
        EXPECT_NEAR(deformed->positions[5].y, -0.01000000536441803 + c.w0 * 0.018932528793811798 + c.w1 * 0.019890835508704185, 1e-7) << c.t;
        EXPECT_NEAR(deformed->positions[5].x, -0.00999999325722456, 1e-9);
        EXPECT_NEAR(glm::length(deformed->normals[5]), 1.0, 1e-5);
    }
    // A morphed (not skinned) mesh keeps its node's transform
    const FrameSnapshot frame = evaluate(s, 1);
    EXPECT_EQ(frame.objects[std::size_t(mesh)].worldFromObject, frame.objects[std::size_t(s.objects[std::size_t(mesh)].parent)].worldFromObject);
}

// A triangle with one sparse morph target (no buffer view: zeros, then vertex 2 moved by (0, 0, 1)),
// weights keyed CUBICSPLINE at 0 and 1 s, and default weights on the mesh
std::string writeSparseMorph(const std::filesystem::path& dir) {
    const float positions[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    const std::uint8_t sparseIndex[4] = {2, 0, 0, 0};  // padded to 4 bytes
    const float sparseValue[3] = {0, 0, 1};
    const float times[2] = {0, 1};
    const float weights[6] = {0, 0, 0, /**/ 0, 1, 0};  // (in, value, out) per key, one target
    std::ofstream bin(dir / "morph.bin", std::ios::binary);
    bin.write(reinterpret_cast<const char*>(positions), sizeof positions);      // 0..36
    bin.write(reinterpret_cast<const char*>(sparseIndex), sizeof sparseIndex);  // 36..40
    bin.write(reinterpret_cast<const char*>(sparseValue), sizeof sparseValue);  // 40..52
    bin.write(reinterpret_cast<const char*>(times), sizeof times);              // 52..60
    bin.write(reinterpret_cast<const char*>(weights), sizeof weights);          // 60..84
    bin.close();
    std::ofstream(dir / "morph.gltf") << R"({
  "asset": {"version": "2.0"},
  "buffers": [{"uri": "morph.bin", "byteLength": 84}],
  "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 36}, {"buffer": 0, "byteOffset": 36, "byteLength": 4},
                  {"buffer": 0, "byteOffset": 40, "byteLength": 12}, {"buffer": 0, "byteOffset": 52, "byteLength": 8},
                  {"buffer": 0, "byteOffset": 60, "byteLength": 24}],
  "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [1, 1, 0]},
                {"componentType": 5126, "count": 3, "type": "VEC3", "min": [0, 0, 0], "max": [0, 0, 1],
                 "sparse": {"count": 1, "indices": {"bufferView": 1, "componentType": 5121}, "values": {"bufferView": 2}}},
                {"bufferView": 3, "componentType": 5126, "count": 2, "type": "SCALAR", "min": [0], "max": [1]},
                {"bufferView": 4, "componentType": 5126, "count": 6, "type": "SCALAR"}],
  "meshes": [{"primitives": [{"attributes": {"POSITION": 0}, "targets": [{"POSITION": 1}]}], "weights": [0.25]}],
  "nodes": [{"name": "still", "mesh": 0}, {"name": "moving", "mesh": 0}],
  "scenes": [{"nodes": [0, 1]}],
  "animations": [{"channels": [{"sampler": 0, "target": {"node": 1, "path": "weights"}}],
                  "samplers": [{"input": 2, "output": 3, "interpolation": "CUBICSPLINE"}]}]
})";
    return (dir / "morph.gltf").string();
}

TEST(GltfMorph, SparseTargetDefaultAndCubicWeights) {
    const auto dir = std::filesystem::temp_directory_path() / ("keyray-morph-" + std::to_string(getpid()));
    std::filesystem::create_directories(dir);
    writeSparseMorph(dir);
    const SceneDesc s = parseScene("keyray: 1\nrender: {frames: [1, 25], fps: 24}\nobjects:\n  - {name: m, gltf: morph.gltf}\n", "scene.yaml",
                                   dir.string());
    const int still = s.findObject("m/still#mesh"), moving = s.findObject("m/moving#mesh");
    ASSERT_GE(still, 0);
    ASSERT_GE(moving, 0);
    ASSERT_TRUE(s.objects[std::size_t(still)].deformer && s.objects[std::size_t(moving)].deformer);
    for (double t : {0.0, 0.3, 0.5, 1.0}) {
        const FrameSnapshot frame = evaluate(s, s.render.frameOfTime(t));
        const auto& a = *frame.objects[std::size_t(still)].deformed;
        const auto& b = *frame.objects[std::size_t(moving)].deformed;
        EXPECT_EQ(a.positions[0], glm::vec3(0, 0, 0));  // sparse: untouched vertices stay
        EXPECT_EQ(a.positions[1], glm::vec3(1, 0, 0));
        EXPECT_NEAR(a.positions[2].z, 0.25, 1e-7);  // the mesh's default weight
        // Hermite with zero tangents from 0 to 1: 3t^2 - 2t^3
        EXPECT_NEAR(b.positions[2].z, 3 * t * t - 2 * t * t * t, 1e-6) << t;
    }
    std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace keyray::scene
