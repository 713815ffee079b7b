// Loading good scenes: every section, channels against the spline module, key forms, colours,
// parenting, and the example scenes of scenes/.

#include <keyray/core/error.hpp>
#include <keyray/core/text.hpp>
#include <keyray/scene/channels.hpp>
#include <keyray/scene/loader.hpp>
#include <keyray/scene/snapshot.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

namespace keyray::scene {
namespace {

SceneDesc parse(const std::string& text) { return parseScene(text, "scene.yaml", "/scenes"); }

TEST(Loader, DefaultsForAMinimalScene) {
    const SceneDesc s = parse("keyray: 1\n");
    EXPECT_EQ(s.render.width, 640);
    EXPECT_EQ(s.render.height, 360);
    EXPECT_EQ(s.render.firstFrame, 1);
    EXPECT_EQ(s.render.lastFrame, 1);
    EXPECT_EQ(s.render.output, "output/scene/frame_####.png");
    EXPECT_TRUE(s.objects.empty());
}

TEST(Loader, RenderSection) {
    const SceneDesc s = parse(R"(keyray: 1
render: {resolution: [320, 180], frames: [10, 20], fps: 30, spp: 4, max_bounces: 2, seed: 7, loop: true,
         output: ../out/f_##.exr, filter: box, exposure: -1}
)");
    EXPECT_EQ(s.render.width, 320);
    EXPECT_EQ(s.render.firstFrame, 10);
    EXPECT_EQ(s.render.lastFrame, 20);
    EXPECT_EQ(s.render.fps, 30);
    EXPECT_EQ(s.render.spp, 4);
    EXPECT_EQ(s.render.maxBounces, 2);
    EXPECT_EQ(s.render.seed, 7u);
    EXPECT_TRUE(s.render.loop);
    EXPECT_EQ(s.render.output, "/out/f_##.exr");
    EXPECT_EQ(s.render.filter, PixelFilter::Box);
    EXPECT_EQ(s.render.exposure, -1);
    EXPECT_DOUBLE_EQ(s.render.timeOfFrame(13), 0.1);
}

TEST(Loader, ViewTransformLookAndDenoise) {
    const SceneDesc s = parse("keyray: 1\nrender: {view: filmic, look: low-contrast, denoise: true}\n");
    EXPECT_EQ(s.render.view, ViewTransform::Filmic);
    EXPECT_EQ(s.render.look, Look::LowContrast);
    EXPECT_TRUE(s.render.denoise);
    const SceneDesc defaults = parse("keyray: 1\n");
    EXPECT_EQ(defaults.render.view, ViewTransform::Standard);
    EXPECT_EQ(defaults.render.look, Look::None);
    EXPECT_FALSE(defaults.render.denoise);
}

TEST(Loader, ResolutionAsTheCommandLineWritesIt) {
    // WIDTHxHEIGHT, as --resolution takes it, read by the same parser (keyray::parseWidthHeight)
    const SceneDesc s = parse("keyray: 1\nrender: {resolution: 480x270, frames: 7}\n");
    EXPECT_EQ(s.render.width, 480);
    EXPECT_EQ(s.render.height, 270);
    EXPECT_EQ(s.render.firstFrame, 7);
    EXPECT_EQ(s.render.lastFrame, 7);
    EXPECT_EQ(parseWidthHeight("480x270"), std::make_optional(std::pair<int, int>(480, 270)));
    for (const char* bad : {"480X270", "480x", "x270", "480x270x2", " 480x270", "480 x 270", "123456x1", "-4x3", ""})
        EXPECT_FALSE(parseWidthHeight(bad)) << bad;
}

TEST(Loader, ChannelsMatchTheSplineModule) {
    // Frames 1..25 at 24 fps: frame f is at (f - 1) / 24 s
    const SceneDesc s = parse(R"(keyray: 1
render: {frames: [1, 25], fps: 24}
objects:
  - name: ball
    shape: {type: sphere}
    position:
      interpolation: catmull-rom
      extrapolate: [linear, cycle]
      keys: [[1, [0, 0, 0]], [7, [1, 2, 3]], {frame: 13.5, value: [2, 0, 1], interpolation: step}, {time: 1, value: [0, 0, 5]}]
)");
    std::vector<anim::Key<glm::dvec3>> keys(4);
    keys[0] = {0.0, {0, 0, 0}, {}, {}, {}, {}, {}};
    keys[1] = {6.0 / 24, {1, 2, 3}, {}, {}, {}, {}, {}};
    keys[2] = {12.5 / 24, {2, 0, 1}, anim::Interpolation::Step, {}, {}, {}, {}};
    keys[3] = {1.0, {0, 0, 5}, {}, {}, {}, {}, {}};
    const Vec3Channel expected(keys, {anim::Interpolation::CatmullRom, anim::Extrapolation::Linear, anim::Extrapolation::Cycle});
    for (double t = -0.5; t < 2.5; t += 0.01)
        for (int c = 0; c < 3; ++c) EXPECT_EQ(s.objects[0].position.value(t)[c], expected.value(t)[c]) << t;
}

TEST(Loader, HermiteTangentsPerFrameArePerSecondTimesFps) {
    const SceneDesc s = parse(R"(keyray: 1
render: {frames: [1, 49], fps: 24}
camera:
  fov: {interpolation: hermite, keys: [{frame: 1, value: 40, tangent: 0.5}, {time: 2, value: 60, in_tangent: -3, out_tangent: 1}]}
)");
    const auto& keys = s.camera.fov.keys();
    EXPECT_DOUBLE_EQ(*keys[0].outTangent, 12.0);  // 0.5 per frame at 24 fps
    EXPECT_DOUBLE_EQ(*keys[1].inTangent, -3.0);   // time keys: per second already
    EXPECT_DOUBLE_EQ(*keys[1].outTangent, 1.0);
    EXPECT_NEAR(s.camera.fov.sample(0).derivative, 12.0, 1e-12);
}

TEST(Loader, BezierHandlesAndJumps) {
    const SceneDesc s = parse(R"(keyray: 1
render: {frames: [0, 10], fps: 1}
lights:
  - name: key
    type: point
    intensity:
      interpolation: bezier
      keys: [{frame: 0, value: 1, handle_out: 4}, {frame: 4, value: 2, handle_in: 0}, [4, 10], [10, 0]]
)");
    const ScalarChannel& c = std::visit([](const auto& k) -> const ScalarChannel& { return k.intensity; }, s.lights[0].kind);
    EXPECT_NEAR(c.value(2), 0.125 * 1 + 0.375 * 4 + 0.375 * 0 + 0.125 * 2, 1e-12);
    EXPECT_EQ(c.value(4), 10);
    EXPECT_NEAR(c.value(4 - 1e-9), 2, 1e-6);
}

TEST(Loader, ColoursLinearAndHexSrgb) {
    const SceneDesc s = parse(R"(keyray: 1
materials:
  a: {color: "#ff8800"}
  b: {color: [0.25, 0.5, 1]}
  c: {color: "#fff"}
)");
    const glm::dvec3 a = s.materials[0].color()->value(0);
    EXPECT_DOUBLE_EQ(a.r, 1.0);
    EXPECT_NEAR(a.g, std::pow((0x88 / 255.0 + 0.055) / 1.055, 2.4), 1e-15);
    EXPECT_DOUBLE_EQ(a.b, 0.0);
    EXPECT_EQ(s.materials[1].color()->value(0), glm::dvec3(0.25, 0.5, 1));
    EXPECT_EQ(s.materials[2].color()->value(0), glm::dvec3(1));
}

TEST(Loader, MaterialsNamedInlineAndOverridden) {
    const SceneDesc s = parse(R"(keyray: 1
materials:
  chrome: {type: metal, color: [0.9, 0.9, 0.9], roughness: 0.1}
objects:
  - {name: a, shape: {type: sphere}, material: chrome}
  - {name: b, shape: {type: box, size: [1, 2, 3]}, material: {type: glass, ior: 1.33}}
  - {name: c, shape: {type: disk, radius: 2}, material: chrome, color: [1, 0, 0]}
  - {name: d, shape: {type: cylinder, radius: 0.2, height: 3}, material: {type: emissive, color: [1, 1, 1], intensity: 5}}
  - {name: e, shape: {type: quad, size: [2, 3]}}
)");
    ASSERT_TRUE(s.objects[0].material.as<materials::Metal>());
    EXPECT_EQ(s.objects[0].material.as<materials::Metal>()->roughness.value(0), 0.1);
    ASSERT_TRUE(s.objects[1].material.as<materials::Glass>());
    EXPECT_EQ(s.objects[1].material.as<materials::Glass>()->ior.value(0), 1.33);
    EXPECT_EQ(s.objects[1].shape.as<shapes::Box>()->size, glm::dvec3(1, 2, 3));
    EXPECT_TRUE(s.objects[2].material.as<materials::Metal>());
    EXPECT_EQ(s.objects[2].material.color()->value(0), glm::dvec3(1, 0, 0));
    EXPECT_EQ(s.objects[0].material.color()->value(0), glm::dvec3(0.9));  // the named material is untouched
    ASSERT_TRUE(s.objects[3].material.as<materials::Emissive>());
    EXPECT_EQ(s.objects[3].material.as<materials::Emissive>()->intensity.value(0), 5);
    EXPECT_EQ(s.objects[4].shape.as<shapes::Quad>()->size, glm::dvec3(2, 1, 3));
    EXPECT_TRUE(s.objects[4].material.as<materials::Diffuse>());
}

TEST(Loader, LightsOfEveryType) {
    const SceneDesc s = parse(R"(keyray: 1
lights:
  - {name: p, type: point, position: [1, 2, 3], intensity: 10}
  - {name: s, type: spot, position: [0, 5, 0], target: [0, 0, 0], angle: 25, blend: 0.2}
  - {name: d, type: directional, direction: [0, -1, 1], color: [1, 0.9, 0.8], intensity: 2}
  - {name: q, type: quad, position: [0, 4, 0], size: [2, 1], direction: [0, -1, 0]}
  - {name: b, type: sphere, position: [2, 2, 2], radius: 0.25}
)");
    ASSERT_EQ(s.lights.size(), 5u);
    ASSERT_TRUE(s.lights[1].as<lights::Spot>());
    EXPECT_TRUE(s.lights[1].as<lights::Spot>()->target);
    ASSERT_TRUE(s.lights[3].as<lights::Quad>());
    EXPECT_EQ(s.lights[3].as<lights::Quad>()->size.value(0), glm::dvec2(2, 1));
    ASSERT_TRUE(s.lights[4].as<lights::Sphere>());
    EXPECT_EQ(s.lights[4].as<lights::Sphere>()->radius.value(0), 0.25);
    const FrameSnapshot f = evaluate(s, 1);
    EXPECT_NEAR(std::get<lights::Directional::State>(f.lights[2]).direction.y, -std::sqrt(0.5), 1e-12);
    const auto& spot = std::get<lights::Spot::State>(f.lights[1]);
    EXPECT_NEAR(spot.cosOuter, std::cos(glm::radians(25.0)), 1e-12);
    EXPECT_NEAR(spot.cosInner, std::cos(glm::radians(20.0)), 1e-12);
    EXPECT_EQ(std::get<lights::Point::State>(f.lights[0]).radiance, glm::dvec3(10));
}

TEST(Loader, EnvironmentGradient) {
    const SceneDesc s = parse(R"(keyray: 1
environment: {type: gradient, top: [0.2, 0.4, 1], bottom: [0.1, 0.1, 0.1], intensity: 2}
)");
    const FrameSnapshot f = evaluate(s, 1);
    ASSERT_TRUE(std::holds_alternative<environments::Gradient::State>(f.environment));
    EXPECT_EQ(std::get<environments::Gradient::State>(f.environment).top, glm::dvec3(0.4, 0.8, 2));
}

TEST(Loader, ParentsMayComeAfterChildrenAndCameraFollowsAnObject) {
    const SceneDesc s = parse(R"(keyray: 1
render: {frames: [1, 2], fps: 1}
camera: {position: [0, 0, -5], look_at: moon}
objects:
  - {name: moon, shape: {type: sphere}, parent: planet, position: [2, 0, 0]}
  - {name: planet, shape: {type: sphere}, position: [0, 1, 0], rotation: {keys: [[1, [0, 0, 0]], [2, [0, 90, 0]]]}}
)");
    EXPECT_EQ(s.objects[0].parent, 1);
    EXPECT_EQ(s.camera.lookAtObject, 0);
    const auto channels = listChannels(s);
    const auto world = std::find_if(channels.begin(), channels.end(), [](auto& c) { return c.name == "objects.moon.world_position"; });
    ASSERT_NE(world, channels.end());
    const auto p = world->evaluate(1.0);  // frame 2: the planet turned 90 degrees about Y
    EXPECT_NEAR(p[0], 0, 1e-12);
    EXPECT_NEAR(p[1], 1, 1e-12);
    EXPECT_NEAR(p[2], -2, 1e-12);
}

TEST(Loader, OrientationQuaternionsAndVisibility) {
    const SceneDesc s = parse(R"(keyray: 1
render: {frames: [1, 3], fps: 1}
objects:
  - name: a
    shape: {type: box}
    orientation: {keys: [[1, [1, 0, 0, 0]], [3, [0, 0, 1, 0]]]}
    visible: {keys: [[1, true], [2, false], [3, 1]]}
    scale: [1, 2, 3]
)");
    ASSERT_TRUE(s.objects[0].orientation);
    const glm::dquat half = s.objects[0].orientation->value(1.0);
    EXPECT_NEAR(half.w, std::sqrt(0.5), 1e-12);
    EXPECT_NEAR(half.y, std::sqrt(0.5), 1e-12);
    EXPECT_TRUE(evaluate(s, 1).objects[0].visible);
    EXPECT_FALSE(evaluate(s, 2.5).objects[0].visible);
    EXPECT_TRUE(evaluate(s, 3).objects[0].visible);
    EXPECT_EQ(s.objects[0].scale.value(0), glm::dvec3(1, 2, 3));
}

TEST(Loader, AnchorsAndAliasesAreFollowed) {
    const SceneDesc s = parse(R"(keyray: 1
materials:
  base: &base {type: diffuse, color: [0.5, 0.5, 0.5]}
objects:
  - {name: a, shape: &ball {type: sphere, radius: 2}, material: *base}
  - {name: b, shape: *ball}
)");
    ASSERT_TRUE(s.objects[1].shape.as<shapes::Sphere>());
    EXPECT_EQ(s.objects[1].shape.as<shapes::Sphere>()->radius, 2);
    EXPECT_EQ(s.objects[0].material.color()->value(0), glm::dvec3(0.5));
}

TEST(Loader, EveryExampleSceneValidates) {
    int count = 0;
    for (const auto& entry : std::filesystem::recursive_directory_iterator(std::string(KEYRAY_SOURCE_DIR) + "/scenes")) {
        if (entry.path().extension() != ".yaml") continue;
        EXPECT_NO_THROW(loadScene(entry.path().string())) << entry.path();
        ++count;
    }
    EXPECT_GT(count, 0);
}

}  // namespace
}  // namespace keyray::scene

namespace keyray::scene {
namespace {

TEST(Loader, ArraysRepeatAnObjectOnAGridWithDeterministicVariation) {
    const std::string yaml = R"(keyray: 1
objects:
  - name: ground
    shape: {type: plane}
  - array: {count: [3, 1, 2], spacing: [2, 0, 5], seed: 7, scale_jitter: [0, 1, 0], colors: ["#ff0000", [0, 0, 1]]}
    object: {name: house, shape: {type: box, size: [1, 2, 1]}, position: [0, 1, 0], parent: ground}
)";
    const SceneDesc a = parseScene(yaml, "s.yaml", "/"), b = parseScene(yaml, "s.yaml", "/");
    ASSERT_EQ(a.objects.size(), 7u);
    EXPECT_EQ(a.objects[1].name, "house_0_0_0");
    EXPECT_EQ(a.objects[6].name, "house_2_0_1");
    EXPECT_EQ(a.objects[6].parent, 0);
    // centred: x in {-2, 0, 2}, z in {-2.5, 2.5}
    EXPECT_NEAR(a.objects[1].position.value(0).x, -2, 1e-12);
    EXPECT_NEAR(a.objects[6].position.value(0).z, 2.5, 1e-12);
    for (std::size_t i = 1; i < 7; ++i) {
        const double sy = a.objects[i].scale.value(0).y;
        EXPECT_GE(sy, 1);
        EXPECT_LT(sy, 2);
        // a taller box is raised so that its base stays at y = 0: centre at half its height
        EXPECT_NEAR(a.objects[i].position.value(0).y, sy, 1e-12);
        EXPECT_EQ(a.objects[i].scale.value(0), b.objects[i].scale.value(0));  // the same seed, the same town
        const glm::dvec3 c = a.objects[i].material.color()->value(0);
        EXPECT_TRUE(c == glm::dvec3(1, 0, 0) || c == glm::dvec3(0, 0, 1));
    }
}

}  // namespace
}  // namespace keyray::scene

namespace keyray::scene {
namespace {

TEST(Loader, TheReadmeExampleValidates) {
    std::ifstream in(std::string(KEYRAY_SOURCE_DIR) + "/README.md");
    std::string line, yaml;
    bool inside = false;
    while (std::getline(in, line)) {
        if (line == "```yaml") { inside = true; continue; }
        if (inside && line == "```") break;
        if (inside) yaml += line + "\n";
    }
    ASSERT_FALSE(yaml.empty());
    const SceneDesc s = parseScene(yaml, "README.md", "/tmp");
    EXPECT_EQ(s.objects.size(), 2u);
    EXPECT_EQ(s.camera.lookAtObject, 0);
}

}  // namespace
}  // namespace keyray::scene
