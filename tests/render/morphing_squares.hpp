#pragma once
// A morphing test scene shared by the deformation tests (test_deform.cpp) and deformation blur
// (test_motion.cpp).

#include <keyray/scene/deform.hpp>
#include <keyray/scene/scene_desc.hpp>

#include <memory>
#include <string>
#include <vector>

namespace keyray::render::testing {

/// A unit square in XY at z = 0 facing -Z, with one morph target lifting it by (0, 0, 1), its weight
/// keyed 0 at frame 1 and 1 at frame 2 (fps 1): \p count objects "square0", ... at x = 0, 3, 6, ..., the
/// first \p deformed of them sharing the morph, the others rigid
inline scene::SceneDesc morphingSquares(int count, int deformed) {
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
    for (int i = 0; i < count; ++i) {
        scene::ObjectDesc o;
        o.name = "square" + std::to_string(i);
        o.shape.kind = mesh;
        o.position = anim::Vec3Channel(glm::dvec3(3.0 * i, 0, 0));
        if (i < deformed) o.deformer = deformer;  // the others stay rigid
        s.objects.push_back(o);
    }
    return s;
}

}  // namespace keyray::render::testing
