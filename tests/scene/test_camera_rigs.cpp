// Camera rigs: the orbit loops without a repeated frame; the path moves at constant speed, eases,
// looks ahead, banks within its bound, and keeps its up vector through vertical tangents.

#include <keyray/core/error.hpp>
#include <keyray/scene/camera_rigs.hpp>
#include <keyray/scene/loader.hpp>
#include <keyray/scene/snapshot.hpp>

#include <gtest/gtest.h>

#include <glm/geometric.hpp>

#include <cmath>
#include <numeric>

namespace keyray::scene {
namespace {

SceneDesc parse(const std::string& text) { return parseScene(text, "rig.yaml", "/"); }

TEST(OrbitRig, LoopsSeamlesslyWithoutADuplicatedFrame) {
    const SceneDesc s = parse("keyray: 1\nrender: {frames: [1, 24], loop: true}\ncamera: {orbit: {center: [0, 1, 0], radius: 5, height: 2}}\n");
    const double step = 360.0 / 24;
    for (int f = 1; f <= 24; ++f) {
        const glm::dvec3 p = evaluate(s, f).camera.position;
        const double angle = glm::degrees(std::atan2(p.x, -p.z));
        EXPECT_NEAR(std::remainder(angle - (f - 1) * step, 360.0), 0, 1e-9) << f;
        EXPECT_NEAR(std::hypot(p.x, p.z), 5, 1e-12);
        EXPECT_NEAR(p.y, 3, 1e-12);
    }
    // Frame 25 (one past the end) would be frame 1 again; frame 24 is not
    EXPECT_GT(glm::length(evaluate(s, 24).camera.position - evaluate(s, 1).camera.position), 1);
    EXPECT_LT(glm::length(evaluate(s, 25).camera.position - evaluate(s, 1).camera.position), 1e-9);
    // Without loop the last frame closes the circle
    const SceneDesc open = parse("keyray: 1\nrender: {frames: [1, 24]}\ncamera: {orbit: {radius: 5}}\n");
    EXPECT_LT(glm::length(evaluate(open, 24).camera.position - evaluate(open, 1).camera.position), 1e-9);
    // It looks at its centre
    EXPECT_NEAR(glm::dot(evaluate(s, 7).camera.forward, glm::normalize(glm::dvec3(0, 1, 0) - evaluate(s, 7).camera.position)), 1, 1e-12);
}

const char* kPath = R"(keyray: 1
render: {frames: [1, 60], fps: 24}
camera:
  path:
    points: {interpolation: catmull-rom, keys: [[1, [0, 1, 0]], [10, [10, 1, 2]], [40, [14, 1, 20]], [60, [0, 1, 30]]]}
    ease: 0
)";

TEST(PathRig, ArcLengthGivesEqualDistancesPerFrame) {
    const SceneDesc s = parse(kPath);
    std::vector<double> steps;
    for (int f = 1; f < 60; ++f) steps.push_back(glm::length(evaluate(s, f + 1).camera.position - evaluate(s, f).camera.position));
    const double mean = std::accumulate(steps.begin(), steps.end(), 0.0) / double(steps.size());
    for (std::size_t i = 0; i < steps.size(); ++i) EXPECT_NEAR(steps[i] / mean, 1, 0.01) << "frame " << i + 1;
    // and it goes the whole way, from the first waypoint to the last
    EXPECT_LT(glm::length(evaluate(s, 1).camera.position - glm::dvec3(0, 1, 0)), 1e-9);
    EXPECT_LT(glm::length(evaluate(s, 60).camera.position - glm::dvec3(0, 1, 30)), 1e-6);
}

TEST(PathRig, KeyTimingWhenAskedAndEaseAtTheEnds) {
    SceneDesc keyed = parse(std::string(kPath) + "    constant_speed: false\n");
    EXPECT_LT(glm::length(evaluate(keyed, 10).camera.position - glm::dvec3(10, 1, 2)), 1e-9);
    SceneDesc eased = parse(std::string(kPath).replace(std::string(kPath).find("ease: 0"), 7, "ease: 0.2"));
    const double first = glm::length(evaluate(eased, 2).camera.position - evaluate(eased, 1).camera.position);
    const double middle = glm::length(evaluate(eased, 31).camera.position - evaluate(eased, 30).camera.position);
    EXPECT_LT(first, 0.2 * middle);  // starts slowly
    for (double p = 0; p < 1; p += 0.01) EXPECT_LE(easeInOut(p, 0.2), easeInOut(p + 0.01, 0.2));
    EXPECT_NEAR(easeInOut(0.5, 0.2), 0.5, 1e-12);
    EXPECT_NEAR(easeInOut(1, 0.2), 1, 1e-12);
}

TEST(PathRig, LooksAheadBanksWithinItsBoundAndKeepsUpStable) {
    const SceneDesc s = parse(kPath);
    double largestRoll = 0;
    for (int f = 1; f <= 60; ++f) {
        const CameraState c = evaluate(s, f).camera;
        const double roll = std::asin(std::clamp(-glm::dot(c.right, glm::dvec3(0, 1, 0)), -1.0, 1.0));
        largestRoll = std::max(largestRoll, std::fabs(roll));
        EXPECT_GT(c.up.y, 0.9) << f;  // never upside down
    }
    EXPECT_GT(largestRoll, glm::radians(1.0));   // it does bank in the turns
    EXPECT_LE(largestRoll, glm::radians(15.0) + 1e-9);  // by at most the default bound

    // A path that climbs straight up: the up vector carries through, no flip
    const SceneDesc climb = parse(R"(keyray: 1
render: {frames: [1, 30]}
camera:
  path:
    points: {interpolation: catmull-rom, keys: [[1, [0, 0, 0]], [10, [0, 0, 5]], [20, [0, 5, 6]], [30, [0, 10, 6]]]}
    ease: 0
    bank: 0
)");
    glm::dvec3 previous = evaluate(climb, 1).camera.up;
    for (int f = 2; f <= 30; ++f) {
        const glm::dvec3 up = evaluate(climb, f).camera.up;
        EXPECT_GT(glm::dot(up, previous), 0.8) << "the up vector jumped at frame " << f;
        previous = up;
    }
}

/// The camera's roll about its view direction, from level: the signed angle from `up` made
/// perpendicular to the view to the camera's up (radians), positive when the up leans to the left as
/// the rig's roll is.
double rollFromLevel(const CameraState& c, const glm::dvec3& up = {0, 1, 0}) {
    const glm::dvec3 level = glm::normalize(up - glm::dot(up, c.forward) * c.forward);
    return std::atan2(glm::dot(glm::cross(c.up, level), c.forward), glm::dot(level, c.up));
}

TEST(PathRig, TheFlythroughBanksWithinItsBoundAtEveryFrame) {
    // Its path dives into a left turn and climbs out of a right one: a rotation-minimising frame
    // alone drifts from level there by tens of degrees (frames 100-120 showed the ground tilted 30-50)
    const SceneDesc s = loadScene(KEYRAY_SOURCE_DIR "/scenes/flythrough.yaml");
    const double limit = glm::radians(s.camera.path.bank.value(0));
    double largest = 0;
    for (double f = s.render.firstFrame; f <= s.render.lastFrame; f += 0.25) {
        const double roll = rollFromLevel(evaluate(s, f).camera);
        EXPECT_LE(std::fabs(roll), limit + 1e-9) << "frame " << f << ": roll " << glm::degrees(roll);
        largest = std::max(largest, std::fabs(roll));
    }
    EXPECT_GT(largest, glm::radians(2.0));  // it does bank
}

TEST(PathRig, ATightClimbingTurnBanksExactlyToItsBound) {
    // A descending tight right turn into a climbing tight left one, fast: the coordinated-turn angle
    // is far past the bound, so the roll must sit at the bound, and never past it
    const SceneDesc s = parse(R"(keyray: 1
render: {frames: [1, 60], fps: 24}
camera:
  path:
    points: {interpolation: catmull-rom, keys: [[1, [0, 30, 0]], [10, [20, 22, 0]], [20, [24, 16, 12]], [30, [16, 12, 20]], [40, [10, 18, 30]], [50, [16, 26, 40]], [60, [30, 34, 42]]]}
    ease: 0
    bank: 12
    look_ahead: 4
)");
    double largest = 0;
    for (double f = 1; f <= 60; f += 0.25) {
        const CameraState c = evaluate(s, f).camera;
        const double roll = rollFromLevel(c);
        EXPECT_LE(std::fabs(roll), glm::radians(12.0) + 1e-9) << "frame " << f << ": roll " << glm::degrees(roll);
        // the roll the rig reports is the roll the camera has
        EXPECT_NEAR(roll, evaluateRig(s, worldTransforms(s, s.render.timeOfFrame(f)), f).roll, 1e-9) << f;
        largest = std::max(largest, std::fabs(roll));
    }
    EXPECT_NEAR(largest, glm::radians(12.0), 1e-6);
}

TEST(PathRig, Errors) {
    try {
        parse("keyray: 1\ncamera: {position: [0, 0, 0], orbit: {radius: 2}}\n");
        FAIL();
    } catch (const Error& e) {
        EXPECT_STREQ(e.what(), "rig.yaml:2:9: camera: give one of 'position', 'orbit' and 'path'");
    }
    try {
        parse("keyray: 1\ncamera: {path: {points: [0, 0, 0]}}\n");
        FAIL();
    } catch (const Error& e) {
        EXPECT_STREQ(e.what(), "rig.yaml:2:25: camera.path.points: expected a channel of at least two waypoints at different frames");
    }
}

}  // namespace
}  // namespace keyray::scene
