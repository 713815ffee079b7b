// Deforming meshes in the render layer: the frame's vertices reach Embree (refitted, not rebuilt), objects
// sharing a Deformer share one prototype, and a rigid object of the same mesh keeps its own.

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

}  // namespace
}  // namespace keyray::render
