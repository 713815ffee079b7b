// Evaluating a scene built in code (no YAML): transforms, parenting, camera basis, visibility.

#include <keyray/scene/snapshot.hpp>

#include <gtest/gtest.h>

#include <glm/gtc/matrix_transform.hpp>

namespace keyray::scene {
namespace {

TEST(Snapshot, EulerOrderIsXThenYThenZAboutFixedAxes) {
    ObjectDesc o;
    o.rotation = Vec3Channel(glm::dvec3(90, 90, 0));
    // Rx(90) takes +Y to +Z; then Ry(90) takes +Z to +X
    const glm::dvec4 v = localTransform(o, 0) * glm::dvec4(0, 1, 0, 0);
    EXPECT_NEAR(v.x, 1, 1e-12);
    EXPECT_NEAR(v.y, 0, 1e-12);
    EXPECT_NEAR(v.z, 0, 1e-12);
}

TEST(Snapshot, TranslateRotateScaleOrder) {
    ObjectDesc o;
    o.position = Vec3Channel(glm::dvec3(10, 0, 0));
    o.rotation = Vec3Channel(glm::dvec3(0, 0, 90));
    o.scale = Vec3Channel(glm::dvec3(2, 1, 1));
    // scale x by 2 -> (2, 0, 0); rotate Z 90 -> (0, 2, 0); translate -> (10, 2, 0)
    const glm::dvec4 p = localTransform(o, 0) * glm::dvec4(1, 0, 0, 1);
    EXPECT_NEAR(p.x, 10, 1e-12);
    EXPECT_NEAR(p.y, 2, 1e-12);
}

TEST(Snapshot, ParentTransformIsAppliedAndHiddenParentsHideChildren) {
    SceneDesc s;
    s.objects.resize(2);
    s.objects[0].parent = 1;
    s.objects[0].position = Vec3Channel(glm::dvec3(1, 0, 0));
    s.objects[1].position = Vec3Channel(glm::dvec3(0, 5, 0));
    s.objects[1].scale = Vec3Channel(glm::dvec3(3));
    s.objects[1].visible = ScalarChannel(0.0);
    const FrameSnapshot f = evaluate(s, 1);
    EXPECT_NEAR(f.objects[0].worldFromObject[3].x, 3, 1e-12);
    EXPECT_NEAR(f.objects[0].worldFromObject[3].y, 5, 1e-12);
    EXPECT_FALSE(f.objects[0].visible);
}

TEST(Snapshot, CameraBasisIsOrthonormalAndRightHanded) {
    SceneDesc s;
    s.camera.position = Vec3Channel(glm::dvec3(0, 0, -5));
    const CameraState c = evaluate(s, 1).camera;
    EXPECT_NEAR(c.forward.z, 1, 1e-12);
    EXPECT_NEAR(glm::dot(c.right, c.up), 0, 1e-12);
    EXPECT_NEAR(c.right.x, -1, 1e-12);  // looking down +Z with +Y up, +X is on the left
    EXPECT_NEAR(c.up.y, 1, 1e-12);
    // Looking straight down the up vector still gives a valid basis
    s.camera.position = Vec3Channel(glm::dvec3(0, 10, 0));
    const CameraState down = evaluate(s, 1).camera;
    EXPECT_NEAR(glm::length(down.right), 1, 1e-12);
    EXPECT_NEAR(glm::dot(down.right, down.forward), 0, 1e-12);
}

}  // namespace
}  // namespace keyray::scene
