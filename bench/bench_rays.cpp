// keyray's ray throughput on the geometry of ../shared/bench/embree_ceiling.cpp: the same 15 spheres
// of 16k triangles (here one mesh instanced 15 times, as keyray builds scenes) and ground quad, the same
// camera rays and random incoherent rays, traced through RenderScene::intersect, which also computes the
// hit's position and normals for shading. Compare with the ceiling's rtcIntersect1 figures in one run:
//
//   scripts/bench-renderer.sh        (builds and runs both)
//   build/bench_rays 1280 720 0 8    # width height threads(0 = all) repetitions

#include "bench_geometry.hpp"

#include <keyray/render/render_scene.hpp>

#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>

#include <pmmintrin.h>
#include <xmmintrin.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <random>

using namespace keyray;

int main(int argc, char** argv) {
    const int W = argc > 1 ? std::atoi(argv[1]) : 1280, H = argc > 2 ? std::atoi(argv[2]) : 720;
    const int threads = argc > 3 ? std::atoi(argv[3]) : 0;
    const int reps = argc > 4 ? std::atoi(argv[4]) : 8;
    tbb::global_control gc(tbb::global_control::max_allowed_parallelism,
                           threads > 0 ? std::size_t(threads) : std::size_t(tbb::this_task_arena::max_concurrency()));

    scene::SceneDesc s;
    const auto sphere = bench::uvSphere(0.5f, 64);
    for (int x = -2; x <= 2; ++x)
        for (int z = 0; z < 3; ++z) {
            scene::ObjectDesc o;
            o.shape = bench::meshShape(sphere);
            o.position = scene::Vec3Channel(glm::dvec3(x * 1.2, 0, 4 + z * 1.5));
            s.objects.push_back(o);
        }
    scene::ObjectDesc ground;
    ground.shape.kind = shapes::Plane{};
    ground.position = scene::Vec3Channel(glm::dvec3(0, -0.5, 0));
    s.objects.push_back(ground);

    render::EmbreeDevice device;
    render::RenderScene renderScene(s, device);
    renderScene.update(scene::evaluate(s, 1));

    const float inf = std::numeric_limits<float>::infinity();
    auto dirOf = [&](int px, int py) {
        const float fx = (2.f * (float(px) + 0.5f) / float(W) - 1.f) * float(W) / float(H) * 0.6f;
        const float fy = (1.f - 2.f * (float(py) + 0.5f) / float(H)) * 0.6f;
        return glm::normalize(glm::vec3(fx, fy, 1.f));
    };
    std::atomic<long> hits{0};
    auto camera = [&]() {
        tbb::parallel_for(tbb::blocked_range<int>(0, H, 1), [&](const tbb::blocked_range<int>& r) {
            _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
            _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
            long h = 0;
            render::SurfaceHit hit;
            for (int y = r.begin(); y < r.end(); ++y)
                for (int x = 0; x < W; ++x) h += renderScene.intersect({0, 0.5f, 0}, dirOf(x, y), inf, hit, true);
            hits += h;
        });
    };
    auto packets = [&]() {
        tbb::parallel_for(tbb::blocked_range<int>(0, H / 2, 1), [&](const tbb::blocked_range<int>& r) {
            _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
            _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
            long h = 0;
            render::SurfaceHit packet[8];
            bool found[8];
            const int valid[8] = {1, 1, 1, 1, 1, 1, 1, 1};
            glm::vec3 origins[8], directions[8];
            for (int y2 = r.begin(); y2 < r.end(); ++y2)
                for (int x4 = 0; x4 < W / 4; ++x4) {
                    for (int k = 0; k < 8; ++k) {
                        origins[k] = {0, 0.5f, 0};
                        directions[k] = dirOf(x4 * 4 + (k & 3), y2 * 2 + (k >> 2));
                    }
                    renderScene.intersect8(origins, directions, valid, packet, found);
                    for (int k = 0; k < 8; ++k) h += found[k];
                }
            hits += h;
        });
    };
    auto incoherent = [&]() {
        tbb::parallel_for(tbb::blocked_range<int>(0, H, 1), [&](const tbb::blocked_range<int>& r) {
            _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
            _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
            std::minstd_rand rng(unsigned(r.begin()));
            std::uniform_real_distribution<float> U(-1.f, 1.f);
            long h = 0;
            render::SurfaceHit hit;
            for (int y = r.begin(); y < r.end(); ++y)
                for (int x = 0; x < W; ++x) {
                    const glm::vec3 o(U(rng) * 3, 0.6f + U(rng) * 0.5f, 5 + U(rng) * 2);
                    float dx, dy, dz;
                    do {
                        dx = U(rng);
                        dy = U(rng);
                        dz = U(rng);
                    } while (dx * dx + dy * dy + dz * dz > 1 || dx * dx + dy * dy + dz * dz < 1e-4f);
                    h += renderScene.intersect(o, glm::normalize(glm::vec3(dx, dy, dz)), inf, hit);
                }
            hits += h;
        });
    };
    auto bench = [&](auto fn, const char* name) {
        fn();
        double best = 1e9;
        for (int i = 0; i < reps; ++i) {
            const auto a = std::chrono::steady_clock::now();
            fn();
            best = std::min(best, std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count());
        }
        std::printf("%s: %.1f Mrays/s (best of %d, %dx%d)\n", name, W * double(H) / best / 1e6, reps, W, H);
    };
    bench(camera, "keyray camera, one by one (RenderScene::intersect)");
    bench(packets, "keyray camera, 4x2 packets as rendered (RenderScene::intersect8)");
    bench(incoherent, "keyray incoherent (RenderScene::intersect)");
    std::printf("triangles: %zu in one instanced mesh x 15, threads %d\n", sphere->triangleCount(), threads);
}
