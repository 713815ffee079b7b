// keyray_obj_load FILE.obj [SMOOTH_DEGREES]: times loadObj in-process (no start-up, no scene), for
// docs/PERFORMANCE.md's comparison with Blender's importer. Not installed.

#include <keyray/core/error.hpp>
#include <keyray/scene/mesh_files.hpp>

#include <chrono>
#include <cstdio>
#include <ctime>
#include <string>

int main(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: keyray_obj_load FILE.obj [SMOOTH_DEGREES]\n");
        return 64;
    }
    keyray::shapes::Smoothing smoothing;
    if (argc > 2) smoothing = {true, std::stod(argv[2])};
    try {
        const auto wall = std::chrono::steady_clock::now();
        const std::clock_t cpu = std::clock();
        const auto mesh = keyray::scene::loadObj(argv[1], smoothing, keyray::scene::progressFromEnvironment());
        const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall).count();
        std::printf("loadObj %s: %zu triangles, %zu vertices, %.2f s wall, %.2f s cpu\n", argv[1], mesh->triangleCount(),
                    mesh->positions.size(), seconds, double(std::clock() - cpu) / CLOCKS_PER_SEC);
    } catch (const keyray::Error& e) {
        std::fprintf(stderr, "%s\n", e.what());
        return 65;
    }
}
