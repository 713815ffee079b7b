// The OBJ loader (tinyobjloader behind keyray's checks), with smoothing on so that the normal
// building runs too.
#include "fuzz_common.hpp"

#include <keyray/scene/mesh_files.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string path = keyray::fuzz::writeInput(data, size, "model.obj");
    keyray::fuzz::expectAnswer([&] {
        keyray::scene::LoadProgress quiet;
        quiet.when = keyray::scene::LoadProgress::When::Never;
        (void)keyray::scene::loadObj(path, {true, 60}, quiet);
    });
    return 0;
}
