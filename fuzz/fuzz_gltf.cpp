// The glTF importer: the input as a .gltf (JSON) when it starts with '{' or white space, else as a
// .glb. Buffers and images it refers to resolve in the scratch folder.
#include "fuzz_common.hpp"

#include <keyray/scene/gltf_import.hpp>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const bool json = size > 0 && (data[0] == '{' || data[0] == ' ' || data[0] == '\n');
    const std::string path = keyray::fuzz::writeInput(data, size, json ? "model.gltf" : "model.glb");
    keyray::fuzz::expectAnswer([&] { (void)keyray::scene::importGltf(path, "fuzz", -1, 0); });
    return 0;
}
