// Motion blur and depth of field against closed forms: a streak's length and profile, a rotation's arc
// against the average of sub-frames, the closed shutter against the render without one, and the thin
// lens's circle of confusion.

#include <keyray/core/error.hpp>
#include <keyray/render/camera.hpp>
#include <keyray/render/render_scene.hpp>
#include <keyray/render/renderer.hpp>
#include <keyray/scene/loader.hpp>

#include "morphing_squares.hpp"

#include <gtest/gtest.h>

#include <tbb/global_control.h>

#include <cmath>
#include <string>
#include <vector>

namespace keyray::render {
namespace {

scene::SceneDesc parse(const std::string& text) { return scene::parseScene(text, "motion.yaml", "."); }

Film renderFrame(const scene::SceneDesc& scene, double frame, RenderSettingsOverride settings = {}, FrameStats* statsOut = nullptr) {
    settings.embreeIsa = "sse4.2";
    Renderer renderer(scene, settings);
    FrameStats stats;
    Film film = renderer.render(frame, stats);
    if (statsOut) *statsOut = stats;
    return film;
}

double luminance(const Film& film, int x, int y) {
    const glm::vec3 l = film.at(x, y).meanRadiance();
    return (double(l.x) + l.y + l.z) / 3;
}

double total(const Film& film) {
    double sum = 0;
    for (int y = 0; y < film.height(); ++y)
        for (int x = 0; x < film.width(); ++x) sum += luminance(film, x, y);
    return sum;
}

/// Energy-weighted mean squared distance (pixels^2) of the image from film point (cx, cy).
double secondMoment(const Film& film, double cx, double cy) {
    double sum = 0, weight = 0;
    for (int y = 0; y < film.height(); ++y)
        for (int x = 0; x < film.width(); ++x) {
            const double w = luminance(film, x, y), dx = x + 0.5 - cx, dy = y + 0.5 - cy;
            sum += w * (dx * dx + dy * dy);
            weight += w;
        }
    return sum / weight;
}

// An emissive ball 10 pixels across crossing a 96 x 16 frame at 60 pixels per frame (6 units a frame at
// depth 10, where tan(fov / 2) = 0.08 makes 10 pixels a unit), centred at frame 2
std::string crossingBall(const std::string& shutter, const std::string& lens = "") {
    return "keyray: 1\n"
           "render: {resolution: [96, 16], frames: [1, 3], spp: 256, max_bounces: 0, filter: box" +
           shutter +
           "}\n"
           "camera: {position: [0, 0, -10], look_at: [0, 0, 0], fov: 9.148695" + lens + "}\n"
           "objects:\n"
           "  - name: ball\n"
           "    shape: {type: sphere, radius: 0.5}\n"
           "    material: {type: emissive, color: [1, 1, 1], intensity: 1}\n"
           "    position: {keys: [[1, [-6, 0, 0]], [3, [6, 0, 0]]]}\n";
}

TEST(MotionBlur, ShutterFormsInTheSceneAndOnTheCommandLine) {
    auto shutterOf = [](const std::string& value) {
        return scene::parseScene("keyray: 1\nrender: {shutter: " + value + "}\n", "s.yaml", ".").render.shutter;
    };
    auto same = [](const scene::Shutter& a, const scene::Shutter& b) { return a.open == b.open && a.close == b.close; };
    EXPECT_TRUE(same(shutterOf("0.5"), {-0.25, 0.25}));
    EXPECT_TRUE(same(shutterOf("[-0.1, 0.3]"), {-0.1, 0.3}));
    EXPECT_TRUE(same(shutterOf("{length: 0.5, placement: start}"), {0, 0.5}));
    EXPECT_TRUE(same(shutterOf("{length: 0.5, placement: end}"), {-0.5, 0}));
    EXPECT_FALSE(scene::parseScene("keyray: 1\n", "s.yaml", ".").render.shutter.isOpen());
    EXPECT_EQ(scene::parseScene("keyray: 1\nrender: {motion_steps: auto}\n", "s.yaml", ".").render.motionSteps, 0);
    EXPECT_EQ(scene::parseScene("keyray: 1\nrender: {motion_steps: 7}\n", "s.yaml", ".").render.motionSteps, 7);
    EXPECT_TRUE(same(scene::parseShutter("0.5"), {-0.25, 0.25}));
    EXPECT_TRUE(same(scene::parseShutter("0.5:start"), {0, 0.5}));
    EXPECT_TRUE(same(scene::parseShutter("0.5:end"), {-0.5, 0}));
    EXPECT_TRUE(same(scene::parseShutter("-0.25,0.25"), {-0.25, 0.25}));
    EXPECT_FALSE(scene::parseShutter("0").isOpen());
    EXPECT_THROW(scene::parseShutter("0.5:middle"), Error);
    EXPECT_THROW(scene::parseShutter("2"), Error);
}

TEST(MotionBlur, ClosedShutterEqualsNoShutterBitForBit) {
    const scene::SceneDesc none = parse(crossingBall(""));
    const scene::SceneDesc closed = parse(crossingBall(", shutter: [0.25, 0.25]"));
    RenderSettingsOverride zero;
    zero.shutter = scene::Shutter{0, 0};
    const Film a = renderFrame(none, 2), b = renderFrame(closed, 2), c = renderFrame(none, 2, zero);
    for (int y = 0; y < a.height(); ++y)
        for (int x = 0; x < a.width(); ++x) {
            ASSERT_EQ(a.at(x, y).meanRadiance(), b.at(x, y).meanRadiance()) << x << ", " << y;
            ASSERT_EQ(a.at(x, y).meanRadiance(), c.at(x, y).meanRadiance()) << x << ", " << y;
        }
    EXPECT_GT(total(a), 0);
}

TEST(MotionBlur, CrossingBallLeavesStreakOfShutterTimesSpeedWithBoxProfile) {
    const scene::SceneDesc sharp = parse(crossingBall(""));
    const scene::SceneDesc blurred = parse(crossingBall(", shutter: 0.5"));
    FrameStats stats;
    const Film still = renderFrame(sharp, 2), streak = renderFrame(blurred, 2, {}, &stats);
    EXPECT_EQ(stats.movingInstances, 1);
    // The same light over the frame: the streak spreads the ball, it does not add or lose any
    EXPECT_NEAR(total(streak) / total(still), 1.0, 0.03);
    // Column sums: a box 0.5 x 60 = 30 pixels long, blurred at its ends by the ball's 10-pixel width
    // (symmetrically, so that it is still at half height 15 pixels either side of the centre)
    std::vector<double> columns(std::size_t(streak.width()), 0.0);
    for (int x = 0; x < streak.width(); ++x)
        for (int y = 0; y < streak.height(); ++y) columns[std::size_t(x)] += luminance(streak, x, y);
    const double plateau = total(still) / 30;
    int above = 0;
    for (int x = 0; x < streak.width(); ++x) above += columns[std::size_t(x)] > plateau / 2;
    EXPECT_NEAR(above, 30, 1.5);
    // Flat inside: every column of the middle 18 (where the whole ball passes) within 6 % of the box's height
    for (int x = 48 - 9; x < 48 + 9; ++x) EXPECT_NEAR(columns[std::size_t(x)] / plateau, 1.0, 0.06) << "column " << x;
    // Nothing beyond the ends (15 pixels of streak, 5 of ball, and one for the perspective)
    for (int x = 0; x < 48 - 21; ++x) EXPECT_EQ(columns[std::size_t(x)], 0.0) << "column " << x;
    for (int x = 48 + 21; x < 96; ++x) EXPECT_EQ(columns[std::size_t(x)], 0.0) << "column " << x;
}

TEST(MotionVectors, CrossingBallMovesSixtyPixelsAFrameOnScreen) {
    RenderSettingsOverride aovs;
    aovs.aovs = true;
    for (const std::string shutter : {"", ", shutter: 0.5"}) {
        const Film film = renderFrame(parse(crossingBall(shutter)), 2, aovs);
        // 6 units a frame at depth z is 600 / z pixels (the ball's front, at 9.5 to 10, a little more than 60),
        // and world +x is image left (the camera looks along +z with +y up)
        const Pixel& centre = film.at(48, 8);
        ASSERT_GT(centre.coverage, 0u);
        const float depth = centre.depth / float(centre.coverage);
        EXPECT_GT(depth, 9.45f);
        ASSERT_NE(film.motionAt(48, 8), nullptr);
        EXPECT_NEAR(film.motionAt(48, 8)->x / float(centre.coverage), -600 / depth, 0.3f);
        EXPECT_NEAR(film.motionAt(48, 8)->y / float(centre.coverage), 0.0f, 0.5f);
        EXPECT_EQ(*film.motionAt(2, 2), glm::vec2(0));  // nothing there
    }
}

TEST(MotionBlur, PixelsAreTheSameForAnyThreadCountWithShutterAndLens) {
    const scene::SceneDesc s = parse(crossingBall(", shutter: 0.5", ", lens_radius: 0.3, focus_distance: 8"));
    auto withThreads = [&](int threads) {
        tbb::global_control limit(tbb::global_control::max_allowed_parallelism, std::size_t(threads));
        return renderFrame(s, 2);
    };
    const Film one = withThreads(1), two = withThreads(2);
    for (int y = 0; y < one.height(); ++y)
        for (int x = 0; x < one.width(); ++x) ASSERT_EQ(one.at(x, y).meanRadiance(), two.at(x, y).meanRadiance()) << x << ", " << y;
}

TEST(MotionBlur, LightChangingInsideTheShutterBlends) {
    // A point light red until frame 2, blue from it (step); the shutter [-0.25, 0.25] about frame 2 sees
    // each half the time, so the lit floor is the mean of the red-lit and the blue-lit one
    auto scene = [](const std::string& shutter) {
        return parse("keyray: 1\n"
                     "render: {resolution: [24, 24], frames: [1, 3], spp: 64, max_bounces: 0" + shutter + "}\n"
                     "camera: {position: [0, 3, -3], look_at: [0, 0, 0], fov: 40}\n"
                     "lights: [{type: point, position: [0, 2, 0], intensity: 10,\n"
                     "          color: {interpolation: step, keys: [[1, [1, 0, 0]], [2, [0, 0, 1]]]}}]\n"
                     "objects: [{name: floor, shape: {type: plane, size: 20}}]\n");
    };
    auto mean = [](const Film& film) {
        glm::dvec3 sum(0);
        for (int y = 0; y < film.height(); ++y)
            for (int x = 0; x < film.width(); ++x) sum += glm::dvec3(film.at(x, y).meanRadiance());
        return sum / double(film.width() * film.height());
    };
    const glm::dvec3 red = mean(renderFrame(scene(""), 1.9)), blue = mean(renderFrame(scene(""), 2.1));
    const glm::dvec3 blended = mean(renderFrame(scene(", shutter: [-0.25, 0.25]"), 2));
    ASSERT_GT(red.x, 0.01);
    ASSERT_GT(blue.z, 0.01);
    EXPECT_NEAR(blended.x / red.x, 0.5, 0.03);
    EXPECT_NEAR(blended.z / blue.z, 0.5, 0.03);
}

// A bar turning 180 degrees a frame about the view axis: with shutter 0.5 it sweeps a quarter turn
std::string turningBar(int spp, const std::string& shutter) {
    return "keyray: 1\n"
           "render: {resolution: [48, 48], frames: [1, 3], spp: " +
           std::to_string(spp) + ", max_bounces: 0, filter: box" + shutter +
           "}\n"
           "camera: {position: [0, 0, -5], look_at: [0, 0, 0], fov: 24}\n"
           "objects:\n"
           "  - name: bar\n"
           "    shape: {type: box, size: [1.8, 0.2, 0.2]}\n"
           "    material: {type: emissive, color: [1, 1, 1], intensity: 1}\n"
           "    rotation: {keys: [[1, [0, 0, -180]], [3, [0, 0, 180]]]}\n";
}

TEST(MotionBlur, TurningBarBlursAlongItsArcAsTheAverageOfSubFrames) {
    // Two motion steps only: a quarter turn is an arc because Embree slerps the rotation
    const Film blurred = renderFrame(parse(turningBar(256, ", shutter: 0.5, motion_steps: 2")), 2);
    const scene::SceneDesc still = parse(turningBar(16, ""));
    Renderer renderer(still, [] {
        RenderSettingsOverride o;
        o.embreeIsa = "sse4.2";
        return o;
    }());
    std::vector<double> average(48 * 48, 0.0);
    constexpr int kSubFrames = 64;
    for (int i = 0; i < kSubFrames; ++i) {
        FrameStats stats;
        const Film film = renderer.render(2 - 0.25 + 0.5 * (i + 0.5) / kSubFrames, stats);
        for (int y = 0; y < 48; ++y)
            for (int x = 0; x < 48; ++x) average[std::size_t(y * 48 + x)] += luminance(film, x, y) / kSubFrames;
    }
    // 4 x 4 blocks, so that the comparison is of the blur, not of either side's noise
    double worst = 0, sumBlur = 0, sumAverage = 0;
    for (int by = 0; by < 12; ++by)
        for (int bx = 0; bx < 12; ++bx) {
            double a = 0, b = 0;
            for (int y = 4 * by; y < 4 * by + 4; ++y)
                for (int x = 4 * bx; x < 4 * bx + 4; ++x) {
                    a += luminance(blurred, x, y) / 16;
                    b += average[std::size_t(y * 48 + x)] / 16;
                }
            worst = std::max(worst, std::fabs(a - b));
            sumBlur += a;
            sumAverage += b;
        }
    EXPECT_LT(worst, 0.05);
    EXPECT_NEAR(sumBlur / sumAverage, 1.0, 0.02);
}

// An emissive ball of radius 0.02 on the axis at depth 4, seen by a 64 x 64 camera with fov 30
std::string ballOnAxis(const std::string& lens) {
    return "keyray: 1\n"
           "render: {resolution: [64, 64], spp: 256, max_bounces: 0, filter: box}\n"
           "camera: {position: [0, 0, 0], look_at: [0, 0, 1], fov: 30" +
           lens +
           "}\n"
           "objects:\n"
           "  - name: ball\n"
           "    shape: {type: sphere, radius: 0.02}\n"
           "    material: {type: emissive, color: [1, 1, 1], intensity: 1}\n"
           "    position: [0, 0, 4]\n";
}

TEST(DepthOfField, PointAtFocusDistanceStaysSharp) {
    const Film pinhole = renderFrame(parse(ballOnAxis("")), 1);
    const Film lens = renderFrame(parse(ballOnAxis(", lens_radius: 0.2, focus_distance: 4")), 1);
    const Film byObject = renderFrame(parse(ballOnAxis(", aperture: 0.125, focal_length: 50, focus: ball")), 1);
    const double sharp = secondMoment(pinhole, 32, 32);
    EXPECT_NEAR(secondMoment(lens, 32, 32), sharp, 0.1);
    EXPECT_NEAR(secondMoment(byObject, 32, 32), sharp, 0.1);
    EXPECT_NEAR(total(lens) / total(pinhole), 1.0, 0.02);
}

TEST(DepthOfField, CircleOfConfusionMatchesThinLens) {
    const double pinhole = secondMoment(renderFrame(parse(ballOnAxis("")), 1), 32, 32);
    for (const double focus : {2.0, 8.0}) {
        const Film film = renderFrame(parse(ballOnAxis(", lens_radius: 0.2, focus_distance: " + std::to_string(focus))), 1);
        // A uniform disc of radius R has E[r^2] = R^2 / 2; the ball's own image adds its variance
        const double measured = std::sqrt(2 * (secondMoment(film, 32, 32) - pinhole));
        // On the plane of focus the rays from the lens meet the point's depth d over a disc of radius
        // A |d - f| / d; the film shows that plane at 64 / (2 f tan 15 deg) pixels a unit
        const double expected = 0.2 * std::fabs(4 - focus) / 4 * 64 / (2 * focus * std::tan(15 * kPi / 180));
        EXPECT_NEAR(measured, expected, 1.0) << "focus at " << focus;
    }
}

TEST(DepthOfField, PolygonalApertureIsUniformOnThePolygon) {
    // A square (four blades) of circumradius 1 turned 45 degrees has its sides on x, y = +-sqrt(1/2)
    for (int i = 0; i < 4096; ++i) {
        const glm::vec2 u((float(i % 64) + 0.5f) / 64, (float(i / 64) + 0.5f) / 64);
        const glm::vec2 p = sampleAperture(u, 4, 45);
        EXPECT_LE(std::max(std::fabs(p.x), std::fabs(p.y)), std::sqrt(0.5f) + 1e-5f);
    }
    // Uniform: the inner square of half the side gets a quarter of the points
    int inner = 0;
    for (int i = 0; i < 4096; ++i) {
        const glm::vec2 p = sampleAperture({(float(i % 64) + 0.5f) / 64, (float(i / 64) + 0.5f) / 64}, 4, 45);
        inner += std::max(std::fabs(p.x), std::fabs(p.y)) < std::sqrt(0.5f) / 2;
    }
    EXPECT_NEAR(inner / 4096.0, 0.25, 0.02);
}

}  // namespace
}  // namespace keyray::render

namespace keyray::render {
namespace {

// The Embree side: rays at shutter times 0, 1/2 and 1 meet moving and deforming shapes where the
// channels put them at those times

TEST(MotionBlur, RaysAtShutterTimesMeetObjectsWhereTheChannelsPutThem) {
    // fps 1: frame 1 is 0 s, frame 2 is 1 s; a ball moving 1 along z, a box spinning about its own
    // centre, and a child on a pivot turning a quarter turn
    const scene::SceneDesc s = parse(
        "keyray: 1\n"
        "render: {fps: 1, frames: [1, 2]}\n"
        "objects:\n"
        "  - {name: ball, shape: {type: sphere, radius: 0.5}, position: {keys: [[1, [0, 0, 0]], [2, [0, 0, 1]]]}}\n"
        "  - {name: spinner, shape: {type: box, size: [2, 0.2, 0.2]}, position: [5, 0, 0], rotation: {keys: [[1, [0, 0, 0]], [2, [0, 0, 90]]]}}\n"
        "  - {name: pivot, position: [10, 0, 0], rotation: {keys: [[1, [0, 0, 0]], [2, [0, 90, 0]]]}}\n"
        "  - {name: moon, parent: pivot, shape: {type: sphere, radius: 0.1}, position: [2, 0, 0]}\n");
    EmbreeDevice device;
    RenderScene scene(s, device);
    scene.update(scene::evaluate(s, 1.5), ShutterTimes{0, 1, 0});
    const std::vector<Instance>& instances = scene.instances();
    ASSERT_EQ(instances.size(), 3u);
    EXPECT_EQ(instances[0].motionSteps, 2);  // a straight line
    EXPECT_EQ(instances[1].motionSteps, 2);  // a turn about its own centre: slerp is exact
    EXPECT_GT(instances[2].motionSteps, 2);  // an orbit: its translation is an arc
    for (const float time : {0.0f, 0.5f, 1.0f}) {
        SurfaceHit hit;
        ASSERT_TRUE(scene.intersect({0, 0, -5}, {0, 0, 1}, 100, hit, false, time));
        EXPECT_NEAR(hit.distance, 4.5 + time, 1e-4) << time;
        // Every instance's transform at this time is the channels' own
        const std::vector<glm::dmat4> world = scene::worldTransforms(s, time);
        for (std::size_t i = 0; i < instances.size(); ++i) {
            const glm::mat4 embree = scene.worldFromObjectAt(unsigned(i), time), truth(world[std::size_t(instances[i].object)]);
            for (int c = 0; c < 4; ++c)
                for (int r = 0; r < 4; ++r) EXPECT_NEAR(embree[c][r], truth[c][r], instances[i].object == 3 && time == 0.5f ? 2e-3 : 1e-5) << i << " " << time;
        }
    }
    // The bar's end, 1 from its centre, is at 45 degrees half way: on the arc, not the chord (0.707)
    SurfaceHit hit;
    const float c = std::sqrt(0.5f) * 0.95f;
    EXPECT_TRUE(scene.intersect({5 + c, c, -5}, {0, 0, 1}, 100, hit, false, 0.5f));
    // The shutter closed again: one transform each
    scene.update(scene::evaluate(s, 1.5));
    for (const Instance& instance : scene.instances()) EXPECT_EQ(instance.motionSteps, 1);
}

TEST(DeformationBlur, RaysAtShutterTimesMeetTheMeshAsItDeforms) {
    // A unit square at z = 0 whose one morph target lifts it by 1 along z, weight 0 at 0 s and 1 at 1 s
    const scene::SceneDesc s = testing::morphingSquares(1, 1);

    EmbreeDevice device;
    RenderScene scene(s, device);
    const UpdateStats stats = scene.update(scene::evaluate(s, 1.5), ShutterTimes{0, 1, 0});
    EXPECT_EQ(stats.deformedSteps, 2);  // linear in time: two buffers are exact
    for (const float time : {0.0f, 0.25f, 0.5f, 1.0f}) {
        SurfaceHit hit;
        ASSERT_TRUE(scene.intersect({0.3f, 0.6f, -5}, {0, 0, 1}, 100, hit, false, time));
        EXPECT_NEAR(hit.distance, 5 + time, 1e-5) << time;
    }
    // Closed again: the frame's vertices only
    scene.update(scene::evaluate(s, 1.5));
    SurfaceHit hit;
    ASSERT_TRUE(scene.intersect({0.3f, 0.6f, -5}, {0, 0, 1}, 100, hit));
    EXPECT_NEAR(hit.distance, 5.5, 1e-5);
}

}  // namespace
}  // namespace keyray::render
