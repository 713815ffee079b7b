// The light tree's cost per frame: LightSet built from a scene's frame with the tree and with uniform
// selection (their difference is the tree's build), and the tree's choices per second from random
// shading points. A timing: run it on a quiet machine (scripts/bench-lights.sh does).
//
//   build/bench_light_tree [scene.yaml] [repetitions]   (default scenes/many-lights.yaml, 200)

#include <keyray/render/lights.hpp>
#include <keyray/render/render_scene.hpp>
#include <keyray/render/sampling.hpp>
#include <keyray/scene/loader.hpp>
#include <keyray/scene/snapshot.hpp>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

int main(int argc, char** argv) {
    using namespace keyray;
    using Clock = std::chrono::steady_clock;
    const auto seconds = [](Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); };
    const std::string path = argc > 1 ? argv[1] : "scenes/many-lights.yaml";
    const int repetitions = argc > 2 ? std::atoi(argv[2]) : 200;
    const scene::SceneDesc desc = scene::loadScene(path);
    render::EmbreeDevice device;
    render::RenderScene scene(desc, device);
    const scene::FrameSnapshot frame = scene::evaluate(desc, desc.render.firstFrame);
    scene.update(frame);
    double best[2] = {1e30, 1e30};
    std::size_t lights = 0;
    for (int r = 0; r < repetitions; ++r)
        for (int k = 0; k < 2; ++k) {
            const auto start = Clock::now();
            const render::LightSet set(frame, scene, nullptr, nullptr, k == 0 ? scene::LightSamplerKind::Tree : scene::LightSamplerKind::Uniform);
            best[k] = std::min(best[k], seconds(start));
            lights = set.size();
        }
    std::printf("%zu lights: LightSet with the tree %.3f ms, uniform %.3f ms: the tree's build %.3f ms (best of %d)\n", lights, 1e3 * best[0],
                1e3 * best[1], 1e3 * (best[0] - best[1]), repetitions);
    const render::LightSet set(frame, scene, nullptr, nullptr, scene::LightSamplerKind::Tree);
    render::Rng rng(1, 0, 0, 0);
    constexpr int kChoices = 1000000;
    std::size_t chosen = 0;
    const auto start = Clock::now();
    for (int i = 0; i < kChoices; ++i) {
        const glm::vec3 p(20 * rng.uniform() - 10, 3 * rng.uniform(), 150 * rng.uniform());
        chosen += set.pick(p, glm::vec3(0, 1, 0), rng.uniform()).has_value();
    }
    const double s = seconds(start);
    std::printf("tree: %.0f ns a choice (%zu of %d points had a light; tree of %zu nodes, depth %zu)\n", 1e9 * s / kChoices, chosen, kChoices,
                set.tree().nodeCount(), set.tree().depth());
}
