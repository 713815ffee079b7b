// Deforming meshes in the render layer: the frame's vertices reach Embree (refitted, not rebuilt), objects
// sharing a Deformer share one prototype, and a rigid object of the same mesh keeps its own.

#include <keyray/render/render_scene.hpp>
#include <keyray/scene/snapshot.hpp>

#include <gtest/gtest.h>

namespace keyray::render {
namespace {

/// A unit square in XY at z = 0 facing -Z, with one morph target lifting it by (0, 0, 1), its weight
/// keyed 0 at frame 1 and 1 at frame 2 (fps 1)
scene::SceneDesc morphingSquares() {
    auto base = std::make_shared<shapes::MeshData>();
    base->positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
    base->normals.assign(4, glm::vec3(0, 0, -1));
    base->indices = {0, 2, 1, 0, 3, 2};
    auto morph = std::make_shared<scene::MorphTargets>();
    morph->targets.push_back({std::vector<glm::vec3>(4, glm::vec3(0, 0, 1)), {}, {}});
    morph->defaultWeights = {0};
    auto deformer = std::make_shared<scene::Deformer>();
    deformer->base = base;
    deformer->morph = morph;
    std::vector<anim::Key<double>> keys(2);
    keys[1].time = keys[1].value = 1;
    deformer->weights.emplace_back(keys, anim::ChannelOptions{anim::Interpolation::Linear});
    scene::SceneDesc s;
    s.render.fps = 1;
    shapes::Mesh mesh;
    mesh.file = "square";
    mesh.mesh = base;
    for (int i = 0; i < 3; ++i) {
        scene::ObjectDesc o;
        o.name = "square" + std::to_string(i);
        o.shape.kind = mesh;
        o.position = anim::Vec3Channel(glm::dvec3(3.0 * i, 0, 0));
        if (i < 2) o.deformer = deformer;  // the third stays rigid
        s.objects.push_back(o);
    }
    return s;
}

TEST(Deform, RefittedVerticesAreHitAndSharedDeformersInstance) {
    const scene::SceneDesc s = morphingSquares();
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
