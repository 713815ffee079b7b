// Deforming meshes in the render layer: the frame's vertices reach Embree (refitted, not rebuilt), objects
// sharing a Deformer share one prototype, and a rigid object of the same mesh keeps its own; an emissive
// deforming mesh is light-sampled on its deformed triangles.

#include <keyray/render/lights.hpp>
#include <keyray/render/render_scene.hpp>
#include <keyray/scene/snapshot.hpp>

#include "morphing_squares.hpp"

#include <gtest/gtest.h>

namespace keyray::render {
namespace {

using testing::morphingSquares;

TEST(Deform, RefittedVerticesAreHitAndSharedDeformersInstance) {
    const scene::SceneDesc s = morphingSquares(3, 2);  // one deformed, shared by two objects; one rigid
    EmbreeDevice device;
    RenderScene scene(s, device);
    EXPECT_EQ(scene.prototypeCount(), 2u);  // one deformed, shared by two objects; one rigid
    for (double frame : {1.0, 1.5, 2.0}) {
        const UpdateStats stats = scene.update(scene::evaluate(s, frame));
        EXPECT_EQ(stats.deformed, 1u);
        const double lift = frame - 1;
        for (int i = 0; i < 3; ++i) {
            SurfaceHit hit;
            ASSERT_TRUE(scene.intersect({3.0f * float(i) + 0.3f, 0.6f, -5}, {0, 0, 1}, 100, hit)) << i;
            EXPECT_NEAR(hit.distance, i < 2 ? 5 + lift : 5, 1e-5) << "object " << i << " frame " << frame;
            EXPECT_NEAR(hit.shadingNormal.z, -1, 1e-6);
        }
    }
    // The same frame again writes nothing
    const scene::FrameSnapshot again = scene::evaluate(s, 2.0);
    scene.update(again);
    EXPECT_EQ(scene.update(again).deformed, 0u);
}

TEST(Deform, AnEmissiveMorphIsLightSampledWhereItsVerticesAre) {
    // The square lifted to z = 1 by its morph at frame 2, and the same square placed there rigidly: next
    // event estimation from a receiver below sees the same light (sample by sample, and by density)
    scene::SceneDesc morphing = morphingSquares(1, 1), placed = morphingSquares(1, 0);
    placed.objects[0].position = anim::Vec3Channel(glm::dvec3(0, 0, 1));
    for (scene::SceneDesc* s : {&morphing, &placed}) {
        materials::Emissive e;
        e.color = scene::ColorChannel(glm::dvec3(1));
        e.intensity = scene::ScalarChannel(5.0);
        s->objects[0].material.kind = e;
    }
    EmbreeDevice device;
    RenderScene deformed(morphing, device), rigid(placed, device);
    const scene::FrameSnapshot deformedFrame = scene::evaluate(morphing, 2.0), rigidFrame = scene::evaluate(placed, 2.0);
    deformed.update(deformedFrame);
    rigid.update(rigidFrame);
    const LightSet deformedLights(deformedFrame, deformed), rigidLights(rigidFrame, rigid);
    ASSERT_EQ(deformedLights.size(), 1u);
    ASSERT_EQ(rigidLights.size(), 1u);
    const glm::vec3 receiver(0.3f, 0.4f, -2), up(0, 0, 1);
    for (float ux : {0.1f, 0.45f, 0.8f})
        for (float uy : {0.2f, 0.7f}) {
            LightSample a, b;
            ASSERT_TRUE(deformedLights.sample(0, 1, receiver, up, {ux, uy}, a));
            ASSERT_TRUE(rigidLights.sample(0, 1, receiver, up, {ux, uy}, b));
            const glm::vec3 pa = receiver + a.distance * a.wi, pb = receiver + b.distance * b.wi;
            EXPECT_NEAR(pa.z, 1, 1e-5) << "the sample lies on the lifted square";
            for (int c = 0; c < 3; ++c) EXPECT_NEAR(pa[c], pb[c], 1e-5) << ux << " " << uy;
            EXPECT_NEAR(a.pdf, b.pdf, 1e-5 * b.pdf);
            EXPECT_EQ(a.radiance, b.radiance);
            // A ray that hits the deformed square: the density of choosing that point, as the rigid one's
            SurfaceHit hit;
            ASSERT_TRUE(deformed.intersect(receiver, a.wi, 100, hit));
            EXPECT_NEAR(hit.distance, a.distance, 1e-5);
            EXPECT_NEAR(deformedLights.pdfHit(receiver, up, hit), b.pdf, 1e-5 * b.pdf);
        }
}

}  // namespace
}  // namespace keyray::render
