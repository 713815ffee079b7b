// The map environment's section of the scene file: its settings, and its errors with their locations
// and kinds (a missing image is MissingInput, exit 66; a bad value is Data, exit 65).

#include <keyray/core/error.hpp>
#include <keyray/scene/loader.hpp>
#include <keyray/scene/snapshot.hpp>

#include <gtest/gtest.h>

#include <string>

namespace keyray::scene {
namespace {

const std::string kHdri = std::string(KEYRAY_SOURCE_DIR) + "/scenes/hdri";

SceneDesc withEnvironment(const std::string& environment) {
    return parseScene("keyray: 1\nrender: {frames: [1, 25]}\nenvironment: " + environment + "\n", "scene.yaml", kHdri);
}

/// The error \p environment gives, as "KIND: message".
std::string errorOf(const std::string& environment) {
    try {
        withEnvironment(environment);
    } catch (const Error& e) {
        return (e.kind() == ErrorKind::MissingInput ? "missing: " : e.kind() == ErrorKind::Data ? "data: " : "other: ") + std::string(e.what());
    }
    return "no error";
}

TEST(EnvironmentMapLoader, ReadsEverySetting) {
    const SceneDesc s = withEnvironment(
        "{type: map, file: sunset.exr, rotation: {keys: [[1, 0], [25, 90]]}, intensity: 2, background: [0.1, 0.2, 0.3], sampling: uniform}");
    const auto& map = std::get<environments::Map>(s.environment.kind);
    EXPECT_EQ(map.file, kHdri + "/sunset.exr");
    EXPECT_FALSE(map.backgroundIsMap);
    EXPECT_EQ(map.sampling, environments::MapSampling::Uniform);
    const auto state = std::get<environments::Map::State>(evaluate(s, 25).environment);
    EXPECT_NEAR(state.rotation, 3.14159265f / 2, 1e-6f);
    EXPECT_FLOAT_EQ(state.intensity, 2);
    EXPECT_EQ(state.backgroundColor, glm::vec3(0.1f, 0.2f, 0.3f));
    EXPECT_NEAR(std::get<environments::Map::State>(evaluate(s, 13).environment).rotation, 3.14159265f / 4, 1e-6f);
}

TEST(EnvironmentMapLoader, DefaultsShowTheMapAndImportanceSampleIt) {
    const SceneDesc s = withEnvironment("{type: map, file: studio.exr}");
    const auto& map = std::get<environments::Map>(s.environment.kind);
    EXPECT_TRUE(map.backgroundIsMap);
    EXPECT_EQ(map.sampling, environments::MapSampling::Importance);
    EXPECT_FALSE(std::get<environments::Map>(withEnvironment("{type: map, file: studio.exr, background: false}").environment.kind).backgroundIsMap);
    EXPECT_TRUE(std::get<environments::Map>(withEnvironment("{type: map, file: studio.exr, background: true}").environment.kind).backgroundIsMap);
}

TEST(EnvironmentMapLoader, ErrorsAreLocated) {
    EXPECT_EQ(errorOf("{type: map, file: nowhere.exr}"), "missing: scene.yaml:3:32: environment.file: " + kHdri + "/nowhere.exr: no such file");
    EXPECT_EQ(errorOf("{type: map, file: .}"), "missing: scene.yaml:3:32: environment.file: " + kHdri + "/: not a file");
    EXPECT_EQ(errorOf("{type: map}"), "data: scene.yaml:3:14: environment: missing required key 'file'");
    EXPECT_EQ(errorOf("{type: map, file: sunset.exr, sampling: cosine}"),
              "data: scene.yaml:3:54: environment.sampling: unknown sampling 'cosine'; expected one of importance, uniform");
    EXPECT_EQ(errorOf("{type: map, file: sunset.exr, background: maybe}"),
              "data: scene.yaml:3:56: environment.background: expected true or false, got maybe");
    EXPECT_EQ(errorOf("{type: map, file: sunset.exr, background: [1, 2]}"),
              "data: scene.yaml:3:56: environment.background: expected a list of 3 numbers, got 2");
    EXPECT_EQ(errorOf("{type: map, file: sunset.exr, rotation: [1, 2]}"),
              "data: scene.yaml:3:54: environment.rotation: expected a number, got a list of 2");
    EXPECT_EQ(errorOf("{type: gradient, top: [1, 1, 1], bottom: [0, 0, 0], file: sunset.exr}"),
              "data: scene.yaml:3:66: environment: unknown key 'file'");
}

}  // namespace
}  // namespace keyray::scene
