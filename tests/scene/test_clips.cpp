// Several clips on one model (clips.hpp): a list played one after the other with cross-fades, and a
// weighted blend, for glTF and Assimp models alike; node transforms, skins and morph weights against
// values computed by hand; the clip times of speed, offset and repeats; determinism.

#include "assimp_scene.hpp"

#include <keyray/core/error.hpp>
#include <keyray/scene/clips.hpp>
#include <keyray/scene/deform.hpp>
#include <keyray/scene/loader.hpp>
#include <keyray/scene/snapshot.hpp>

#include <gtest/gtest.h>

#include <glm/gtc/quaternion.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <unistd.h>

namespace keyray::scene {
namespace {

namespace fs = std::filesystem;

const std::string kData = std::string(KEYRAY_SOURCE_DIR) + "/tests/scene/data/gltf";

/// Two clips: "Walk" moves mover (0,0,0) -> (2,0,0) in 2 s; "Run" moves mover (0,0,0) -> (0,0,3) in 1 s
/// and turns spin 0 -> 90 degrees about Y (slerp) in 1 s
class ClipsTest : public ::testing::Test {
protected:
    void SetUp() override {
        dir = fs::temp_directory_path() / ("keyray-clips-" + std::to_string(getpid()) + "-" +
                                           ::testing::UnitTest::GetInstance()->current_test_info()->name());
        fs::remove_all(dir);
        fs::create_directories(dir);
        const float h = float(std::sqrt(0.5));
        const float data[] = {0, 2, /**/ 0, 0, 0, 2, 0, 0, /**/ 0, 1, /**/ 0, 0, 0, 0, 0, 3, /**/ 0, 0, 0, 1, 0, h, 0, h};
        std::ofstream(dir / "walker.bin", std::ios::binary).write(reinterpret_cast<const char*>(data), sizeof data);
        std::ofstream(dir / "walker.gltf") << R"({"asset": {"version": "2.0"}, "buffers": [{"uri": "walker.bin", "byteLength": 96}],
  "bufferViews": [{"buffer": 0, "byteOffset": 0, "byteLength": 8}, {"buffer": 0, "byteOffset": 8, "byteLength": 24},
                  {"buffer": 0, "byteOffset": 32, "byteLength": 8}, {"buffer": 0, "byteOffset": 40, "byteLength": 24},
                  {"buffer": 0, "byteOffset": 64, "byteLength": 32}],
  "accessors": [{"bufferView": 0, "componentType": 5126, "count": 2, "type": "SCALAR", "min": [0], "max": [2]},
                {"bufferView": 1, "componentType": 5126, "count": 2, "type": "VEC3"},
                {"bufferView": 2, "componentType": 5126, "count": 2, "type": "SCALAR", "min": [0], "max": [1]},
                {"bufferView": 3, "componentType": 5126, "count": 2, "type": "VEC3"},
                {"bufferView": 4, "componentType": 5126, "count": 2, "type": "VEC4"}],
  "nodes": [{"name": "mover"}, {"name": "spin"}], "scenes": [{"nodes": [0, 1]}],
  "animations": [{"name": "Walk", "channels": [{"sampler": 0, "target": {"node": 0, "path": "translation"}}],
                  "samplers": [{"input": 0, "output": 1}]},
                 {"name": "Run", "channels": [{"sampler": 0, "target": {"node": 0, "path": "translation"}},
                                              {"sampler": 1, "target": {"node": 1, "path": "rotation"}}],
                  "samplers": [{"input": 2, "output": 3}, {"input": 2, "output": 4}]}]})";
    }
    void TearDown() override { fs::remove_all(dir); }

    SceneDesc load(const std::string& model, const std::string& folder = "") const {
        return parseScene("keyray: 1\nrender: {fps: 24}\nobjects:\n  - {name: m, " + model + "}\n", "scene.yaml", folder.empty() ? dir.string() : folder);
    }
    std::string errorOf(const std::string& model) const {
        try {
            load(model);
        } catch (const Error& e) {
            return e.what();
        }
        return "no error";
    }
    fs::path dir;
};

const ObjectDesc& object(const SceneDesc& s, const std::string& name) { return s.objects[std::size_t(s.findObject(name))]; }

glm::dvec3 translationAt(const SceneDesc& s, const std::string& name, double t) { return glm::dvec3(localTransform(object(s, name), t)[3]); }

/// The angle about +Y of an object's local rotation at \p t (its rotation is about Y)
double yAngleAt(const SceneDesc& s, const std::string& name, double t) {
    const glm::dmat4 m = localTransform(object(s, name), t);
    EXPECT_NEAR(m[1][1], 1, 1e-12) << "not a turn about Y";
    return std::atan2(m[2][0], m[0][0]);
}

void expectNear(const glm::dvec3& got, const glm::dvec3& want, double tolerance, const std::string& what) {
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], want[c], tolerance) << what << " component " << c;
}

constexpr double kDeg = 3.14159265358979323846 / 180;

TEST_F(ClipsTest, ASequencePlaysEachClipAndCrossFades) {
    // Walk on [0, 2]; Run from 1.5 (a 0.5 s fade) to 2.5
    const SceneDesc s = load("gltf: {file: walker.gltf, animation: [{clip: Walk}, {clip: Run, blend: 0.5}]}");
    expectNear(translationAt(s, "m/mover", 1), {1, 0, 0}, 1e-12, "inside Walk");
    EXPECT_NEAR(yAngleAt(s, "m/spin", 1), 0, 1e-12);
    // Inside the fade, half way: Walk at 1.75 s, Run at 0.25 s, half each
    expectNear(translationAt(s, "m/mover", 1.75), 0.5 * glm::dvec3(1.75, 0, 0) + 0.5 * glm::dvec3(0, 0, 0.75), 1e-12, "fade");
    EXPECT_NEAR(yAngleAt(s, "m/spin", 1.75), 0.5 * 22.5 * kDeg, 1e-12);  // nlerp of 0 and 22.5 degrees at 50/50
    // A quarter into the fade: weights 0.75 and 0.25
    expectNear(translationAt(s, "m/mover", 1.625), 0.75 * glm::dvec3(1.625, 0, 0) + 0.25 * glm::dvec3(0, 0, 0.375), 1e-12, "quarter");
    expectNear(translationAt(s, "m/mover", 2.25), {0, 0, 2.25}, 1e-12, "inside Run");
    EXPECT_NEAR(yAngleAt(s, "m/spin", 2.25), 67.5 * kDeg, 1e-12);
    expectNear(translationAt(s, "m/mover", 9), {0, 0, 3}, 1e-12, "held after the end");
    expectNear(translationAt(s, "m/mover", -1), {0, 0, 0}, 1e-12, "held before the start");
    // Both clips play
    ASSERT_EQ(object(s, "m").clips.size(), 2u);
    EXPECT_TRUE(object(s, "m").clips[0].playing);
    EXPECT_TRUE(object(s, "m").clips[1].playing);
}

TEST_F(ClipsTest, RepeatsSpeedAndOffsetPlaceAList) {
    // Walk twice at double speed from 1 s (on [1, 3]); Run from 2.5, at double speed, forever
    const SceneDesc s = load("gltf: {file: walker.gltf, offset: 1, speed: 2, animation: [{clip: Walk, loop: 2}, {clip: Run, blend: 0.5, loop: true}]}");
    expectNear(translationAt(s, "m/mover", 0.5), {0, 0, 0}, 1e-12, "before the offset");
    expectNear(translationAt(s, "m/mover", 1.5), {1, 0, 0}, 1e-12, "first time");
    expectNear(translationAt(s, "m/mover", 2.25), {0.5, 0, 0}, 1e-12, "second time");
    // Run's clip time at scene time t is 2 (t - 2.5), wrapped by 1 s
    expectNear(translationAt(s, "m/mover", 3.125), {0, 0, 0.75}, 1e-12, "Run, twice round");
    expectNear(translationAt(s, "m/mover", 10.125), {0, 0, 0.75}, 1e-12, "Run, forever");
    // Inside the fade (2.5 to 3): at 2.75 half each, Walk at clip time 1.5 (its second time), Run at 0.5
    expectNear(translationAt(s, "m/mover", 2.75), 0.5 * glm::dvec3(1.5, 0, 0) + 0.5 * glm::dvec3(0, 0, 1.5), 1e-12, "fade");
}

TEST_F(ClipsTest, ABlendWeighsTheClips) {
    const SceneDesc half = load("gltf: {file: walker.gltf, animation: {blend: [{clip: Walk, weight: 1}, {clip: Run, weight: 1}]}}");
    expectNear(translationAt(half, "m/mover", 0.5), {0.25, 0, 0.75}, 1e-12, "50/50");
    EXPECT_NEAR(yAngleAt(half, "m/spin", 0.5), 22.5 * kDeg, 1e-12);  // half of Run's 45 degrees (Walk leaves it at rest)
    // 0.7 / 0.3 (any scale): the translations weighted, the rotation the normalised weighted sum
    const SceneDesc weighted = load("gltf: {file: walker.gltf, animation: {blend: [{clip: Walk, weight: 7}, {clip: 1, weight: 3}]}}");
    expectNear(translationAt(weighted, "m/mover", 0.5), 0.7 * glm::dvec3(0.5, 0, 0) + 0.3 * glm::dvec3(0, 0, 1.5), 1e-12, "70/30");
    const double half45 = 22.5 * kDeg;
    EXPECT_NEAR(yAngleAt(weighted, "m/spin", 0.5), 2 * std::atan2(0.3 * std::sin(half45), 0.7 + 0.3 * std::cos(half45)), 1e-12);
    // Weights near the largest double are a 50/50 blend too: no sum overflows to infinity
    const SceneDesc huge = load("gltf: {file: walker.gltf, animation: {blend: [{clip: Walk, weight: 1e308}, {clip: Run, weight: 1e308}]}}");
    expectNear(translationAt(huge, "m/mover", 0.5), {0.25, 0, 0.75}, 1e-12, "1e308 each");
    // Animated weights: Run's from 0 at frame 1 to 1 at frame 25 (1 s), Walk's 1 throughout
    const SceneDesc animated = load("gltf: {file: walker.gltf, animation: {blend: [Walk, {clip: Run, weight: {keys: [[1, 0], [25, 1]]}}]}}");
    expectNear(translationAt(animated, "m/mover", 0), {0, 0, 0}, 1e-12, "t=0");
    expectNear(translationAt(animated, "m/mover", 0.5), (glm::dvec3(0.5, 0, 0) + 0.5 * glm::dvec3(0, 0, 1.5)) / 1.5, 1e-12, "t=0.5");
}

TEST_F(ClipsTest, TheMixIsDeterministic) {
    const std::string model = "gltf: {file: walker.gltf, animation: [{clip: Walk}, {clip: Run, blend: 0.5}]}";
    const SceneDesc a = load(model), b = load(model);
    for (double t = -0.5; t < 3; t += 0.0625) {
        EXPECT_EQ(worldTransforms(a, t), worldTransforms(b, t)) << t;
        EXPECT_EQ(worldTransforms(a, t), worldTransforms(a, t)) << t;
    }
}

TEST_F(ClipsTest, BadListsAndBlendsAreLocated) {
    EXPECT_EQ(errorOf("gltf: {file: walker.gltf, animation: [Walk, Jog]}"),
              "scene.yaml:4:59: objects[0].gltf.animation[1]: " + (dir / "walker.gltf").string() + ": no animation 'Jog' (it has 'Walk', 'Run')");
    EXPECT_EQ(errorOf("gltf: {file: walker.gltf, animation: Jog}"),
              "scene.yaml:4:52: objects[0].gltf.animation: " + (dir / "walker.gltf").string() + ": no animation 'Jog' (it has 'Walk', 'Run')");
    EXPECT_EQ(errorOf("gltf: {file: walker.gltf, animation: {blend: [{clip: Walk, weight: -1}, Run]}}"),
              "scene.yaml:4:82: objects[0].gltf.animation.blend[0].weight: a clip's weight must be 0 or more, not -1");
    EXPECT_EQ(errorOf("gltf: {file: walker.gltf, animation: {blend: [{clip: Walk, weight: 0}, {clip: Run, weight: 0}]}}"),
              "scene.yaml:4:60: objects[0].gltf.animation.blend: the clips' weights sum to 0 at time 0 s: at least one must be above 0 at every time");
    EXPECT_EQ(errorOf("gltf: {file: walker.gltf, animation: [Walk, {clip: Run, blend: 1.5}]}"),
              "scene.yaml:4:78: objects[0].gltf.animation[1].blend: a 1.5 s cross-fade is longer than the clip it fades to (1 s)");
    EXPECT_EQ(errorOf("gltf: {file: walker.gltf, animation: [{clip: Walk, loop: true}, Run]}"),
              "scene.yaml:4:72: objects[0].gltf.animation[0].loop: a clip that loops forever must be the last of the list");
    EXPECT_EQ(errorOf("gltf: {file: walker.gltf, loop: true, animation: [Walk, Run]}"),
              "scene.yaml:4:47: objects[0].gltf.loop: with a list or blend of clips, give 'loop' to each clip");
}

TEST_F(ClipsTest, MorphWeightsMix) {
    // AnimatedMorphCube's weights at 2 s are (0.8055556362982228, 0.19444439350356665); blended half
    // with no animation (the default weights, 0)
    const SceneDesc s = load("gltf: {file: AnimatedMorphCube.glb, animation: {blend: [0, none]}}", kData + "/AnimatedMorphCube");
    const ObjectDesc* mesh = nullptr;
    for (const ObjectDesc& o : s.objects)
        if (o.deformer) mesh = &o;
    ASSERT_TRUE(mesh);
    const std::vector<double> w = morphWeights(*mesh->deformer, 2.0);
    ASSERT_EQ(w.size(), 2u);
    EXPECT_NEAR(w[0], 0.5 * 0.8055556362982228, 1e-6);
    EXPECT_NEAR(w[1], 0.5 * 0.19444439350356665, 1e-6);
    // The deformed vertices follow them (vertex 5's y: base and displacements from the file)
    const FrameSnapshot frame = evaluate(s, s.render.frameOfTime(2.0));
    const auto& deformed = frame.objects[std::size_t(mesh - s.objects.data())].deformed;
    ASSERT_TRUE(deformed);
    EXPECT_NEAR(deformed->positions[5].y, -0.01000000536441803 + w[0] * 0.018932528793811798 + w[1] * 0.019890835508704185, 1e-7);
}

TEST_F(ClipsTest, AssimpSkinsAndNodesMixToo) {
    // The knee turns 0 -> 90 degrees in 1 s; half of it blended with the rest pose at 1 s is the pose
    // at 0.5 s (45 degrees: nlerp at 50/50 is slerp)
    // So is a list of Bend twice with a 0.5 s fade, half way through the fade (67.5 and 22.5 degrees)
    test::writeSkinnedScene((dir / "bend.dae").string(), "collada");
    const SceneDesc blend = load("model: {file: bend.dae, animation: {blend: [Bend, none]}}");
    const SceneDesc list = load("model: {file: bend.dae, animation: [Bend, {clip: Bend, blend: 0.5}]}");
    for (const auto& [s, t] : {std::pair<const SceneDesc*, double>{&blend, 1.0}, {&list, 0.75}}) {
        const ObjectDesc& body = object(*s, "m/body#mesh");
        ASSERT_TRUE(body.deformer && body.deformer->skin);
        const std::vector<glm::dmat4> world = worldTransforms(*s, t);
        const DeformedMesh deformed = deformMesh(*body.deformer, world, t);
        for (std::size_t v = 0; v < deformed.positions.size(); ++v) {
            int written = 0;
            for (int k = 0; k < 4; ++k)
                if (glm::length(glm::dvec3(body.deformer->base->positions[v]) - test::kSkinVertices[k]) < 1e-6) written = k;
            expectNear(glm::dvec3(world[0] * glm::dvec4(glm::dvec3(deformed.positions[v]), 1)), test::skinnedVertexAt(written, 0.5), 1e-5, "vertex");
        }
    }
    // A placed clip of a model read through Assimp: offset 1, double speed
    const SceneDesc placed = load("model: {file: bend.dae, offset: 1, speed: 2}");
    const SceneDesc plain = load("model: bend.dae");
    EXPECT_EQ(worldTransforms(placed, 0.5), worldTransforms(plain, 0.0));
    for (double t : {1.25, 1.5}) {
        const auto a = worldTransforms(placed, t), b = worldTransforms(plain, 2 * (t - 1));
        for (std::size_t i = 0; i < a.size(); ++i)
            for (int c = 0; c < 4; ++c) expectNear(glm::dvec3(a[i][c]), glm::dvec3(b[i][c]), 1e-12, "object " + std::to_string(i));
    }
    // Its clips are listed, with the one that plays
    ASSERT_EQ(object(plain, "m").clips.size(), 1u);
    EXPECT_EQ(object(plain, "m").clips[0].name, "Bend");
    EXPECT_TRUE(object(plain, "m").clips[0].playing);
}

TEST(ClipMix, ClipTimes) {
    ClipMix mix;
    ClipLayer once, twice, forever;
    once.offset = 1, once.speed = 2;
    twice.repeats = 2;
    forever.repeats = 0, forever.offset = -0.25;
    mix.layers = {once, twice, forever};
    mix.lengths = {1, 0.5, 0.5};
    EXPECT_EQ(mix.clipTime(0, 0), 0);
    EXPECT_EQ(mix.clipTime(0, 1.25), 0.5);
    EXPECT_EQ(mix.clipTime(0, 5), 1);
    EXPECT_EQ(mix.clipTime(1, 0.75), 0.25);
    EXPECT_EQ(mix.clipTime(1, 1.5), 0.5);
    EXPECT_EQ(mix.clipTime(2, 100.0), 0.25);
}

TEST(ClipMix, RotationsAlignToOneHemisphere) {
    // Turns of 10 and 30 degrees about one axis, the second given as -q: half way is 20 degrees
    auto mix = std::make_shared<ClipMix>();
    mix->layers.resize(2);
    mix->lengths = {0, 0};
    ObjectClips clips;
    clips.mix = mix;
    clips.tracks.resize(2);
    const glm::dvec3 axis = glm::normalize(glm::dvec3(1, 2, 3));
    clips.tracks[0].orientation = anim::QuatChannel(glm::angleAxis(10 * kDeg, axis));
    clips.tracks[1].orientation = anim::QuatChannel(-glm::angleAxis(30 * kDeg, axis));
    const ClipPose pose = mixedPose(clips, 0);
    EXPECT_NEAR(std::fabs(glm::dot(pose.rotation, glm::angleAxis(20 * kDeg, axis))), 1, 1e-12);
    // Euler tracks and quaternion tracks mix alike: 30 degrees about X from either
    clips.tracks[0].orientation.reset();
    clips.tracks[0].rotation = anim::Vec3Channel(glm::dvec3(30, 0, 0));
    clips.tracks[1].orientation = anim::QuatChannel(glm::angleAxis(30 * kDeg, glm::dvec3(1, 0, 0)));
    EXPECT_NEAR(std::fabs(glm::dot(mixedPose(clips, 0).rotation, glm::angleAxis(30 * kDeg, glm::dvec3(1, 0, 0)))), 1, 1e-12);
}

}  // namespace
}  // namespace keyray::scene
