// The animation-update benchmark: 1,000 key-framed objects sharing one 20,000-triangle mesh. Per frame:
// spline evaluation of every object's channels, instance transforms, top-level commit. Against: one full
// build of all their geometry, the 20 million transformed triangles as one BVH (what a renderer without
// instancing rebuilds every frame).
//
//   build/bench_update [objects] [frames]

#include "bench_geometry.hpp"

#include <keyray/render/render_scene.hpp>
#include <keyray/scene/snapshot.hpp>

#include <embree3/rtcore.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <random>

using namespace keyray;

namespace {

double seconds(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace

int main(int argc, char** argv) {
    const int objects = argc > 1 ? std::atoi(argv[1]) : 1000;
    const int frames = argc > 2 ? std::atoi(argv[2]) : 48;
    const auto mesh = bench::uvSphere(0.5f, 71);  // 20,164 triangles less the collapsed pole ones

    // 1,000 objects with catmull-rom position, linear rotation and eased scale channels
    scene::SceneDesc s;
    s.render.firstFrame = 1;
    s.render.lastFrame = frames;
    std::mt19937_64 rng(1);
    std::uniform_real_distribution<double> u(-20, 20);
    for (int i = 0; i < objects; ++i) {
        scene::ObjectDesc o;
        o.shape = bench::meshShape(mesh);
        std::vector<anim::Key<glm::dvec3>> position, rotation, scale;
        for (int k = 0; k < 8; ++k) {
            const double t = s.render.timeOfFrame(1 + k * frames / 7.0);
            position.push_back({t, {u(rng), u(rng), u(rng)}, {}, {}, {}, {}, {}});
            rotation.push_back({t, {u(rng) * 9, u(rng) * 9, u(rng) * 9}, {}, {}, {}, {}, {}});
            scale.push_back({t, glm::dvec3(1 + 0.02 * u(rng)), {}, {}, {}, {}, {}});
        }
        o.position = scene::Vec3Channel(position, {anim::Interpolation::CatmullRom, {}, {}});
        o.rotation = scene::Vec3Channel(rotation, {anim::Interpolation::Linear, {}, {}});
        o.scale = scene::Vec3Channel(scale, {anim::Interpolation::Ease, {}, {}});
        s.objects.push_back(o);
    }

    render::EmbreeDevice device;
    auto start = std::chrono::steady_clock::now();
    render::RenderScene renderScene(s, device);
    renderScene.update(scene::evaluate(s, 1));
    const double instancedBuild = seconds(start);

    // Per-frame update, every object moving
    double evaluate = 0, update = 0, commit = 0;
    for (int f = 2; f <= frames; ++f) {
        start = std::chrono::steady_clock::now();
        const scene::FrameSnapshot snapshot = scene::evaluate(s, f);
        evaluate += seconds(start);
        const render::UpdateStats stats = renderScene.update(snapshot);
        update += stats.updateSeconds;
        commit += stats.commitSeconds;
    }
    const double perFrame = (evaluate + update + commit) / (frames - 1);

    // One full build: every object's triangles transformed into one flat scene
    const scene::FrameSnapshot snapshot = scene::evaluate(s, 1);
    RTCScene flat = rtcNewScene(device.get());
    RTCGeometry g = rtcNewGeometry(device.get(), RTC_GEOMETRY_TYPE_TRIANGLE);
    const std::size_t vertexCount = mesh->positions.size() * std::size_t(objects), triangleCount = mesh->triangleCount() * std::size_t(objects);
    auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 12, vertexCount));
    auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 12, triangleCount));
    start = std::chrono::steady_clock::now();
    for (int i = 0; i < objects; ++i) {
        const glm::mat4 m(snapshot.objects[std::size_t(i)].worldFromObject);
        const std::size_t vBase = mesh->positions.size() * std::size_t(i);
        for (std::size_t v = 0; v < mesh->positions.size(); ++v) {
            const glm::vec3 p = glm::vec3(m * glm::vec4(mesh->positions[v], 1));
            for (int c = 0; c < 3; ++c) vertices[3 * (vBase + v) + std::size_t(c)] = p[c];
        }
        for (std::size_t k = 0; k < mesh->indices.size(); ++k)
            indices[mesh->indices.size() * std::size_t(i) + k] = unsigned(vBase) + mesh->indices[k];
    }
    rtcCommitGeometry(g);
    rtcAttachGeometry(flat, g);
    rtcReleaseGeometry(g);
    rtcCommitScene(flat);
    const double fullBuild = seconds(start);
    rtcReleaseScene(flat);

    std::printf("objects %d sharing one mesh of %zu triangles (%zu triangles in all), %d frames\n", objects,
                mesh->triangleCount(), triangleCount, frames - 1);
    std::printf("per-frame update: %.3f ms (spline evaluation %.3f ms, instance transforms %.3f ms, top-level commit %.3f ms)\n",
                perFrame * 1e3, evaluate / (frames - 1) * 1e3, update / (frames - 1) * 1e3, commit / (frames - 1) * 1e3);
    std::printf("instanced scene, first build: %.1f ms\n", instancedBuild * 1e3);
    std::printf("full build of all geometry (flat BVH): %.1f ms\n", fullBuild * 1e3);
    std::printf("update / full build: %.3f %%\n", 100 * perFrame / fullBuild);
}
