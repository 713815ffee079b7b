// A glTF file's light and camera in a render: a KHR_lights_punctual point light of 683 x I candela, seen
// through the file's camera, gives the image of a keyray point light of I W/sr seen through the same
// camera written in YAML (same pose, the file's yfov as fov).

#include <keyray/render/renderer.hpp>
#include <keyray/scene/loader.hpp>

#include <gtest/gtest.h>

#include <glm/trigonometric.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

namespace keyray::render {
namespace {

namespace fs = std::filesystem;

// The light 3 above the floor, turned and moved by its parent's animation (constant here: one key), and
// the camera 4 back and 1 up, looking down -Z at a slight downward tilt (10 degrees about X)
const char* kFile = R"({"asset": {"version": "2.0"}, "extensionsUsed": ["KHR_lights_punctual"],
  "extensions": {"KHR_lights_punctual": {"lights": [{"type": "point", "color": [1, 0.8, 0.6], "intensity": 1366}]}},
  "cameras": [{"type": "perspective", "perspective": {"yfov": 0.9, "znear": 0.05}}],
  "nodes": [{"name": "Holder", "translation": [0.5, 3, 0], "children": [1]},
            {"name": "Bulb", "translation": [0, 0, -1], "extensions": {"KHR_lights_punctual": {"light": 0}}},
            {"name": "Eye", "translation": [0, 1, 4], "rotation": [-0.087155742747658166, 0, 0, 0.99619469809174553], "camera": 0}]})";

const char* kFloor = "  - {name: floor, shape: {type: plane, size: [8, 8]}, material: {color: [0.8, 0.8, 0.8]}}\n"
                     "  - {name: ball, shape: {type: sphere, radius: 0.5}, position: [0, 0.5, -1], material: {color: [0.5, 0.7, 0.9]}}\n";

Film render(const scene::SceneDesc& scene) {
    RenderSettingsOverride settings;
    settings.embreeIsa = "sse4.2";
    Renderer renderer(scene, settings);
    FrameStats stats;
    return renderer.render(1, stats);
}

TEST(GltfLights, PointLightAndCameraRenderAsTheirKeyrayEquivalents) {
    const fs::path dir = fs::temp_directory_path() / ("keyray-gltf-light-render-" + std::to_string(getpid()));
    fs::create_directories(dir);
    std::ofstream(dir / "lamp.gltf") << kFile;
    const std::string header = "keyray: 1\nrender: {resolution: [48, 27], spp: 4, max_bounces: 2}\n";
    const scene::SceneDesc gltf = scene::parseScene(header + "camera: {gltf: lamp/Eye}\nobjects:\n  - {name: lamp, gltf: lamp.gltf}\n" + kFloor,
                                                    "gltf.yaml", dir.string());
    const double tilt = glm::radians(10.0);
    const std::string lookAt = "[0, " + std::to_string(1 - std::sin(tilt)) + ", " + std::to_string(4 - std::cos(tilt)) + "]";
    const scene::SceneDesc yaml = scene::parseScene(header + "camera: {position: [0, 1, 4], look_at: " + lookAt + ", fov: " +
                                                        std::to_string(glm::degrees(0.9)) + "}\n" +
                                                        "lights:\n  - {type: point, position: [0.5, 3, -1], color: [1, 0.8, 0.6], intensity: 2}\n"
                                                        "objects:\n" + kFloor,
                                                    "yaml.yaml", dir.string());
    fs::remove_all(dir);
    ASSERT_EQ(gltf.lights.size(), 1u);
    const Film a = render(gltf), b = render(yaml);
    double sumA = 0, sumB = 0, largest = 0;
    for (int y = 0; y < a.height(); ++y)
        for (int x = 0; x < a.width(); ++x) {
            const glm::vec3 pa = a.at(x, y).meanRadiance(), pb = b.at(x, y).meanRadiance();
            for (int c = 0; c < 3; ++c) {
                sumA += pa[c];
                sumB += pb[c];
                largest = std::max(largest, double(std::fabs(pa[c] - pb[c])));
            }
        }
    EXPECT_GT(sumA, 1.0) << "the glTF light lights the floor";
    // The same samples see the same light: the images agree to float rounding of the transforms (the
    // look-at point's 6 digits), far inside the noise of 4 samples
    EXPECT_NEAR(sumA / sumB, 1.0, 1e-3);
    EXPECT_LT(largest, 0.02);
}

}  // namespace
}  // namespace keyray::render
