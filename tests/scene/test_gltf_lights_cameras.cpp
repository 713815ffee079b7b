// glTF lights (KHR_lights_punctual) and cameras: placed by their nodes' world transforms at every time
// (the node's animation, its parents, the model object's transform and clip), the spec's units turned into
// keyray's, spot cones, and `camera: {gltf: MODEL/NAME}`. Expected values are computed here from the
// file's numbers with glm, not with keyray's transform code.

#include <keyray/core/error.hpp>
#include <keyray/scene/channels.hpp>
#include <keyray/scene/loader.hpp>
#include <keyray/scene/snapshot.hpp>

#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <unistd.h>

namespace keyray::scene {
namespace {

namespace fs = std::filesystem;

// Key times 0 and 1 s; the lamp's translations (0,0,0) -> (2,0,0); the eye's rotations identity -> 90
// degrees about Y (x, y, z, w)
std::string animationBuffer() {
    const float s = float(std::sqrt(0.5));
    const float data[16] = {0, 1, 0, 0, 0, 2, 0, 0, 0, 0, 0, 1, 0, s, 0, s};
    return std::string(reinterpret_cast<const char*>(data), sizeof data);
}

// Rig (turned 90 degrees about Y, lifted 1) carries Lamp (a spot, animated translation, turned -90 about
// X: pointing down) and Eye (the perspective camera, animated rotation); Sun (directional) and Bulb (point)
// stand at the root; Side carries the orthographic camera
const char* kModel = R"({"asset": {"version": "2.0"}, "extensionsUsed": ["KHR_lights_punctual"],
  "extensions": {"KHR_lights_punctual": {"lights": [
    {"name": "Spot", "type": "spot", "color": [1, 0.5, 0.25], "intensity": 683, "spot": {"innerConeAngle": 0.2, "outerConeAngle": 0.4}},
    {"type": "directional", "intensity": 1366},
    {"name": "Bulb", "type": "point", "intensity": 68.3, "range": 10}]}},
  "cameras": [{"name": "Cam", "type": "perspective", "perspective": {"yfov": 0.7, "aspectRatio": 1.7777778, "znear": 0.1}},
              {"name": "Ortho", "type": "orthographic", "orthographic": {"xmag": 1, "ymag": 1, "znear": 0, "zfar": 10}}],
  "buffers": [{"uri": "m.bin", "byteLength": 64}],
  "bufferViews": [{"buffer": 0, "byteLength": 8}, {"buffer": 0, "byteOffset": 8, "byteLength": 24}, {"buffer": 0, "byteOffset": 32, "byteLength": 32}],
  "accessors": [{"bufferView": 0, "componentType": 5126, "count": 2, "type": "SCALAR", "min": [0], "max": [1]},
                {"bufferView": 1, "componentType": 5126, "count": 2, "type": "VEC3"},
                {"bufferView": 2, "componentType": 5126, "count": 2, "type": "VEC4"}],
  "nodes": [{"name": "Rig", "children": [1, 2], "translation": [0, 1, 0], "rotation": [0, 0.70710678118654752, 0, 0.70710678118654752]},
            {"name": "Lamp", "rotation": [-0.70710678118654752, 0, 0, 0.70710678118654752], "extensions": {"KHR_lights_punctual": {"light": 0}}},
            {"name": "Eye", "translation": [0, 0, 5], "camera": 0},
            {"name": "Sun", "rotation": [0.5, 0, 0, 0.86602540378443865], "extensions": {"KHR_lights_punctual": {"light": 1}}},
            {"name": "Bulb", "translation": [1, 2, 3], "extensions": {"KHR_lights_punctual": {"light": 2}}},
            {"name": "Side", "camera": 1}],
  "scenes": [{"nodes": [0, 3, 4, 5]}],
  "animations": [{"samplers": [{"input": 0, "output": 1}, {"input": 0, "output": 2}],
                  "channels": [{"sampler": 0, "target": {"node": 1, "path": "translation"}}, {"sampler": 1, "target": {"node": 2, "path": "rotation"}}]}]})";

class GltfLightsCameras : public ::testing::Test {
protected:
    void SetUp() override {
        dir_ = fs::temp_directory_path() / ("keyray-gltf-lights-" + std::to_string(getpid()));
        fs::create_directories(dir_ / "models");
        std::ofstream(dir_ / "models" / "m.bin", std::ios::binary) << animationBuffer();
    }
    void TearDown() override { fs::remove_all(dir_); }

    /// A scene of 24 fps importing \p json as object `m` (turned 30 degrees about Z, moved to (0, 0, -1),
    /// its clip played at double speed, and \p more keys) with \p camera as its camera section
    SceneDesc load(const std::string& camera, const std::string& json = kModel, const std::string& more = "") {
        std::ofstream(dir_ / "models" / "m.gltf") << json;
        return parseScene("keyray: 1\nrender: {resolution: [64, 36], frames: [1, 25], fps: 24}\nobjects:\n"
                          "  - {name: m, position: [0, 0, -1], rotation: [0, 0, 30], gltf: {file: models/m.gltf, speed: 2}" + more + "}\n" +
                              camera,
                          "scene.yaml", dir_.string());
    }
    std::string error(const std::string& camera, const std::string& json = kModel) {
        try {
            load(camera, json);
        } catch (const Error& e) {
            EXPECT_EQ(e.kind(), ErrorKind::Data) << e.what();
            return e.what();
        }
        return "(no error)";
    }
    std::string modelPath() const { return (dir_ / "models" / "m.gltf").string(); }
    fs::path dir_;
};

// The model object's transform, then the Rig node's: world from Rig
glm::dmat4 worldFromRig() {
    const glm::dmat4 object = glm::translate(glm::dmat4(1), glm::dvec3(0, 0, -1)) * glm::rotate(glm::dmat4(1), glm::radians(30.0), glm::dvec3(0, 0, 1));
    return object * glm::translate(glm::dmat4(1), glm::dvec3(0, 1, 0)) * glm::rotate(glm::dmat4(1), glm::radians(90.0), glm::dvec3(0, 1, 0));
}

/// Clip time at scene time t: speed 2, held after its last key (1 s)
double clipTime(double t) { return std::min(2 * t, 1.0); }

void expectNear(const glm::dvec3& got, const glm::dvec3& want, double tolerance, const std::string& what) {
    EXPECT_NEAR(got.x, want.x, tolerance) << what;
    EXPECT_NEAR(got.y, want.y, tolerance) << what;
    EXPECT_NEAR(got.z, want.z, tolerance) << what;
}

TEST_F(GltfLightsCameras, LightsFollowTheirNodesAtEveryTime) {
    const SceneDesc s = load("");
    ASSERT_EQ(s.lights.size(), 3u);
    EXPECT_EQ(s.lights[0].name, "m/Lamp");
    EXPECT_EQ(s.lights[1].name, "m/Sun");
    EXPECT_EQ(s.lights[2].name, "m/Bulb");
    for (double frame : {1.0, 4.0, 7.0, 13.0, 25.0}) {
        const double t = (frame - 1) / 24, u = clipTime(t);
        const FrameSnapshot f = evaluate(s, frame);
        const std::string at = "frame " + std::to_string(frame);
        // Lamp: at (2u, 0, 0) in Rig, pointing down Rig's -Y (its -Z turned -90 degrees about X)
        const glm::dmat4 lamp = worldFromRig() * glm::translate(glm::dmat4(1), glm::dvec3(2 * u, 0, 0));
        const auto& spot = std::get<lights::Spot::State>(f.lights[0]);
        expectNear(spot.position, glm::dvec3(lamp * glm::dvec4(0, 0, 0, 1)), 1e-9, at);
        expectNear(spot.direction, glm::normalize(glm::dvec3(lamp * glm::dvec4(0, -1, 0, 0))), 1e-9, at);
        // Sun: -Z turned 60 degrees about X, then the object's 30 about Z
        const glm::dmat4 object = glm::rotate(glm::dmat4(1), glm::radians(30.0), glm::dvec3(0, 0, 1));
        const glm::dvec3 sunDirection = glm::dvec3(object * glm::dvec4(0, std::sin(glm::radians(60.0)), -std::cos(glm::radians(60.0)), 0));
        expectNear(std::get<lights::Directional::State>(f.lights[1]).direction, sunDirection, 1e-9, at);
        const glm::dmat4 bulb = glm::translate(glm::dmat4(1), glm::dvec3(0, 0, -1)) * object;
        expectNear(std::get<lights::Point::State>(f.lights[2]).position, glm::dvec3(bulb * glm::dvec4(1, 2, 3, 1)), 1e-9, at);
    }
    // validate --channels: the lamp's world position, animated
    for (const NamedChannel& c : listChannels(s))
        if (c.name == "lights.m/Lamp.world_position") {
            EXPECT_TRUE(c.animated);
            const std::vector<double> p = c.evaluate(0.25);
            expectNear(glm::dvec3(p[0], p[1], p[2]), glm::dvec3(worldFromRig() * glm::dvec4(2 * clipTime(0.25), 0, 0, 1)), 1e-9, "channel");
            return;
        }
    ADD_FAILURE() << "no channel lights.m/Lamp.world_position";
}

TEST_F(GltfLightsCameras, IntensitiesInCandelaAndLuxBecomeWattsAt683LumensPerWatt) {
    const SceneDesc s = load("");
    const FrameSnapshot f = evaluate(s, 1);
    const auto& spot = std::get<lights::Spot::State>(f.lights[0]);
    expectNear(spot.radiance, glm::dvec3(1, 0.5, 0.25), 1e-12, "spot: 683 cd = 1 W/sr, times its colour");
    expectNear(std::get<lights::Directional::State>(f.lights[1]).radiance, glm::dvec3(2), 1e-12, "sun: 1366 lux = 2 W/m^2, white by default");
    expectNear(std::get<lights::Point::State>(f.lights[2]).radiance, glm::dvec3(0.1), 1e-12, "bulb: 68.3 cd = 0.1 W/sr");
    // The range is ignored, with one warning naming the light
    ASSERT_EQ(s.warnings.size(), 1u);
    EXPECT_EQ(s.warnings[0], modelPath() + ": KHR_lights_punctual: the range of lights[2] ('Bulb') is ignored (keyray's point and spot lights fall off "
                                           "as 1/d^2 with no cut-off)");
}

TEST_F(GltfLightsCameras, LightsOfAHiddenModelAreDark) {
    const SceneDesc s = load("", kModel, ", visible: {keys: [[1, true], [3, false]]}");
    const FrameSnapshot shown = evaluate(s, 2), hidden = evaluate(s, 3);
    for (std::size_t i = 0; i < 3; ++i) {
        const auto radiance = [i](const FrameSnapshot& f) { return std::visit([](const auto& state) { return state.radiance; }, f.lights[i]); };
        EXPECT_GT(radiance(shown).x, 0) << i;
        EXPECT_EQ(radiance(hidden), glm::dvec3(0)) << i;
    }
}

TEST_F(GltfLightsCameras, SpotConeTakesTheOuterAngleAndBlendsToTheInner) {
    const SceneDesc s = load("");
    const auto& desc = std::get<lights::Spot>(s.lights[0].kind);
    EXPECT_NEAR(desc.angle.value(0), glm::degrees(0.4), 1e-12);
    EXPECT_NEAR(desc.blend.value(0), 0.5, 1e-12);  // 1 - inner / outer
    const FrameSnapshot f = evaluate(s, 1);
    const auto& spot = std::get<lights::Spot::State>(f.lights[0]);
    EXPECT_NEAR(spot.cosOuter, std::cos(0.4), 1e-12);
    EXPECT_NEAR(spot.cosInner, std::cos(0.2), 1e-12);
    // A spot with no cone of its own: the spec's defaults, 0 and pi/4
    std::string json = kModel;
    const std::string cone = R"("spot": {"innerConeAngle": 0.2, "outerConeAngle": 0.4})";
    json.replace(json.find(cone), cone.size(), R"("spot": {})");
    const SceneDesc d = load("", json);
    const auto& defaults = std::get<lights::Spot>(d.lights[0].kind);
    EXPECT_NEAR(defaults.angle.value(0), 45, 1e-9);
    EXPECT_NEAR(defaults.blend.value(0), 1, 1e-12);
}

TEST_F(GltfLightsCameras, CameraFollowsItsNodeWithTheFilesVerticalFov) {
    for (const char* name : {"Cam", "Eye", "0"}) {  // the camera's name, its node's, its index
        const SceneDesc s = load(std::string("camera: {gltf: m/") + name + "}\n");
        EXPECT_EQ(s.camera.rig, CameraRig::Gltf);
        EXPECT_TRUE(s.warnings.size() == 1) << "only the range warning: the aspect ratio matches 64 x 36";
        for (double frame : {1.0, 5.0, 9.0, 13.0, 20.0}) {
            const double t = (frame - 1) / 24, u = clipTime(t);
            const glm::dmat4 eye = worldFromRig() * glm::translate(glm::dmat4(1), glm::dvec3(0, 0, 5)) *
                                   glm::rotate(glm::dmat4(1), glm::radians(90.0 * u), glm::dvec3(0, 1, 0));
            const CameraState c = evaluate(s, frame).camera;
            const std::string at = std::string(name) + " frame " + std::to_string(frame);
            expectNear(c.position, glm::dvec3(eye[3]), 1e-6, at);
            expectNear(c.forward, -glm::normalize(glm::dvec3(eye[2])), 1e-6, at);
            expectNear(c.up, glm::normalize(glm::dvec3(eye[1])), 1e-6, at);
            EXPECT_NEAR(c.fovDegrees, glm::degrees(0.7), 1e-12);
        }
    }
}

TEST_F(GltfLightsCameras, CameraSettingsCombineAndAnAspectMismatchWarns) {
    // fov overrides the file's; depth of field needs a focus distance (there is no look-at point)
    const SceneDesc s = load("camera: {gltf: m/Cam, fov: 20, lens_radius: 0.1, focus_distance: 4}\n");
    const CameraState c = evaluate(s, 1).camera;
    EXPECT_DOUBLE_EQ(c.fovDegrees, 20);
    EXPECT_DOUBLE_EQ(c.lensRadius, 0.1);
    EXPECT_DOUBLE_EQ(c.focusDistance, 4);
    EXPECT_EQ(error("camera: {gltf: m/Cam, aperture: 2, focal_length: 50}\n"),
              "scene.yaml:5:33: camera.aperture: a glTF camera has no look-at point to focus on: give 'focus' or 'focus_distance'");
    EXPECT_EQ(error("camera: {gltf: m/Cam, position: [0, 0, 0]}\n"), "scene.yaml:5:33: camera.position: a glTF camera is placed by its node: give no 'position'");
    std::string square = kModel;
    square.replace(square.find("1.7777778"), 9, "1");
    const SceneDesc w = load("camera: {gltf: m/Cam}\n", square);
    ASSERT_EQ(w.warnings.size(), 2u);
    EXPECT_EQ(w.warnings[1], "scene.yaml:5:16: camera.gltf: camera 'Cam' of 'm' has aspect ratio 1, the render 64x36 has 1.77778: its vertical field of view is kept");
}

TEST_F(GltfLightsCameras, CameraErrorsNameWhatExists) {
    EXPECT_EQ(error("camera: {gltf: m/Nope}\n"), "scene.yaml:5:16: camera.gltf: no camera 'Nope' in 'm' (it has 'Cam' on 'm/Eye', 'Ortho' on 'm/Side')");
    EXPECT_EQ(error("camera: {gltf: m/Ortho}\n"), "scene.yaml:5:16: camera.gltf: camera 'Ortho' of 'm' is orthographic: keyray's camera is a perspective one");
    EXPECT_EQ(error("camera: {gltf: q/Cam}\n"), "scene.yaml:5:16: camera.gltf: expected MODEL/CAMERA, MODEL an object with a model file (the scene has 'm')");
}

TEST_F(GltfLightsCameras, BadLightsAreLocated) {
    const std::string prefix = "scene.yaml:4:5: objects[0].gltf: " + modelPath() + ": ";
    std::string index = kModel;
    index.replace(index.find(R"({"light": 2})"), 12, R"({"light": 3})");
    EXPECT_EQ(error("", index), prefix + "nodes[4].extensions.KHR_lights_punctual.light: light 3 does not exist (the file has 3)");
    std::string type = kModel;
    type.replace(type.find(R"("type": "point")"), 15, R"("type": "area")");
    EXPECT_EQ(error("", type), prefix + "extensions.KHR_lights_punctual.lights[2].type: 'area' is not a punctual light type (expected directional, point or spot)");
    std::string cone = kModel;
    cone.replace(cone.find("\"innerConeAngle\": 0.2"), 21, "\"innerConeAngle\": 0.5");
    EXPECT_EQ(error("", cone), prefix + "extensions.KHR_lights_punctual.lights[0].spot: expected 0 <= innerConeAngle < outerConeAngle <= pi/2, got 0.5 and 0.4");
    std::string negative = kModel;
    negative.replace(negative.find("\"intensity\": 1366"), 17, "\"intensity\": -1");
    EXPECT_EQ(error("", negative), prefix + "extensions.KHR_lights_punctual.lights[1].intensity: expected a number >= 0");
}

}  // namespace
}  // namespace keyray::scene
