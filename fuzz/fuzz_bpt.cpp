// The Bezier patch (BPT) reader and its tessellation.
#include "fuzz_common.hpp"

#include <keyray/scene/mesh_files.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string path = keyray::fuzz::writeInput(data, size, "model.bpt");
    keyray::fuzz::expectAnswer([&] { (void)keyray::scene::tessellate(keyray::scene::readBezierPatches(path), 2); });
    return 0;
}
